#pragma once
// Small hand-made meshes shared by the tests.

#include <cmath>
#include <functional>

#include "sealdec/mesh.h"

namespace sealdec::test {

/// Axis-aligned box [lo, hi], 8 vertices and 12 outward triangles.
inline TriMesh box(Vec3 lo = {0, 0, 0}, Vec3 hi = {1, 1, 1}) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.points.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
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

/// A grid of nu × nv quads, each split into two triangles, on the parametric surface
/// `at(u, v)` for u, v in [0, 1]: an open sheet (one side only).
inline TriMesh sheet(int nu, int nv, const std::function<Vec3(double, double)>& at) {
  TriMesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) m.points.push_back(at(double(i) / nu, double(j) / nv));
  auto id = [nu](int i, int j) { return static_cast<Index>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// A terrain-like height field over the unit square: 11 × 11 quads, 242 faces.
inline TriMesh heightField() {
  return sheet(11, 11, [](double u, double v) {
    return Vec3{u, v, 0.15 * std::sin(6 * u) * std::cos(5 * v) + 0.1 * u * v};
  });
}

/// A strip of 6 × 1 quads (12 triangles), 3 long and 0.5 wide, folded by 90° in its middle.
inline TriMesh foldedStrip() {
  return sheet(6, 1, [](double u, double v) {
    const double s = 3 * u;
    return s <= 1.5 ? Vec3{s, 0.5 * v, 0} : Vec3{1.5, 0.5 * v, s - 1.5};
  });
}

/// A sheet-metal part as CAD exports it, one side only: a U-channel (two walls 0.4 high on a
/// base 0.6 wide, 2 long), 45 × 70 quads: 6,300 faces, 230 boundary edges.
inline TriMesh channelShell() {
  return sheet(45, 70, [](double u, double v) {
    const double s = 1.4 * u;  // along the profile: wall, base, wall
    const double y = 2 * v;
    if (s < 0.4) return Vec3{0, y, 0.4 - s};
    if (s < 1.0) return Vec3{s - 0.4, y, 0};
    return Vec3{0.6, y, s - 1.0};
  });
}

/// `mesh` with a copy of every face taken the other way round: a zero-thickness surface
/// with both sides present, as game assets often are.
inline TriMesh doubleSided(const TriMesh& mesh) {
  TriMesh m = mesh;
  for (const Triangle& t : mesh.faces) m.faces.push_back({t[0], t[2], t[1]});
  return m;
}

}  // namespace sealdec::test
