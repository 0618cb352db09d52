#pragma once
/// @file shapes.h
/// @brief Built-in solids made of primitives (spheres, boxes, cylinders, capsules), meshed
/// as closed manifold triangle meshes with every face labelled by its primitive: the ground
/// truth for the demo, the tests and the benchmarks.
///
/// Each shape is the union of a few primitives. The union's signed distance (the minimum of
/// the primitives' exact signed distances) is sampled on an OpenVDB narrow-band level set and
/// meshed with volumeToMesh at isovalue 0 and adaptivity 0; quads are split along their better
/// diagonal, vertices are moved onto the analytic surface (which removes most of the meshing's
/// volume deficit on thin, curved parts), and the result is oriented outwards and verified to
/// be a closed solid (if a rare lattice coincidence spoils it, the lattice is shifted and the
/// shape meshed again). Sharp edges stay chamfered by about a voxel. Primitive
/// sizes and placements are chosen so that the union's volume is known exactly (see
/// Shape::analyticVolume), and so that every feature (a leg's diameter, a slab's thickness, a
/// gap between a leg and the body) spans several voxels at every accepted resolution.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sealdec/mesh.h"
#include "sealdec/segment.h"

namespace sealdec {

enum class PrimitiveKind {
  Sphere,    ///< centre a, radius
  Box,       ///< axis-aligned, corners a (low) and b (high)
  Cylinder,  ///< solid, flat caps; axis from a to b, radius
  Capsule,   ///< all points within radius of the segment a–b
  Torus,     ///< centre a, axis from a towards b (b − a of unit length), major radius `radius`, tube `tube`
};
const char* toString(PrimitiveKind kind);  ///< "sphere", "box", "cylinder", "capsule", "torus"

/// One primitive of a shape, with its exact geometry so that callers can evaluate the
/// ground truth themselves (signedDistance below).
struct ShapePrimitive {
  std::string name;  ///< unique within the shape, e.g. "leg_front_left"
  PrimitiveKind kind = PrimitiveKind::Sphere;
  Vec3 a, b;          ///< see PrimitiveKind
  double radius = 0;  ///< unused for a box
  double volume = 0;  ///< exact volume of the primitive alone
  double tube = 0;    ///< a torus's minor radius
};

/// Exact signed distance to a primitive: negative inside, positive outside.
double signedDistance(const ShapePrimitive& primitive, Vec3 p);

struct ShapeOptions {
  /// Voxels across the largest extent of the shape's bounding box. Faces grow with its
  /// square: the default gives 5–22 thousand faces (milliseconds to build) for tests, 16–24
  /// give 1–3 thousand for the convex shapes; 400 gives a few hundred thousand for
  /// benchmarks. Each shape has a minimum (minResolution)
  /// below which its thinnest feature would span too few voxels to mesh as a manifold;
  /// resolutions below it, or above 2048, are rejected with InvalidArgument.
  int resolution = 48;
};

struct Shape {
  std::string name;
  TriMesh mesh;                      ///< closed, manifold, CCW outward
  std::vector<std::int32_t> labels;  ///< per face: index into primitives
  std::vector<ShapePrimitive> primitives;
  /// Voids carved out of the union (the cup's inside): the shape is the union of
  /// `primitives` minus the union of these. A face on a void's surface is labelled with
  /// the primitive it lies in.
  std::vector<ShapePrimitive> carved;
  /// Exact volume of the union of the primitives, by inclusion–exclusion over overlaps whose
  /// volumes have closed forms (sphere lenses, a cylinder inside a sphere from its centre,
  /// box intersections, a leg inside a slab), except the tpipe's cylinder–cylinder overlap,
  /// which is a smooth one-dimensional integral evaluated by Simpson's rule to ~1e-12. The
  /// mesh's volume differs from it by the meshing error only (well under 1% at the default
  /// resolution).
  double analyticVolume = 0;
  double voxelSize = 0;  ///< world units per voxel of the level set the mesh came from
};

/// Names makeShape accepts, in a fixed order: "sphere", "box", "dumbbell", "table",
/// "lbracket", "tpipe", "ant", "cup" (an open, thin-walled container with a ring handle).
std::vector<std::string> shapeNames();

/// The smallest ShapeOptions::resolution makeShape accepts for `name`.
/// @throw Error(InvalidArgument) for an unknown name.
int minResolution(const std::string& name);

/// Builds a shape. Deterministic: the same name and options give identical meshes and labels.
/// A face's label is the primitive whose signed distance at the face's centroid is smallest
/// (ties, e.g. on coplanar faces of two boxes, go to the lower primitive index).
/// @throw Error(InvalidArgument) for an unknown name (the message lists the valid ones) or a
///        resolution out of range; Error(NonManifold) if the meshed surface is not a closed
///        solid (a bug: the accepted resolutions are chosen so that this does not happen).
Shape makeShape(const std::string& name, const ShapeOptions& options = {});

/// Minimum over the shape's primitives of their signed distances (its carved voids
/// subtracted): negative inside, a bound of the true distance.
double signedDistance(const Shape& shape, Vec3 p);

/// The over-segmentation of a shape's primitive labels (overSegment in sealdec/segment.h).
inline std::vector<std::int32_t> overSegment(const Shape& shape, int patchesPerPrimitive = 4) {
  return overSegment(shape.mesh, shape.labels, patchesPerPrimitive);
}

/// Not a solid, for the tests of what the repair refuses or thickens: an open cup (a
/// cylinder of radius 0.5 and height 0.8 on a flat bottom, no lid) with every face present
/// twice, once facing each way, as game assets often are: a zero-thickness surface.
/// `segments` around (at least 3) and segments / 4 + 1 rings up the wall, welded:
/// 2 · segments · (2 · rings + 1) faces. Built directly, without OpenVDB.
/// @throw Error(InvalidArgument) for fewer than 3 segments.
TriMesh makeDoubleSidedCup(int segments = 32);

}  // namespace sealdec
