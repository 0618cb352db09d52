// Variational Shape Approximation (Cohen-Steiner, Alliez, Desbrun 2004); see segment.h.
//
// Everything runs on the faces in a canonical order derived from geometry (Morton code of
// the centroid, then exact coordinates), so that the result does not depend on the order
// of the input faces, and the order keeps neighbouring faces close in memory. Face
// indices below are canonical ("internal") unless named otherwise.

#include "sealdec/segment.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Dense>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/topology.h"
#include "util/morton.h"

namespace sealdec {

const char* toString(VsaMetric metric) {
  switch (metric) {
    case VsaMetric::L21:
      return "l21";
    case VsaMetric::L2:
      return "l2";
  }
  return "unknown";
}

int autoProxyCount(Index faceCount) {
  if (faceCount == 0) return 0;
  const double n = faceCount;
  double k = 50;
  if (n < 4000)
    k = std::max(8.0, 50.0 * std::sqrt(n / 4000.0));
  else if (n > 50000)
    k = 50.0 + 10.0 * std::log2(n / 50000.0);
  return static_cast<int>(std::min<double>(std::round(k), n));
}

namespace {

/// A planar proxy: unit normal, and (for L2) a point on the plane.
struct Proxy {
  Vec3 normal;
  Vec3 point;
};

/// A flooding candidate, packed in one integer: the error rounded to float in the high
/// half (errors are ≥ 0, so their IEEE bit patterns order like the values) and the face
/// in the low half. The proxy is not stored: only the best candidate pushed for a face
/// can win it (see Vsa::flood), so the face's pending proxy says whose it is. Keys are
/// distinct per face, so the pop order is a strict total order that does not depend on
/// the order of pushes.
using Candidate = std::uint64_t;
inline Candidate candidate(double error, Index face) {
  return static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(static_cast<float>(error))) << 32 | face;
}

/// A 4-ary min-heap of packed candidates: half the depth of a binary heap, four children
/// in one cache line, one integer comparison per step.
class CandidateHeap {
 public:
  bool empty() const { return items_.empty(); }
  void clear() { items_.clear(); }
  void push(Candidate c) {
    std::size_t i = items_.size();
    items_.push_back(c);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (c >= items_[parent]) break;
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = c;
  }
  Candidate pop() {
    const Candidate top = items_.front();
    const Candidate last = items_.back();
    items_.pop_back();
    const std::size_t n = items_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      if (first + 4 <= n) {
        // Branch-free minimum of four.
        const std::size_t b01 = items_[first + 1] < items_[first] ? first + 1 : first;
        const std::size_t b23 = items_[first + 3] < items_[first + 2] ? first + 3 : first + 2;
        best = items_[b23] < items_[b01] ? b23 : b01;
      } else {
        for (std::size_t j = first + 1; j < n; ++j)
          if (items_[j] < items_[best]) best = j;
      }
      if (items_[best] >= last) break;
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = last;
    return top;
  }

 private:
  std::vector<Candidate> items_;
};

/// Lexicographic order of points.
bool pointLess(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

class Vsa {
 public:
  Vsa(const TriMesh& mesh, VsaMetric metric) : metric_(metric) {
    const Index n = mesh.numFaces();
    for (const Triangle& t : mesh.faces)
      for (Index v : t)
        if (v >= mesh.numVertices())
          throw Error(ErrorCode::InvalidArgument, "segmentSurface: a face references vertex " + std::to_string(v) +
                                                      " of " + std::to_string(mesh.numVertices()));
    // Coordinates relative to the bounding-box centre of the referenced vertices, so that
    // meshes far from the origin keep their precision; the box is independent of the
    // face order.
    Box box;
    for (const Triangle& t : mesh.faces)
      for (Index v : t) box.extend(mesh.points[v]);
    const Vec3 centre = (box.lo + box.hi) * 0.5;
    points_.resize(mesh.points.size());
    for (std::size_t v = 0; v < mesh.points.size(); ++v) points_[v] = mesh.points[v] - centre;

    // Canonical order.
    std::vector<Vec3> centroid(n);
    std::vector<std::uint64_t> morton(n);
    const Vec3 size = box.size();
    const double extent = std::max({size.x, size.y, size.z});
    const double scale = extent > 0 ? 2097151.0 / extent : 0.0;
    for (Index f = 0; f < n; ++f) {
      const Triangle& t = mesh.faces[f];
      centroid[f] = (points_[t[0]] + points_[t[1]] + points_[t[2]]) / 3.0;
      std::uint64_t code = 0;
      for (int a = 0; a < 3; ++a) {
        const double q = std::clamp((centroid[f][a] + 0.5 * size[a]) * scale, 0.0, 2097151.0);
        code |= spreadBits(static_cast<std::uint64_t>(q)) << a;
      }
      morton[f] = code;
    }
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), Index{0});
    auto sortedCorners = [&](Index f) {
      std::array<Vec3, 3> c = {points_[mesh.faces[f][0]], points_[mesh.faces[f][1]], points_[mesh.faces[f][2]]};
      std::sort(c.begin(), c.end(), pointLess);
      return c;
    };
    std::sort(order_.begin(), order_.end(), [&](Index a, Index b) {
      if (morton[a] != morton[b]) return morton[a] < morton[b];
      if (centroid[a] != centroid[b]) return pointLess(centroid[a], centroid[b]);
      const auto ca = sortedCorners(a), cb = sortedCorners(b);
      for (int k = 0; k < 3; ++k)
        if (ca[k] != cb[k]) return pointLess(ca[k], cb[k]);
      return a < b;  // coincident faces: nothing geometric tells them apart
    });
    std::vector<Index> internalOf(n);
    for (Index i = 0; i < n; ++i) internalOf[order_[i]] = i;

    // Vertices renumbered by first use in the canonical face order, so that a face's
    // corners lie near its neighbours' in memory (the L2 error reads them).
    std::vector<Index> vertexOf(mesh.points.size(), kInvalid);
    std::vector<Vec3> renumbered;
    renumbered.reserve(mesh.points.size());
    faces_.resize(n);
    for (Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const Index v = mesh.faces[order_[i]][k];
        if (vertexOf[v] == kInvalid) {
          vertexOf[v] = static_cast<Index>(renumbered.size());
          renumbered.push_back(points_[v]);
        }
        faces_[i][k] = vertexOf[v];
      }
    points_.swap(renumbered);
    normal_.resize(n);
    area_.resize(n);
    centroid_.resize(n);
    for (Index i = 0; i < n; ++i) {
      const Index f = order_[i];
      const Vec3 c =
          cross(points_[faces_[i][1]] - points_[faces_[i][0]], points_[faces_[i][2]] - points_[faces_[i][0]]);
      area_[i] = 0.5 * norm(c);
      normal_[i] = normalized(c);
      centroid_[i] = centroid[f];
    }
    const std::vector<Index> neighbours = faceNeighbours(buildEdgeTable(mesh));
    neighbours_.resize(3 * static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const Index g = neighbours[3 * static_cast<std::size_t>(order_[i]) + k];
        neighbours_[3 * static_cast<std::size_t>(i) + k] = g == kInvalid ? kInvalid : internalOf[g];
      }
    label_.assign(n, kInvalid);
    scratch_.assign(n, kInvalid);
    pendingProxy_.assign(n, kInvalid);
    pendingError_.assign(n, 0.0);
  }

  Index numFaces() const { return static_cast<Index>(faces_.size()); }
  Index numProxies() const { return static_cast<Index>(proxies_.size()); }
  const std::vector<Index>& order() const { return order_; }
  const std::vector<Index>& labels() const { return label_; }
  double distortion() const { return total_; }

  /// Error of face f against proxy p.
  double error(Index f, const Proxy& p) const {
    if (metric_ == VsaMetric::L21) return area_[f] * squaredNorm(normal_[f] - p.normal);
    const Triangle& t = faces_[f];
    const double d1 = dot(points_[t[0]] - p.point, p.normal);
    const double d2 = dot(points_[t[1]] - p.point, p.normal);
    const double d3 = dot(points_[t[2]] - p.point, p.normal);
    // (d1² + d2² + d3² + d1d2 + d1d3 + d2d3) written as a sum of squares, so that it is
    // never negative in floating point (the heap keys rely on errors ≥ 0).
    const double s12 = d1 + d2, s13 = d1 + d3, s23 = d2 + d3;
    return area_[f] / 12.0 * (s12 * s12 + s13 * s13 + s23 * s23);
  }

  /// The proxy a single face defines: its own plane.
  Proxy proxyOfFace(Index f) const { return {normal_[f], centroid_[f]}; }

  /// One proxy per connected component (across manifold edges), seeded at the face
  /// farthest from the component's area-weighted centroid; labels = components.
  /// Returns the number of components.
  Index initialise() {
    const Index n = numFaces();
    std::fill(label_.begin(), label_.end(), kInvalid);
    std::vector<Index> stack;
    Index components = 0;
    for (Index s = 0; s < n; ++s) {
      if (label_[s] != kInvalid) continue;
      label_[s] = components;
      stack.push_back(s);
      while (!stack.empty()) {
        const Index f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const Index g = neighbours_[3 * static_cast<std::size_t>(f) + k];
          if (g != kInvalid && label_[g] == kInvalid) {
            label_[g] = components;
            stack.push_back(g);
          }
        }
      }
      ++components;
    }
    std::vector<Vec3> weighted(components);
    std::vector<double> area(components, 0.0);
    std::vector<Vec3> plain(components);
    std::vector<Index> count(components, 0);
    for (Index f = 0; f < n; ++f) {
      weighted[label_[f]] += centroid_[f] * area_[f];
      area[label_[f]] += area_[f];
      plain[label_[f]] += centroid_[f];
      ++count[label_[f]];
    }
    std::vector<Vec3> centre(components);
    for (Index c = 0; c < components; ++c)
      centre[c] = area[c] > 0 ? weighted[c] / area[c] : plain[c] / static_cast<double>(count[c]);
    std::vector<Index> seed(components, kInvalid);
    std::vector<double> farthest(components, -1.0);
    for (Index f = 0; f < n; ++f) {
      const double d = squaredNorm(centroid_[f] - centre[label_[f]]);
      if (d > farthest[label_[f]]) {
        farthest[label_[f]] = d;
        seed[label_[f]] = f;
      }
    }
    proxies_.clear();
    for (Index c = 0; c < components; ++c) proxies_.push_back(proxyOfFace(seed[c]));
    refit();
    evaluate();
    return components;
  }

  /// Adds up to `count` proxies, at the worst faces of the most distorted regions with at
  /// least two faces (one per region), and floods. Returns how many were added.
  Index insert(Index count, bool local) {
    std::vector<Index> candidates;
    for (Index p = 0; p < numProxies(); ++p)
      if (count_[p] >= 2) candidates.push_back(p);
    std::sort(candidates.begin(), candidates.end(), [&](Index a, Index b) {
      if (regionError_[a] != regionError_[b]) return regionError_[a] > regionError_[b];
      if (count_[a] != count_[b]) return count_[a] > count_[b];
      return a < b;
    });
    count = std::min<Index>(count, static_cast<Index>(candidates.size()));
    if (count == 0) return 0;
    std::vector<Index> seeds = best_;
    for (Index i = 0; i < count; ++i) {
      const Index w = worst_[candidates[i]];
      proxies_.push_back(proxyOfFace(w));
      seeds.push_back(w);
    }
    if (local) {
      // Reflood only the regions that received a proxy, from their old and new seeds;
      // the other regions keep their faces until the next global iteration.
      std::vector<char> split(numProxies(), 0);
      for (Index i = 0; i < count; ++i) split[candidates[i]] = 1;
      for (Index p = 0; p < numProxies() - count; ++p)
        if (!split[p]) seeds[p] = kInvalid;
      for (Index f = 0; f < numFaces(); ++f)
        if (split[label_[f]]) label_[f] = kInvalid;
      flood(seeds, label_, false);
    } else {
      flood(seeds, label_, true);
    }
    refit();
    evaluate();
    return count;
  }

  /// One Lloyd iteration: seeds, flooding, refit. Returns whether any label changed.
  bool lloyd() {
    flood(best_, scratch_, true);
    const bool changed = scratch_ != label_;
    label_.swap(scratch_);
    refit();
    evaluate();
    return changed;
  }

  /// Restores a partition saved from labels(), with its proxies.
  void restore(const std::vector<Index>& labels, const std::vector<Proxy>& proxies) {
    label_ = labels;
    proxies_ = proxies;
    evaluate();
  }
  const std::vector<Proxy>& proxies() const { return proxies_; }

 private:
  /// Priority-queue flooding from one seed face per proxy: regions grow across manifold
  /// edges, each face going to the proxy that reaches it first at the least error.
  /// `seeds[p]` is proxy p's seed face, or kInvalid for a proxy that does not grow. With
  /// `reset`, every face is unassigned first; without, only the faces the caller
  /// unassigned are flooded.
  void flood(const std::vector<Index>& seeds, std::vector<Index>& label, bool reset) {
    if (reset) std::fill(label.begin(), label.end(), kInvalid);
    // The best candidate pushed so far for each unassigned face: a candidate that would
    // pop after it can never win the face, so it is not pushed at all. This gives the
    // same regions as pushing everything, with far fewer heap operations.
    std::fill(pendingProxy_.begin(), pendingProxy_.end(), kInvalid);
    heap_.clear();
    for (Index p = 0; p < seeds.size(); ++p)
      if (seeds[p] != kInvalid) label[seeds[p]] = p;
    auto pushNeighbours = [&](Index f, Index p) {
      const Proxy& proxy = proxies_[p];
      for (int k = 0; k < 3; ++k) {
        const Index g = neighbours_[3 * static_cast<std::size_t>(f) + k];
        if (g == kInvalid || label[g] != kInvalid) continue;
        const double e = error(g, proxy);
        if (pendingProxy_[g] != kInvalid && (e > pendingError_[g] || (e == pendingError_[g] && p >= pendingProxy_[g])))
          continue;
        pendingError_[g] = e;
        pendingProxy_[g] = p;
        heap_.push(candidate(e, g));
      }
    };
    for (Index p = 0; p < seeds.size(); ++p)
      if (seeds[p] != kInvalid) pushNeighbours(seeds[p], p);
    while (!heap_.empty()) {
      const Index f = static_cast<Index>(heap_.pop() & 0xffffffffu);
      if (label[f] != kInvalid) continue;  // an older, worse candidate for the face
      label[f] = pendingProxy_[f];
      pushNeighbours(f, label[f]);
    }
  }

  /// Fits every proxy to its region. A region whose fit is undefined (normals summing to
  /// zero, as over a whole closed component, or zero area) keeps its proxy.
  void refit() {
    const Index k = numProxies();
    const Index n = numFaces();
    std::vector<Vec3> normalSum(k);
    std::vector<double> area(k, 0.0);
    for (Index f = 0; f < n; ++f) {
      normalSum[label_[f]] += normal_[f] * area_[f];
      area[label_[f]] += area_[f];
    }
    if (metric_ == VsaMetric::L21) {
      for (Index p = 0; p < k; ++p)
        if (norm(normalSum[p]) > 1e-9 * area[p]) proxies_[p].normal = normalized(normalSum[p]);
      return;
    }
    std::vector<Vec3> centre(k);
    for (Index f = 0; f < n; ++f) centre[label_[f]] += centroid_[f] * area_[f];
    for (Index p = 0; p < k; ++p)
      if (area[p] > 0) centre[p] = centre[p] / area[p];
    // Covariance of the region's triangles about its centre: for a triangle with corners
    // d_i relative to it, ∫ x xᵀ dA = A/12 (Σ d_i d_iᵀ + (Σ d_i)(Σ d_i)ᵀ).
    std::vector<std::array<double, 6>> moment(k, std::array<double, 6>{});
    for (Index f = 0; f < n; ++f) {
      const Index p = label_[f];
      const Triangle& t = faces_[f];
      const Vec3 d[3] = {points_[t[0]] - centre[p], points_[t[1]] - centre[p], points_[t[2]] - centre[p]};
      const Vec3 s = d[0] + d[1] + d[2];
      const double w = area_[f] / 12.0;
      std::array<double, 6>& m = moment[p];
      m[0] += w * (d[0].x * d[0].x + d[1].x * d[1].x + d[2].x * d[2].x + s.x * s.x);
      m[1] += w * (d[0].x * d[0].y + d[1].x * d[1].y + d[2].x * d[2].y + s.x * s.y);
      m[2] += w * (d[0].x * d[0].z + d[1].x * d[1].z + d[2].x * d[2].z + s.x * s.z);
      m[3] += w * (d[0].y * d[0].y + d[1].y * d[1].y + d[2].y * d[2].y + s.y * s.y);
      m[4] += w * (d[0].y * d[0].z + d[1].y * d[1].z + d[2].y * d[2].z + s.y * s.z);
      m[5] += w * (d[0].z * d[0].z + d[1].z * d[1].z + d[2].z * d[2].z + s.z * s.z);
    }
    for (Index p = 0; p < k; ++p) {
      if (!(area[p] > 0)) continue;
      const std::array<double, 6>& m = moment[p];
      Eigen::Matrix3d c;
      c << m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5];
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
      if (solver.info() != Eigen::Success) continue;
      const Eigen::Vector3d e = solver.eigenvectors().col(0);
      Vec3 normal = normalized(Vec3{e.x(), e.y(), e.z()});
      if (squaredNorm(normal) == 0) continue;
      // The plane's orientation does not change the L2 error; follow the surface's, and
      // the previous proxy's when the region's normals cancel.
      const Vec3 reference = norm(normalSum[p]) > 1e-9 * area[p] ? normalSum[p] : proxies_[p].normal;
      if (dot(normal, reference) < 0) normal = -normal;
      proxies_[p] = {normal, centre[p]};
    }
  }

  /// Per region: total error, face count, best face (least error, first in order) and
  /// worst face (greatest error, last in order).
  void evaluate() {
    const Index k = numProxies();
    regionError_.assign(k, 0.0);
    count_.assign(k, 0);
    best_.assign(k, kInvalid);
    worst_.assign(k, kInvalid);
    bestError_.assign(k, 0.0);
    worstError_.assign(k, 0.0);
    for (Index f = 0; f < numFaces(); ++f) {
      const Index p = label_[f];
      const double e = error(f, proxies_[p]);
      regionError_[p] += e;
      if (count_[p]++ == 0 || e < bestError_[p]) {
        bestError_[p] = e;
        best_[p] = f;
      }
      if (worst_[p] == kInvalid || e >= worstError_[p]) {
        worstError_[p] = e;
        worst_[p] = f;
      }
    }
    total_ = 0;
    for (double e : regionError_) total_ += e;
  }

  VsaMetric metric_;
  std::vector<Vec3> points_;     // by vertex, relative to the box centre
  std::vector<Index> order_;     // internal face -> input face
  std::vector<Triangle> faces_;  // by internal face
  std::vector<Vec3> normal_, centroid_;
  std::vector<double> area_;
  std::vector<Index> neighbours_;  // 3 per internal face, internal indices
  std::vector<Index> label_, scratch_, pendingProxy_;
  std::vector<double> pendingError_;
  CandidateHeap heap_;
  std::vector<Proxy> proxies_;
  std::vector<double> regionError_, bestError_, worstError_;
  std::vector<Index> count_, best_, worst_;
  double total_ = 0;
};

}  // namespace

VsaResult segmentSurface(const TriMesh& mesh, const VsaOptions& options) {
  if (mesh.faces.empty()) throw Error(ErrorCode::InvalidArgument, "segmentSurface: the mesh has no faces");
  if (options.proxies < 0)
    throw Error(ErrorCode::InvalidArgument,
                "segmentSurface: proxies must be >= 0 (0 = auto), got " + std::to_string(options.proxies));
  if (options.maxIterations < 0 || options.iterationsPerInsertion < 0)
    throw Error(ErrorCode::InvalidArgument, "segmentSurface: iteration counts must be >= 0");
  if (!(options.insertionGrowth >= 0))
    throw Error(ErrorCode::InvalidArgument, "segmentSurface: insertionGrowth must be >= 0");

  Vsa vsa(mesh, options.metric);
  const Index n = vsa.numFaces();
  const Index components = vsa.initialise();
  const Index requested =
      options.proxies == 0 ? static_cast<Index>(autoProxyCount(n)) : static_cast<Index>(options.proxies);
  const Index target = std::min(std::max(requested, components), n);

  while (vsa.numProxies() < target) {
    const Index k = vsa.numProxies();
    Index batch = 1;
    if (options.insertionGrowth > 0) batch = static_cast<Index>(std::max(1.0, std::floor(options.insertionGrowth * k)));
    batch = std::min(batch, target - k);
    if (vsa.insert(batch, options.localInsertion) == 0) break;  // every region is a single face
    for (int i = 0; i < options.iterationsPerInsertion; ++i)
      if (!vsa.lloyd()) break;
  }

  VsaResult result;
  // Lloyd with flooding need not decrease the distortion monotonically (and can cycle):
  // keep the best partition seen.
  std::vector<Index> bestLabels = vsa.labels();
  std::vector<Proxy> bestProxies = vsa.proxies();
  double bestDistortion = vsa.distortion();
  for (int i = 0; i < options.maxIterations; ++i) {
    const bool changed = vsa.lloyd();
    ++result.iterations;
    if (vsa.distortion() < bestDistortion) {
      bestDistortion = vsa.distortion();
      bestLabels = vsa.labels();
      bestProxies = vsa.proxies();
    }
    if (!changed) {
      result.converged = true;
      break;
    }
  }
  if (bestLabels != vsa.labels()) vsa.restore(bestLabels, bestProxies);

  // Labels in order of each region's smallest input face.
  const std::vector<Index>& order = vsa.order();
  std::vector<Index> internalOf(n);
  for (Index i = 0; i < n; ++i) internalOf[order[i]] = i;
  std::vector<std::int32_t> renumber(vsa.numProxies(), -1);
  std::int32_t next = 0;
  result.labels.resize(n);
  for (Index f = 0; f < n; ++f) {
    const Index p = vsa.labels()[internalOf[f]];
    if (renumber[p] < 0) renumber[p] = next++;
    result.labels[f] = renumber[p];
  }
  result.proxies = next;
  result.distortion = vsa.distortion();
  return result;
}

}  // namespace sealdec
