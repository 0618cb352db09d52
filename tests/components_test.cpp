// An input of several disjoint solids: each is decomposed as if it were alone, and no part
// spans two of them. Not an error.

#include <doctest/doctest.h>

#include <algorithm>

#include "check/solid_components.h"
#include "checks.h"
#include "sealdec/decompose.h"
#include "sealdec/geometry.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

using namespace sealdec;

namespace {

TriMesh translated(TriMesh mesh, Vec3 by) {
  for (Vec3& p : mesh.points) p = p + by;
  return mesh;
}

/// Labels of `b` moved past every label of `a`, so that no region spans both.
std::vector<std::int32_t> joinLabels(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
  const std::int32_t offset = a.empty() ? 0 : *std::max_element(a.begin(), a.end()) + 1;
  std::vector<std::int32_t> joined = a;
  for (std::int32_t label : b) joined.push_back(label + offset);
  return joined;
}

}  // namespace

TEST_CASE("components: two disjoint solids in one mesh decompose as each does alone") {
  const Shape dumbbell = makeShape("dumbbell");
  const Shape bracket = makeShape("lbracket");
  // The bracket one unit beyond the dumbbell's bounding box along x.
  const Box a = boundingBox(dumbbell.mesh), b = boundingBox(bracket.mesh);
  const TriMesh second = translated(bracket.mesh, {a.hi.x - b.lo.x + 1, 0, 0});
  const TriMesh both = test::join(dumbbell.mesh, second);
  const Index firstFaces = dumbbell.mesh.numFaces();
  REQUIRE(checkTopology(both).components == 2);
  const std::vector<std::int32_t> regionsA = overSegment(dumbbell, 4), regionsB = overSegment(bracket, 4);
  const std::vector<std::int32_t> regions = joinLabels(regionsA, regionsB);

  for (SurfaceBoundary rule : {SurfaceBoundary::Regions, SurfaceBoundary::Free}) {
    const std::string ruleName = rule == SurfaceBoundary::Free ? "free" : "regions";
    CAPTURE(ruleName);
    DecomposeOptions options;
    options.cut.surfaceBoundary = rule;
    const std::size_t aloneA = decompose(dumbbell.mesh, regionsA, options).parts.size();
    const std::size_t aloneB = decompose(second, regionsB, options).parts.size();
    const Decomposition d = decompose(both, regions, options);

    checkSealed(both, d);
    std::size_t partsA = 0, partsB = 0;
    for (const Part& part : d.parts) {
      REQUIRE_FALSE(part.inputFaces.empty());
      const bool inFirst = part.inputFaces.front() < firstFaces;
      const bool mixed = std::any_of(part.inputFaces.begin(), part.inputFaces.end(),
                                     [&](Index f) { return (f < firstFaces) != inFirst; });
      CHECK_FALSE(mixed);
      ++(inFirst ? partsA : partsB);
    }
    CHECK(partsA == aloneA);
    CHECK(partsB == aloneB);
  }
}

TEST_CASE("components: only plainly separate solids are split apart") {
  auto groups = [](const TriMesh& mesh) { return separateSolids(mesh).size(); };
  const TriMesh a = test::box();
  CHECK(groups(a) == 1);
  CHECK(groups(test::join(a, test::box({2, 0, 0}, {3, 1, 1}))) == 2);
  // Listed out of order, the groups are still in order of their smallest face.
  const TriMesh three = test::join(test::join(a, test::box({0, 3, 0}, {1, 4, 1})), test::box({2, 0, 0}, {3, 1, 1}));
  const auto solids = separateSolids(three);
  REQUIRE(solids.size() == 3);
  CHECK(solids[0].front() == 0);
  CHECK(solids[1].front() == 12);
  CHECK(solids[2].front() == 24);
  CHECK(solids[2].size() == 12);

  // A cavity: the inner surface, facing inwards, belongs to the solid around it.
  TriMesh cavity = test::box({0.25, 0.25, 0.25}, {0.75, 0.75, 0.75});
  for (Triangle& t : cavity.faces) std::swap(t[1], t[2]);
  CHECK(groups(test::join(test::box(), cavity)) == 1);
  // A solid inside another without a cavity between is not two separate solids either.
  CHECK(groups(test::join(test::box(), test::box({0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}))) == 1);
  // Nor are surfaces that cross, or that share a vertex.
  CHECK(groups(test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}))) == 1);
  TriMesh touching = test::join(test::box(), test::box({1, 1, 1}, {2, 2, 2}));
  for (Triangle& t : touching.faces)
    for (Index& v : t)
      if (v == 8) v = 7;  // the second box's low corner is the first's high corner
  CHECK(groups(touching) == 1);

  // The winding number that tells nested from apart.
  const std::vector<Index> faces = separateSolids(a).front();
  CHECK(windingNumber(a, faces, {0.5, 0.5, 0.5}) == doctest::Approx(1.0));
  CHECK(windingNumber(a, faces, {2, 0.5, 0.5}) == doctest::Approx(0.0));
  CHECK(windingNumber(cavity, faces, {0.5, 0.5, 0.5}) == doctest::Approx(-1.0));
}
