#include "cut/convexity_cut.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>

#include "sealdec/error.h"
#include "sealdec/hulls.h"

namespace sealdec {
namespace {

/// Planes are ranked on at most this many surface points per part (every k-th): the
/// hulls of a sample rank planes as the whole does, at a fraction of the cost.
constexpr std::size_t kRankingPoints = 800;
constexpr int kPositions = 9;  ///< planes per direction, at tenths of the extent

double hullVolume(std::span<const Vec3> points) {
  if (points.size() < 4) return 0;
  try {
    return convexHullVolume(points);
  } catch (const Error&) {
    return 0;  // flat: no volume
  }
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
  // Only the vertices on the sub-mesh's boundary can be the hull's: those of the tet faces
  // on the input surface (no neighbour) or shared with a tet outside it.
  const TetMesh& tets = problem.tets;
  sub.claim(problem);
  std::vector<Index> vertices;
  for (Index t : sub.tets)
    for (int k = 0; k < 4; ++k) {
      const Index u = tets.neighbour(t, k);
      if (u != kInvalid && sub.contains(problem, u)) continue;
      for (int j = 1; j < 4; ++j) vertices.push_back(tets.tets[t][(k + j) % 4]);
    }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<Vec3> points(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) points[i] = tets.points[vertices[i]];
  return SubMeshHull{hullVolume(points)};
}

std::vector<CutPlane> convexityPlanes(const DecompositionProblem& problem, const SubMesh& sub,
                                      const SubMeshHull& hull, std::size_t count) {
  const TriMesh& surface = *problem.surface;
  std::vector<Index> vertices;
  vertices.reserve(3 * sub.faces.size());
  for (Index f : sub.faces)
    for (Index v : surface.faces[f]) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  const std::size_t step = std::max<std::size_t>(1, (vertices.size() + kRankingPoints - 1) / kRankingPoints);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < vertices.size(); i += step) points.push_back(surface.points[vertices[i]]);
  if (points.size() < 8) return {};
  // The sample's hull stands for the part's: the sums below compare with it.
  const double whole = std::min(hull.volume, hullVolume(points));
  if (getenv("SD_DEBUG")) fprintf(stderr, "planes: %zu points, hull %g sample %g\n", points.size(), hull.volume, hullVolume(points));

  struct Ranked {
    CutPlane plane;
    double sum;
  };
  std::vector<Ranked> ranked;
  std::vector<Vec3> below, above;
  for (const Vec3& n : cutDirections(points)) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vec3& q : points) {
      lo = std::min(lo, dot(n, q));
      hi = std::max(hi, dot(n, q));
    }
    const double extent = hi - lo;
    if (!(extent > 0)) continue;
    const double band = std::max(0.05 * extent, 2 * problem.meanEdgeLength);
    for (int i = 1; i <= kPositions; ++i) {
      const double offset = lo + extent * i / (kPositions + 1);
      below.clear();
      above.clear();
      for (const Vec3& q : points) (dot(n, q) < offset ? below : above).push_back(q);
      const double sum = hullVolume(below) + hullVolume(above);
      if (sum < whole) ranked.push_back({CutPlane{n, offset, band}, sum});
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) { return a.sum < b.sum; });
  std::vector<CutPlane> planes;
  for (std::size_t i = 0; i < ranked.size() && planes.size() < count; ++i) planes.push_back(ranked[i].plane);
  return planes;
}

}  // namespace sealdec
