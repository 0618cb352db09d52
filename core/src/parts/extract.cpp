// Extraction of Tri(T_i): the boundary of one part of the tet mesh as a closed triangle mesh.

#include <algorithm>

#include "parts/parts.h"
#include "sealdec/geometry.h"
#include "util/compaction.h"

namespace sealdec {

Part extractPart(const TetMesh& mesh, const TriMesh& surface, const std::vector<Index>& tetPart,
                 std::span<const Index> partTets, Index part) {
  Part out;
  out.tets = static_cast<Index>(partTets.size());
  std::vector<Triangle> faces;
  std::vector<std::uint8_t> isCut;
  for (Index t : partTets) {
    out.volume += mesh.volume(t);
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(t, k);
      if (n != kInvalid && tetPart[n] == part) continue;
      const Index f = mesh.surface(t, k);
      if (f != kInvalid) out.inputFaces.push_back(f);
      faces.push_back(f != kInvalid ? surface.faces[f] : mesh.faceVertices(t, k));
      isCut.push_back(f == kInvalid);
    }
  }
  std::sort(out.inputFaces.begin(), out.inputFaces.end());
  out.mesh = compactMesh(mesh.points, faces);
  for (Index i = 0; i < out.mesh.numFaces(); ++i) {
    const double a = faceArea(out.mesh, i);
    out.area += a;
    if (isCut[i]) out.cutArea += a;
  }
  return out;
}

}  // namespace sealdec
