#pragma once
/// @file part_tet_mesh.h
/// @brief The tet mesh a decomposition ends with, one part per tet: what a simulation takes.

#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// The final tet mesh of a decomposition (after the part repair and the smoothing of the
/// cut surfaces), kept when DecomposeOptions::keepTetMesh is set. The parts share the
/// nodes of their common cut surfaces, so the mesh is conforming across the cuts: the
/// tets of part p are exactly the solid of Decomposition::parts[p] (their volumes add up
/// to Part::volume, and their outer faces are its mesh).
struct PartTetMesh {
  std::vector<Vec3> points;
  std::vector<Tet> tets;       ///< positively oriented (tetVolume > 0)
  std::vector<Index> tetPart;  ///< per tet: its index in Decomposition::parts
  /// The boundary of the solid: the faces of the surface decomposed (Decomposition::surface
  /// when the repair changed the input, else the input), in its face order, oriented
  /// outwards, as indices into `points`.
  std::vector<Triangle> boundary;
  std::vector<Index> boundaryPart;  ///< per boundary face: the part holding it

  bool empty() const { return tets.empty(); }
};

}  // namespace sealdec
