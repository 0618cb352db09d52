#pragma once
/// @file metrics.h
/// @brief The Princeton Segmentation Benchmark's four metrics (Chen, Golovinskiy,
/// Funkhouser, "A Benchmark for 3D Mesh Segmentation", SIGGRAPH 2009), computed as the
/// benchmark's evaluation program computes them so that figures compare with published ones.
///
/// A segmentation is one int32 label per face, in face order (a .seg file). Labels need not
/// be contiguous or non-negative; a segment is the set of faces sharing a label (connected
/// or not — the benchmark does not split labels into components). All scores are distances:
/// 0 for identical segmentations, larger for more different ones.
///
/// Conventions (the benchmark's, where it has one):
/// - Rand Index: over unordered pairs of distinct faces, unweighted; reported as 1 − RI.
///   The benchmark divides by n·⌊(n−1)/2⌋ (an integer division) instead of n(n−1)/2; we use
///   the exact pair count, a relative difference below 1/(n−2) (5e-5 on 20,000 faces).
/// - GCE / LCE (Martin et al., ICCV 2001), the benchmark's area-based variant (its "GCEa",
///   "LCEa"): E(S1,S2,f) = 1 − area(R1 ∩ R2) / area(R1) with R1, R2 the segments holding
///   face f; GCE = min(Σ_f E12, Σ_f E21) / n, LCE = Σ_f min(E12, E21) / n, each face counted
///   once. Both are 0 when either segmentation has one segment or one segment per face.
///   `gceFaces` / `lceFaces` are the same with face counts in place of areas (the
///   benchmark's other variant, printed as plain "GCE" / "LCE" by its program).
/// - Hamming (Huang & Dom, ICIP 1995), area weighted, with the candidate as S1 and the
///   reference (human) as S2: Rm ("missing rate") = (T − Σ_j max_i A_ij) / T sums over the
///   reference's segments j the area its best-matching candidate segment misses;
///   Rf ("false alarm rate") = (T − Σ_i max_j A_ij) / T does the same over candidate
///   segments. A_ij is the area shared by candidate segment i and reference segment j, T the
///   total area. A candidate that merges everything has Rm = 0 and a large Rf; one that
///   over-segments has a large Rm and a small Rf. Hamming distance = (Rm + Rf) / 2.
/// - Cut discrepancy: a cut vertex is an endpoint of an edge whose faces carry different
///   labels. For each cut vertex of one segmentation, its distance along mesh edges
///   (Euclidean edge lengths) to the nearest cut vertex of the other; both directions are
///   pooled into one mean, divided by the mesh's average radius (area-weighted mean distance
///   of face centroids from the area-weighted centroid). NaN when either segmentation has no
///   cut. Cut vertices that cannot reach the other cut (another connected component without
///   a cut of the other segmentation) are left out of the mean; the benchmark would add
///   FLT_MAX for them.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "sealdec/mesh.h"
#include "sealdec/topology.h"

namespace sealdec {

/// The benchmark's scores of one candidate against one reference, all in [0, 1] except the
/// cut discrepancy (a multiple of the average radius, NaN when undefined).
struct SegmentationScores {
  double randIndex = 0;  ///< 1 − Rand Index over pairs of faces
  double gce = 0;        ///< Global Consistency Error, area based
  double lce = 0;        ///< Local Consistency Error, area based
  double gceFaces = 0;   ///< Global Consistency Error, face-count based
  double lceFaces = 0;   ///< Local Consistency Error, face-count based
  double hamming = 0;    ///< (hammingRm + hammingRf) / 2
  double hammingRm = 0;  ///< missing rate: reference area not covered by best candidate matches
  double hammingRf = 0;  ///< false-alarm rate: candidate area not covered by best reference matches
  double cutDiscrepancy = std::numeric_limits<double>::quiet_NaN();  ///< NaN: a side has no cut
};

/// What the metrics need of a mesh, computed once and reused across many comparisons
/// (the benchmark compares each candidate with every human segmentation of the mesh).
class SegmentationEvaluator {
 public:
  /// @param mesh  any triangle mesh with at least one face; need not be closed.
  /// @throw Error(InvalidArgument) for a mesh without faces or without area.
  explicit SegmentationEvaluator(const TriMesh& mesh);

  /// @param candidate, reference  one label per face.
  /// @throw Error(InvalidArgument) when a label array's size is not the face count.
  SegmentationScores compare(std::span<const std::int32_t> candidate, std::span<const std::int32_t> reference) const;

  Index numFaces() const { return static_cast<Index>(faceArea_.size()); }
  double averageRadius() const { return averageRadius_; }

 private:
  std::vector<double> faceArea_;
  double averageRadius_ = 0;
  EdgeTable edges_;
  // Vertex adjacency in CSR form with Euclidean edge lengths, for the distance fields.
  std::vector<Index> adjOffsets_, adjVertices_;
  std::vector<double> adjLengths_;
};

/// One candidate against one reference. For many references on one mesh, build a
/// SegmentationEvaluator once instead.
/// @throw Error(InvalidArgument) on a size mismatch or a mesh without faces.
SegmentationScores compareSegmentations(const TriMesh& mesh, std::span<const std::int32_t> candidate,
                                        std::span<const std::int32_t> reference);

/// The mean of compareSegmentations over several references (the benchmark's score of a
/// candidate on one mesh). The cut discrepancy is averaged over the references where it is
/// defined, NaN when it is defined for none; `cutDiscrepancyCount`, when given, receives
/// that number.
/// @throw Error(InvalidArgument) when `references` is empty or a size does not match.
SegmentationScores averageScores(const TriMesh& mesh, std::span<const std::int32_t> candidate,
                                 const std::vector<std::vector<std::int32_t>>& references,
                                 std::size_t* cutDiscrepancyCount = nullptr);

/// The mean of several scores, cut discrepancy over the defined ones (NaN if none); what
/// averageScores and the batch evaluation use. An empty list gives all-NaN scores.
SegmentationScores meanScores(std::span<const SegmentationScores> scores, std::size_t* cutDiscrepancyCount = nullptr);

}  // namespace sealdec
