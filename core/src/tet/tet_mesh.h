#pragma once
/// @file tet_mesh.h
/// @brief The tetrahedral mesh of a solid, with the adjacency the cuts walk over.

#include <atomic>
#include <memory>
#include <span>
#include <string>

#include "sealdec/decompose.h"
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

/// Tetrahedralizes the solid bounded by `surface` (a closed, oriented, manifold,
/// non-self-intersecting mesh: the caller checks), keeping every input triangle as a
/// surface triangle, and verifies that the tet mesh's surface is exactly the input.
/// The void of a cavity (an inner surface facing into the solid) is left without tets.
/// TetGen runs in its worker process when there is one (tetgenWorkerPath() in
/// sealdec/helper_programs.h); when `cancel`
/// becomes true while it runs there, the worker is killed and the call ends with
/// ErrorCode::Cancelled (TetGen in this process cannot be stopped).
/// @throw Error TetgenFailed (no tets, TetGen's own error, TetGen crashed), BoundaryMismatch,
///        Cancelled.
TetMesh tetrahedralize(const TriMesh& surface, const TetOptions& options = {},
                       const std::atomic<bool>* cancel = nullptr);

class TetgenJob;

/// tetrahedralize() in two steps, so that the caller works while TetGen runs in its
/// worker: the constructor starts TetGen there (TetgenJob, tet/tetgen_run.h), finish()
/// waits for it and builds the tet mesh. Dropping it unfinished kills the worker at once,
/// so the caller may start TetGen before its check of the input and stop it when the
/// check refuses. Without a worker TetGen runs in finish(), in this process, where an
/// input it rejects crashes the process: call finish() on checked input only.
/// `surface` must outlive it.
class PendingTetMesh {
 public:
  /// @throw Error InvalidArgument for negative options.
  PendingTetMesh(const TriMesh& surface, const TetOptions& options);
  ~PendingTetMesh();
  PendingTetMesh(const PendingTetMesh&) = delete;
  PendingTetMesh& operator=(const PendingTetMesh&) = delete;
  /// Whether TetGen is running in its worker (started and not waited for).
  bool inWorker() const;
  /// The tet mesh, as tetrahedralize() makes it; call once.
  TetMesh finish(const std::atomic<bool>* cancel = nullptr);

 private:
  const TriMesh& surface_;
  std::unique_ptr<TetgenJob> job_;
};

/// Matches every surface face of the tet mesh to the input face on the same three
/// vertices, by sorting both lists: Tri(T) = M holds when the match is a bijection.
void mapSurfaceFaces(const TriMesh& surface, TetMesh& mesh);

/// TetGen carves away the tets outside the outer surface only (it is given no hole
/// points): the void of a cavity, a closed surface of the input inside the solid, comes
/// back filled with tets. Every input face the tets hold inside has the solid behind it
/// and the void in front (its normal points out of the solid). So the tets in front of
/// such a face, and all tets reached from them without crossing an input face, are the
/// voids' tets: they are removed, with the Steiner points only they used.
void removeCavityTets(const TriMesh& surface, TetMesh& mesh);

/// Splits every tet with two or more surface faces 1-to-4 at its centroid, so that each
/// tet holds at most one input face. Returns the number of tets split.
Index splitMultiSurfaceTets(TetMesh& mesh);

/// Renumbers the tets along a Morton curve of their centroids, so that tets near each
/// other in space are near each other in memory: the cuts' walks over the tets (distance
/// fields, flow graphs, max-flow) then read memory in runs.
void sortTetsAlongMortonCurve(TetMesh& mesh);

}  // namespace sealdec
