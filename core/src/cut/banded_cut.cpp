// The multilevel banded min cut (banded_cut.h). Each level: heavy-arc matching groups the
// nodes into clusters (a few rounds, so that a cluster holds up to 2^rounds nodes), the
// clusters make a coarser CutGraph with summed capacities, that graph is cut (recursively,
// down to a size cut exactly), and the cut, projected back onto the nodes, is refined by
// an exact cut of the band of nodes near it, every other node tied to its projected side.

#include "cut/banded_cut.h"

#include <algorithm>
#include <limits>

#include "cut/maxflow.h"

namespace sealdec {
namespace {

/// Every node's arcs in both directions, in CSR order (self-loops left out): entry i of
/// node u is the arc to neighbour[i] of capacity out[i] (u → neighbour) and in[i] (back).
/// The capacities are copied beside the neighbours so that a pass over a node's arcs reads
/// memory in order.
struct Adjacency {
  std::vector<Index> start, neighbour;
  std::vector<double> out, in;
};

Adjacency adjacencyOf(const CutGraph& g) {
  Adjacency adj;
  adj.start.assign(std::size_t{g.nodes} + 1, 0);
  for (const FlowEdge& e : g.arcs) {
    if (e.u == e.v) continue;
    ++adj.start[e.u + 1];
    ++adj.start[e.v + 1];
  }
  for (Index u = 0; u < g.nodes; ++u) adj.start[u + 1] += adj.start[u];
  adj.neighbour.resize(adj.start.back());
  adj.out.resize(adj.start.back());
  adj.in.resize(adj.start.back());
  std::vector<Index> fill(adj.start.begin(), adj.start.end() - 1);
  for (const FlowEdge& e : g.arcs) {
    if (e.u == e.v) continue;
    const Index i = fill[e.u]++, j = fill[e.v]++;
    adj.neighbour[i] = e.v;
    adj.out[i] = e.forward;
    adj.in[i] = e.backward;
    adj.neighbour[j] = e.u;
    adj.out[j] = e.backward;
    adj.in[j] = e.forward;
  }
  return adj;
}

/// The capacity no finite cut reaches, when the graph has one: its largest capacity, if
/// that is above the sum of all smaller ones (buildCutGraph's ∞ is twice the finite sum,
/// plus one). +inf otherwise.
double infiniteCapacity(const CutGraph& g) {
  double largest = 0;
  auto each = [&](auto&& f) {
    for (const FlowEdge& e : g.arcs) f(e.forward), f(e.backward);
    for (const auto& t : g.terminals) f(t[0]), f(t[1]);
  };
  each([&](double c) { largest = std::max(largest, c); });
  double rest = 0;
  each([&](double c) { rest += c < largest ? c : 0; });
  return largest > rest ? largest : std::numeric_limits<double>::infinity();
}

/// 1 for a node tied to the source by an ∞ t-link, 2 to the sink, 0 otherwise.
std::vector<std::uint8_t> seedSides(const CutGraph& g, double infinite) {
  std::vector<std::uint8_t> seed(g.nodes, 0);
  for (Index u = 0; u < g.nodes; ++u) {
    if (g.terminals[u][0] >= infinite)
      seed[u] = 1;
    else if (g.terminals[u][1] >= infinite)
      seed[u] = 2;
  }
  return seed;
}

/// One round of heavy-arc matching: each unmatched node, in index order, pairs with its
/// unmatched neighbour across the arc that is dearest to cut (the smaller of its two
/// capacities, the least a cut between them may pay; ties to the lower index), never a
/// source seed with a sink seed. Sets each node's cluster,
/// clusters numbered in the order of their first node; returns their count.
Index matchNodes(const CutGraph& g, const Adjacency& adj, const std::vector<std::uint8_t>& seed, bool reverse,
                 std::vector<Index>& cluster) {
  cluster.assign(g.nodes, kInvalid);
  Index clusters = 0;
  for (Index k = 0; k < g.nodes; ++k) {
    const Index u = reverse ? g.nodes - 1 - k : k;
    if (cluster[u] != kInvalid) continue;
    Index best = kInvalid;
    double bestWeight = -1;
    for (Index i = adj.start[u]; i < adj.start[u + 1]; ++i) {
      const Index v = adj.neighbour[i];
      if (cluster[v] != kInvalid || (seed[u] && seed[v] && seed[u] != seed[v])) continue;
      const double w = std::min(adj.out[i], adj.in[i]);
      if (w > bestWeight || (w == bestWeight && v < best)) best = v, bestWeight = w;
    }
    cluster[u] = clusters;
    if (best != kInvalid) cluster[best] = clusters;
    ++clusters;
  }
  return clusters;
}

/// A hint field of the clusters: the smallest of their nodes', and the order of the
/// clusters by it (from the nodes' order: a cluster's first node in it has its smallest).
void contractHint(const std::vector<double>& field, const std::vector<Index>& order, const std::vector<Index>& cluster,
                  Index clusters, std::vector<double>& coarseField, std::vector<Index>& coarseOrder) {
  if (field.size() != cluster.size()) return;
  coarseField.assign(clusters, std::numeric_limits<double>::infinity());
  for (Index u = 0; u < cluster.size(); ++u) coarseField[cluster[u]] = std::min(coarseField[cluster[u]], field[u]);
  if (order.empty()) return;
  std::vector<std::uint8_t> seen(clusters, 0);
  for (Index u : order)
    if (!seen[cluster[u]]) seen[cluster[u]] = 1, coarseOrder.push_back(cluster[u]);
}

/// The graph of the clusters: t-links summed, arcs between two clusters merged into one
/// (in the order of the lower cluster, then of first appearance), arcs inside one dropped.
CutGraph contract(const CutGraph& g, const Adjacency& adj, const std::vector<Index>& cluster, Index clusters) {
  std::vector<Index> memberStart(std::size_t{clusters} + 1, 0), members(g.nodes);
  for (Index u = 0; u < g.nodes; ++u) ++memberStart[cluster[u] + 1];
  for (Index c = 0; c < clusters; ++c) memberStart[c + 1] += memberStart[c];
  {
    std::vector<Index> fill(memberStart.begin(), memberStart.end() - 1);
    for (Index u = 0; u < g.nodes; ++u) members[fill[cluster[u]]++] = u;
  }
  CutGraph coarse;
  coarse.nodes = clusters;
  coarse.terminals.assign(clusters, {0, 0});
  coarse.arcs.reserve(g.arcs.size() / 2);
  std::vector<Index> slotOwner(clusters, kInvalid), slot(clusters, 0);
  for (Index c = 0; c < clusters; ++c) {
    for (Index m = memberStart[c]; m < memberStart[c + 1]; ++m) {
      const Index u = members[m];
      coarse.terminals[c][0] += g.terminals[u][0];
      coarse.terminals[c][1] += g.terminals[u][1];
      for (Index i = adj.start[u]; i < adj.start[u + 1]; ++i) {
        const Index d = cluster[adj.neighbour[i]];
        if (d <= c) continue;  // inside the cluster, or seen from the lower cluster d
        if (slotOwner[d] != c) {
          slotOwner[d] = c;
          slot[d] = static_cast<Index>(coarse.arcs.size());
          coarse.arcs.push_back({c, d, 0, 0});
        }
        FlowEdge& merged = coarse.arcs[slot[d]];
        merged.forward += adj.out[i];
        merged.backward += adj.in[i];
      }
    }
  }
  contractHint(g.towardSink, g.sinkOrder, cluster, clusters, coarse.towardSink, coarse.sinkOrder);
  contractHint(g.towardSource, g.sourceOrder, cluster, clusters, coarse.towardSource, coarse.sourceOrder);
  return coarse;
}

/// The next coarser level: `rounds` rounds of matching, in descending node order if
/// `reverse`. `cluster` maps the graph's nodes onto the coarse graph's.
CutGraph coarsen(const CutGraph& g, const Adjacency& adj, double infinite, int rounds, bool reverse,
                 std::vector<Index>& cluster) {
  cluster.resize(g.nodes);
  for (Index u = 0; u < g.nodes; ++u) cluster[u] = u;
  CutGraph coarse;
  const CutGraph* current = &g;
  std::vector<Index> step;
  for (int r = 0; r < rounds; ++r) {
    const Adjacency currentAdj = r == 0 ? Adjacency{} : adjacencyOf(*current);
    const Adjacency& a = r == 0 ? adj : currentAdj;
    const Index clusters = matchNodes(*current, a, seedSides(*current, infinite), reverse, step);
    CutGraph next = contract(*current, a, step, clusters);
    for (Index& c : cluster) c = step[c];
    coarse = std::move(next);
    current = &coarse;
  }
  return coarse;
}

/// The nodes within `hops` arcs of an arc the cut `side` crosses, ascending.
std::vector<Index> bandAround(const Adjacency& adj, const std::vector<std::uint8_t>& side, int hops) {
  const Index n = static_cast<Index>(side.size());
  std::vector<int> hop(n, -1);
  std::vector<Index> frontier, next;
  for (Index u = 0; u < n; ++u)
    for (Index i = adj.start[u]; i < adj.start[u + 1]; ++i)
      if (side[adj.neighbour[i]] != side[u]) {
        hop[u] = 0;
        frontier.push_back(u);
        break;
      }
  for (int h = 1; h <= hops && !frontier.empty(); ++h) {
    next.clear();
    for (Index u : frontier)
      for (Index i = adj.start[u]; i < adj.start[u + 1]; ++i)
        if (const Index v = adj.neighbour[i]; hop[v] < 0) hop[v] = h, next.push_back(v);
    frontier.swap(next);
  }
  std::vector<Index> band;
  for (Index u = 0; u < n; ++u)
    if (hop[u] >= 0) band.push_back(u);
  return band;
}

/// The graph of the band alone: arcs inside it as they are, and each arc to a node
/// outside, whose side is fixed, turned into a t-link to that side (the capacity the cut
/// crosses when the band's node takes the other side). Hints restricted to the band.
CutGraph bandGraph(const CutGraph& g, const Adjacency& adj, const std::vector<Index>& band,
                   const std::vector<Index>& local, const std::vector<std::uint8_t>& side) {
  CutGraph b;
  b.nodes = static_cast<Index>(band.size());
  b.terminals.resize(band.size());
  for (Index i = 0; i < band.size(); ++i) {
    const Index u = band[i];
    b.terminals[i] = g.terminals[u];
    for (Index k = adj.start[u]; k < adj.start[u + 1]; ++k) {
      const Index v = adj.neighbour[k];
      if (local[v] != kInvalid) {
        if (u < v) b.arcs.push_back({i, local[v], adj.out[k], adj.in[k]});  // once, from its lower end
      } else if (side[v]) {
        b.terminals[i][0] += adj.in[k];  // v → u crosses when u is on the sink side
      } else {
        b.terminals[i][1] += adj.out[k];  // u → v crosses when u is on the source side
      }
    }
  }
  auto restrict = [&](const std::vector<double>& field, const std::vector<Index>& order, std::vector<double>& bandField,
                      std::vector<Index>& bandOrder) {
    if (field.size() != g.nodes) return;
    bandField.resize(band.size());
    for (Index i = 0; i < band.size(); ++i) bandField[i] = field[band[i]];
    for (Index u : order)
      if (local[u] != kInvalid) bandOrder.push_back(local[u]);
  };
  restrict(g.towardSink, g.sinkOrder, b.towardSink, b.sinkOrder);
  restrict(g.towardSource, g.sourceOrder, b.towardSource, b.sourceOrder);
  return b;
}

/// Cuts the band around `side` exactly and writes its nodes' sides into `side`. Returns
/// whether the new cut runs along the band's border: a band node on the other side than a
/// neighbour outside.
bool refineInBand(const CutGraph& g, const Adjacency& adj, int hops, std::vector<std::uint8_t>& side) {
  const std::vector<Index> band = bandAround(adj, side, hops);
  std::vector<Index> local(g.nodes, kInvalid);
  for (Index i = 0; i < band.size(); ++i) local[band[i]] = i;
  const CutSolution inner = solveExactCut(bandGraph(g, adj, band, local, side));
  for (Index i = 0; i < band.size(); ++i) side[band[i]] = inner.sourceSide[i];
  for (Index u : band)
    for (Index i = adj.start[u]; i < adj.start[u + 1]; ++i)
      if (const Index v = adj.neighbour[i]; local[v] == kInvalid && side[v] != side[u]) return true;
  return false;
}

/// The banded cut of one level; `adj` is the graph's adjacency when the caller has it
/// (nullptr: made here). The sides only: the caller evaluates the cost it needs.
CutSolution solveLevel(const CutGraph& g, const Adjacency* adj, const BandedCutOptions& options, double infinite,
                       bool reverse, int hops) {
  if (g.nodes <= options.coarsestNodes) return solveExactCut(g);
  Adjacency own;
  if (!adj) adj = &(own = adjacencyOf(g));
  std::vector<Index> cluster;
  std::vector<std::uint8_t> side(g.nodes);
  {
    const CutGraph coarse = coarsen(g, *adj, infinite, options.matchingRounds, reverse, cluster);
    // A graph that hardly coarsens (nodes without arcs, or seeds against seeds) would
    // only add levels.
    if (4 * std::size_t{coarse.nodes} > 3 * std::size_t{g.nodes}) return solveExactCut(g);
    const CutSolution coarseCut = solveLevel(coarse, nullptr, options, infinite, reverse, options.bandHops);
    for (Index u = 0; u < g.nodes; ++u) side[u] = coarseCut.sourceSide[cluster[u]];
  }
  // While the band's cut runs along the band's border, the band is laid again around it.
  bool touchesBorder = refineInBand(g, *adj, hops, side);
  for (int round = 0; touchesBorder && round < options.extraBandRounds; ++round)
    touchesBorder = refineInBand(g, *adj, hops, side);
  CutSolution solution;
  solution.sourceSide = std::move(side);
  solution.banded = true;
  return solution;
}

}  // namespace

BandedCutOptions bandedCutOptions(Index exactCutTets, BandedCutOptions options) {
  options.coarsestNodes = std::min(options.coarsestNodes, exactCutTets);
  return options;
}

CutSolution solveExactCut(CutGraph graph) {
  const Index n = graph.nodes;
  MaxFlow flow = toMaxFlow(std::move(graph));
  CutSolution solution;
  solution.cost = flow.solve();
  solution.sourceSide.resize(n);
  for (Index u = 0; u < n; ++u) solution.sourceSide[u] = flow.sourceSide(u) ? 1 : 0;
  return solution;
}

CutSolution solveBandedCut(const CutGraph& graph, const BandedCutOptions& options) {
  if (graph.nodes <= options.coarsestNodes) return solveExactCut(graph);
  const double infinite = infiniteCapacity(graph);
  const Adjacency adj = adjacencyOf(graph);
  CutSolution best;
  for (int k = 0; k < std::max(options.clusterings, 1); ++k) {
    CutSolution cut = solveLevel(graph, &adj, options, infinite, k % 2 == 1, options.finestBandHops);
    if (!cut.banded) return cut;  // did not coarsen: the exact cut
    cut.cost = cutCost(graph, cut.sourceSide);
    if (k == 0 || cut.cost < best.cost) best = std::move(cut);
  }
  return best;
}

double cutCost(const CutGraph& graph, const std::vector<std::uint8_t>& sourceSide) {
  double cost = 0;
  for (Index u = 0; u < graph.nodes; ++u) cost += sourceSide[u] ? graph.terminals[u][1] : graph.terminals[u][0];
  for (const FlowEdge& e : graph.arcs) {
    if (sourceSide[e.u] && !sourceSide[e.v])
      cost += e.forward;
    else if (!sourceSide[e.u] && sourceSide[e.v])
      cost += e.backward;
  }
  return cost;
}

}  // namespace sealdec
