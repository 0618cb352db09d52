#pragma once
/// @file compaction.h
/// @brief A face list made a mesh of its own: the points no face uses dropped, the rest
/// kept in their order; and the orientation of a closed mesh made outward.

#include <span>

#include "sealdec/mesh.h"

namespace sealdec {

/// The mesh of `faces` over `points` without the points no face uses; the others keep their
/// order (so a face list over a mesh's points gives the same points, in the same order,
/// whichever way it is compacted).
TriMesh compactMesh(std::span<const Vec3> points, std::span<const Triangle> faces);

/// Reverses every face when the mesh encloses a negative signed volume, so that a closed
/// mesh faces outward whatever the winding convention it was made with.
void orientOutward(TriMesh& mesh);

}  // namespace sealdec
