#pragma once
#include <atomic>
/// @file tet_mesh.h
/// @brief The tetrahedral mesh of a solid, with the adjacency the cuts walk over.

#include <span>
#include <string>

#include "sealdec/mesh.h"

namespace sealdec {

/// Face k of a tet is the triangle opposite its vertex k, listed so that its right-hand
/// normal points out of the tet (for a positively oriented tet).
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces{{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

/// A tetrahedral mesh of the solid bounded by an input surface.
/// Points [0, inputPoints) are the input surface's points with their indices and exact
/// coordinates; later points lie strictly inside (TetGen's Steiner points, centroids of
/// split tets). Every tet is positively oriented (tetVolume > 0).
struct TetMesh {
  std::vector<Vec3> points;
  std::vector<Tet> tets;
  /// 4 per tet: the tet across face k, or kInvalid where face k is on the surface.
  std::vector<Index> neighbours;
  /// 4 per tet: the input face that face k is, or kInvalid for an interior face.
  std::vector<Index> surfaceFace;
  /// Per input face: the tet that holds it.
  std::vector<Index> faceTet;
  Index inputPoints = 0;

  Index numTets() const { return static_cast<Index>(tets.size()); }
  Index neighbour(Index t, int k) const { return neighbours[4 * std::size_t{t} + k]; }
  Index surface(Index t, int k) const { return surfaceFace[4 * std::size_t{t} + k]; }
  std::array<Index, 3> faceVertices(Index t, int k) const {
    const Tet& tet = tets[t];
    return {tet[kTetFaces[k][0]], tet[kTetFaces[k][1]], tet[kTetFaces[k][2]]};
  }
  Vec3 centroid(Index t) const {
    const Tet& v = tets[t];
    return (points[v[0]] + points[v[1]] + points[v[2]] + points[v[3]]) * 0.25;
  }
  double volume(Index t) const;
  double faceArea(Index t, int k) const;
};

/// TetGen's quality and size switches, exposed as options.
struct TetOptions {
  /// Radius–edge ratio bound for TetGen's -q (adds interior Steiner points only, the
  /// surface is kept). 0 = no quality refinement. TetGen accepts values above ~1.1.
  /// The default (TetGen's own -q default) puts interior points on the cut surfaces, so
  /// that smoothing has vertices to move; without them every cut vertex is a surface vertex.
  double quality = 2.0;
  /// Maximum tet volume for TetGen's -a, in the input's units cubed. 0 = no bound.
  double maxVolume = 0;
};

/// The TetGen switch string for the options: always p (PLC), Y (keep every input
/// triangle), z (0-based), Q (quiet), n (neighbours).
std::string tetgenSwitches(const TetOptions& options);

/// Tetrahedralizes the solid bounded by `surface` (a closed, oriented, manifold,
/// non-self-intersecting mesh: the caller checks), keeping every input triangle as a
/// surface triangle, and verifies that the tet mesh's surface is exactly the input.
/// The void of a cavity (an inner surface facing into the solid) is left without tets.
/// TetGen runs in its worker process when there is one (tetgenWorkerPath()); when `cancel`
/// becomes true while it runs there, the worker is killed and the call ends with
/// ErrorCode::Cancelled (TetGen in this process cannot be stopped).
/// @throw Error TetgenFailed (no tets, TetGen's own error, TetGen crashed), BoundaryMismatch,
///        Cancelled.
TetMesh tetrahedralize(const TriMesh& surface, const TetOptions& options = {},
                       const std::atomic<bool>* cancel = nullptr);

/// The TetGen worker (sealdec-tetgen) tetrahedralize() runs TetGen in: the first helper
/// folder that holds it (the library's search path, then <libdir>/sealdec), or empty
/// when none does. Debian's TetGen ends its process on some inputs that pass every check
/// made before it (an assertion on nearly degenerate point sets); in the worker that ends
/// the worker, tetrahedralize() tries once more with TetGen's random insertion order, and
/// throws TetgenFailed when that crashes too. Without a worker TetGen runs in the calling
/// process, one call at a time (its exact predicates keep static state).
std::string tetgenWorkerPath();

/// Splits every tet with two or more surface faces 1-to-4 at its centroid, so that each
/// tet holds at most one input face. Returns the number of tets split.
Index splitMultiSurfaceTets(TetMesh& mesh);

}  // namespace sealdec
