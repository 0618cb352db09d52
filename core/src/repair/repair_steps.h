#pragma once
/// @file repair_steps.h
/// @brief The steps of repairSurface (surface_repair.cpp), each in the file of its stage:
/// hole filling (hole_fill.cpp), the voxel rebuild (voxel_rebuild.cpp), thickening
/// (thicken.cpp).

#include <vector>

#include "check/surface_check.h"
#include "sealdec/surface_repair.h"
#include "util/spatial_tree.h"

namespace sealdec {

/// @throw Error(InvalidArgument) when `mesh` (named `what` in the message) has non-finite
///        coordinates or a face referring to a missing vertex.
void validateIndices(const TriMesh& mesh, const char* what);

/// Closing holes. An edge used by an odd number of faces is a boundary edge (parity is what a
/// flood fill of the outside needs; orientation does not matter to it). Boundary edges are
/// chained into loops and every loop is closed by a fan around its centroid, so that the
/// level set's outside cannot leak in through a hole and the signed volume is defined.

TriMesh closeHoles(const TriMesh& mesh);

/// `mesh` with exact duplicate faces dropped (the same corners, welded by coordinates, in
/// the same cyclic order; the first is kept) and every face-connected piece (across edges
/// of two faces) oriented consistently, the way most of its faces already face (a piece
/// that already is, an inward cavity's included, is left as it is). Neither changes the solid the faces bound; both
/// make the signed volume of the closed result that solid's volume, the reference a rebuild is held to.
TriMesh withoutDuplicatesOriented(const TriMesh& mesh);

/// A meshed isosurface as a closed outward mesh: bubbles and unused points dropped.
TriMesh finishIsosurface(TriMesh mesh, Vec3 centre);

/// A closed solid TetGen can take, but for self-intersections (checked apart, after the
/// projection): a lattice point that volumeToMesh puts next to another can leave an edge
/// below TetGen's tolerance, which decompose() would refuse.
bool isValidSolid(const TriMesh& mesh);

/// Faces that cross, or that TetGen would take for touching; their indices into `faces`
/// when given (otherwise the test stops at the first pair).
bool selfIntersects(const TriMesh& mesh, std::vector<Index>* faces = nullptr);

/// A self-intersecting input's signed volume (the integral of its winding number) counts an
/// overlap as often as it is covered and a lobe turned inside out negatively, so the union
/// the rebuild makes may lie on either side of it: within a factor of two (every point covered
/// twice, or a lobe as large as the rest inverted) it is taken.
constexpr double kOverlapFactor = 2.0;

/// Whether a rebuilt volume moved too far from the input's: beyond maxVolumeChange either way
/// when the input's volume is a reference, otherwise beyond a factor of kOverlapFactor.
bool volumeOutOfLimits(double change, bool volumeIsReference, const RepairOptions& options);

/// The voxel rebuild of `closed` (the input, cleaned and with its holes closed): the lattice
/// shifts and refinements of the file comment, into result.mesh, volumeChange, voxelSize and
/// attempts. Throws the input's code (Internal for a sound input) when no lattice gives a
/// valid surface or the volume moves beyond the limit.
void rebuildByVoxels(const TriMesh& input, const TriMesh& closed, const detail::SurfaceDiagnosis& diagnosis,
                     const RepairOptions& options, RepairedSurface& result);

/// RepairMode::Thicken on an input that is not a valid solid (see RepairOptions::thickness).
void thicken(const TriMesh& input, const detail::SurfaceDiagnosis& diagnosis, const RepairOptions& options,
             RepairedSurface& result);

}  // namespace sealdec
