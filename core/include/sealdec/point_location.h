#pragma once
/// @file point_location.h
/// @brief Where a point lies against a closed triangle surface, decided exactly: on the
/// surface, or off it with the surface's winding number there (1 inside an outward closed
/// surface, 0 outside).
///
/// The winding number is counted as the signed crossings of the ray from the point along
/// +x: a face crossed in front of the point counts +1 when its normal has a positive x
/// component (the ray leaves the solid), −1 when negative. Every sign comes from the exact
/// predicates of predicates.h, and the ray is moved off every edge and corner by
/// simulation of simplicity (its start shifted by (0, ε, ε²) for an infinitesimal ε), so a
/// ray through an edge or a corner of the mesh counts each crossing once: for a closed
/// surface (every edge used as often in each direction) the count is the winding number
/// whatever the ray meets. A point on a face (corners and edges included) is found by
/// exact tests and reported as on the surface. For a surface with holes the count is that
/// of the +x ray, which depends on the ray's direction; the signed crossings of the whole
/// line then need not cancel, which locateRow reports.
///
/// Faces are binned by their (y, z) bounding boxes in a grid of about as many cells as
/// faces, so one ray visits the faces of one cell: about the faces the ray's line passes
/// near, not all of them.

#include <span>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// A point's place against a surface.
struct PointPlace {
  bool onSurface = false;  ///< on a face (its corners and edges included)
  int winding = 0;         ///< the winding number; meaningful when not on the surface
  /// Off the surface and enclosed: a nonzero winding number.
  bool inside() const { return !onSurface && winding != 0; }
  /// Off the surface and not enclosed.
  bool outside() const { return !onSurface && winding == 0; }
};

/// Exact point location against one triangle mesh. Keeps a reference to the mesh, which
/// must outlive it. Thread-safe after construction (the queries are const and allocate
/// their own scratch).
class PointLocator {
 public:
  explicit PointLocator(const TriMesh& mesh);

  PointPlace locate(Vec3 p) const;
  /// The places of the points (xs[n], y, z), all on one ray: the faces the ray meets are
  /// found once for the row. `places` has xs.size() entries. Returns the signed crossings
  /// of the whole line (y, z): 0 for a closed surface, which the line leaves as often as
  /// it enters; not 0 when it passes through a hole.
  int locateRow(double y, double z, std::span<const double> xs, std::span<PointPlace> places) const;

  const Box& box() const { return box_; }

 private:
  const TriMesh& mesh_;
  Box box_;
  int cellsY_ = 0, cellsZ_ = 0;
  double scaleY_ = 0, scaleZ_ = 0;  ///< cells per unit length
  std::vector<Index> cellStart_;    ///< CSR offsets into cellFaces_, cellsY_ × cellsZ_ + 1
  std::vector<Index> cellFaces_;

  int cellY(double y) const;
  int cellZ(double z) const;
};

}  // namespace sealdec
