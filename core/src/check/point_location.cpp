// Exact point location (point_location.h): signed ray crossings along +x with the ray's
// start perturbed symbolically, faces binned by their (y, z) boxes.

#include "sealdec/point_location.h"

#include <algorithm>
#include <cmath>

#include "check/predicates.h"
#include "sealdec/geometry.h"

namespace sealdec {
namespace {

/// orient2d(a, b, p) in the (y, z) plane, with p moved to (p.y + ε, p.z + ε²): never 0
/// when a and b differ there. The determinant (b − a) × (p − a) grows by −(b.z − a.z) ε
/// + (b.y − a.y) ε², so a zero is settled by the first of those that is not zero. It is
/// antisymmetric in a and b, so the two faces of an edge agree on the side p lies on.
int perturbedOrient(const Vec3& a, const Vec3& b, double y, double z) {
  const int s = orient2d(a.y, a.z, b.y, b.z, y, z);
  if (s != 0) return s;
  if (a.z != b.z) return a.z > b.z ? 1 : -1;
  return b.y > a.y ? 1 : (b.y < a.y ? -1 : 0);
}

/// p on the closed segment ab (exactly).
bool onSegment(const Vec3& a, const Vec3& b, const Vec3& p) {
  for (int k = 0; k < 3; ++k) {
    if (p[k] < std::min(a[k], b[k]) || p[k] > std::max(a[k], b[k])) return false;
    if (orient2dProjected(a, b, p, k) != 0) return false;
  }
  return true;
}

/// p on the closed triangle abc (exactly), degenerate triangles included.
bool onTriangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  if (orient3d(a, b, c, p) != 0) return false;
  for (int drop = 0; drop < 3; ++drop) {
    const int s = orient2dProjected(a, b, c, drop);
    if (s == 0) continue;
    // In the plane, and in the triangle's projection along an axis it is not parallel to.
    for (const auto& [u, v] : {std::pair{&a, &b}, std::pair{&b, &c}, std::pair{&c, &a}}) {
      if (orient2dProjected(*u, *v, p, drop) == -s) return false;
    }
    return true;
  }
  return onSegment(a, b, p) || onSegment(b, c, p) || onSegment(c, a, p);
}

}  // namespace

PointLocator::PointLocator(const TriMesh& mesh) : mesh_(mesh), box_(boundingBox(mesh)) {
  if (mesh.faces.empty() || box_.empty()) return;
  // About as many cells as faces, shaped like the box's (y, z) extent.
  const double sy = std::max(box_.hi.y - box_.lo.y, 0.0), sz = std::max(box_.hi.z - box_.lo.z, 0.0);
  const double cells = std::clamp(static_cast<double>(mesh.faces.size()), 1.0, double(1 << 22));
  if (sy > 0 && sz > 0) {
    cellsY_ = static_cast<int>(std::clamp(std::round(std::sqrt(cells * sy / sz)), 1.0, cells));
    cellsZ_ = static_cast<int>(std::clamp(std::round(cells / cellsY_), 1.0, cells));
  } else {
    cellsY_ = sy > 0 ? static_cast<int>(cells) : 1;
    cellsZ_ = sz > 0 ? static_cast<int>(cells) : 1;
  }
  scaleY_ = sy > 0 ? cellsY_ / sy : 0;
  scaleZ_ = sz > 0 ? cellsZ_ / sz : 0;
  // Two passes over the faces' cell ranges: count, then fill.
  const size_t numCells = static_cast<size_t>(cellsY_) * static_cast<size_t>(cellsZ_);
  cellStart_.assign(numCells + 1, 0);
  auto forCells = [&](const Triangle& t, auto&& visit) {
    const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
    const int y0 = cellY(std::min({a.y, b.y, c.y})), y1 = cellY(std::max({a.y, b.y, c.y}));
    const int z0 = cellZ(std::min({a.z, b.z, c.z})), z1 = cellZ(std::max({a.z, b.z, c.z}));
    for (int i = y0; i <= y1; ++i)
      for (int j = z0; j <= z1; ++j) visit(static_cast<size_t>(i) * cellsZ_ + j);
  };
  for (const Triangle& t : mesh.faces) forCells(t, [&](size_t cell) { ++cellStart_[cell + 1]; });
  for (size_t c = 0; c < numCells; ++c) cellStart_[c + 1] += cellStart_[c];
  cellFaces_.resize(cellStart_[numCells]);
  std::vector<Index> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (Index f = 0; f < mesh.numFaces(); ++f)
    forCells(mesh.faces[f], [&](size_t cell) { cellFaces_[fill[cell]++] = f; });
}

// Monotone in the coordinate (a rounded difference, product and floor all are), so a
// face's box and a point inside it fall into cells in the same order: the point's cell
// lies in the face's range of cells.
int PointLocator::cellY(double y) const {
  return static_cast<int>(std::clamp(std::floor((y - box_.lo.y) * scaleY_), 0.0, double(cellsY_ - 1)));
}
int PointLocator::cellZ(double z) const {
  return static_cast<int>(std::clamp(std::floor((z - box_.lo.z) * scaleZ_), 0.0, double(cellsZ_ - 1)));
}

PointPlace PointLocator::locate(Vec3 p) const {
  PointPlace place;
  locateRow(p.y, p.z, std::span<const double>(&p.x, 1), std::span<PointPlace>(&place, 1));
  return place;
}

int PointLocator::locateRow(double y, double z, std::span<const double> xs, std::span<PointPlace> places) const {
  std::fill(places.begin(), places.end(), PointPlace{});
  if (cellStart_.empty() || y < box_.lo.y || y > box_.hi.y || z < box_.lo.z || z > box_.hi.z) return 0;
  struct Crossing {
    Index face;
    int sign;  // of the face normal's x component
  };
  std::vector<Crossing> crossings;
  std::vector<Index> touching;  // faces whose closed (y, z) projection holds (y, z)
  const size_t cell = static_cast<size_t>(cellY(y)) * cellsZ_ + cellZ(z);
  for (Index n = cellStart_[cell]; n < cellStart_[cell + 1]; ++n) {
    const Index f = cellFaces_[n];
    const Triangle& t = mesh_.faces[f];
    const Vec3 &a = mesh_.points[t[0]], &b = mesh_.points[t[1]], &c = mesh_.points[t[2]];
    if (y < std::min({a.y, b.y, c.y}) || y > std::max({a.y, b.y, c.y}) || z < std::min({a.z, b.z, c.z}) ||
        z > std::max({a.z, b.z, c.z}))
      continue;
    const int s = orient2dProjected(a, b, c, 0);
    const int oab = orient2d(a.y, a.z, b.y, b.z, y, z), obc = orient2d(b.y, b.z, c.y, c.z, y, z),
              oca = orient2d(c.y, c.z, a.y, a.z, y, z);
    if (s == 0) {
      // Parallel to x: its projection is a segment (or a point), never crossed by the
      // perturbed ray, but the points of the row may lie on it.
      if (oab == 0 && obc == 0 && oca == 0) touching.push_back(f);
      continue;
    }
    if (oab == -s || obc == -s || oca == -s) continue;
    touching.push_back(f);
    if (perturbedOrient(a, b, y, z) == s && perturbedOrient(b, c, y, z) == s && perturbedOrient(c, a, y, z) == s)
      crossings.push_back({f, s});
  }
  int lineCrossings = 0;
  for (const Crossing& k : crossings) lineCrossings += k.sign;
  for (size_t i = 0; i < xs.size(); ++i) {
    const Vec3 p{xs[i], y, z};
    PointPlace& place = places[i];
    for (Index f : touching) {
      const Triangle& t = mesh_.faces[f];
      const Vec3 &a = mesh_.points[t[0]], &b = mesh_.points[t[1]], &c = mesh_.points[t[2]];
      if (p.x < std::min({a.x, b.x, c.x}) || p.x > std::max({a.x, b.x, c.x})) continue;
      if (onTriangle(a, b, c, p)) {
        place.onSurface = true;
        break;
      }
    }
    if (place.onSurface) continue;
    // The face's plane meets the ray in front of p when p lies on the side its normal's x
    // component points away from.
    for (const Crossing& k : crossings) {
      const Triangle& t = mesh_.faces[k.face];
      if (orient3d(mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]], p) == -k.sign) place.winding += k.sign;
    }
  }
  return lineCrossings;
}

}  // namespace sealdec
