// The cut hierarchy: the score of a candidate cut, the best-first ranking of a cut forest,
// and the parts of a decomposition at a coarser level of it.

#include "cut/hierarchy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <tuple>

#include "sealdec/error.h"

namespace sealdec {

namespace {
constexpr double kNeckExponent = 0.1;
constexpr double kSheetExponent = 0.5;
/// Cuts at least this round (isoperimetric ratio) are not sheet cuts.
constexpr double kRoundCut = 0.8;
}  // namespace

double cutScore(const CutRecord& cut, double solidVolume) {
  // Concavity (1 − α) times two shape terms, whose exponents and scale were chosen by
  // measurement (docs/benchmarks.md, "Which cuts"):
  // - a neck term, the smaller side's volume^(2/3) over the cut's area, both relative to
  //   the solid, so that a narrow neck with a mild crease (a head on shoulders, a fish's
  //   tail) can outrank a sharp crease across a wide section;
  // - a sheet term, the cut's isoperimetric ratio 4π·area / perimeter² (1 for a disc, small
  //   for a ribbon), so that a cut through a thin wall (a cup's or a vase's, whose inside
  //   is concave all over) ranks low unless its crease is sharp: thin shells stay whole.
  const double smaller = std::min(cut.volume[0], cut.volume[1]);
  const double area = cut.area / std::cbrt(solidVolume * solidVolume);
  const double neck = area > 0 ? std::cbrt(smaller * smaller) / area : 1.0;
  const double roundness = cut.perimeter > 0 ? 4 * std::numbers::pi * cut.area / (cut.perimeter * cut.perimeter) : 1.0;
  const double sheet = std::min(1.0, roundness / kRoundCut);
  return (1.0 - cut.alpha) * std::pow(neck, kNeckExponent) * std::pow(sheet, kSheetExponent);
}

double cutScoreBound(double alpha) { return (1.0 - alpha) * std::pow(1024.0, kNeckExponent); }

std::vector<Index> rankCuts(const std::vector<RankedNode>& nodes, const std::vector<Index>& roots,
                            std::vector<CutRecord>& ranked, std::vector<Index>& nodeParent) {
  std::vector<Index> number(nodes.size(), kInvalid);
  const Index solids = static_cast<Index>(roots.size());
  nodeParent.assign(solids, kInvalid);
  ranked.clear();
  // Highest score first; equal scores by the smaller tie key.
  auto later = [&](Index a, Index b) {
    const double sa = nodes[a].cut->score, sb = nodes[b].cut->score;
    return sa != sb ? sa < sb : nodes[a].tieKey > nodes[b].tieKey;
  };
  std::priority_queue<Index, std::vector<Index>, decltype(later)> ready(later);
  for (Index s = 0; s < solids; ++s) {
    number[roots[s]] = s;
    if (nodes[roots[s]].cut) ready.push(roots[s]);
  }
  while (!ready.empty()) {
    const Index n = ready.top();
    ready.pop();
    CutRecord cut = *nodes[n].cut;
    cut.rank = static_cast<Index>(ranked.size()) + 1;
    cut.node = number[n];
    for (int side = 0; side < 2; ++side) {
      const Index child = nodes[n].children[side];
      number[child] = solids + 2 * (cut.rank - 1) + side;
      cut.children[side] = number[child];
      nodeParent.push_back(number[n]);
      if (nodes[child].cut) ready.push(child);
    }
    ranked.push_back(cut);
  }
  return number;
}

std::vector<Index> coarserParts(const Decomposition& d, Index cuts) {
  const Index levelEnd = d.solids + 2 * std::min<Index>(cuts, static_cast<Index>(d.cuts.size()));
  // The nodes at the level, numbered in order of their node numbers.
  std::vector<Index> ancestor(d.parts.size());
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    Index node = d.parts[p].node;
    while (node >= levelEnd) {
      if (node >= d.nodeParent.size()) throw Error(ErrorCode::InvalidArgument, "a part's node is not in the hierarchy");
      node = d.nodeParent[node];
    }
    ancestor[p] = node;
  }
  std::vector<Index> sorted = ancestor;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (Index& a : ancestor) a = static_cast<Index>(std::lower_bound(sorted.begin(), sorted.end(), a) - sorted.begin());
  return ancestor;
}

}  // namespace sealdec
