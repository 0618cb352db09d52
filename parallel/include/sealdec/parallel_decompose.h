#pragma once
/// @file parallel_decompose.h
/// @brief sealdec::decompose(): the whole sealed decomposition, run as a oneTBB task tree.

#include <span>

#include "sealdec/decompose.h"
#include "sealdec/segment.h"

namespace sealdec {

/// Splits a closed solid into closed parts along the concave boundaries of a surface
/// segmentation.
/// @param mesh     closed, oriented (outward), manifold, not self-intersecting
/// @param regions  one label per face of `mesh`, any integers; faces with one label that
///                 are connected form a region
/// @return parts numbered by the smallest input face each holds; the same input and
///         options give the same result whatever the thread count.
/// Runs in the caller's task arena (honouring tbb::global_control), or in an arena of
/// `options.threads` threads when that is non-zero. Thread-safe; prints nothing.
/// @throw Error with a code saying what is wrong with the input or options,
///        ErrorCode::ResourceLimit (before any work) when the estimated peak memory is
///        above `options.maxMemoryBytes`, or ErrorCode::Cancelled when `options.cancel`
///        was set. Before returning, the result is held to verifyParts (sealdec/verify.h):
///        parts that are not closed solids or whose volumes do not add up to the input's
///        are never returned (ErrorCode::Internal, a bug).
Decomposition decompose(const TriMesh& mesh, std::span<const std::int32_t> regions,
                        const DecomposeOptions& options = {});

/// The same from the bare mesh: segments the surface with VSA (segmentSurface in
/// sealdec/segment.h) while the input is checked and tetrahedralized, then cuts along the
/// VSA regions. The result equals decompose(mesh, segmentSurface(mesh, vsa).labels,
/// options). `segmentation`, when given, receives the VSA result; the VSA seconds are in
/// stats.seconds.segment.
Decomposition decompose(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options = {},
                        VsaResult* segmentation = nullptr);

}  // namespace sealdec
