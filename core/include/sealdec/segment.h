#pragma once
/// @file segment.h
/// @brief Surface segmentation by Variational Shape Approximation (Cohen-Steiner, Alliez,
/// Desbrun, SIGGRAPH 2004): the regions R the decomposition cuts along.
///
/// Faces are clustered into K connected regions, each approximated by a planar proxy, so
/// that the total distortion (the sum over faces of the error of the face against its
/// region's proxy) is low. The algorithm:
///  1. One proxy per connected component (faces joined across manifold edges), seeded at
///     the component's face farthest from its area-weighted centroid.
///  2. Insertion rounds until there are K proxies: the most distorted regions (up to
///     `insertionGrowth` × the current count per round) each receive a new proxy at their
///     worst face; those regions are flooded again from their old and new seeds (or the
///     whole surface from all seeds, see `localInsertion`) and the proxies refitted,
///     followed by `iterationsPerInsertion` Lloyd iterations.
///  3. Lloyd iterations until the labels stop changing or `maxIterations`: each proxy's
///     seed is the face of its region with the least error against it; regions grow from
///     the seeds by priority-queue flooding (a 4-ary heap of (error, face) keys), so each
///     region is connected; proxies are refitted to their regions.
///
/// Determinism: the faces are processed in a canonical order computed from their geometry
/// alone (a Morton code of the centroid, then the exact coordinates), and every choice
/// breaks ties by that order. Permuting the input faces therefore permutes the labels and
/// yields exactly the same regions; the same input gives the same output on every run.

#include <cstdint>
#include <span>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

enum class VsaMetric {
  /// L^{2,1}: ∫ |n(x) − N|² dA over the face, i.e. area × squared deviation of the face
  /// normal from the proxy normal N (the area-weighted mean normal of the region,
  /// normalized). Follows orientation: finds planar and near-planar patches.
  L21,
  /// L^2: ∫ d(x, P)² dA, the squared distance to the proxy plane P integrated over the
  /// triangle, (A/6)(d1² + d2² + d3² + d1d2 + d1d3 + d2d3) for corner distances d1, d2, d3.
  /// The proxy is the least-squares plane of the region's triangles (area-weighted
  /// covariance, smallest eigenvector).
  L2,
};
const char* toString(VsaMetric metric);  ///< "l21", "l2"

struct VsaOptions {
  /// Number of proxies (regions) K; 0 (the default, the CLI's "auto") chooses
  /// autoProxyCount(faces). Raised to the number of connected components (each needs one)
  /// and capped at the number of faces.
  int proxies = 0;
  VsaMetric metric = VsaMetric::L21;
  /// Cap on the Lloyd iterations after the last insertion (each: seed, flood, refit);
  /// they stop earlier when the labels stop changing. 0 keeps the partition the
  /// insertion rounds produced.
  int maxIterations = 10;
  /// Lloyd iterations after each insertion round's flood, before the next round.
  int iterationsPerInsertion = 0;
  /// Each insertion round adds max(1, ⌊insertionGrowth × current K⌋) proxies, one per
  /// region, in the most distorted regions (then one flood and refit). 0 inserts one
  /// proxy per round, as the original algorithm.
  double insertionGrowth = 0.25;
  /// After each insertion round, reflood only the regions that received a proxy (from
  /// their old and new seeds) instead of the whole surface. About 15% faster at equal
  /// distortion on the benchmark meshes below, but on boxes it leaves regions spanning
  /// two perpendicular sides that the final iterations do not undo, so it is off.
  bool localInsertion = false;
  // The defaults were chosen by measurement on six Princeton benchmark meshes of 8k–20k
  // faces with 50 proxies (L21 distortion against CPU time): growth 0.25 with global
  // rounds and 10 final iterations gave 3–21% lower distortion than doubling (growth 1)
  // with 30 final iterations on all six, in 70% of its time; one proxy per round was
  // within ±4% of it at twice the time; Lloyd iterations between rounds cost time
  // without gain.
};

struct VsaResult {
  /// One label per face, 0..proxies−1, numbered in order of each region's smallest face
  /// index. Every region is non-empty and connected across manifold edges.
  std::vector<std::int32_t> labels;
  int proxies = 0;         ///< K actually used
  double distortion = 0;   ///< total: sum over faces of the error against the final proxies
  int iterations = 0;      ///< Lloyd iterations after the last insertion
  bool converged = false;  ///< the labels stopped changing before maxIterations
};

/// The proxy count `VsaOptions::proxies = 0` uses: 50 for 4k–50k faces (the count a
/// prototype measured best on the Princeton benchmark meshes of that size), growing by 10
/// per doubling above 50k and shrinking with the square root of the face count below 4k
/// (at least 8), never more than the face count. A starting rule, to be tuned by
/// measurement with `sealdec eval`.
int autoProxyCount(Index faceCount);

/// Segments a triangle mesh into K connected regions by VSA. Any mesh is accepted (open,
/// non-manifold, several components, degenerate faces); regions connect only across edges
/// with exactly two faces. Deterministic, no global state, no output.
/// @throw Error InvalidArgument for a mesh without faces, a face index out of range,
///        proxies < 0, maxIterations < 0, iterationsPerInsertion < 0 or insertionGrowth < 0.
VsaResult segmentSurface(const TriMesh& mesh, const VsaOptions& options = {});

/// An over-segmentation of a labelled mesh, finer than its labels, as a surface segmentation
/// of a real mesh would be: each label's faces are clustered by normal (spherical k-means with
/// `patchesPerLabel` clusters, deterministic farthest-point seeds, area weighted), each cluster
/// is split into face-connected components, and components of fewer than
/// max(4, labelFaces / (20 · patchesPerLabel)) faces are merged into the same-label
/// neighbouring patch they share most edges with. Every patch is connected (across manifold
/// edges) and lies within one label. Patches are numbered 0.. in order of their smallest face.
/// @param labels  one per face, ≥ 0
/// @throw Error(InvalidArgument) for mismatched sizes, a negative label or patchesPerLabel < 1.
std::vector<std::int32_t> overSegment(const TriMesh& mesh, std::span<const std::int32_t> labels,
                                      int patchesPerLabel = 4);

}  // namespace sealdec
