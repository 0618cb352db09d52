#pragma once
// What `decompose` and `batch` share: the options that say how one mesh is decomposed,
// and the run of one mesh around decompose() — read, refuse if too large, decompose
// (which repairs and segments as the options say), and afterwards label the input file's
// faces with their parts.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "output_options.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"
#include "sealdec/segment.h"
#include "sealdec/surface_repair.h"

namespace sealdec::cli {

/// --repair's word: what is done with a surface TetGen cannot take. Voxel is RepairMode::Auto
/// without the local repair; thicken=T gives Thicken with its thickness (MeshRunArgs::thickness).
enum class RepairChoice { Never, Auto, Voxel, Always, Thicken };
const char* toString(RepairChoice choice);  ///< "never", "auto", "voxel", "always", "thicken"

/// --repair's word "thicken=T": T (a finite number > 0) goes to `thickness` and the word
/// becomes "thicken"; false when T is not such a number. Any other word is left as it is.
bool takeThickness(std::string& word, double& thickness);

/// The shared options as the command line gives them.
struct MeshRunArgs {
  std::string proxies = "auto";
  VsaMetric metric = VsaMetric::L21;
  SurfaceBoundary surfaceBoundary = SurfaceBoundary::Free;
  RepairChoice repair = RepairChoice::Auto;
  double thickness = 0;  ///< thicken=T's T; 0 = the default thickness
  /// --max-memory as written; empty = the machine's memory (see machineMemoryBytes).
  std::string maxMemory;
  bool noSmooth = false;
  bool exactCuts = false;  ///< --exact-cuts: every cut the exact min cut (CutOptions::exactCutTets = 0)
  bool force = false;      ///< --force: write into a folder that holds files sealdec did not write
  /// --convexity; negative = not given: kHullsConvexity with --hulls, else off.
  double convexity = -1;
  /// The options registered directly (λ, concavity, TetGen's switches).
  DecomposeOptions options;
  FolderOutputArgs output;  ///< --format, --single-file, --hulls, --hull-vertices
};

/// Registers --proxies, --metric, --surface-boundary, --lambda, --concavity,
/// --tet-quality, --max-tet-volume, --no-smooth, --repair, --max-memory, --force and the
/// folder's output options (output_options.h) on `cmd`.
/// `args` must outlive the parse.
void addMeshRunOptions(CLI::App& cmd, MeshRunArgs& args);

/// The shared options resolved into the library's.
struct MeshRunSettings {
  /// With smoothing, the surface rule, the repair and the memory limit set.
  DecomposeOptions decompose;
  VsaOptions vsa;                  ///< used when a mesh has no --seg
  std::string segmentationSource;  ///< how VSA was run, for the report
  bool force = false;
  FolderOutputSettings output;
};
/// @throw Error(InvalidArgument) for values the parser's checks cannot catch.
MeshRunSettings resolveMeshRun(const MeshRunArgs& args);

/// One mesh read and ready for decompose(), which repairs it where it needs it.
struct PreparedMesh {
  /// The input as read: its triangles, and which of the file's faces each came from.
  ReadResult read;
  /// From --seg: one label per triangle of read.mesh; empty: VSA beside TetGen.
  std::vector<std::int32_t> regions;
  /// The report's account of the input, repair and segmentation, with warnings (not yet
  /// printed). Its decomposedSurface is left null (writeMeshOutput sets it).
  RunInfo info;
};

/// Reads `meshPath`, refuses it when the run would need more than the memory limit (before
/// any repair or segmentation), and takes its regions from `segPath` (one label per face of
/// the file, or per triangle), or leaves them to VSA when that is empty. Fills `prepared`
/// (a new one) as it goes, so that after an exception its info still holds what was learnt
/// before (the reader's warnings).
void prepareMesh(const std::filesystem::path& meshPath, const std::string& segPath, const MeshRunSettings& settings,
                 PreparedMesh& prepared);

/// decompose() on a prepared mesh, with the repair settings.repair says (the library's own
/// repair path), along its regions or from the bare surface with VSA beside TetGen. Fills
/// in the report's repair and segmentation figures and the repair's warning, and makes
/// facePart label the faces of the input file (a polygon takes the part holding most of
/// its area).
Decomposition decomposePrepared(PreparedMesh& prepared, const MeshRunSettings& settings,
                                const DecomposeOptions& options);

/// The account of a finished decomposition in `prepared.info`: repair (with its warning)
/// and segmentation. decomposePrepared calls it; a batch's store stage calls it on the
/// decomposition decomposeBatch made.
void recordRun(const Decomposition& decomposition, PreparedMesh& prepared);

/// Makes facePart label the faces of the input file where it had polygons (each takes the
/// part holding most of its area); does nothing for a file of triangles.
void labelFileFaces(Decomposition& decomposition, const PreparedMesh& prepared);

/// The part of each triangle of the mesh as read (facePart labels the file's faces, which
/// may be polygons).
std::vector<Index> trianglePartsOf(const Decomposition& decomposition, const PreparedMesh& prepared);

/// Prints each warning as a `sealdec: warning: ...` line on stderr.
void printWarnings(const std::vector<std::string>& warnings);

/// Writes the output folder of one mesh (see writeDecomposition for the rules on `dir` and
/// settings.force) in the format settings.output asks for, with the parts' hulls when it asks
/// for them (which it returns; none otherwise); the surface decomposed is saved beside the
/// parts when the repair rebuilt it.
std::vector<ConvexHull> writeMeshOutput(const std::filesystem::path& dir, const Decomposition& decomposition,
                                        const PreparedMesh& prepared, const MeshRunSettings& settings);

}  // namespace sealdec::cli
