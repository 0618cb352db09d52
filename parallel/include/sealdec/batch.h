#pragma once
/// @file batch.h
/// @brief Many decompositions at once: one oneTBB task per mesh, each decomposition's own
/// task tree nested inside it, results in input order, a failing mesh reported with its
/// error while the others go on.
///
/// Two forms. decomposeBatch(items, options) takes meshes already in memory and returns
/// their decompositions. decomposeBatch(count, stages, options) runs caller-supplied
/// stages inside each mesh's task (load: read and segment a file; store: write the
/// output), so that file work overlaps with the other meshes' computation and only the
/// meshes in flight are held in memory. The library itself does no file I/O.

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/segment.h"

namespace sealdec {

/// One mesh of a batch and its surface segmentation (one label per face).
struct BatchItem {
  TriMesh mesh;
  /// One label per face; empty: the mesh is segmented by VSA (BatchOptions::vsa) beside
  /// TetGen, after any repair.
  std::vector<std::int32_t> regions;
  /// Optional: checkSurface(mesh), when the caller has checked the mesh already; decompose()
  /// then skips its own check (see DecomposeOptions::checked).
  std::optional<CheckedSurface> checked = std::nullopt;
};

/// What became of one mesh.
struct BatchResult {
  bool ok = false;
  /// When !ok: what went wrong. std::bad_alloc is reported as Internal with the message
  /// "out of memory"; any other non-sealdec exception as Internal with its what().
  ErrorCode error = ErrorCode::Internal;
  std::string message;
  bool outOfMemory = false;  ///< the failure was std::bad_alloc
  Index faces = 0;           ///< of the input, once loaded
  std::size_t parts = 0;     ///< of the decomposition, when it was made
  /// Wall-clock seconds of the mesh's whole task (load, decompose, store).
  double seconds = 0;
  /// The decomposition itself: kept by decomposeBatch(items, ...) only; the staged form
  /// hands it to `store` and frees it, so that memory stays bounded by the meshes in flight.
  std::optional<Decomposition> decomposition;
};

struct BatchOptions {
  /// Meshes decomposed at once (the number of mesh tasks in flight); 0 = the arena's
  /// concurrency. Threads a mesh task leaves idle help with the other meshes' task trees.
  unsigned jobs = 0;
  /// Threads of the arena the batch runs in; 0 = the caller's arena (honouring
  /// tbb::global_control).
  unsigned threads = 0;
  /// The options of every decomposition. Its `threads` is ignored: each decomposition runs
  /// in the batch's arena. Its `cancel` also stops the batch: meshes not yet started end
  /// with ErrorCode::Cancelled. Its `progress`, if set, is called from every mesh.
  DecomposeOptions decompose;
  /// The segmentation of items without regions.
  VsaOptions vsa;
  /// Optional; called once per mesh as it finishes, from worker threads, possibly
  /// concurrently (it must be thread-safe). `index` is the mesh's position in the input.
  std::function<void(std::size_t index, const BatchResult& result)> finished;
};

/// The stages of one mesh's task, each called inside that task, from worker threads,
/// possibly concurrently for different indices (never twice for one index).
struct BatchStages {
  /// Required: produces mesh `index`'s input (e.g. reads a file and segments it).
  std::function<BatchItem(std::size_t index)> load;
  /// Optional: consumes the decomposition (e.g. writes its output folder). An exception
  /// from it fails that mesh.
  std::function<void(std::size_t index, const BatchItem& item, const Decomposition& decomposition)> store;
  /// Optional: an estimate of mesh `index`'s work (e.g. its file size). Meshes start in
  /// decreasing estimate (ties in input order), which shortens the batch's tail; without
  /// it they start in input order. Results are in input order either way.
  std::function<double(std::size_t index)> cost;
};

/// Decomposes every item; result i is item i's. Larger meshes (by face count) start first.
/// Never throws for a failing mesh (its result says why); throws InvalidArgument only for
/// bad options.
std::vector<BatchResult> decomposeBatch(std::span<const BatchItem> items, const BatchOptions& options = {});

/// Runs `count` mesh tasks of load → decompose → store; result i is mesh i's, without its
/// decomposition. An exception from a stage fails that mesh only.
/// @throw Error(InvalidArgument) when stages.load is empty.
std::vector<BatchResult> decomposeBatch(std::size_t count, const BatchStages& stages, const BatchOptions& options = {});

}  // namespace sealdec
