#pragma once
/// @file regions.h
/// @brief The regions of the input surface and their pieces in a sub-mesh, shared by the
/// steps that read them (regions.cpp, cut_graph.cpp, split.cpp).

#include <algorithm>
#include <cstdint>
#include <span>

#include "decompose_steps.h"

namespace sealdec {

/// @throw Error(InvalidArgument) unless there is one label per face of `surface`.
void checkLabelCount(const TriMesh& surface, std::span<const std::int32_t> labels);

/// Index of face f in a sub-mesh's face list (which is sorted), or kInvalid.
/// Inline: it is asked for every surface edge of every cut.
inline Index faceSlot(const SubMesh& sub, Index f) {
  const auto it = std::lower_bound(sub.faces.begin(), sub.faces.end(), f);
  return it != sub.faces.end() && *it == f ? static_cast<Index>(it - sub.faces.begin()) : kInvalid;
}

/// Calls visit(s, gs, k) once for every edge between two input faces held by a sub-mesh:
/// edge k of face sub.faces[s], whose other face is sub.faces[gs] (visited from the smaller
/// face of the two, in the order of the sub-mesh's faces).
template <class Visit>
void forEachSurfaceEdge(const DecompositionProblem& p, const SubMesh& sub, Visit&& visit) {
  for (Index s = 0; s < sub.faces.size(); ++s) {
    const Index f = sub.faces[s];
    for (int k = 0; k < 3; ++k) {
      const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
      if (g == kInvalid || g < f) continue;
      const Index gs = faceSlot(sub, g);
      if (gs != kInvalid) visit(s, gs, k);
    }
  }
}

/// Groups a sub-mesh's faces into connected pieces of input regions, numbered by their
/// smallest face.
void buildPieces(const DecompositionProblem& p, SubMesh& sub);

}  // namespace sealdec
