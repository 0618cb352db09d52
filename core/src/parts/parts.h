#pragma once
/// @file parts.h
/// @brief From the leaves of the cut tree to closed parts, each step on the tet mesh with one
/// part number per tet: part repair (part_repair.cpp), smoothing of
/// the cut surfaces (smooth.cpp), extraction of each part's boundary (extract.cpp);
/// assemble.cpp runs them in that order (assembleParts in decompose_steps.h).

#include <span>
#include <vector>

#include "decompose_steps.h"
#include "util/csr.h"

namespace sealdec {

/// The tets around each vertex, ascending.
inline Csr tetsAroundVertices(const TetMesh& mesh) {
  return buildCsr(mesh.points.size(), [&](auto emit) {
    for (Index t = 0; t < mesh.numTets(); ++t)
      for (Index v : mesh.tets[t]) emit(v, t);
  });
}

/// Makes every part one face-connected solid with a manifold boundary. The first pass
/// looks at every vertex; later passes only at the vertices of tets moved since and of
/// pinches still open, since a pinch is decided by the tets around its vertex. Fills the
/// repair figures of `stats`.
void repairParts(const TetMesh& mesh, std::vector<Index>& tetPart, Index& numParts, double minPartVolume,
                 const ForEach& forEach, DecomposeStats& stats);

/// Umbrella smoothing of the cut surfaces (eq. 5, §3.4 of the paper), Gauss–Seidel, in place on the shared
/// tet mesh points: O (surface) vertices stay; I vertices (on curves where three or more
/// parts meet) move to the mean of their two curve neighbours, or stay where several
/// curves meet; R vertices move to the mean of their cut-surface neighbours. A move that
/// would leave any tet around the vertex without positive volume is halved, up to four
/// times, then skipped.
Index smoothCuts(TetMesh& mesh, const std::vector<Index>& tetPart, const SmoothOptions& options);

/// Tri(T_i): the boundary of one part as a compact mesh. Input faces keep the input's
/// vertex order; cut faces are oriented out of the part.
Part extractPart(const TetMesh& mesh, const TriMesh& surface, const std::vector<Index>& tetPart,
                 std::span<const Index> partTets, Index part);

}  // namespace sealdec
