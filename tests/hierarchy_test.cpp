// The cut hierarchy: part counts, nesting, the coarser levels read from a decomposition,
// the minimum part, and a choice of cuts that does not depend on the thread count.

#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <set>

#include "checks.h"
#include "sealdec/decompose.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

/// Whether every part of `fine` lies within one part of `coarse` (per input face labels).
bool refines(const std::vector<Index>& fine, const std::vector<Index>& coarse) {
  std::map<Index, Index> owner;
  for (std::size_t f = 0; f < fine.size(); ++f) {
    const auto [it, inserted] = owner.emplace(fine[f], coarse[f]);
    if (!inserted && it->second != coarse[f]) return false;
  }
  return true;
}

std::size_t distinct(const std::vector<Index>& labels) { return std::set<Index>(labels.begin(), labels.end()).size(); }

const Shape& ant() {
  static const Shape shape = makeShape("ant");
  return shape;
}

Decomposition withParts(Index count, unsigned threads = 0) {
  DecomposeOptions options;
  options.parts.count = count;
  options.threads = threads;
  return decompose(ant().mesh, overSegment(ant(), 4), options);
}

}  // namespace

TEST_CASE("hierarchy: --parts N gives exactly N sealed parts, each level nested in the one before") {
  std::vector<Index> previous;
  for (Index n = 1; n <= 6; ++n) {
    CAPTURE(n);
    const Decomposition d = withParts(n);
    checkSealed(ant().mesh, d);
    CHECK(d.parts.size() == n);
    CHECK(d.cuts.size() == n - 1);
    CHECK(d.partsShort == 0);
    CHECK(distinct(d.facePart) == n);
    if (!previous.empty()) CHECK(refines(d.facePart, previous));
    previous = d.facePart;
  }
}

TEST_CASE("hierarchy: a count beyond what the shape allows gives what it allows, and says how many are missing") {
  DecomposeOptions options;
  options.parts.count = 40;
  const Shape box = makeShape("box");
  const Decomposition d = decompose(box.mesh, overSegment(box, 4), options);
  checkSealed(box.mesh, d);
  CHECK(d.parts.size() == 1);
  CHECK(d.partsShort == 39);
}

TEST_CASE("hierarchy: cuts are ranked best first and number the nodes by rank") {
  const Decomposition d = decompose(ant().mesh, overSegment(ant(), 4));
  REQUIRE(d.cuts.size() >= 3);
  CHECK(d.solids == 1);
  CHECK(d.nodeParent.size() == 1 + 2 * d.cuts.size());
  for (std::size_t i = 0; i < d.cuts.size(); ++i) {
    const CutRecord& c = d.cuts[i];
    CAPTURE(i);
    CHECK(c.rank == i + 1);
    CHECK(c.children[0] == 1 + 2 * i);
    CHECK(c.children[1] == 2 + 2 * i);
    CHECK(d.nodeParent[c.children[0]] == c.node);
    CHECK(d.nodeParent[c.children[1]] == c.node);
    // The node cut exists before: the root or a child of an earlier cut.
    CHECK(c.node < 1 + 2 * i);
    CHECK(c.volume[0] >= DecomposeOptions{}.parts.minPart);
    CHECK(c.volume[1] >= DecomposeOptions{}.parts.minPart);
    CHECK(c.area > 0);
  }
  // Every part is a leaf of the hierarchy, no two parts the same one.
  std::set<Index> leaves;
  for (const Part& p : d.parts) {
    CHECK(p.node < d.nodeParent.size());
    leaves.insert(p.node);
  }
  CHECK(leaves.size() == d.parts.size());
  for (const CutRecord& c : d.cuts) CHECK(!leaves.count(c.node));
}

TEST_CASE("hierarchy: a coarser level read from the result is the decomposition with that many parts") {
  const Decomposition fine = decompose(ant().mesh, overSegment(ant(), 4));
  const Index cuts = static_cast<Index>(fine.cuts.size());
  REQUIRE(cuts >= 3);
  for (Index k = 0; k <= cuts; ++k) {
    CAPTURE(k);
    const std::vector<Index> coarser = coarserParts(fine, k);
    REQUIRE(coarser.size() == fine.parts.size());
    std::vector<Index> faceLabels(fine.facePart.size());
    for (std::size_t f = 0; f < faceLabels.size(); ++f) faceLabels[f] = coarser[fine.facePart[f]];
    CHECK(distinct(faceLabels) == k + 1);
    const Decomposition direct = withParts(k + 1);
    CHECK(refines(faceLabels, direct.facePart));
    CHECK(refines(direct.facePart, faceLabels));
  }
}

TEST_CASE("hierarchy: no part below the minimum part, and a part above it is not lost") {
  // The table's legs are 4.6% of its volume each.
  const Shape table = makeShape("table");
  DecomposeOptions options;
  options.parts.minPart = 0.06;
  Decomposition d = decompose(table.mesh, overSegment(table, 4), options);
  checkSealed(table.mesh, d);
  CHECK(d.parts.size() == 1);
  options.parts.minPart = 0.03;
  d = decompose(table.mesh, overSegment(table, 4), options);
  checkSealed(table.mesh, d);
  CHECK(d.parts.size() == 5);
  // The defaults on every built-in shape.
  for (const std::string& name : shapeNames()) {
    CAPTURE(name);
    const Shape shape = makeShape(name);
    const Decomposition dd = decompose(shape.mesh, overSegment(shape, 4));
    double total = 0;
    for (const Part& p : dd.parts) total += p.volume;
    for (const Part& p : dd.parts) CHECK(p.volume >= DecomposeOptions{}.parts.minPart * total);
  }
}

TEST_CASE("hierarchy: the choice of the next cut is the same with 1 and 2 threads") {
  for (Index n : {Index{3}, Index{5}}) {
    CAPTURE(n);
    const Decomposition one = withParts(n, 1), two = withParts(n, 2);
    CHECK(one.facePart == two.facePart);
    REQUIRE(one.cuts.size() == two.cuts.size());
    for (std::size_t i = 0; i < one.cuts.size(); ++i) {
      CHECK(one.cuts[i].node == two.cuts[i].node);
      CHECK(one.cuts[i].score == two.cuts[i].score);
      CHECK(one.cuts[i].regionA == two.cuts[i].regionA);
      CHECK(one.cuts[i].regionB == two.cuts[i].regionB);
    }
  }
}

TEST_CASE("hierarchy: the cup's handle is its first cut, and the cup is sealed") {
  // The handle's junction is the sharpest crease; the inside of the cup, concave all over,
  // ranks below it. (The cup is not yet split as a person would: docs/limits.md.)
  const Shape cup = makeShape("cup");
  DecomposeOptions options;
  options.parts.count = 2;
  const Decomposition d = decompose(cup.mesh, overSegment(cup, 4), options);
  checkSealed(cup.mesh, d);
  REQUIRE(d.parts.size() == 2);
  // Most of the handle's area is in the smaller part (0.88: a stub at the lower junction
  // stays with the body), and almost none of the body's.
  std::vector<double> area(4, 0.0);  // [primitive][in the smaller part]
  const Index smaller = d.parts[0].volume < d.parts[1].volume ? 0 : 1;
  for (Index f = 0; f < cup.mesh.numFaces(); ++f)
    area[2 * cup.labels[f] + (d.facePart[f] == smaller)] += faceArea(cup.mesh, f);
  CHECK(area[3] / (area[2] + area[3]) > 0.8);
  CHECK(area[1] / (area[0] + area[1]) < 0.02);
}
