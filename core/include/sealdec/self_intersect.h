#pragma once
/// @file self_intersect.h
/// @brief Exact detection of faces of a triangle mesh that intersect each other, run
/// before TetGen (which takes the whole process down on a self-intersecting input).

#include <array>
#include <cstddef>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

struct SelfIntersectOptions {
  /// Keep at most this many pairs in SelfIntersectionReport::pairs (the smallest ones in
  /// (first, second) order); all pairs are still counted. Default 1000.
  std::size_t maxPairs = 1000;
  /// Stop at the first intersecting pair found (a yes/no answer: numPairs is then 0 or 1).
  bool stopAtFirst = false;
  /// Also report faces that do not touch but come closer than this (vertex to face or edge
  /// to edge, in double precision), as intersecting pairs counted in nearPairs too: faces
  /// sharing no vertex, of one piece of the mesh (connected through shared vertices;
  /// separate pieces are separate solids to decompose(), tetrahedralized one by one).
  /// TetGen takes such faces for touching (its tolerance is relative to the bounding box)
  /// and moves the points involved. Default 0: none.
  double contactTolerance = 0;
};

struct SelfIntersectionReport {
  /// Number of intersecting face pairs (every pair, not capped by maxPairs).
  std::size_t numPairs = 0;
  /// Of numPairs, the pairs that do not touch but are closer than contactTolerance.
  std::size_t nearPairs = 0;
  /// Intersecting pairs {f, g} with f < g, sorted, at most SelfIntersectOptions::maxPairs.
  std::vector<std::array<Index, 2>> pairs;
  /// Every face in some intersecting pair, ascending (not capped).
  std::vector<Index> faces;
  /// Faces whose three corners are collinear (exactly) or repeat a vertex. They are tested
  /// only against non-degenerate faces they share no vertex with; see findSelfIntersections.
  Index degenerateFaces = 0;

  bool intersects() const { return numPairs > 0; }
  bool truncated() const { return pairs.size() < numPairs; }
};

/// Finds every pair of faces whose closed triangles intersect, beyond what adjacency
/// allows. Exact: all decisions are made with exact orientation predicates
/// (sealdec/predicates.h) on the input doubles.
///
/// - Faces sharing no vertex index intersect if the closed triangles have any common
///   point, touching included (a vertex on another face, two faces meeting along a line,
///   coplanar overlap). Distinct vertices at equal coordinates are not merged: faces that
///   meet only there are reported.
/// - Faces sharing exactly one vertex intersect if they have a common point other than
///   that vertex (interiors crossing, an edge lying in the other face, coplanar overlap).
/// - Faces sharing an edge intersect if they are coplanar and lie on the same side of the
///   edge (a fold onto each other); otherwise they meet in the edge alone.
/// - Faces on the same three vertices intersect.
/// - Degenerate faces (collinear corners, repeated vertex) are counted in
///   `degenerateFaces` and tested only against non-degenerate faces sharing no vertex with
///   them; pairs of two degenerate faces and degenerate faces' adjacencies are not tested.
///   checkTopology() rejects such meshes anyway.
/// - With SelfIntersectOptions::contactTolerance, faces of one piece sharing no vertex
///   that come closer than it are reported too (decided in double precision: a distance
///   against a tolerance, not a sign).
///
/// Cost: a bounding-volume hierarchy over the faces' boxes, O(n log n) build and
/// traversal for meshes of bounded local overlap; sequential, no allocation per pair.
/// The output does not depend on anything but the input.
///
/// @param[in] mesh  any triangle mesh; it need not be closed or manifold
/// @throw Error(ErrorCode::InvalidArgument) when a face refers to a missing vertex
SelfIntersectionReport findSelfIntersections(const TriMesh& mesh, const SelfIntersectOptions& options = {});

}  // namespace sealdec
