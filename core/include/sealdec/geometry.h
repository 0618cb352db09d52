#pragma once
/// @file geometry.h
/// @brief Measures of triangle meshes: volume, area, normals, dihedral angles.

#include <span>

#include "sealdec/mesh.h"

namespace sealdec {

/// (b − a) × (c − a): twice the area, along the outward normal of a CCW face.
Vec3 faceCross(const TriMesh& mesh, Index face);
double faceArea(const TriMesh& mesh, Index face);
Vec3 faceNormal(const TriMesh& mesh, Index face);  ///< unit, zero for a degenerate face
Vec3 faceCentroid(const TriMesh& mesh, Index face);
std::vector<double> faceAreas(const TriMesh& mesh);

/// Signed volume enclosed by a closed mesh (divergence theorem, positive for outward
/// faces). Summed relative to the bounding-box centre so far-from-origin meshes keep
/// their precision.
double signedVolume(const TriMesh& mesh);
/// signedVolume of each group of faces, e.g. of each shell: `group` holds one index in
/// [0, groups) per face (faceComponents' numbering, say). The same origin and summation.
std::vector<double> signedVolumes(const TriMesh& mesh, std::span<const Index> group, Index groups);
double surfaceArea(const TriMesh& mesh);
Box boundingBox(const TriMesh& mesh);
Box boundingBox(std::span<const Vec3> points);

/// Signed volume of the tetrahedron (a, b, c, d): positive when d lies on the side of
/// (b − a) × (c − a), i.e. when a, b, c are clockwise seen from d.
inline double tetVolume(Vec3 a, Vec3 b, Vec3 c, Vec3 d) { return dot(cross(b - a, c - a), d - a) / 6.0; }

/// The point of the closed triangle abc nearest to p (Ericson, Real-Time Collision
/// Detection, 5.1.5: the Voronoi regions of the corners, then of the edges, then the
/// face). A degenerate triangle gives the nearest point of its three edges.
Vec3 closestPointOnTriangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c);

/// The exterior dihedral angle at the edge shared by two consistently oriented faces,
/// measured through the outside of the solid, in [0, 2π]: π on a flat surface, above π
/// at a convex edge (a box's edge gives 3π/2), below π at a concave one (an L-bracket's
/// inner edge gives π/2). `edgeFrom`→`edgeTo` is the edge as it runs in face `f0`.
double exteriorDihedralAngle(Vec3 edgeFrom, Vec3 edgeTo, Vec3 normal0, Vec3 normal1);

}  // namespace sealdec
