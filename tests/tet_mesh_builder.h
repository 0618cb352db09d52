#pragma once
// Tet meshes built by hand for the tests of the stages on them (cut, parts, tet): tets given
// by their corners, neighbours found by their shared faces, the surface made of the faces
// no other tet shares and mapped to the tets (Tri(T) = M), as tetrahedralize() leaves it.

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "sealdec/geometry.h"
#include "tet/tet_mesh.h"

namespace sealdec::test {

struct HandTetMesh {
  TetMesh tets;
  TriMesh surface;  ///< the tets' boundary faces, outward, in the order (tet, face k)
};

/// The tets `corners` over `points`, each turned positive; every point is a surface point.
inline HandTetMesh handTetMesh(std::vector<Vec3> points, std::vector<Tet> corners) {
  HandTetMesh h;
  TetMesh& m = h.tets;
  m.points = std::move(points);
  m.tets = std::move(corners);
  m.inputPoints = static_cast<Index>(m.points.size());
  for (Tet& t : m.tets)
    if (tetVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
  m.neighbours.assign(4 * m.tets.size(), kInvalid);
  std::map<std::array<Index, 3>, std::pair<Index, int>> open;
  for (Index t = 0; t < m.numTets(); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<Index, 3> key = m.faceVertices(t, k);
      std::sort(key.begin(), key.end());
      const auto it = open.find(key);
      if (it == open.end()) {
        open[key] = {t, k};
        continue;
      }
      m.neighbours[4 * std::size_t{t} + k] = it->second.first;
      m.neighbours[4 * std::size_t{it->second.first} + it->second.second] = t;
      open.erase(it);
    }
  h.surface.points = m.points;
  for (Index t = 0; t < m.numTets(); ++t)
    for (int k = 0; k < 4; ++k)
      if (m.neighbour(t, k) == kInvalid) h.surface.faces.push_back(m.faceVertices(t, k));
  mapSurfaceFaces(h.surface, m);
  return h;
}

}  // namespace sealdec::test
