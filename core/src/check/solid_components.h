#pragma once
/// @file solid_components.h
/// @brief The separate solids of an input made of several closed surfaces, so that each
/// can be decomposed on its own: a cut in one solid has nothing to do with another, and
/// a part must never hold pieces of two.

#include <span>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// The input faces of each separate solid of `mesh`, ascending, the solids in order of
/// their smallest face; or one group of all faces when the mesh is one solid or its
/// surfaces are not plainly separate. They are separate when the mesh is a closed,
/// manifold, oriented surface without bad faces, its face-connected components do not
/// intersect each other, each encloses a positive volume and none lies inside another.
/// Anything else — a hollow solid (a cavity's surface lies inside its solid's), surfaces
/// that cross, an open or broken mesh — stays one group, for the decomposition's own
/// checks to accept or refuse as a whole.
std::vector<std::vector<Index>> separateSolids(const TriMesh& mesh);

/// The faces `faces` of `mesh` (in the order given) as a mesh of their own, with the
/// vertices they use in ascending order of their index in `mesh`, at the same coordinates.
TriMesh extractFaces(const TriMesh& mesh, std::span<const Index> faces);

/// The generalized winding number of a closed surface at `p`: 1 inside an outward
/// surface, 0 outside (−1 inside an inward one), the sum of the faces' solid angles / 4π.
double windingNumber(const TriMesh& mesh, std::span<const Index> faces, Vec3 p);

}  // namespace sealdec
