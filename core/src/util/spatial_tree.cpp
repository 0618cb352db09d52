// BoxTree and the queries made of it (spatial_tree.h).

#include "util/spatial_tree.h"

#include <algorithm>
#include <numeric>

namespace sealdec {

double boxDistanceSquared(const Box& box, Vec3 p) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({box.lo[i] - p[i], 0.0, p[i] - box.hi[i]});
    s += d * d;
  }
  return s;
}

BoxTree::BoxTree(std::vector<Box> boxes, std::vector<Vec3> centres)
    : boxes_(std::move(boxes)), centres_(std::move(centres)), order_(boxes_.size()) {
  std::iota(order_.begin(), order_.end(), Index{0});
  if (!order_.empty()) build(0, static_cast<Index>(order_.size()));
}

Index BoxTree::build(Index begin, Index end) {
  const Index id = static_cast<Index>(nodes_.size());
  nodes_.emplace_back();
  Box box, centres;
  for (Index i = begin; i < end; ++i) {
    box.extend(boxes_[order_[i]].lo);
    box.extend(boxes_[order_[i]].hi);
    centres.extend(centres_[order_[i]]);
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
                   [&](Index a, Index b) { return centres_[a][axis] < centres_[b][axis]; });
  const Index left = build(begin, mid);
  const Index right = build(mid, end);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

namespace {

std::vector<Box> faceBoxes(const TriMesh& mesh) {
  std::vector<Box> boxes(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f)
    for (Index v : mesh.faces[f]) boxes[f].extend(mesh.points[v]);
  return boxes;
}

std::vector<Vec3> faceCentroids(const TriMesh& mesh) {
  std::vector<Vec3> centroids(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) centroids[f] = faceCentroid(mesh, f);
  return centroids;
}

std::vector<Box> pointBoxes(const std::vector<Vec3>& points) {
  std::vector<Box> boxes(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) boxes[i].extend(points[i]);
  return boxes;
}

}  // namespace

TriangleTree::TriangleTree(const TriMesh& mesh) : mesh_(mesh), tree_(faceBoxes(mesh), faceCentroids(mesh)) {}

std::pair<Vec3, Index> TriangleTree::closest(Vec3 p) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3 point;
  Index face = kInvalid;
  tree_.nearestFirst(p, best, false, [&](Index f) {
    const Triangle& t = mesh_.faces[f];
    const Vec3 q = closestPointOnTriangle(p, mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]]);
    const double d = squaredNorm(q - p);
    if (d < best) {
      best = d;
      point = q;
      face = f;
    }
  });
  return {point, face};
}

PointTree::PointTree(std::vector<Vec3> points) : points_(std::move(points)), tree_(pointBoxes(points_), points_) {}

Index PointTree::nearest(Vec3 p) const {
  double best = std::numeric_limits<double>::infinity();
  Index index = kInvalid;
  tree_.nearestFirst(p, best, true, [&](Index i) {
    const double d = squaredNorm(points_[i] - p);
    if (d < best || (d == best && i < index)) {
      best = d;
      index = i;
    }
  });
  return index;
}

}  // namespace sealdec
