#pragma once
// decompose() in three steps, for the batch's pipeline (batch.cpp): checkRun (the memory
// limit, the split into separate solids and the input's check) may run beside other
// meshes; tetrahedralizeRun (TetGen and the tables built on its tets) runs one at a time
// in a process, as TetGen does anyway (its predicates keep static state); finishRun does
// the rest, the cut tree and the parts. The three in turn are decompose().
// Internal to sealdec_parallel.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/decompose_steps.h"

namespace sealdec::detail {

struct PreparedRun {
  /// The input, checked; empty when it holds several separate solids (or before checkRun).
  std::optional<CheckedSurface> checked;
  /// After tetrahedralizeRun: the tetrahedralized input with its regions. Null when the
  /// input holds several separate solids, which finishRun decomposes one by one (each solid
  /// takes its own turn at TetGen there).
  std::unique_ptr<DecompositionProblem> problem;
  std::vector<std::vector<Index>> solids;  ///< the separate solids, when there are several
  DecomposeStats stats;
};

/// The memory limit, the split into separate solids and, for one solid, the input's check.
PreparedRun checkRun(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options);

/// For one solid, prepareProblem on the checked input (the options, the label count,
/// TetGen, the regions). Runs on the calling thread.
void tetrahedralizeRun(std::span<const std::int32_t> regions, const DecomposeOptions& options, PreparedRun& run);

/// The rest of decompose() on what the two steps above made of the same mesh, regions and
/// options.
Decomposition finishRun(const TriMesh& mesh, std::span<const std::int32_t> regions, PreparedRun prepared,
                        const DecomposeOptions& options);

}  // namespace sealdec::detail
