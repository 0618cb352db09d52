#pragma once
// What `decompose` and `batch` share: the options that say how one mesh is decomposed,
// and the run of one mesh around decompose() — read, refuse if too large, repair if
// needed, segment, and afterwards label the input's faces with their parts.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/segment.h"
#include "sealdec/surface_repair.h"

namespace sealdec::cli {

/// The shared options as the command line gives them.
struct MeshRunArgs {
  std::string proxies = "auto", metric = "l21", surfaceBoundary = "free", repair = "auto";
  /// --max-memory as written; empty = the machine's memory (see machineMemoryBytes).
  std::string maxMemory;
  bool noSmooth = false;
  /// The options registered directly (λ, concavity, TetGen's switches).
  DecomposeOptions options;
};

/// Registers --proxies, --metric, --surface-boundary, --lambda, --concavity,
/// --tet-quality, --max-tet-volume, --no-smooth, --repair and --max-memory on `cmd`.
/// `args` must outlive the parse.
void addMeshRunOptions(CLI::App& cmd, MeshRunArgs& args);

/// The shared options resolved into the library's.
struct MeshRunSettings {
  DecomposeOptions decompose;  ///< with smoothing, the surface rule and the memory limit set
  VsaOptions vsa;              ///< used when a mesh has no --seg
  RepairOptions repair;
  std::string segmentationSource;  ///< how VSA was run, for the report
};
/// @throw Error(InvalidArgument) for values the parser's checks cannot catch.
MeshRunSettings resolveMeshRun(const MeshRunArgs& args);

/// One mesh read and ready for decompose().
struct PreparedMesh {
  /// The surface to decompose: the input, or the input flipped or rebuilt (see repair).
  TriMesh surface;
  std::vector<std::int32_t> regions;  ///< one label per face of `surface`
  /// Set when the input passed decompose()'s check as it was read (no repair): spares
  /// decompose() that check. Its fingerprint is of `surface`'s content, so it survives a move.
  std::optional<CheckedSurface> checked;
  /// Per input face, its nearest face of `surface` when the surface was rebuilt; empty
  /// when the surface's faces are the input's.
  std::vector<Index> inputToSurface;
  /// The report's account of the input, repair and segmentation, with warnings (not yet
  /// printed). Its decomposedSurface is left null (writeMeshOutput sets it), so that
  /// `surface` may move.
  RunInfo info;
};

/// Reads `meshPath`, refuses it when the run would need more than the memory limit (before
/// any repair or segmentation), repairs it as settings.repair says, and takes its regions
/// from `segPath` (carried over to a rebuilt surface) or, when that is empty, from VSA.
/// Fills `prepared` (a new one) as it goes, so that after an exception its info still holds what was
/// learnt before (the reader's warnings).
/// With `deferSegmentation`, no VSA is run here: `regions` stays empty and
/// decomposePrepared() segments the surface while TetGen runs.
void prepareMesh(const std::filesystem::path& meshPath, const std::string& segPath, const MeshRunSettings& settings,
                 PreparedMesh& prepared, bool deferSegmentation = false);

/// decompose() on a prepared mesh: along its regions, or, where prepareMesh deferred the
/// segmentation, from the bare surface with VSA beside TetGen (the report's segmentation
/// figures are filled in then).
Decomposition decomposePrepared(PreparedMesh& prepared, const MeshRunSettings& settings, const DecomposeOptions& options);

/// Prints each warning as a `sealdec: warning: ...` line on stderr.
void printWarnings(const std::vector<std::string>& warnings);

/// Makes facePart speak of the input's faces when the surface was rebuilt (each input face
/// takes the part of its nearest rebuilt face); does nothing otherwise.
void labelInputFaces(Decomposition& decomposition, const PreparedMesh& prepared);

/// Writes the output folder of one mesh whose facePart already labels the input's faces
/// (see labelInputFaces). `surface` is the surface decomposed (prepared.surface, unless
/// the caller moved it elsewhere); it is saved beside the parts when it was rebuilt.
void writeMeshOutput(const std::filesystem::path& dir, const Decomposition& decomposition,
                     const PreparedMesh& prepared, const TriMesh& surface);

}  // namespace sealdec::cli
