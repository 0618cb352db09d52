#pragma once
/// @file maxflow.h
/// @brief Boykov–Kolmogorov max-flow / min-cut ("An Experimental Comparison of
/// Min-Cut/Max-Flow Algorithms for Energy Minimization in Vision", PAMI 2004) on compact
/// arrays: 32-bit node and arc indices, arcs in CSR order, no per-node heap objects.

#include <cstddef>
#include <deque>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// An arc u→v of capacity `forward` and its reverse v→u of capacity `backward`.
struct FlowEdge {
  Index u, v;
  double forward, backward;
};

class MaxFlow {
 public:
  explicit MaxFlow(Index nodes);

  /// An arc u→v of capacity `forward` and v→u of capacity `backward` (both ≥ 0).
  void addEdge(Index u, Index v, double forward, double backward);
  /// Many edges at once, as addEdge in their order. The first call takes the vector's
  /// storage over, so a graph built as plain data reaches the solver without a copy.
  void addEdges(std::vector<FlowEdge> edges);
  /// Capacities source→u and u→sink (both ≥ 0; only their difference matters to the cut,
  /// but both count in the flow value).
  void addTerminal(Index u, double fromSource, double toSink);

  /// Optional hints for a first sweep that moves flow in bulk: each node's distance to
  /// the sink side (`towardSink`) and to the source side (`towardSource`), e.g. the
  /// distance fields of the sink and source seeds. solve() then first lets each node's
  /// surplus from the source run down `towardSink` and each deficit to the sink run down
  /// `towardSource`, visiting every node once, before the search for augmenting paths.
  /// The result is the same (this is a valid preflow) but the search no longer routes
  /// every node's small surplus across the whole graph one path at a time.
  void setHints(std::vector<double> towardSink, std::vector<double> towardSource) {
    towardSink_ = std::move(towardSink);
    towardSource_ = std::move(towardSource);
  }
  /// The same, with the nodes already in ascending order of each field (e.g. as the
  /// fields' Dijkstra settled them; nodes at infinite distance may be left out), which
  /// spares solve() sorting them.
  void setHints(std::vector<double> towardSink, std::vector<double> towardSource, std::vector<Index> sinkOrder,
                std::vector<Index> sourceOrder) {
    setHints(std::move(towardSink), std::move(towardSource));
    sinkOrder_ = std::move(sinkOrder);
    sourceOrder_ = std::move(sourceOrder);
  }

  /// Computes the maximum flow; returns its value. Call once.
  double solve();
  /// After solve(): whether u lies on the source side of a minimum cut. Nodes reachable
  /// from the source in the residual graph are on the source side, all others on the sink
  /// side.
  bool sourceSide(Index u) const { return nodes_[u].parent != kNone && !nodes_[u].sink; }

  Index numNodes() const { return static_cast<Index>(nodes_.size() - 1); }
  std::size_t numArcs() const { return arcs_.size(); }

 private:
  static constexpr Index kNone = kInvalid;          // not in a tree
  static constexpr Index kTerminal = kInvalid - 1;  // parent is the terminal
  static constexpr Index kOrphan = kInvalid - 2;    // lost its parent, being adopted

  // Arrays of structs, not of fields: the search touches a node's or an arc's fields
  // together, and on graphs of millions of nodes each separate array costs its own cache
  // miss per visit.
  struct Arc {
    Index head;       ///< the node the arc points to
    Index sister;     ///< the reverse arc
    double residual;  ///< residual capacity
  };
  struct Node {
    double terminal = 0;   ///< residual t-link: > 0 from the source, < 0 to the sink
    Index firstArc = 0;    ///< the node's arcs are [firstArc, next node's firstArc)
    Index parent = kNone;  ///< arc to the parent, or kNone / kTerminal / kOrphan
    Index next = kNone;    ///< active queue link (self at the tail), kNone if inactive
    Index timestamp = 0, distance = 0;
    bool sink = false;  ///< in the sink's tree (when parent != kNone)
  };

  void buildArcs();
  void prePush();
  void setActive(Index i);
  Index nextActive();
  void augment(Index middleArc);
  void adopt(Index i);
  Index tail(Index arc) const { return arcs_[arcs_[arc].sister].head; }
  Index arcsBegin(Index i) const { return nodes_[i].firstArc; }
  Index arcsEnd(Index i) const { return nodes_[i + 1].firstArc; }

  std::vector<FlowEdge> pending_;
  std::vector<double> towardSink_, towardSource_;
  std::vector<Index> sinkOrder_, sourceOrder_;  ///< ascending distance; empty = sort in prePush
  double flow_ = 0;

  std::vector<Node> nodes_;  ///< one more than the graph's nodes: its firstArc ends the last
  std::vector<Arc> arcs_;    ///< in CSR order
  Index queueFirst_ = kNone, queueLast_ = kNone;
  std::deque<Index> orphans_;  ///< augment adds at the front, adoption at the back
  Index time_ = 0;
};

}  // namespace sealdec
