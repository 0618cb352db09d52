#include "cut/maxflow.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sealdec/error.h"

namespace sealdec {

MaxFlow::MaxFlow(Index nodes) : nodes_(std::size_t{nodes} + 1) {}

void MaxFlow::addEdge(Index u, Index v, double forward, double backward) {
  if (u == v) return;
  pending_.push_back({u, v, forward, backward});
}

void MaxFlow::addEdges(std::vector<FlowEdge> edges) {
  // Self-loops carry no flow; addEdge drops them too.
  std::erase_if(edges, [](const FlowEdge& e) { return e.u == e.v; });
  if (pending_.empty())
    pending_ = std::move(edges);
  else
    pending_.insert(pending_.end(), edges.begin(), edges.end());
}

void MaxFlow::addTerminal(Index u, double fromSource, double toSink) {
  // Flow through source→u→sink saturates the smaller of the two at once.
  const double both = std::min(fromSource, toSink);
  flow_ += both;
  nodes_[u].terminal += fromSource - toSink;
}

void MaxFlow::buildArcs() {
  const Index n = numNodes();
  // Counts first (in firstArc of the node after), then prefix sums: CSR offsets.
  for (const FlowEdge& e : pending_) {
    ++nodes_[e.u + 1].firstArc;
    ++nodes_[e.v + 1].firstArc;
  }
  for (Index i = 0; i < n; ++i) nodes_[i + 1].firstArc += nodes_[i].firstArc;
  arcs_.resize(nodes_[n].firstArc);
  std::vector<Index> cursor(n);
  for (Index i = 0; i < n; ++i) cursor[i] = nodes_[i].firstArc;
  for (const FlowEdge& e : pending_) {
    const Index a = cursor[e.u]++, b = cursor[e.v]++;
    arcs_[a] = {e.v, b, e.forward};
    arcs_[b] = {e.u, a, e.backward};
  }
  pending_.clear();
  pending_.shrink_to_fit();
}

namespace {

/// The nodes by descending `distance`, from `ascending` (by ascending distance) when it is
/// given, else by sorting.
std::vector<Index> farthestFirst(const std::vector<double>& distance, std::vector<Index> ascending) {
  if (ascending.empty()) {
    ascending.resize(distance.size());
    for (Index i = 0; i < ascending.size(); ++i) ascending[i] = i;
    std::stable_sort(ascending.begin(), ascending.end(), [&](Index a, Index b) { return distance[a] < distance[b]; });
  }
  std::reverse(ascending.begin(), ascending.end());
  return ascending;
}

}  // namespace

void MaxFlow::prePush() {
  // Surplus from the source runs down towardSink: nodes are visited from the farthest,
  // so all that reaches a node has arrived when it passes its surplus on. Where surplus
  // meets a deficit to the sink the two cancel into real flow. Any order gives a valid
  // preflow; this one moves the most.
  for (Index u : farthestFirst(towardSink_, std::move(sinkOrder_))) {
    if (!std::isfinite(towardSink_[u])) continue;
    double& excess = nodes_[u].terminal;
    for (Index a = arcsBegin(u); a < arcsEnd(u) && excess > 0; ++a) {
      Arc& arc = arcs_[a];
      const Index v = arc.head;
      if (!(towardSink_[v] < towardSink_[u]) || arc.residual <= 0) continue;
      const double x = std::min(excess, arc.residual);
      arc.residual -= x;
      arcs_[arc.sister].residual += x;
      excess -= x;
      flow_ += std::min(x, std::max(0.0, -nodes_[v].terminal));
      nodes_[v].terminal += x;
    }
  }
  // Deficits run down towardSource the same way, pulling flow from nodes nearer the source.
  for (Index u : farthestFirst(towardSource_, std::move(sourceOrder_))) {
    if (!std::isfinite(towardSource_[u])) continue;
    double& excess = nodes_[u].terminal;
    for (Index a = arcsBegin(u); a < arcsEnd(u) && excess < 0; ++a) {
      Arc& arc = arcs_[a];
      Arc& back = arcs_[arc.sister];  // v → u
      const Index v = arc.head;
      if (!(towardSource_[v] < towardSource_[u]) || back.residual <= 0) continue;
      const double x = std::min(-excess, back.residual);
      back.residual -= x;
      arc.residual += x;
      excess += x;
      flow_ += std::min(x, std::max(0.0, nodes_[v].terminal));
      nodes_[v].terminal -= x;
    }
  }
}

void MaxFlow::setActive(Index i) {
  if (nodes_[i].next != kNone) return;
  if (queueLast_ != kNone)
    nodes_[queueLast_].next = i;
  else
    queueFirst_ = i;
  queueLast_ = i;
  nodes_[i].next = i;
}

Index MaxFlow::nextActive() {
  for (;;) {
    const Index i = queueFirst_;
    if (i == kNone) return kNone;
    Node& node = nodes_[i];
    if (node.next == i)
      queueFirst_ = queueLast_ = kNone;
    else
      queueFirst_ = node.next;
    node.next = kNone;
    if (node.parent != kNone) return i;
  }
}

double MaxFlow::solve() {
  buildArcs();
  if (towardSink_.size() == numNodes() && towardSource_.size() == numNodes()) prePush();
  towardSink_.clear();
  towardSource_.clear();
  sinkOrder_.clear();
  sourceOrder_.clear();
  const Index n = numNodes();
  for (Index i = 0; i < n; ++i) {
    Node& node = nodes_[i];
    if (node.terminal == 0) continue;
    node.sink = node.terminal < 0;
    node.parent = kTerminal;
    node.distance = 1;
    setActive(i);
  }

  Index current = kNone;
  for (;;) {
    Index i = current;
    if (i != kNone) {
      nodes_[i].next = kNone;
      if (nodes_[i].parent == kNone) i = kNone;
    }
    if (i == kNone && (i = nextActive()) == kNone) break;

    // Grow the tree of i by one layer; stop at the first arc into the other tree.
    Index found = kNone;
    const Node& from = nodes_[i];
    const bool sinkTree = from.sink;
    for (Index a = arcsBegin(i); a < arcsEnd(i); ++a) {
      const Arc& arc = arcs_[a];
      // Source tree: flow goes i → j; sink tree: j → i, on the sister arc.
      if ((sinkTree ? arcs_[arc.sister].residual : arc.residual) <= 0) continue;
      const Index j = arc.head;
      Node& to = nodes_[j];
      if (to.parent == kNone) {
        to.sink = sinkTree;
        to.parent = arc.sister;
        to.timestamp = from.timestamp;
        to.distance = from.distance + 1;
        setActive(j);
      } else if (to.sink != sinkTree) {
        found = sinkTree ? arc.sister : a;
        break;
      } else if (to.timestamp <= from.timestamp && to.distance > from.distance) {
        to.parent = arc.sister;
        to.timestamp = from.timestamp;
        to.distance = from.distance + 1;
      }
    }

    ++time_;
    if (found == kNone) {
      current = kNone;
      continue;
    }
    nodes_[i].next = i;  // keep i active: it may have more arcs into the other tree
    current = i;
    augment(found);
    while (!orphans_.empty()) {
      const Index o = orphans_.front();
      orphans_.pop_front();
      adopt(o);
    }
  }
  return flow_;
}

void MaxFlow::augment(Index middle) {
  double bottleneck = arcs_[middle].residual;
  for (Index i = tail(middle);;) {
    const Index a = nodes_[i].parent;
    if (a == kTerminal) {
      bottleneck = std::min(bottleneck, nodes_[i].terminal);
      break;
    }
    bottleneck = std::min(bottleneck, arcs_[arcs_[a].sister].residual);
    i = arcs_[a].head;
  }
  for (Index i = arcs_[middle].head;;) {
    const Index a = nodes_[i].parent;
    if (a == kTerminal) {
      bottleneck = std::min(bottleneck, -nodes_[i].terminal);
      break;
    }
    bottleneck = std::min(bottleneck, arcs_[a].residual);
    i = arcs_[a].head;
  }

  arcs_[arcs_[middle].sister].residual += bottleneck;
  arcs_[middle].residual -= bottleneck;
  for (Index i = tail(middle);;) {
    Node& node = nodes_[i];
    const Index a = node.parent;
    if (a == kTerminal) {
      node.terminal -= bottleneck;
      if (node.terminal <= 0) {
        node.parent = kOrphan;
        orphans_.push_front(i);
      }
      break;
    }
    Arc& up = arcs_[a];  // i → parent; flow runs parent → i on its sister
    Arc& down = arcs_[up.sister];
    up.residual += bottleneck;
    down.residual -= bottleneck;
    if (down.residual <= 0) {
      node.parent = kOrphan;
      orphans_.push_front(i);
    }
    i = up.head;
  }
  for (Index i = arcs_[middle].head;;) {
    Node& node = nodes_[i];
    const Index a = node.parent;
    if (a == kTerminal) {
      node.terminal += bottleneck;
      if (node.terminal >= 0) {
        node.parent = kOrphan;
        orphans_.push_front(i);
      }
      break;
    }
    Arc& up = arcs_[a];  // i → parent, the way flow runs in the sink tree
    arcs_[up.sister].residual += bottleneck;
    up.residual -= bottleneck;
    if (up.residual <= 0) {
      node.parent = kOrphan;
      orphans_.push_front(i);
    }
    i = up.head;
  }
  flow_ += bottleneck;
}

// An orphan looks for a new parent in its own tree whose path leads to the terminal
// (not through another orphan), preferring the shortest; without one it becomes free and
// its children become orphans in turn. In the source tree flow comes from the parent, so
// the arc parent → orphan must have residual capacity; in the sink tree, orphan → parent.
void MaxFlow::adopt(Index i) {
  constexpr Index kInfinite = std::numeric_limits<Index>::max();
  const bool sink = nodes_[i].sink;
  auto open = [&](Index a) { return (sink ? arcs_[a].residual : arcs_[arcs_[a].sister].residual) > 0; };
  auto inTree = [&](const Node& j) { return j.sink == sink && j.parent != kNone; };
  Index best = kNone, bestDistance = kInfinite;
  for (Index a = arcsBegin(i); a < arcsEnd(i); ++a) {
    if (!open(a)) continue;
    Index j = arcs_[a].head;
    if (!inTree(nodes_[j])) continue;
    Index d = 0;
    for (;;) {
      Node& node = nodes_[j];
      if (node.timestamp == time_) {
        d += node.distance;
        break;
      }
      const Index up = node.parent;
      ++d;
      if (up == kTerminal) {
        node.timestamp = time_;
        node.distance = 1;
        break;
      }
      if (up == kOrphan) {
        d = kInfinite;
        break;
      }
      j = arcs_[up].head;
    }
    if (d == kInfinite) continue;
    if (d < bestDistance) {
      best = a;
      bestDistance = d;
    }
    for (j = arcs_[a].head; nodes_[j].timestamp != time_; j = arcs_[nodes_[j].parent].head) {
      nodes_[j].timestamp = time_;
      nodes_[j].distance = d--;
    }
  }
  Node& orphan = nodes_[i];
  if (best != kNone) {
    orphan.parent = best;
    orphan.timestamp = time_;
    orphan.distance = bestDistance + 1;
    return;
  }
  for (Index a = arcsBegin(i); a < arcsEnd(i); ++a) {
    const Index j = arcs_[a].head;
    Node& child = nodes_[j];
    if (!inTree(child)) continue;
    if (open(a)) setActive(j);
    const Index up = child.parent;
    if (up != kTerminal && up != kOrphan && arcs_[up].head == i) {
      child.parent = kOrphan;
      orphans_.push_back(j);
    }
  }
  orphan.parent = kNone;
}

}  // namespace sealdec
