// The part stage on its own, on the tet mesh of a box cut into parts by a ragged rule: the
// part repair (islands and pinches), smoothing (eq. 5) and the extraction of Tri(T_i).

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <vector>

#include "decompose_steps.h"
#include "parts/parts.h"
#include "sealdec/geometry.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"

using namespace sealdec;

namespace {

/// The built-in box [-1, 1] × [-0.75, 0.75] × [-0.5, 0.5], coarsely meshed.
TriMesh builtInBox() {
  ShapeOptions options;
  options.resolution = 16;
  return makeShape("box", options).mesh;
}

/// The tet mesh of a box, with Steiner points inside (TetGen's -q).
std::unique_ptr<DecompositionProblem> boxProblem(const TriMesh& box) {
  DecomposeStats stats;
  return prepareSolid(box, DecomposeOptions{}, stats);
}

/// Three parts by the side of two planes each tet's centroid lies on, with every seventh tet
/// near a plane flipped to the other side: islands and pinched boundaries all along the cuts.
std::vector<Index> raggedParts(const TetMesh& mesh) {
  std::vector<Index> part(mesh.numTets());
  for (Index t = 0; t < mesh.numTets(); ++t) {
    const Vec3 c = mesh.centroid(t);
    part[t] = c.x < -0.2 ? 0 : (c.y < 0 ? 1 : 2);
    const bool nearCut = std::abs(c.x + 0.2) < 0.2 || (c.x >= -0.2 && std::abs(c.y) < 0.2);
    if (nearCut && t % 7 == 0) part[t] = (part[t] + 1) % 3;
  }
  return part;
}

std::vector<Part> extractAll(const TetMesh& mesh, const TriMesh& surface, const std::vector<Index>& tetPart,
                             Index parts) {
  std::vector<Part> out;
  for (Index p = 0; p < parts; ++p) {
    std::vector<Index> tets;
    for (Index t = 0; t < mesh.numTets(); ++t)
      if (tetPart[t] == p) tets.push_back(t);
    out.push_back(extractPart(mesh, surface, tetPart, tets, p));
  }
  return out;
}

/// The box's tet mesh cut into ragged parts, repaired.
struct RepairedBox {
  TriMesh box = builtInBox();
  std::unique_ptr<DecompositionProblem> problem = boxProblem(box);
  TetMesh& mesh = problem->tets;
  std::vector<Index> tetPart = raggedParts(mesh);
  Index numParts = 3;
  DecomposeStats stats;
  RepairedBox() { repairParts(mesh, tetPart, numParts, 0.0, forEachInOrder, stats); }
};

bool allSolids(const std::vector<Part>& parts) {
  for (const Part& part : parts) {
    const TopologyReport r = checkTopology(part.mesh);
    if (!r.isClosedSolid() || r.components != 1) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("part repair: ragged parts become one solid each, with manifold boundaries") {
  const TriMesh box = builtInBox();
  auto problem = boxProblem(box);
  const TetMesh& mesh = problem->tets;
  REQUIRE(mesh.numTets() > 500);
  std::vector<Index> tetPart = raggedParts(mesh);
  Index numParts = 3;
  REQUIRE_FALSE(allSolids(extractAll(mesh, box, tetPart, numParts)));  // something to repair
  DecomposeStats stats;
  repairParts(mesh, tetPart, numParts, 0.0, forEachInOrder, stats);
  CHECK(stats.repairMoves > 0);
  const std::vector<Part> parts = extractAll(mesh, box, tetPart, numParts);
  CHECK(numParts >= 2);
  for (const Part& part : parts) {
    const TopologyReport r = checkTopology(part.mesh);
    INFO(r.problems());
    CHECK(r.isClosedSolid());
    CHECK(r.components == 1);
  }
  // Parts are numbered by the smallest input face each holds.
  Index lastFirstFace = 0;
  for (Index p = 0; p < parts.size(); ++p) {
    REQUIRE_FALSE(parts[p].inputFaces.empty());
    if (p > 0) CHECK(parts[p].inputFaces.front() > lastFirstFace);
    lastFirstFace = parts[p].inputFaces.front();
  }
}

TEST_CASE("smoothing: the cut surfaces move, the input surface stays, no tet is inverted") {
  RepairedBox r;
  TetMesh& mesh = r.mesh;
  const std::vector<Vec3> before = mesh.points;
  SmoothOptions options;
  options.maxIterations = 500;
  options.tolerance = 1e-9;
  CHECK(smoothCuts(mesh, r.tetPart, options) > 0);
  std::size_t moved = 0;
  for (Index v = 0; v < mesh.points.size(); ++v) {
    if (v < mesh.inputPoints) CHECK(mesh.points[v] == before[v]);
    moved += !(mesh.points[v] == before[v]);
  }
  CHECK(moved > 0);
  Index inverted = 0;
  for (Index t = 0; t < mesh.numTets(); ++t) inverted += !(mesh.volume(t) > 0);
  CHECK(inverted == 0);
}

TEST_CASE("extraction: every input face comes out exactly, its coordinates and corner order kept") {
  RepairedBox r;
  const TriMesh& box = r.box;
  smoothCuts(r.mesh, r.tetPart, SmoothOptions{});
  const std::vector<Part> parts = extractAll(r.mesh, box, r.tetPart, r.numParts);
  std::vector<int> seen(box.numFaces(), 0);
  double cutArea = 0;
  for (const Part& part : parts) {
    std::set<std::array<double, 9>> faces;
    for (const Triangle& t : part.mesh.faces) {
      const Vec3 a = part.mesh.points[t[0]], b = part.mesh.points[t[1]], c = part.mesh.points[t[2]];
      faces.insert({a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z});
    }
    for (Index f : part.inputFaces) {
      ++seen[f];
      const Triangle& t = box.faces[f];
      const Vec3 a = box.points[t[0]], b = box.points[t[1]], c = box.points[t[2]];
      CHECK(faces.count({a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z}) == 1);
    }
    CHECK(part.area == doctest::Approx(surfaceArea(part.mesh)));
    cutArea += part.cutArea;
  }
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(box.numFaces()));
  // Each cut face lies in two parts; what is not cut is the box's surface.
  double total = 0;
  for (const Part& part : parts) total += part.area;
  CHECK(total - cutArea == doctest::Approx(surfaceArea(box)));
}
