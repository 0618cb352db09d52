#include "cut/convexity_cut.h"

#include <Eigen/Dense>
#include <algorithm>

#include "cut/regions.h"
#include "sealdec/error.h"
#include "sealdec/hulls.h"
#include "util/disjoint_sets.h"

namespace sealdec {
namespace {

/// Planes are ranked on a sample of at most this many input faces per part (every k-th):
/// the hulls of a sample rank planes as the whole does, at a fraction of the cost.
constexpr std::size_t kRankingFaces = 600;
constexpr int kCoarsePositions = 6;  ///< the coarse planes cut each direction into sixths

double hullVolume(std::span<const Vec3> points) {
  if (points.size() < 4) return 0;
  try {
    return convexHullVolume(points);
  } catch (const Error&) {
    return 0;  // flat: no volume
  }
}

/// Sums the hull volumes of point groups: `group[i]` of points[i], groups in [0, groups).
double groupedHullVolume(std::span<const Vec3> points, std::span<const Index> group, Index groups) {
  std::vector<std::vector<Vec3>> members(groups);
  for (std::size_t i = 0; i < points.size(); ++i) members[group[i]].push_back(points[i]);
  double sum = 0;
  for (const std::vector<Vec3>& m : members) sum += hullVolume(m);
  return sum;
}

/// The six directions: the coordinate axes and the principal axes of `points`.
std::array<Vec3, 6> cutDirections(std::span<const Vec3> points) {
  Vec3 mean{};
  for (const Vec3& q : points) mean += q;
  mean = mean / static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const Vec3& q : points) {
    const Eigen::Vector3d d(q.x - mean.x, q.y - mean.y, q.z - mean.z);
    c += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
  std::array<Vec3, 6> directions{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = solver.eigenvectors().col(2 - i);
    directions[3 + i] = normalized(Vec3{v.x(), v.y(), v.z()});
  }
  return directions;
}

}  // namespace

SubMeshHull subMeshHull(const DecompositionProblem& problem, const SubMesh& sub) {
  const TriMesh& surface = *problem.surface;
  sub.claim(problem);
  std::vector<Index> component;
  SubMeshHull hull;
  hull.components = tetComponents(problem, sub, {}, component);
  // The hull of a component's input faces, not of its tets: the tets along a cut stick out
  // of it by up to their size, and TetGen's inner tets are large, while the smoothing of
  // the cut surfaces (smooth.cpp) takes the part to about the hull of its input faces.
  std::vector<std::pair<Index, Index>> vertices;  // (component, vertex)
  vertices.reserve(3 * sub.faces.size());
  for (Index f : sub.faces)
    for (Index v : surface.faces[f]) vertices.push_back({component[problem.tetLocal[problem.tets.faceTet[f]]], v});
  std::vector<double> volume(hull.components, 0);
  for (Index u = 0; u < sub.tets.size(); ++u) volume[component[u]] += problem.tets.volume(sub.tets[u]);
  hull.smallestComponent = *std::min_element(volume.begin(), volume.end());
  std::vector<std::uint8_t> hasFace(hull.components, 0);
  for (const auto& [c, v] : vertices) hasFace[c] = 1;
  hull.faceless = std::find(hasFace.begin(), hasFace.end(), 0) != hasFace.end();
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<Vec3> points;
  std::vector<Index> group;
  points.reserve(vertices.size());
  group.reserve(vertices.size());
  for (const auto& [c, v] : vertices) {
    points.push_back(surface.points[v]);
    group.push_back(c);
  }
  hull.volume = groupedHullVolume(points, group, hull.components);
  return hull;
}

std::vector<CutPlane> convexityPlanes(const DecompositionProblem& problem, const SubMesh& sub, std::size_t count,
                                      const ForEach& forEach) {
  const TriMesh& surface = *problem.surface;
  const Index nf = static_cast<Index>(sub.faces.size());
  // A side's pieces are told apart on the surface, by its faces joined across edges: tets
  // split by their centroids would shatter wherever the plane runs inside a thin wall.
  std::vector<std::array<Index, 2>> edges;
  forEachSurfaceEdge(problem, sub, [&](Index s, Index gs, int) { edges.push_back({s, gs}); });
  std::vector<Vec3> faceCentre(nf);
  for (Index s = 0; s < nf; ++s) {
    const Triangle& f = surface.faces[sub.faces[s]];
    faceCentre[s] = (surface.points[f[0]] + surface.points[f[1]] + surface.points[f[2]]) / 3.0;
  }
  // The sample: a corner of every k-th face.
  const std::size_t step = std::max<std::size_t>(1, (nf + kRankingFaces - 1) / kRankingFaces);
  std::vector<Vec3> points;
  std::vector<Index> pointFace;
  for (Index s = 0; s < nf; s += step) {
    points.push_back(surface.points[surface.faces[sub.faces[s]][0]]);
    pointFace.push_back(s);
  }
  if (points.size() < 12) return {};
  const double whole = hullVolume(points);

  // Coarse planes first: sixths of the extent across each direction.
  std::vector<CutPlane> planes;
  std::vector<double> spacing;  // per plane: that of its direction's planes
  const std::array<Vec3, 6> directions = cutDirections(points);
  for (std::size_t d = 0; d < directions.size(); ++d) {
    const Vec3 normal = directions[d];
    // A principal axis along a coordinate axis would only repeat its planes.
    bool repeated = false;
    for (std::size_t e = 0; e < d; ++e) repeated = repeated || std::abs(dot(normal, directions[e])) > 0.98;
    if (repeated) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& q : points) {
      lo = std::min(lo, dot(normal, q));
      hi = std::max(hi, dot(normal, q));
    }
    const double extent = hi - lo;
    if (!(extent > 0)) continue;
    const double band = std::max(0.05 * extent, 2 * problem.meanEdgeLength);
    for (int i = 1; i < kCoarsePositions; ++i) {
      planes.push_back({normal, lo + extent * i / kCoarsePositions, band});
      spacing.push_back(extent / kCoarsePositions);
    }
  }
  // Each plane's sides' pieces and their hulls, for the planes from `first` on.
  std::vector<double> sum;
  const auto evaluate = [&](std::size_t first) {
    sum.resize(planes.size());
    forEach(static_cast<Index>(planes.size() - first), [&](Index j) {
      const std::size_t i = first + j;
      const CutPlane& plane = planes[i];
      std::vector<std::uint8_t> side(nf);
      for (Index s = 0; s < nf; ++s) side[s] = dot(plane.normal, faceCentre[s]) > plane.offset;
      DisjointSets sets(nf);
      for (const auto& [a, b] : edges)
        if (side[a] == side[b]) sets.unite(a, b);
      std::vector<Index> component, group(points.size());
      const Index components = sets.numberSets(component);
      for (std::size_t k = 0; k < points.size(); ++k) group[k] = component[pointFace[k]];
      sum[i] = groupedHullVolume(points, group, components);
    });
  };
  const auto ranked = [&] {
    std::vector<Index> order;
    for (Index i = 0; i < planes.size(); ++i)
      if (sum[i] < whole) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return sum[a] < sum[b]; });
    return order;
  };
  evaluate(0);
  // Then halfway to each neighbour of the best coarse planes.
  const std::size_t coarse = planes.size();
  const std::vector<Index> best0 = ranked();
  for (std::size_t k = 0; k < best0.size() && k < count; ++k)
    for (double shift : {-0.5, 0.5}) {
      CutPlane plane = planes[best0[k]];
      plane.offset += shift * spacing[best0[k]];
      planes.push_back(plane);
    }
  evaluate(coarse);
  std::vector<CutPlane> best;
  for (Index i : ranked()) {
    if (best.size() == count) break;
    best.push_back(planes[i]);
  }
  return best;
}

}  // namespace sealdec
