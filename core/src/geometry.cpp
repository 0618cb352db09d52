#include "sealdec/geometry.h"

#include <numbers>

namespace sealdec {

Vec3 faceCross(const TriMesh& mesh, Index face) {
  const Triangle& t = mesh.faces[face];
  const Vec3 a = mesh.points[t[0]];
  return cross(mesh.points[t[1]] - a, mesh.points[t[2]] - a);
}

double faceArea(const TriMesh& mesh, Index face) { return 0.5 * norm(faceCross(mesh, face)); }

Vec3 faceNormal(const TriMesh& mesh, Index face) { return normalized(faceCross(mesh, face)); }

Vec3 faceCentroid(const TriMesh& mesh, Index face) {
  const Triangle& t = mesh.faces[face];
  return (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3.0;
}

std::vector<double> faceAreas(const TriMesh& mesh) {
  std::vector<double> areas(mesh.faces.size());
  for (Index f = 0; f < mesh.numFaces(); ++f) areas[f] = faceArea(mesh, f);
  return areas;
}

Box boundingBox(std::span<const Vec3> points) {
  Box box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

Box boundingBox(const TriMesh& mesh) { return boundingBox(mesh.points); }

double signedVolume(const TriMesh& mesh) {
  // The origin is the centre of the corners the faces use, not of every point: for a closed
  // surface any origin gives the same volume, but a far point no face uses would put the
  // origin far away and the terms' rounding would swamp the sum.
  Box box;
  for (const Triangle& t : mesh.faces)
    for (Index v : t) box.extend(mesh.points[v]);
  const Vec3 origin = box.empty() ? Vec3{} : (box.lo + box.hi) * 0.5;
  // Pairwise-free but compensated: Neumaier summation keeps the sum of a million
  // small signed terms accurate to a few ulps.
  double sum = 0, compensation = 0;
  for (const Triangle& t : mesh.faces) {
    const double term = tetVolume(origin, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
    const double next = sum + term;
    compensation += std::abs(sum) >= std::abs(term) ? (sum - next) + term : (term - next) + sum;
    sum = next;
  }
  return sum + compensation;
}

double surfaceArea(const TriMesh& mesh) {
  double sum = 0;
  for (Index f = 0; f < mesh.numFaces(); ++f) sum += faceArea(mesh, f);
  return sum;
}

double exteriorDihedralAngle(Vec3 edgeFrom, Vec3 edgeTo, Vec3 normal0, Vec3 normal1) {
  // The normals turn about the edge by φ = angle(n0, n1). Seen along the edge as it runs
  // in face 0, they turn counter-clockwise at a convex edge and clockwise at a concave
  // one, so the exterior angle is π + φ or π − φ.
  const Vec3 edge = normalized(edgeTo - edgeFrom);
  const double sine = dot(cross(normal0, normal1), edge);
  const double cosine = dot(normal0, normal1);
  return std::numbers::pi + std::atan2(sine, cosine);
}

}  // namespace sealdec
