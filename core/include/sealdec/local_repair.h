#pragma once
/// @file local_repair.h
/// @brief Repairing a surface only around its offending faces: the faces TetGen cannot take
/// are dropped, the holes that leaves (and the input's own holes) are filled, and every other
/// input face is kept exactly (same corners, same coordinates).
///
/// Steps, all deterministic:
/// 1. Vertices closer than TetGen's tolerance (1e-8 of the bounding box's diagonal; identical
///    coordinates always) are merged, the lowest index standing for them: a mesh whose faces
///    were written with their own corners (an STL soup) is connected, and an edge too short
///    for TetGen collapses (its two faces become degenerate and go). A kept face that used a
///    merged vertex keeps its index, its corner moved by less than the tolerance.
/// 2. Dropped: degenerate faces (a repeated corner or zero area); duplicate faces (same three
///    corners; all copies when they disagree in orientation, otherwise all but the first); the
///    faces of every pair findSelfIntersections reports, crossing or closer than TetGen's
///    tolerance, with intersectionRings rings of neighbours (faces sharing a vertex). Then, until nothing changes:
///    every face on an edge with three or more faces, both faces of an edge they run the same way, and every face
///    around a vertex whose faces form more than one fan. What remains is an oriented manifold with holes, whose
///    boundary half-edges form simple directed loops.
/// 3. Each loop is filled with triangles on its own vertices that run its edges the other
///    way, so orientation carries over. Loops up to maxDynamicLoop edges are triangulated by
///    Liepa's dynamic programme (O(k³)) minimising area plus a small term on the squared
///    length of each new edge (which breaks the ties of planar holes towards short diagonals);
///    a triangle of (near) zero area, or a new edge that is already an edge of the mesh, is
///    never used. Longer loops are split along their shortest chord between vertices about
///    half the loop apart, recursively.
/// 4. The result is verified as decompose() verifies its input (checkTopology's closed solid,
///    positive volume, no edge below TetGen's tolerance, no faces crossing or closer than
///    it). When faces still cross or come too close, the crossing input faces
///    and the input faces around crossing fill faces are dropped too (with the same rings) and
///    steps 2–4 run again, at most maxRounds times.
///
/// The caller (repairSurface) compares the volume with the input's and falls back to the voxel
/// rebuild when this fails.

#include <cstddef>
#include <string>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

struct LocalRepairOptions {
  /// Rings of neighbouring faces (sharing a vertex) dropped around each face of a crossing
  /// pair: with 0 only the crossing faces go, and the fill of their hole, spanning the same
  /// corners, mostly crosses again. Default 1.
  int intersectionRings = 1;
  /// Rounds of growing the dropped region around faces that still cross after filling.
  /// Default 3.
  int maxRounds = 3;
  /// Loops of at most this many edges are filled by the O(k³) dynamic programme; longer ones
  /// are split first. Default 100 (a millisecond-scale programme per loop).
  Index maxDynamicLoop = 100;
  /// Give up when more than this fraction of the input faces would be dropped: beyond it
  /// the surface is more fill than input and the voxel rebuild is the better repair. Default
  /// 0.05.
  double maxTouchedFraction = 0.05;
};

struct LocalRepair {
  bool ok = false;      ///< false: mesh is not valid, see failure
  std::string failure;  ///< why the local repair gave up (empty when ok)
  /// Closed, manifold, oriented, non-self-intersecting (when ok): the kept input faces in input
  /// order, then the fill faces; the points are the input's that the faces use, in input order.
  TriMesh mesh;
  /// Per input face: its index in mesh when kept, kInvalid when dropped.
  std::vector<Index> inputToSurface;
  /// Per face of mesh: the input face it is, kInvalid for a (not restored) fill face.
  std::vector<Index> surfaceToInput;
  /// Input faces not in mesh exactly: dropped, and not restored by a fill that happened to
  /// choose the same triangle (a fill face on a dropped face's corners, the same way round,
  /// is that face, with its corner order and its entry in both maps).
  std::size_t facesTouched = 0;
  std::size_t facesAdded = 0;   ///< fill faces, restored ones not counted
  std::size_t holesFilled = 0;  ///< loops filled (after the last round)
  /// Vertices merged into another at different coordinates (step 1; identical ones not
  /// counted).
  std::size_t verticesMerged = 0;
  int rounds = 0;  ///< fill-and-verify rounds run
};

/// Repairs `input` locally (see the file comment). Never throws for a bad mesh: failure says
/// why it gave up. No printing, no global state.
/// @param input  any triangle mesh with finite coordinates and valid indices
/// @throw Error(InvalidArgument) for negative options
LocalRepair repairLocally(const TriMesh& input, const LocalRepairOptions& options = {});

}  // namespace sealdec
