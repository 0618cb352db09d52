#pragma once
/// @file hulls.h
/// @brief Convex collision hulls of a decomposition's parts, as physics engines take them.
///
/// The hull of a part is the convex hull of its vertices (qhull, reentrant API). Engines
/// limit the vertices of a convex shape (V-HACD's default is 64), so a hull with more is
/// reduced, always to a shape that still contains every vertex of its part:
///  1. Start from support planes of the points: the axis-aligned box (8 vertices), or a
///     tetrahedron's four face directions when fewer than 8 vertices are allowed.
///  2. Greedily cut the corner that sticks out farthest: among the vertices of the
///     current polytope (the intersection of the planes' half-spaces), take the one
///     farthest outside a facet plane of the exact hull, and add that facet's plane, with
///     its offset set to the largest n·p over the part's vertices, so it never cuts one off.
///     A plane that would give the polytope more than N vertices is skipped for the next
///     worst corner (a few are tried); the loop ends when none fits or none sticks out.
///  3. Every plane is a support plane of the part, so their intersection contains the part.
///     The hull is that intersection, triangulated; as a last guard against rounding it is
///     scaled about its interior point until no part vertex lies outside any of its facets.
/// The half-space intersections are computed in the dual: the plane n·x ≤ d, seen from an
/// interior point c, is the point n / (d − n·c), and each facet of those points' hull is
/// a vertex of the intersection.

#include <span>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/mesh.h"

namespace sealdec {

struct HullOptions {
  /// At most this many vertices per hull (V-HACD's default); 0 = no limit (the exact convex
  /// hull). Otherwise at least 4.
  Index maxVertices = 64;
};

/// One convex hull.
struct ConvexHull {
  TriMesh mesh;       ///< closed, convex, triangulated, faces outward
  double volume = 0;  ///< of `mesh`
  /// True when `mesh` is the exact convex hull of the points (it had at most maxVertices
  /// vertices); false when it was reduced, and so is larger.
  bool exact = true;
};

/// The convex hull of `points` (at least 4 not all in one plane), reduced as the file
/// comment says when it has more than options.maxVertices vertices.
/// @throw Error InvalidArgument for maxVertices in 1..3, or points that span no volume;
///        Internal when qhull fails on them otherwise (its message is kept).
ConvexHull convexHull(std::span<const Vec3> points, const HullOptions& options = {});

/// The volume of the exact convex hull of `points`, without making its mesh: what a search
/// over many candidate cuts compares.
/// @throw Error as convexHull.
double convexHullVolume(std::span<const Vec3> points);

/// One hull per part of `decomposition`, in part order.
std::vector<ConvexHull> computeHulls(const Decomposition& decomposition, const HullOptions& options = {});

/// Part volume over hull volume: 1 for a convex part, smaller the more it is not.
inline double convexity(const Part& part, const ConvexHull& hull) {
  return hull.volume > 0 ? part.volume / hull.volume : 0;
}

}  // namespace sealdec
