#pragma once
// The checks several test files make of a decomposition: that it is sealed (closed,
// manifold, outward parts that hold every input face once and add up to the input's
// volume), and that two runs gave the same result.

#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/geometry.h"
#include "sealdec/topology.h"

namespace sealdec {

/// The checks every decomposition must pass: closed, manifold, outward parts whose
/// volumes sum to the input's, every input face in exactly one part.
inline void checkSealed(const TriMesh& input, const Decomposition& d) {
  double volume = 0;
  std::vector<int> seen(input.faces.size(), 0);
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const Part& part = d.parts[p];
    const TopologyReport r = checkTopology(part.mesh);
    INFO("part " << p << ": " << r.problems());
    CHECK(r.isClosedSolid());
    CHECK(r.components == 1);
    CHECK(signedVolume(part.mesh) > 0);
    CHECK(signedVolume(part.mesh) == doctest::Approx(part.volume).epsilon(1e-9));
    volume += signedVolume(part.mesh);
    for (Index f : part.inputFaces) {
      ++seen[f];
      CHECK(d.facePart[f] == p);
    }
  }
  CHECK(volume == doctest::Approx(signedVolume(input)).epsilon(1e-9));
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(seen.size()));
  CHECK(d.stats.invertedTets == 0);
}

/// Everything decompose() returns except timings, compared exactly.
inline void checkSame(const Decomposition& a, const Decomposition& b) {
  REQUIRE(a.parts.size() == b.parts.size());
  CHECK((a.facePart == b.facePart));
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    CAPTURE(p);
    CHECK((a.parts[p].mesh.points == b.parts[p].mesh.points));
    CHECK((a.parts[p].mesh.faces == b.parts[p].mesh.faces));
    CHECK((a.parts[p].inputFaces == b.parts[p].inputFaces));
    CHECK(a.parts[p].tets == b.parts[p].tets);
    CHECK(a.parts[p].volume == b.parts[p].volume);
    CHECK(a.parts[p].cutArea == b.parts[p].cutArea);
  }
  REQUIRE(a.cuts.size() == b.cuts.size());
  for (std::size_t c = 0; c < a.cuts.size(); ++c) {
    CHECK(a.cuts[c].regionA == b.cuts[c].regionA);
    CHECK(a.cuts[c].regionB == b.cuts[c].regionB);
    CHECK(a.cuts[c].cost == b.cuts[c].cost);
    CHECK(a.cuts[c].tets == b.cuts[c].tets);
  }
  CHECK(a.stats.tetgenTets == b.stats.tetgenTets);
  CHECK(a.stats.tets == b.stats.tets);
  CHECK(a.stats.repairMoves == b.stats.repairMoves);
  CHECK(a.stats.smoothIterations == b.stats.smoothIterations);
}

}  // namespace sealdec
