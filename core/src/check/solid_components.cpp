// Several solids in one input. TetGen meshes them together happily, but the task tree
// would not treat them apart: it cuts one solid at a time and every other solid, which no
// seed reaches, goes whole to one side, so that a leaf ends holding pieces of two solids
// and the repair merges one of them into a neighbour. Decomposing each solid alone avoids
// that, and makes the thresholds that are fractions of the input's area and volume those
// of the solid itself.

#include "check/solid_components.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"
#include "util/compaction.h"

namespace sealdec {
namespace {

bool boxInside(const Box& inner, const Box& outer) {
  return inner.lo.x >= outer.lo.x && inner.lo.y >= outer.lo.y && inner.lo.z >= outer.lo.z && inner.hi.x <= outer.hi.x &&
         inner.hi.y <= outer.hi.y && inner.hi.z <= outer.hi.z;
}

}  // namespace

double windingNumber(const TriMesh& mesh, std::span<const Index> faces, Vec3 p) {
  // Van Oosterom and Strackee's solid angle of a triangle seen from p.
  double sum = 0;
  for (Index f : faces) {
    const Triangle& t = mesh.faces[f];
    const Vec3 a = mesh.points[t[0]] - p, b = mesh.points[t[1]] - p, c = mesh.points[t[2]] - p;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double numerator = dot(a, cross(b, c));
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    sum += 2 * std::atan2(numerator, denominator);
  }
  return sum / (4 * std::numbers::pi);
}

TriMesh extractFaces(const TriMesh& mesh, std::span<const Index> faces) {
  std::vector<Triangle> triangles;
  triangles.reserve(faces.size());
  for (Index f : faces) triangles.push_back(mesh.faces[f]);
  return compactMesh(mesh.points, triangles);
}

std::vector<std::vector<Index>> separateSolids(const TriMesh& mesh) {
  std::vector<Index> all(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) all[f] = f;
  std::vector<std::vector<Index>> whole{all};
  if (mesh.numFaces() == 0) return whole;
  for (const Triangle& t : mesh.faces)
    for (Index v : t)
      if (v >= mesh.numVertices()) return whole;  // the decomposition's checks say what is wrong

  const EdgeTable edges = buildEdgeTable(mesh);
  Index count = 0;
  const std::vector<Index> component = faceComponents(mesh, edges, &count);
  if (count < 2) return whole;
  // Surfaces that share a vertex, are open, or cross each other are not separate solids.
  if (!checkTopology(mesh).isClosedSolid()) return whole;
  SelfIntersectOptions firstOnly;
  firstOnly.stopAtFirst = true;
  if (findSelfIntersections(mesh, firstOnly).intersects()) return whole;

  std::vector<std::vector<Index>> solids(count);
  for (Index f = 0; f < mesh.numFaces(); ++f) solids[component[f]].push_back(f);
  // faceComponents numbers components by their smallest face: the order promised.
  // A cavity (or an inside-out surface) belongs with the solid around it.
  for (double volume : signedVolumes(mesh, component, count))
    if (!(volume > 0)) return whole;
  std::vector<Box> boxes(count);
  for (Index c = 0; c < count; ++c)
    for (Index f : solids[c])
      for (Index v : mesh.faces[f]) boxes[c].extend(mesh.points[v]);
  // Surfaces that do not cross are nested or apart; a vertex of one tells which. Only
  // a surface whose box lies inside another's box can lie inside it.
  for (Index inner = 0; inner < count; ++inner)
    for (Index outer = 0; outer < count; ++outer) {
      if (inner == outer || !boxInside(boxes[inner], boxes[outer])) continue;
      const Vec3 probe = mesh.points[mesh.faces[solids[inner].front()][0]];
      if (std::abs(windingNumber(mesh, solids[outer], probe)) > 0.5) return whole;
    }
  return solids;
}

}  // namespace sealdec
