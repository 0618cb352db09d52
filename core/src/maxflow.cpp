#include "sealdec/maxflow.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sealdec/error.h"

namespace sealdec {

MaxFlow::MaxFlow(Index nodes) : terminal_(nodes, 0.0) {}

void MaxFlow::addEdge(Index u, Index v, double forward, double backward) {
  if (u == v) return;
  pending_.push_back({u, v, forward, backward});
}

void MaxFlow::addEdges(std::vector<FlowEdge> edges) {
  // Self-loops carry no flow; addEdge drops them too.
  std::erase_if(edges, [](const FlowEdge& e) { return e.u == e.v; });
  if (pending_.empty()) pending_ = std::move(edges);
  else pending_.insert(pending_.end(), edges.begin(), edges.end());
}

void MaxFlow::addTerminal(Index u, double fromSource, double toSink) {
  // Flow through source→u→sink saturates the smaller of the two at once.
  const double both = std::min(fromSource, toSink);
  flow_ += both;
  terminal_[u] += fromSource - toSink;
}

void MaxFlow::buildArcs() {
  const Index n = numNodes();
  first_.assign(std::size_t{n} + 1, 0);
  for (const FlowEdge& e : pending_) ++first_[e.u + 1], ++first_[e.v + 1];
  for (Index i = 0; i < n; ++i) first_[i + 1] += first_[i];
  const std::size_t arcs = first_[n];
  head_.resize(arcs);
  sister_.resize(arcs);
  residual_.resize(arcs);
  std::vector<Index> cursor(first_.begin(), first_.end() - 1);
  for (const FlowEdge& e : pending_) {
    const Index a = cursor[e.u]++, b = cursor[e.v]++;
    head_[a] = e.v, residual_[a] = e.forward, sister_[a] = b;
    head_[b] = e.u, residual_[b] = e.backward, sister_[b] = a;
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
    for (Index a = first_[u]; a < first_[u + 1] && terminal_[u] > 0; ++a) {
      const Index v = head_[a];
      if (!(towardSink_[v] < towardSink_[u]) || residual_[a] <= 0) continue;
      const double x = std::min(terminal_[u], residual_[a]);
      residual_[a] -= x, residual_[sister_[a]] += x;
      terminal_[u] -= x;
      flow_ += std::min(x, std::max(0.0, -terminal_[v]));
      terminal_[v] += x;
    }
  }
  // Deficits run down towardSource the same way, pulling flow from nodes nearer the source.
  for (Index u : farthestFirst(towardSource_, std::move(sourceOrder_))) {
    if (!std::isfinite(towardSource_[u])) continue;
    for (Index a = first_[u]; a < first_[u + 1] && terminal_[u] < 0; ++a) {
      const Index v = head_[a], back = sister_[a];  // back: v → u
      if (!(towardSource_[v] < towardSource_[u]) || residual_[back] <= 0) continue;
      const double x = std::min(-terminal_[u], residual_[back]);
      residual_[back] -= x, residual_[a] += x;
      terminal_[u] += x;
      flow_ += std::min(x, std::max(0.0, terminal_[v]));
      terminal_[v] -= x;
    }
  }
}

void MaxFlow::setActive(Index i) {
  if (next_[i] != kNone) return;
  if (queueLast_ != kNone) next_[queueLast_] = i;
  else queueFirst_ = i;
  queueLast_ = i;
  next_[i] = i;
}

Index MaxFlow::nextActive() {
  for (;;) {
    const Index i = queueFirst_;
    if (i == kNone) return kNone;
    if (next_[i] == i) queueFirst_ = queueLast_ = kNone;
    else queueFirst_ = next_[i];
    next_[i] = kNone;
    if (parent_[i] != kNone) return i;
  }
}

double MaxFlow::solve() {
  buildArcs();
  if (towardSink_.size() == numNodes() && towardSource_.size() == numNodes()) prePush();
  towardSink_.clear(), towardSource_.clear();
  sinkOrder_.clear(), sourceOrder_.clear();
  const Index n = numNodes();
  parent_.assign(n, kNone);
  next_.assign(n, kNone);
  timestamp_.assign(n, 0);
  distance_.assign(n, 0);
  sinkTree_.assign(n, false);
  for (Index i = 0; i < n; ++i) {
    if (terminal_[i] == 0) continue;
    sinkTree_[i] = terminal_[i] < 0;
    parent_[i] = kTerminal;
    distance_[i] = 1;
    setActive(i);
  }

  Index current = kNone;
  for (;;) {
    Index i = current;
    if (i != kNone) {
      next_[i] = kNone;
      if (parent_[i] == kNone) i = kNone;
    }
    if (i == kNone && (i = nextActive()) == kNone) break;

    // Grow the tree of i by one layer; stop at the first arc into the other tree.
    Index found = kNone;
    if (!sinkTree_[i]) {
      for (Index a = first_[i]; a < first_[i + 1]; ++a) {
        if (residual_[a] <= 0) continue;
        const Index j = head_[a];
        if (parent_[j] == kNone) {
          sinkTree_[j] = false, parent_[j] = sister_[a];
          timestamp_[j] = timestamp_[i], distance_[j] = distance_[i] + 1;
          setActive(j);
        } else if (sinkTree_[j]) {
          found = a;
          break;
        } else if (timestamp_[j] <= timestamp_[i] && distance_[j] > distance_[i]) {
          parent_[j] = sister_[a], timestamp_[j] = timestamp_[i], distance_[j] = distance_[i] + 1;
        }
      }
    } else {
      for (Index a = first_[i]; a < first_[i + 1]; ++a) {
        if (residual_[sister_[a]] <= 0) continue;
        const Index j = head_[a];
        if (parent_[j] == kNone) {
          sinkTree_[j] = true, parent_[j] = sister_[a];
          timestamp_[j] = timestamp_[i], distance_[j] = distance_[i] + 1;
          setActive(j);
        } else if (!sinkTree_[j]) {
          found = sister_[a];
          break;
        } else if (timestamp_[j] <= timestamp_[i] && distance_[j] > distance_[i]) {
          parent_[j] = sister_[a], timestamp_[j] = timestamp_[i], distance_[j] = distance_[i] + 1;
        }
      }
    }

    ++time_;
    if (found == kNone) {
      current = kNone;
      continue;
    }
    next_[i] = i;  // keep i active: it may have more arcs into the other tree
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
  double bottleneck = residual_[middle];
  for (Index i = tail(middle);;) {
    const Index a = parent_[i];
    if (a == kTerminal) {
      bottleneck = std::min(bottleneck, terminal_[i]);
      break;
    }
    bottleneck = std::min(bottleneck, residual_[sister_[a]]);
    i = head_[a];
  }
  for (Index i = head_[middle];;) {
    const Index a = parent_[i];
    if (a == kTerminal) {
      bottleneck = std::min(bottleneck, -terminal_[i]);
      break;
    }
    bottleneck = std::min(bottleneck, residual_[a]);
    i = head_[a];
  }

  residual_[sister_[middle]] += bottleneck;
  residual_[middle] -= bottleneck;
  for (Index i = tail(middle);;) {
    const Index a = parent_[i];
    if (a == kTerminal) {
      terminal_[i] -= bottleneck;
      if (terminal_[i] <= 0) parent_[i] = kOrphan, orphans_.push_front(i);
      break;
    }
    residual_[a] += bottleneck;
    residual_[sister_[a]] -= bottleneck;
    if (residual_[sister_[a]] <= 0) parent_[i] = kOrphan, orphans_.push_front(i);
    i = head_[a];
  }
  for (Index i = head_[middle];;) {
    const Index a = parent_[i];
    if (a == kTerminal) {
      terminal_[i] += bottleneck;
      if (terminal_[i] >= 0) parent_[i] = kOrphan, orphans_.push_front(i);
      break;
    }
    residual_[sister_[a]] += bottleneck;
    residual_[a] -= bottleneck;
    if (residual_[a] <= 0) parent_[i] = kOrphan, orphans_.push_front(i);
    i = head_[a];
  }
  flow_ += bottleneck;
}

// An orphan looks for a new parent in its own tree whose path leads to the terminal
// (not through another orphan), preferring the shortest; without one it becomes free and
// its children become orphans in turn. In the source tree flow comes from the parent, so
// the arc parent → orphan must have residual capacity; in the sink tree, orphan → parent.
void MaxFlow::adopt(Index i) {
  constexpr Index kInfinite = std::numeric_limits<Index>::max();
  const bool sink = sinkTree_[i];
  auto open = [&](Index a) { return (sink ? residual_[a] : residual_[sister_[a]]) > 0; };
  auto inTree = [&](Index j) { return sinkTree_[j] == sink && parent_[j] != kNone; };
  Index best = kNone, bestDistance = kInfinite;
  for (Index a = first_[i]; a < first_[i + 1]; ++a) {
    if (!open(a)) continue;
    Index j = head_[a];
    if (!inTree(j)) continue;
    Index d = 0;
    for (;;) {
      if (timestamp_[j] == time_) {
        d += distance_[j];
        break;
      }
      const Index up = parent_[j];
      ++d;
      if (up == kTerminal) {
        timestamp_[j] = time_, distance_[j] = 1;
        break;
      }
      if (up == kOrphan) {
        d = kInfinite;
        break;
      }
      j = head_[up];
    }
    if (d == kInfinite) continue;
    if (d < bestDistance) best = a, bestDistance = d;
    for (j = head_[a]; timestamp_[j] != time_; j = head_[parent_[j]])
      timestamp_[j] = time_, distance_[j] = d--;
  }
  if (best != kNone) {
    parent_[i] = best, timestamp_[i] = time_, distance_[i] = bestDistance + 1;
    return;
  }
  for (Index a = first_[i]; a < first_[i + 1]; ++a) {
    const Index j = head_[a];
    if (!inTree(j)) continue;
    if (open(a)) setActive(j);
    const Index up = parent_[j];
    if (up != kTerminal && up != kOrphan && head_[up] == i) parent_[j] = kOrphan, orphans_.push_back(j);
  }
  parent_[i] = kNone;
}

}  // namespace sealdec
