// What core makes of the OpenVDB module's isosurfaces (openvdb_api.h), shared by the
// built-in shapes and the voxel repair.

#include <algorithm>
#include <cmath>

#include "openvdb/openvdb_api.h"

namespace sealdec::openvdb_module {
namespace {

/// Shape quality of a triangle, 4√3·area / Σ edge², 1 for equilateral, 0 for degenerate.
double triangleQuality(Vec3 a, Vec3 b, Vec3 c) {
  const double edges = squaredNorm(b - a) + squaredNorm(c - b) + squaredNorm(a - c);
  return edges > 0 ? 2 * std::sqrt(3.0) * norm(cross(b - a, c - a)) / edges : 0;
}

}  // namespace

TriMesh triangulate(const Isosurface& surface, std::optional<Vec3> offset) {
  TriMesh mesh;
  mesh.points.reserve(surface.points.size());
  for (const auto& p : surface.points) {
    const Vec3 q{p[0], p[1], p[2]};
    mesh.points.push_back(offset ? q + *offset : q);
  }
  mesh.faces.reserve(surface.triangles.size() + 2 * surface.quads.size());
  for (const auto& t : surface.triangles) mesh.faces.push_back(t);
  for (const auto& q : surface.quads) {
    const Vec3 p0 = mesh.points[q[0]], p1 = mesh.points[q[1]], p2 = mesh.points[q[2]], p3 = mesh.points[q[3]];
    const double across02 = std::min(triangleQuality(p0, p1, p2), triangleQuality(p0, p2, p3));
    const double across13 = std::min(triangleQuality(p0, p1, p3), triangleQuality(p1, p2, p3));
    if (across02 >= across13) {
      mesh.faces.push_back({q[0], q[1], q[2]});
      mesh.faces.push_back({q[0], q[2], q[3]});
    } else {
      mesh.faces.push_back({q[0], q[1], q[3]});
      mesh.faces.push_back({q[1], q[2], q[3]});
    }
  }
  return mesh;
}

Vec3 latticeShift(int attempt, double voxel) {
  static constexpr double kBase[3] = {0.3183098861837907, 0.2718281828459045, 0.1414213562373095};
  Vec3 shift;
  for (int i = 0; i < 3; ++i) {
    const double f = kBase[i] + attempt * 0.6180339887498949 * (i + 1);
    shift[i] = (f - std::floor(f)) * voxel;
  }
  return shift;
}

}  // namespace sealdec::openvdb_module
