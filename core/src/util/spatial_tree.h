#pragma once
/// @file spatial_tree.h
/// @brief Spatial trees for nearest queries: closest points on a triangle mesh and nearest
/// points of a point set. (The self-intersection test keeps a tree of its own: single-precision
/// boxes in Morton order, built for its pair traversal; check/self_intersect.cpp.)

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "sealdec/geometry.h"
#include "sealdec/mesh.h"

namespace sealdec {

/// The squared distance from p to the box (0 inside it).
inline double boxDistanceSquared(const Box& box, Vec3 p) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({box.lo[i] - p[i], 0.0, p[i] - box.hi[i]});
    s += d * d;
  }
  return s;
}

/// A bounding-volume hierarchy over triangles for closest-point queries: median splits of the
/// face centroids along the longest axis, four faces a leaf.
class TriangleTree {
 public:
  explicit TriangleTree(const TriMesh& mesh) : mesh_(mesh), order_(mesh.numFaces()) {
    std::iota(order_.begin(), order_.end(), Index{0});
    centroids_.resize(mesh.numFaces());
    for (Index f = 0; f < mesh.numFaces(); ++f) centroids_[f] = faceCentroid(mesh, f);
    if (!order_.empty()) build(0, static_cast<Index>(order_.size()));
  }

  /// Closest point of the mesh to p and the face it lies on.
  std::pair<Vec3, Index> closest(Vec3 p) const {
    double best = std::numeric_limits<double>::infinity();
    Vec3 point;
    Index face = kInvalid;
    if (!nodes_.empty()) query(0, p, best, point, face);
    return {point, face};
  }

 private:
  struct Node {
    Box box;
    Index begin = 0, end = 0;  ///< leaf range in order_, when left == kInvalid
    Index left = kInvalid, right = kInvalid;
  };

  Index build(Index begin, Index end) {
    const Index id = static_cast<Index>(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (Index i = begin; i < end; ++i) {
      for (Index v : mesh_.faces[order_[i]]) box.extend(mesh_.points[v]);
      centres.extend(centroids_[order_[i]]);
    }
    nodes_[id].box = box;
    if (end - begin <= 4) {
      nodes_[id].begin = begin;
      nodes_[id].end = end;
      return id;
    }
    const Vec3 size = centres.size();
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](Index a, Index b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const Index left = build(begin, mid);
    const Index right = build(mid, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  void query(Index id, Vec3 p, double& best, Vec3& point, Index& face) const {
    const Node& n = nodes_[id];
    if (boxDistanceSquared(n.box, p) >= best) return;
    if (n.left == kInvalid) {
      for (Index i = n.begin; i < n.end; ++i) {
        const Triangle& t = mesh_.faces[order_[i]];
        const Vec3 q = closestPointOnTriangle(p, mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]]);
        const double d = squaredNorm(q - p);
        if (d < best) {
          best = d;
          point = q;
          face = order_[i];
        }
      }
      return;
    }
    const double dl = boxDistanceSquared(nodes_[n.left].box, p);
    const double dr = boxDistanceSquared(nodes_[n.right].box, p);
    if (dl <= dr) {
      query(n.left, p, best, point, face);
      query(n.right, p, best, point, face);
    } else {
      query(n.right, p, best, point, face);
      query(n.left, p, best, point, face);
    }
  }

  const TriMesh& mesh_;
  std::vector<Index> order_;
  std::vector<Vec3> centroids_;
  std::vector<Node> nodes_;
};

/// A k-d tree over points for nearest-neighbour queries.
class PointTree {
 public:
  explicit PointTree(std::vector<Vec3> points) : points_(std::move(points)), order_(points_.size()), axis_(points_.size()) {
    std::iota(order_.begin(), order_.end(), Index{0});
    build(0, static_cast<Index>(order_.size()));
  }

  /// Index of the nearest point (ties to the lower index).
  Index nearest(Vec3 p) const {
    double best = std::numeric_limits<double>::infinity();
    Index index = kInvalid;
    query(0, static_cast<Index>(order_.size()), p, best, index);
    return index;
  }

 private:
  void build(Index begin, Index end) {
    if (end - begin <= 1) return;
    Box box;
    for (Index i = begin; i < end; ++i) box.extend(points_[order_[i]]);
    const Vec3 size = box.size();
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](Index a, Index b) {
      return points_[a][axis] < points_[b][axis] || (points_[a][axis] == points_[b][axis] && a < b);
    });
    axis_[mid] = static_cast<unsigned char>(axis);
    build(begin, mid);
    build(mid + 1, end);
  }

  void query(Index begin, Index end, Vec3 p, double& best, Index& index) const {
    if (begin >= end) return;
    const Index mid = begin + (end - begin) / 2;
    const Index i = order_[mid];
    const double d = squaredNorm(points_[i] - p);
    if (d < best || (d == best && i < index)) {
      best = d;
      index = i;
    }
    if (end - begin == 1) return;
    const int axis = axis_[mid];
    const double delta = p[axis] - points_[i][axis];
    const bool leftFirst = delta <= 0;
    if (leftFirst) query(begin, mid, p, best, index);
    else query(mid + 1, end, p, best, index);
    if (delta * delta <= best) {
      if (leftFirst) query(mid + 1, end, p, best, index);
      else query(begin, mid, p, best, index);
    }
  }

  std::vector<Vec3> points_;
  std::vector<Index> order_;
  std::vector<unsigned char> axis_;
};

}  // namespace sealdec
