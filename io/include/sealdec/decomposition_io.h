#pragma once
/// @file decomposition_io.h
/// @brief A decomposition's output folder: one OBJ per part, the part of every input
/// face, and a JSON report.

#include <filesystem>
#include <string>

#include "sealdec/decompose.h"

namespace sealdec {

/// What the report says about the run beyond the decomposition itself.
struct RunInfo {
  std::string input;              ///< the input mesh's path
  Index inputVertices = 0;
  double inputVolume = 0;
  double inputArea = 0;
  std::string segmentation;       ///< "file" or "vsa"
  std::string segmentationSource; ///< the .seg path, or the VSA settings
  int proxies = 0;                ///< regions of the segmentation (VSA: K)
  double segmentationSeconds = 0;
  double readSeconds = 0;
  /// The caller's own check of the input (checkSurface) before deciding on a repair; the
  /// report's "check" is this plus decompose()'s.
  double checkSeconds = 0;
  DecomposeOptions options;
  std::string repair = "none";     ///< "none", "flipped" or "voxel" (the surface was rebuilt)
  std::size_t repairFacesTouched = 0;
  double repairVolumeChange = 0;   ///< relative
  std::vector<std::string> warnings;
  /// The surface decomposed, when it is not the input (a voxel repair rebuilt it): written
  /// as DIR/surface.obj, so that `sealdec check` can verify the parts against it.
  const TriMesh* decomposedSurface = nullptr;
};

/// The name of part i's file: "part-000.obj", "part-001.obj", ...
std::string partFileName(std::size_t part);

/// The report as JSON text: input, options, parts (volume, area, cut area, faces),
/// cuts (regions, α), statistics and seconds per stage.
std::string decompositionReport(const Decomposition& decomposition, const RunInfo& info, double writeSeconds);

/// Writes DIR/part-NNN.obj, DIR/faces.seg and DIR/report.json (and DIR/surface.obj when
/// the surface decomposed was rebuilt from the input). The files go into a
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
