#pragma once
/// @file banded_cut.h
/// @brief A multilevel banded min cut (after Lombaert, Sun, Grady and Xu, "A Multilevel
/// Banded Graph Cuts Method for Fast Image Segmentation", ICCV 2005) of a CutGraph: the
/// graph is coarsened by heavy-arc matching, the coarsest graph is cut exactly, and each
/// finer level is cut exactly only in a band of a few hops around the cut projected from
/// the level below. The result is a cut, not necessarily the minimum one; its cost is
/// evaluated on the full graph.

#include <cstdint>
#include <vector>

#include "decompose_steps.h"

namespace sealdec {

struct BandedCutOptions {
  /// A graph of at most this many nodes is cut exactly: it is the coarsest level.
  Index coarsestNodes = 60000;
  /// Rounds of heavy-arc matching from one level to the next coarser one: each round at
  /// most halves the nodes, so a cluster holds up to 2^rounds nodes of the finer level.
  int matchingRounds = 2;
  /// The band: nodes within this many arcs of an arc the projected cut crosses, on the
  /// coarser levels (cheap: they are small) ...
  int bandHops = 12;
  /// ... and on the full graph, where the band's exact cut is most of the work: the levels
  /// below have put the cut within a few tets of its place.
  int finestBandHops = 12;
  /// When the band's cut runs along the band's own border (it wanted to go further), the
  /// band is laid again around that cut and solved again, at most this many more times.
  int extraBandRounds = 2;
  /// 2: the whole multilevel cut is made a second time from clusters matched in the
  /// opposite node order, and the cheaper of the two cuts kept (more: alternating orders). A coarse level may pick
  /// the wrong one of two far-apart cuts of similar cost when its clusters straddle the
  /// right one; two clusterings seldom both do.
  int clusterings = 2;
};

/// The options for CutOptions::exactCutTets: the defaults, the coarsest level never larger
/// than a sub-mesh cut exactly anyway (so that a graph above the threshold is coarsened at
/// least once).
BandedCutOptions bandedCutOptions(Index exactCutTets, BandedCutOptions options = {});

/// A cut of a CutGraph: its cost (the capacities of the arcs and t-links it crosses) and
/// each node's side.
struct CutSolution {
  double cost = 0;
  std::vector<std::uint8_t> sourceSide;  ///< 1 = source side
  bool banded = false;                   ///< false: the exact global min cut
};

/// The exact min cut by MaxFlow; the cost is the flow value.
CutSolution solveExactCut(CutGraph graph);
/// The multilevel banded cut; the exact one (banded = false) when the graph has at most
/// options.coarsestNodes nodes or does not coarsen. Deterministic: sequential, and every
/// order it depends on is the graph's own.
CutSolution solveBandedCut(const CutGraph& graph, const BandedCutOptions& options = {});
/// The capacity of the arcs and t-links a cut with these sides crosses.
double cutCost(const CutGraph& graph, const std::vector<std::uint8_t>& sourceSide);

}  // namespace sealdec
