#include "sealdec/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "cut/distance_field.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"

namespace sealdec {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Arbitrary int32 labels renumbered 0..count-1 in increasing label order.
struct DenseLabels {
  std::vector<Index> id;
  Index count = 0;
};

DenseLabels densify(std::span<const std::int32_t> labels) {
  std::vector<std::int32_t> values(labels.begin(), labels.end());
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  DenseLabels out;
  out.count = static_cast<Index>(values.size());
  out.id.resize(labels.size());
  for (std::size_t f = 0; f < labels.size(); ++f)
    out.id[f] = static_cast<Index>(std::lower_bound(values.begin(), values.end(), labels[f]) - values.begin());
  return out;
}

/// One non-empty cell of the contingency table: the faces in candidate segment a and
/// reference segment b.
struct Cell {
  Index a = 0, b = 0;
  Index faces = 0;
  double area = 0;
};

/// The non-empty cells, grouped by a, in O(n + k1 + k2) time and O(n) memory: a dense
/// k1 × k2 table would be quadratic for a one-segment-per-face segmentation.
std::vector<Cell> contingencyCells(const DenseLabels& s1, const DenseLabels& s2, const std::vector<double>& faceArea) {
  const std::size_t n = s1.id.size();
  std::vector<Index> start(static_cast<std::size_t>(s1.count) + 1, 0);
  for (Index a : s1.id) ++start[a + 1];
  for (Index a = 0; a < s1.count; ++a) start[a + 1] += start[a];
  std::vector<Index> byA(n);
  {
    std::vector<Index> cursor(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < n; ++f) byA[cursor[s1.id[f]]++] = static_cast<Index>(f);
  }
  std::vector<Index> faces(s2.count, 0);
  std::vector<double> area(s2.count, 0.0);
  std::vector<Index> touched;
  std::vector<Cell> cells;
  for (Index a = 0; a < s1.count; ++a) {
    touched.clear();
    for (Index k = start[a]; k < start[a + 1]; ++k) {
      const Index f = byA[k];
      const Index b = s2.id[f];
      if (faces[b]++ == 0) touched.push_back(b);
      area[b] += faceArea[f];
    }
    for (Index b : touched) {
      cells.push_back({a, b, faces[b], area[b]});
      faces[b] = 0;
      area[b] = 0.0;
    }
  }
  return cells;
}

std::uint64_t pairs(std::uint64_t k) { return k * (k - (k > 0 ? 1 : 0)) / 2; }

void checkSize(std::span<const std::int32_t> labels, Index faces, const char* what) {
  if (labels.size() != faces)
    throw Error(ErrorCode::InvalidArgument, std::string(what) + " segmentation has " + std::to_string(labels.size()) +
                                                " labels but the mesh has " + std::to_string(faces) + " faces");
}

}  // namespace

SegmentationEvaluator::SegmentationEvaluator(const TriMesh& mesh) {
  const Index nf = mesh.numFaces();
  if (nf == 0) throw Error(ErrorCode::InvalidArgument, "cannot evaluate segmentations of a mesh without faces");
  faceArea_ = faceAreas(mesh);

  // Average radius, as the benchmark's R3Mesh::AverageRadius: the area-weighted mean
  // distance of face centroids from the area-weighted centroid.
  double total = 0;
  Vec3 centre;
  for (Index f = 0; f < nf; ++f) {
    total += faceArea_[f];
    centre += faceArea_[f] * faceCentroid(mesh, f);
  }
  if (!(total > 0)) throw Error(ErrorCode::InvalidArgument, "cannot evaluate segmentations of a mesh without area");
  centre = centre / total;
  double radius = 0;
  for (Index f = 0; f < nf; ++f) radius += faceArea_[f] * norm(faceCentroid(mesh, f) - centre);
  averageRadius_ = radius / total;

  edges_ = buildEdgeTable(mesh);
  const Index nv = mesh.numVertices();
  adjOffsets_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& e : edges_.vertices) {
    ++adjOffsets_[e[0] + 1];
    ++adjOffsets_[e[1] + 1];
  }
  for (Index v = 0; v < nv; ++v) adjOffsets_[v + 1] += adjOffsets_[v];
  adjVertices_.resize(adjOffsets_.back());
  adjLengths_.resize(adjOffsets_.back());
  std::vector<Index> cursor(adjOffsets_.begin(), adjOffsets_.end() - 1);
  for (const auto& e : edges_.vertices) {
    const double length = norm(mesh.points[e[1]] - mesh.points[e[0]]);
    adjVertices_[cursor[e[0]]] = e[1];
    adjLengths_[cursor[e[0]]++] = length;
    adjVertices_[cursor[e[1]]] = e[0];
    adjLengths_[cursor[e[1]]++] = length;
  }
}

namespace {

/// Per segment of either side: faces and area, summed from the cells, so that a segment
/// lying inside one segment of the other side has a cell area bit-identical to its own area.
struct SegmentSizes {
  std::vector<Index> faces1, faces2;
  std::vector<double> area1, area2;
  double totalArea = 0;
};

SegmentSizes segmentSizes(const std::vector<Cell>& cells, Index count1, Index count2) {
  SegmentSizes z;
  z.faces1.assign(count1, 0);
  z.faces2.assign(count2, 0);
  z.area1.assign(count1, 0.0);
  z.area2.assign(count2, 0.0);
  for (const Cell& c : cells) {
    z.faces1[c.a] += c.faces;
    z.faces2[c.b] += c.faces;
    z.area1[c.a] += c.area;
    z.area2[c.b] += c.area;
    z.totalArea += c.area;
  }
  return z;
}

/// 1 − Rand Index: pairs of faces on which the two disagree (together in one, apart in the
/// other) over all pairs, in exact integer arithmetic.
double randIndexError(const std::vector<Cell>& cells, const SegmentSizes& z, Index n) {
  std::uint64_t together1 = 0, together2 = 0, togetherBoth = 0;
  for (Index k : z.faces1) together1 += pairs(k);
  for (Index k : z.faces2) together2 += pairs(k);
  for (const Cell& c : cells) togetherBoth += pairs(c.faces);
  return static_cast<double>(together1 + together2 - 2 * togetherBoth) / static_cast<double>(pairs(n));
}

/// GCE and LCE, by area and by faces; every face of a cell has the same E12 and E21.
void consistencyErrors(const std::vector<Cell>& cells, const SegmentSizes& z, Index n, SegmentationScores& s) {
  double e12 = 0, e21 = 0, eMin = 0, c12 = 0, c21 = 0, cMin = 0;
  for (const Cell& c : cells) {
    const double w = c.faces;
    const double a12 = z.area1[c.a] > 0 ? 1.0 - c.area / z.area1[c.a] : 0.0;
    const double a21 = z.area2[c.b] > 0 ? 1.0 - c.area / z.area2[c.b] : 0.0;
    const double f12 = 1.0 - static_cast<double>(c.faces) / z.faces1[c.a];
    const double f21 = 1.0 - static_cast<double>(c.faces) / z.faces2[c.b];
    e12 += w * a12;
    e21 += w * a21;
    eMin += w * std::min(a12, a21);
    c12 += w * f12;
    c21 += w * f21;
    cMin += w * std::min(f12, f21);
  }
  s.gce = std::min(e12, e21) / n;
  s.lce = eMin / n;
  s.gceFaces = std::min(c12, c21) / n;
  s.lceFaces = cMin / n;
}

/// Directional Hamming distances: each segment's best match on the other side.
void hammingDistances(const std::vector<Cell>& cells, Index count1, Index count2, double totalArea,
                      SegmentationScores& s) {
  std::vector<double> best1(count1, 0.0), best2(count2, 0.0);
  for (const Cell& c : cells) {
    best1[c.a] = std::max(best1[c.a], c.area);
    best2[c.b] = std::max(best2[c.b], c.area);
  }
  double covered2 = 0, covered1 = 0;
  for (double x : best2) covered2 += x;
  for (double x : best1) covered1 += x;
  s.hammingRm = std::max(0.0, totalArea - covered2) / totalArea;
  s.hammingRf = std::max(0.0, totalArea - covered1) / totalArea;
  s.hamming = 0.5 * (s.hammingRm + s.hammingRf);
}

/// The vertices on the boundaries between a segmentation's segments.
std::vector<Index> cutVertices(const EdgeTable& edges, Index nv, const DenseLabels& labels) {
  std::vector<char> onCut(nv, 0);
  for (Index e = 0; e < edges.numEdges(); ++e) {
    const Index first = edges.faceOffsets[e], last = edges.faceOffsets[e + 1];
    bool cut = false;
    for (Index k = first + 1; k < last && !cut; ++k)
      cut = labels.id[edges.edgeFaces[k]] != labels.id[edges.edgeFaces[first]];
    if (cut) onCut[edges.vertices[e][0]] = onCut[edges.vertices[e][1]] = 1;
  }
  std::vector<Index> list;
  for (Index v = 0; v < nv; ++v)
    if (onCut[v]) list.push_back(v);
  return list;
}

/// The mean distance along the edges from each boundary vertex of one side to the nearest
/// of the other's (both ways), over the average radius; NaN when a side has no boundary.
double cutDiscrepancy(const std::vector<Index>& cut1, const std::vector<Index>& cut2, const std::vector<Index>& offsets,
                      const std::vector<Index>& neighbours, const std::vector<double>& lengths, double averageRadius) {
  if (cut1.empty() || cut2.empty() || !(averageRadius > 0)) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> to1 = distanceField(offsets, neighbours, lengths, cut1).distance;
  const std::vector<double> to2 = distanceField(offsets, neighbours, lengths, cut2).distance;
  double sum = 0;
  std::size_t count = 0;
  for (Index v : cut1)
    if (to2[v] < kInf) {
      sum += to2[v];
      ++count;
    }
  for (Index v : cut2)
    if (to1[v] < kInf) {
      sum += to1[v];
      ++count;
    }
  return count > 0 ? sum / static_cast<double>(count) / averageRadius : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

SegmentationScores SegmentationEvaluator::compare(std::span<const std::int32_t> candidate,
                                                  std::span<const std::int32_t> reference) const {
  const Index n = numFaces();
  checkSize(candidate, n, "candidate");
  checkSize(reference, n, "reference");
  const DenseLabels s1 = densify(candidate);
  const DenseLabels s2 = densify(reference);
  const std::vector<Cell> cells = contingencyCells(s1, s2, faceArea_);
  const SegmentSizes sizes = segmentSizes(cells, s1.count, s2.count);

  SegmentationScores s;
  if (n >= 2) s.randIndex = randIndexError(cells, sizes, n);
  const bool trivial = s1.count == 1 || s2.count == 1 || s1.count == n || s2.count == n;
  if (!trivial) consistencyErrors(cells, sizes, n, s);
  hammingDistances(cells, s1.count, s2.count, sizes.totalArea, s);
  const Index nv = static_cast<Index>(adjOffsets_.size() - 1);
  s.cutDiscrepancy = cutDiscrepancy(cutVertices(edges_, nv, s1), cutVertices(edges_, nv, s2), adjOffsets_, adjVertices_,
                                    adjLengths_, averageRadius_);
  return s;
}

SegmentationScores compareSegmentations(const TriMesh& mesh, std::span<const std::int32_t> candidate,
                                        std::span<const std::int32_t> reference) {
  checkSize(candidate, mesh.numFaces(), "candidate");
  checkSize(reference, mesh.numFaces(), "reference");
  return SegmentationEvaluator(mesh).compare(candidate, reference);
}

SegmentationScores meanScores(std::span<const SegmentationScores> scores, std::size_t* cutDiscrepancyCount) {
  SegmentationScores mean;
  std::size_t cdCount = 0;
  double cdSum = 0;
  for (const SegmentationScores& s : scores) {
    mean.randIndex += s.randIndex;
    mean.gce += s.gce;
    mean.lce += s.lce;
    mean.gceFaces += s.gceFaces;
    mean.lceFaces += s.lceFaces;
    mean.hamming += s.hamming;
    mean.hammingRm += s.hammingRm;
    mean.hammingRf += s.hammingRf;
    if (!std::isnan(s.cutDiscrepancy)) {
      cdSum += s.cutDiscrepancy;
      ++cdCount;
    }
  }
  const double k = scores.empty() ? kNaN : static_cast<double>(scores.size());
  mean.randIndex /= k;
  mean.gce /= k;
  mean.lce /= k;
  mean.gceFaces /= k;
  mean.lceFaces /= k;
  mean.hamming /= k;
  mean.hammingRm /= k;
  mean.hammingRf /= k;
  mean.cutDiscrepancy = cdCount > 0 ? cdSum / static_cast<double>(cdCount) : kNaN;
  if (cutDiscrepancyCount) *cutDiscrepancyCount = cdCount;
  return mean;
}

SegmentationScores averageScores(const TriMesh& mesh, std::span<const std::int32_t> candidate,
                                 const std::vector<std::vector<std::int32_t>>& references,
                                 std::size_t* cutDiscrepancyCount) {
  if (references.empty())
    throw Error(ErrorCode::InvalidArgument, "averageScores needs at least one reference segmentation");
  checkSize(candidate, mesh.numFaces(), "candidate");
  for (const auto& r : references) checkSize(r, mesh.numFaces(), "reference");
  const SegmentationEvaluator evaluator(mesh);
  std::vector<SegmentationScores> scores;
  scores.reserve(references.size());
  for (const auto& r : references) scores.push_back(evaluator.compare(candidate, r));
  return meanScores(scores, cutDiscrepancyCount);
}

}  // namespace sealdec
