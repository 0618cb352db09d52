#pragma once
/// @file spatial_tree.h
/// @brief One bounding-volume hierarchy for nearest queries (BoxTree), and the two queries
/// made of it: closest points on a triangle mesh (TriangleTree) and nearest points of a point
/// set (PointTree). (The self-intersection test keeps a tree of its own: single-precision
/// boxes in Morton order, built for its all-pairs traversal; check/self_intersect.cpp.)

#include <limits>
#include <utility>
#include <vector>

#include "sealdec/geometry.h"
#include "sealdec/mesh.h"

namespace sealdec {

/// The squared distance from p to the box (0 inside it).
double boxDistanceSquared(const Box& box, Vec3 p);

/// A bounding-volume hierarchy over items given by their boxes and centres: median splits of
/// the centres along the longest axis of their box, four items a leaf.
class BoxTree {
 public:
  BoxTree(std::vector<Box> boxes, std::vector<Vec3> centres);

  /// Visits the items of the leaves whose boxes lie nearer to p than `best` (a squared
  /// distance, which visit(item) may lower), the nearer child first. With `ties`, boxes as
  /// near as `best` are visited too, so that every item at the least distance is seen.
  template <class Visit>
  void nearestFirst(Vec3 p, double& best, bool ties, Visit&& visit) const {
    if (!nodes_.empty()) descend(0, p, best, ties, visit);
  }

 private:
  struct Node {
    Box box;
    Index begin = 0, end = 0;  ///< leaf range in order_, when left == kInvalid
    Index left = kInvalid, right = kInvalid;
  };

  Index build(Index begin, Index end);

  template <class Visit>
  void descend(Index id, Vec3 p, double& best, bool ties, Visit& visit) const {
    const Node& n = nodes_[id];
    const double d = boxDistanceSquared(n.box, p);
    if (ties ? d > best : d >= best) return;
    if (n.left == kInvalid) {
      for (Index i = n.begin; i < n.end; ++i) visit(order_[i]);
      return;
    }
    const double dl = boxDistanceSquared(nodes_[n.left].box, p);
    const double dr = boxDistanceSquared(nodes_[n.right].box, p);
    const Index first = dl <= dr ? n.left : n.right, second = dl <= dr ? n.right : n.left;
    descend(first, p, best, ties, visit);
    descend(second, p, best, ties, visit);
  }

  std::vector<Box> boxes_;
  std::vector<Vec3> centres_;
  std::vector<Index> order_;
  std::vector<Node> nodes_;
};

/// Closest points on a triangle mesh.
class TriangleTree {
 public:
  explicit TriangleTree(const TriMesh& mesh);

  /// Closest point of the mesh to p and the face it lies on (the first found at the least
  /// distance, in the tree's order); kInvalid for a mesh without faces.
  std::pair<Vec3, Index> closest(Vec3 p) const;

 private:
  const TriMesh& mesh_;
  BoxTree tree_;
};

/// Nearest points of a point set.
class PointTree {
 public:
  explicit PointTree(std::vector<Vec3> points);

  /// Index of the nearest point (ties to the lower index); kInvalid for no points.
  Index nearest(Vec3 p) const;

 private:
  std::vector<Vec3> points_;
  BoxTree tree_;
};

}  // namespace sealdec
