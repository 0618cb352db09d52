#pragma once
// Small hand-made meshes shared by the tests.

#include "sealdec/mesh.h"

namespace sealdec::test {

/// Axis-aligned box [lo, hi], 8 vertices and 12 outward triangles.
inline TriMesh box(Vec3 lo = {0, 0, 0}, Vec3 hi = {1, 1, 1}) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.points.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

/// Regular tetrahedron-like closed mesh: 4 vertices, 4 outward faces.
inline TriMesh tetrahedron() {
  TriMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

/// Concatenation of two meshes (vertices of b renumbered after a's).
inline TriMesh join(const TriMesh& a, const TriMesh& b) {
  TriMesh m = a;
  const Index offset = a.numVertices();
  m.points.insert(m.points.end(), b.points.begin(), b.points.end());
  for (Triangle t : b.faces) m.faces.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}

/// `mesh` with a point put on the edge from the first corner of face 0 to its second, at
/// `fraction` of the edge's length from the first, and both faces of the edge split there:
/// still closed, with an edge `fraction` as long as the one split. Unchanged when the
/// edge has no second face.
inline TriMesh splitEdge(TriMesh mesh, double fraction) {
  const Triangle first = mesh.faces[0];
  const Index a = first[0], b = first[1], c = first[2];
  for (Index f = 1; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] == b && mesh.faces[f][(k + 1) % 3] == a) {
        const Index d = mesh.faces[f][(k + 2) % 3], m = mesh.numVertices();
        mesh.points.push_back(mesh.points[a] + (mesh.points[b] - mesh.points[a]) * fraction);
        mesh.faces[0] = {a, m, c};
        mesh.faces.push_back({m, b, c});
        mesh.faces[f] = {b, m, d};
        mesh.faces.push_back({m, a, d});
        return mesh;
      }
  return mesh;
}

}  // namespace sealdec::test
