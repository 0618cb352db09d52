// The multilevel banded cut (cut/banded_cut.h) against the exact min cut: on graphs built
// here, where the minimum is known, and in whole decompositions of a finely tetrahedralized
// shape.

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cut/banded_cut.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

/// A W × H grid, 4-neighboured, with the left column tied to the source and the right
/// column to the sink by t-links of capacity `seed`. Rightward arcs have random
/// capacities in [1, 2], leftward ones in [3, 4], vertical ones in [1, 2] both ways, except
/// the rightward arcs out of column `weak`, of capacity 0.1: the min cut crosses exactly
/// those, for 0.1 H (every row must be cut, and a row's cheapest rightward arc is 0.1).
/// Free nodes get t-links as eq. 3 gives them, from the fraction of the way across, times
/// `terminal` and a random factor in [0.8, 1.2]: toward the source (x / W) to the sink.
CutGraph gridGraph(Index width, Index height, Index weak, double terminal, unsigned seedValue) {
  std::mt19937 random(seedValue);
  std::uniform_real_distribution<double> unit(0, 1);
  CutGraph g;
  g.nodes = width * height;
  g.terminals.assign(g.nodes, {0, 0});
  auto node = [&](Index x, Index y) { return y * width + x; };
  for (Index y = 0; y < height; ++y)
    for (Index x = 0; x < width; ++x) {
      if (x + 1 < width)
        g.arcs.push_back({node(x, y), node(x + 1, y), x == weak ? 0.1 : 1 + unit(random), 3 + unit(random)});
      if (y + 1 < height) {
        const double c = 1 + unit(random);
        g.arcs.push_back({node(x, y), node(x, y + 1), c, c});
      }
      const double across = static_cast<double>(x) / (width - 1);
      if (x > 0 && x + 1 < width)
        g.terminals[node(x, y)] = {terminal * (1 - across) * (0.8 + 0.4 * unit(random)),
                                   terminal * across * (0.8 + 0.4 * unit(random))};
    }
  double finite = 0;
  for (const FlowEdge& e : g.arcs) finite += e.forward + e.backward;
  for (const auto& t : g.terminals) finite += t[0] + t[1];
  const double infinite = 2 * finite + 1;  // as buildCutGraph's ∞
  for (Index y = 0; y < height; ++y) {
    g.terminals[node(0, y)] = {infinite, 0};
    g.terminals[node(width - 1, y)] = {0, infinite};
  }
  return g;
}

Index sourceCount(const CutSolution& s) {
  Index n = 0;
  for (std::uint8_t side : s.sourceSide) n += side;
  return n;
}

}  // namespace

TEST_CASE("banded cut: a band over the whole graph gives the exact cut, node for node") {
  const CutGraph g = gridGraph(60, 50, 23, 0.5, 7);
  BandedCutOptions options;
  options.coarsestNodes = 100;
  options.bandHops = options.finestBandHops = 1000;  // more than the grid's diameter
  const CutSolution exact = solveExactCut(g);
  const CutSolution banded = solveBandedCut(g, options);
  CHECK(banded.banded);
  CHECK(!exact.banded);
  CHECK(banded.cost == doctest::Approx(exact.cost).epsilon(1e-12));
  CHECK(banded.cost == doctest::Approx(cutCost(g, exact.sourceSide)).epsilon(1e-12));
  CHECK((banded.sourceSide == exact.sourceSide));
}

TEST_CASE("banded cut: finds the known min cut of a grid through a narrow band") {
  const Index width = 120, height = 80, weak = 71;
  const CutGraph g = gridGraph(width, height, weak, 0, 11);
  BandedCutOptions options;
  options.coarsestNodes = 200;
  options.bandHops = options.finestBandHops = 2;
  options.extraBandRounds = 0;
  const CutSolution banded = solveBandedCut(g, options);
  REQUIRE(banded.banded);
  CHECK(banded.cost == doctest::Approx(0.1 * height).epsilon(1e-12));
  CHECK(banded.cost == doctest::Approx(cutCost(g, banded.sourceSide)).epsilon(1e-12));
  CHECK(solveExactCut(g).cost == doctest::Approx(0.1 * height).epsilon(1e-12));
  // The min cut is unique: the columns up to the weak one on the source side.
  CHECK(sourceCount(banded) == (weak + 1) * height);
  for (Index y = 0; y < height; ++y) {
    CHECK(banded.sourceSide[y * width + weak] == 1);
    CHECK(banded.sourceSide[y * width + weak + 1] == 0);
  }
}

TEST_CASE("banded cut: with t-links on every node, within 1% of the exact cut on random grids") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    const CutGraph g = gridGraph(90, 70, 30 + 10 * seed, 1.5, seed);
    BandedCutOptions options;
    options.coarsestNodes = 300;
    const CutSolution exact = solveExactCut(g);
    const CutSolution banded = solveBandedCut(g, options);
    REQUIRE(banded.banded);
    CHECK(banded.cost == doctest::Approx(cutCost(g, banded.sourceSide)).epsilon(1e-12));
    CHECK(banded.cost >= exact.cost * (1 - 1e-12));
    CHECK(banded.cost <= exact.cost * 1.01);
  }
}

TEST_CASE("banded cut: a decomposition of a finely meshed shape stays within 1% of the exact cuts, any thread count") {
  const Shape shape = makeShape("ant");
  const std::vector<std::int32_t> regions = overSegment(shape, 4);
  DecomposeOptions exactOptions;
  exactOptions.tet.maxVolume = 2e-5;  // many small tets, so that every cut coarsens several levels
  exactOptions.cut.exactCutTets = 0;
  exactOptions.threads = 2;
  const Decomposition exact = decompose(shape.mesh, regions, exactOptions);
  DecomposeOptions one = exactOptions, two = exactOptions;
  one.cut.exactCutTets = two.cut.exactCutTets = 1000;
  one.threads = 1;
  const Decomposition a = decompose(shape.mesh, regions, one);
  const Decomposition b = decompose(shape.mesh, regions, two);
  REQUIRE(exact.cuts.size() == a.cuts.size());
  Index banded = 0;
  for (std::size_t c = 0; c < a.cuts.size(); ++c) {
    CAPTURE(c);
    CHECK(!exact.cuts[c].banded);
    CHECK(a.cuts[c].banded == (a.cuts[c].tets > 1000));
    banded += a.cuts[c].banded;
    CHECK(a.cuts[c].cost >= exact.cuts[c].cost * (1 - 1e-9));
    CHECK(a.cuts[c].cost <= exact.cuts[c].cost * 1.01);
  }
  CHECK(banded > 0);
  CHECK(a.stats.tets > 20000);
  // Deterministic: the same with 1 and 2 threads.
  REQUIRE(a.parts.size() == b.parts.size());
  CHECK((a.facePart == b.facePart));
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    CHECK((a.parts[p].mesh.faces == b.parts[p].mesh.faces));
    CHECK((a.parts[p].mesh.points == b.parts[p].mesh.points));
  }
  REQUIRE(a.cuts.size() == b.cuts.size());
  for (std::size_t c = 0; c < a.cuts.size(); ++c) CHECK(a.cuts[c].cost == b.cuts[c].cost);
}
