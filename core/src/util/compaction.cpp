// compactMesh and orientOutward (compaction.h).

#include "util/compaction.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "sealdec/geometry.h"

namespace sealdec {

TriMesh compactMesh(std::span<const Vec3> points, std::span<const Triangle> faces) {
  TriMesh mesh;
  mesh.faces.reserve(faces.size());
  if (points.size() <= 4 * faces.size()) {
    // A table over all points: linear, and the points are few against the faces.
    std::vector<Index> remap(points.size(), kInvalid);
    for (const Triangle& t : faces)
      for (Index v : t) remap[v] = 0;
    Index next = 0;
    for (Index v = 0; v < remap.size(); ++v)
      if (remap[v] == 0) {
        mesh.points.push_back(points[v]);
        remap[v] = next++;
      }
    for (const Triangle& t : faces) mesh.faces.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    return mesh;
  }
  // A few faces over many points (a part of a tet mesh): the used ids sorted, in proportion
  // to the faces.
  std::vector<Index> used;
  used.reserve(3 * faces.size());
  for (const Triangle& t : faces) used.insert(used.end(), t.begin(), t.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  mesh.points.reserve(used.size());
  for (Index v : used) mesh.points.push_back(points[v]);
  auto local = [&](Index v) {
    return static_cast<Index>(std::lower_bound(used.begin(), used.end(), v) - used.begin());
  };
  for (const Triangle& t : faces) mesh.faces.push_back({local(t[0]), local(t[1]), local(t[2])});
  return mesh;
}

void orientOutward(TriMesh& mesh) {
  if (signedVolume(mesh) < 0)
    for (Triangle& t : mesh.faces) std::swap(t[1], t[2]);
}

}  // namespace sealdec
