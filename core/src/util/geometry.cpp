#include "sealdec/geometry.h"

#include <algorithm>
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

std::vector<double> signedVolumes(const TriMesh& mesh, std::span<const Index> group, Index groups) {
  // The origin is the centre of the corners the faces use, not of every point: for a closed
  // surface any origin gives the same volume, but a far point no face uses would put the
  // origin far away and the terms' rounding would swamp the sum.
  Box box;
  for (const Triangle& t : mesh.faces)
    for (Index v : t) box.extend(mesh.points[v]);
  const Vec3 origin = box.empty() ? Vec3{} : (box.lo + box.hi) * 0.5;
  // Pairwise-free but compensated: Neumaier summation keeps the sum of a million
  // small signed terms accurate to a few ulps.
  std::vector<double> sum(groups, 0.0), compensation(groups, 0.0);
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Triangle& t = mesh.faces[f];
    const Index g = group.empty() ? 0 : group[f];
    const double term = tetVolume(origin, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
    const double next = sum[g] + term;
    compensation[g] += std::abs(sum[g]) >= std::abs(term) ? (sum[g] - next) + term : (term - next) + sum[g];
    sum[g] = next;
  }
  for (Index g = 0; g < groups; ++g) sum[g] += compensation[g];
  return sum;
}

double signedVolume(const TriMesh& mesh) { return signedVolumes(mesh, {}, 1).front(); }

double surfaceArea(const TriMesh& mesh) {
  double sum = 0;
  for (Index f = 0; f < mesh.numFaces(); ++f) sum += faceArea(mesh, f);
  return sum;
}

Vec3 closestPointOnTriangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate: the nearest point of the three edges
    auto onSegment = [&](Vec3 u, Vec3 v) {
      const Vec3 uv = v - u;
      const double l = squaredNorm(uv);
      return u + uv * (l > 0 ? std::clamp(dot(p - u, uv) / l, 0.0, 1.0) : 0.0);
    };
    Vec3 best = onSegment(a, b);
    for (const Vec3 q : {onSegment(b, c), onSegment(c, a)})
      if (squaredNorm(p - q) < squaredNorm(p - best)) best = q;
    return best;
  }
  return a + ab * (vb / denom) + ac * (vc / denom);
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
