#pragma once
/// @file decomposition_io.h
/// @brief A decomposition's output folder: the parts (one file each, or one file for all,
/// sealdec/part_files.h), their hulls when asked for, the part of every input face, and a
/// JSON report.

#include <filesystem>
#include <string>

#include "sealdec/decompose.h"
#include "sealdec/hulls.h"
#include "sealdec/part_files.h"

namespace sealdec {

/// What the report says about the run beyond the decomposition itself.
struct RunInfo {
  std::string input;  ///< the input mesh's path
  Index inputVertices = 0;
  double inputVolume = 0;
  double inputArea = 0;
  std::string segmentation;        ///< "file" or "vsa"
  std::string segmentationSource;  ///< the .seg path, or the VSA settings
  int proxies = 0;                 ///< regions of the segmentation (VSA: K)
  double segmentationSeconds = 0;
  double readSeconds = 0;
  /// The caller's own check of the input (checkSurface) before deciding on a repair; the
  /// report's "check" is this plus decompose()'s.
  double checkSeconds = 0;
  DecomposeOptions options;
  std::string repair = "none";  ///< "none", "flipped" or "voxel" (the surface was rebuilt)
  std::size_t repairFacesTouched = 0;
  double repairVolumeChange = 0;  ///< relative
  std::vector<std::string> warnings;
  /// The surface decomposed, when it is not the input (a voxel repair rebuilt it): written
  /// as DIR/surface.obj, so that `sealdec check` can verify the parts against it.
  const TriMesh* decomposedSurface = nullptr;
  /// How the parts (and hulls) are written: format, one file per part or one for all.
  PartFileOptions output;
  /// The parts' collision hulls (computeHulls), one per part, written beside them and
  /// reported (convexity, vertices, the sum of their volumes over the input's); null: none.
  /// Must outlive the write.
  const std::vector<ConvexHull>* hulls = nullptr;
  HullOptions hullOptions;  ///< what the hulls were made with, for the report
  double hullSeconds = 0;
};

/// The name of part i's OBJ file: "part-000.obj", "part-001.obj", ... (other formats:
/// partFileName(part, format) in sealdec/part_files.h).
std::string partFileName(std::size_t part);

/// The report as JSON text: input, options, parts (volume, area, cut area, faces),
/// cuts (regions, α), statistics and seconds per stage.
std::string decompositionReport(const Decomposition& decomposition, const RunInfo& info, double writeSeconds);

/// Writes the parts as `info.output` says (DIR/part-NNN.obj by default), their hulls when
/// `info.hulls` is set, DIR/faces.seg and DIR/report.json (and DIR/surface.obj when the
/// surface decomposed was rebuilt from the input). The files go into a
/// temporary folder beside DIR first, which replaces DIR only once everything is written,
/// so a failed run leaves DIR as it was (and no half-written output).
///
/// DIR must be missing, empty or an earlier decomposition folder (which is replaced as a
/// whole), and may not be or hold the input (`info.input`), the working folder, the home
/// folder or the root (sealdec/output_folder.h). With `force`, a folder holding other files
/// is taken too: sealdec's own files in it are replaced and every other entry stays.
/// @throw Error WriteFailed for a refused target, or naming the path that could not be
///        written, as it would have been inside DIR (the temporary folder is gone by then).
void writeDecomposition(const std::filesystem::path& dir, const Decomposition& decomposition, const RunInfo& info,
                        bool force = false);

}  // namespace sealdec
