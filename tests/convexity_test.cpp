// PartOptions::convexity: parts cut further until their hulls fit them, for collision
// hulls; and the exact hull's own guard against rounding.

#include <doctest/doctest.h>

#include "checks.h"
#include "sealdec/decompose.h"
#include "sealdec/geometry.h"
#include "sealdec/hulls.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

const Shape& shape(const char* name) {
  static const Shape lbracket = makeShape("lbracket"), table = makeShape("table");
  return std::string_view(name) == "lbracket" ? lbracket : table;
}

/// The exact hull convexity of each part.
std::vector<double> convexities(const Decomposition& d) {
  std::vector<double> result;
  for (const Part& part : d.parts) result.push_back(convexity(part, convexHull(part.mesh.points, HullOptions{0})));
  return result;
}

double hullVolume(const Decomposition& d) {
  double sum = 0;
  for (const ConvexHull& hull : computeHulls(d, HullOptions{0})) sum += hull.volume;
  return sum;
}

Decomposition decomposeShape(const char* name, double convexity, double minScore, unsigned threads = 0,
                             Index maxCount = 0) {
  DecomposeOptions options;
  options.parts.convexity = convexity;
  options.parts.minScore = minScore;
  options.parts.maxCount = maxCount;
  options.threads = threads;
  return decompose(shape(name).mesh, overSegment(shape(name), 4), options);
}

/// No score reaches this: only convexity cuts are made.
constexpr double kNoShapeCuts = 1e9;

}  // namespace

TEST_CASE("convexity: an L-bracket with no other cut is cut until each part reaches the target") {
  const Decomposition whole = decomposeShape("lbracket", 0, kNoShapeCuts);
  REQUIRE(whole.parts.size() == 1);
  CHECK(convexities(whole)[0] < 0.8);  // so the target below asks for a cut

  const Decomposition d = decomposeShape("lbracket", 0.9, kNoShapeCuts);
  checkSealed(shape("lbracket").mesh, d);
  CHECK(d.parts.size() >= 2);
  for (double c : convexities(d)) CHECK(c >= 0.9);
  CHECK(d.belowConvexity.empty());
  CHECK(hullVolume(d) < 0.9 * hullVolume(whole));
  // The cuts are recorded as convexity cuts, in the hierarchy like any other.
  for (const CutRecord& cut : d.cuts) {
    CHECK(cut.convexity);
    CHECK(cut.regionA == -1);
  }
}

TEST_CASE("convexity: the parts still below the target are the ones reported") {
  const Decomposition d = decomposeShape("table", 0.97, PartOptions{}.minScore);
  checkSealed(shape("table").mesh, d);
  const std::vector<double> c = convexities(d);
  std::vector<Index> below;
  for (std::size_t p = 0; p < c.size(); ++p)
    if (c[p] < 0.97) below.push_back(static_cast<Index>(p));
  CHECK(d.belowConvexity == below);
}

TEST_CASE("decompose: convexity cuts give the same parts with one thread and two, and never more than --max-parts") {
  const Decomposition one = decomposeShape("table", 0.95, kNoShapeCuts, 1);
  const Decomposition two = decomposeShape("table", 0.95, kNoShapeCuts, 2);
  REQUIRE(one.parts.size() > 2);
  CHECK(one.facePart == two.facePart);
  REQUIRE(one.cuts.size() == two.cuts.size());
  for (std::size_t c = 0; c < one.cuts.size(); ++c) CHECK(one.cuts[c].cost == two.cuts[c].cost);

  const Index cap = static_cast<Index>(one.parts.size()) - 1;
  const Decomposition capped = decomposeShape("table", 0.95, kNoShapeCuts, 0, cap);
  checkSealed(shape("table").mesh, capped);
  CHECK(capped.parts.size() <= cap);
  CHECK(!capped.belowConvexity.empty());
}

TEST_CASE("hulls: the exact hull of a part with flat sides lies within its bounding box") {
  // A flat side of many nearly coplanar points is one merged facet in qhull, whose fan
  // holds slivers along its edges; their normals must not inflate the hull.
  const Decomposition d = decomposeShape("lbracket", 0, PartOptions{}.minScore);
  REQUIRE(d.parts.size() == 2);
  for (const Part& part : d.parts) {
    const ConvexHull hull = convexHull(part.mesh.points, HullOptions{0});
    const Box box = boundingBox(part.mesh.points);
    const Vec3 size = box.hi - box.lo;
    CHECK(hull.volume <= size.x * size.y * size.z * (1 + 1e-9));
    CHECK(convexHullVolume(part.mesh.points) == doctest::Approx(hull.volume).epsilon(1e-6));
  }
}
