// Extraction of Tri(T_i): the boundary of one part of the tet mesh as a closed triangle mesh.

#include <algorithm>

#include "parts/parts.h"
#include "sealdec/geometry.h"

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
  std::vector<Index> ids;
  ids.reserve(3 * faces.size());
  for (const Triangle& t : faces) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  out.mesh.points.reserve(ids.size());
  for (Index v : ids) out.mesh.points.push_back(mesh.points[v]);
  out.mesh.faces.reserve(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    Triangle t;
    for (int c = 0; c < 3; ++c)
      t[c] = static_cast<Index>(std::lower_bound(ids.begin(), ids.end(), faces[i][c]) - ids.begin());
    out.mesh.faces.push_back(t);
    const double a = faceArea(out.mesh, out.mesh.numFaces() - 1);
    out.area += a;
    if (isCut[i]) out.cutArea += a;
  }
  return out;
}

}  // namespace sealdec
