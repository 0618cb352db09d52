#include <doctest/doctest.h>

#include <array>
#include <limits>
#include <queue>
#include <random>

#include "cut/maxflow.h"

using namespace sealdec;

namespace {

/// Edmonds–Karp on a dense capacity matrix with nodes n (source) and n+1 (sink): an
/// independent reference, slow but simple.
struct Reference {
  int n;
  std::vector<std::vector<double>> cap;
  explicit Reference(int nodes) : n(nodes), cap(nodes + 2, std::vector<double>(nodes + 2, 0)) {}
  double solve() {
    const int s = n, t = n + 1, size = n + 2;
    double total = 0;
    for (;;) {
      std::vector<int> prev(size, -1);
      prev[s] = s;
      std::queue<int> queue;
      queue.push(s);
      while (!queue.empty() && prev[t] < 0) {
        const int u = queue.front();
        queue.pop();
        for (int v = 0; v < size; ++v)
          if (prev[v] < 0 && cap[u][v] > 1e-12) {
            prev[v] = u;
            queue.push(v);
          }
      }
      if (prev[t] < 0) return total;
      double b = 1e300;
      for (int v = t; v != s; v = prev[v]) b = std::min(b, cap[prev[v]][v]);
      for (int v = t; v != s; v = prev[v]) {
        cap[prev[v]][v] -= b;
        cap[v][prev[v]] += b;
      }
      total += b;
    }
  }
  /// After solve(): the nodes reachable from the source in the residual graph.
  std::vector<bool> reachable() const {
    const int s = n, size = n + 2;
    std::vector<bool> seen(size, false);
    seen[s] = true;
    std::queue<int> queue;
    queue.push(s);
    while (!queue.empty()) {
      const int u = queue.front();
      queue.pop();
      for (int v = 0; v < size; ++v)
        if (!seen[v] && cap[u][v] > 0) {
          seen[v] = true;
          queue.push(v);
        }
    }
    seen.resize(n);
    return seen;
  }
};

}  // namespace

TEST_CASE("maxflow: agrees with Edmonds-Karp on random graphs, with infinite arcs") {
  std::mt19937 random(12345);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(random() % 40);
    const int edges = static_cast<int>(random() % (3 * n + 1));
    MaxFlow flow(static_cast<Index>(n));
    Reference ref(n);
    std::uniform_real_distribution<double> capacity(0, 10);
    const double infinite = 1e6;  // above the sum of all finite capacities
    struct Arc {
      int u, v;
      double c;
    };
    std::vector<Arc> arcs;
    for (int e = 0; e < edges; ++e) {
      const int u = static_cast<int>(random() % n), v = static_cast<int>(random() % n);
      if (u == v) continue;
      const double a = random() % 10 == 0 ? infinite : capacity(random);
      const double b = random() % 3 == 0 ? 0.0 : capacity(random);
      flow.addEdge(u, v, a, b);
      ref.cap[u][v] += a;
      ref.cap[v][u] += b;
      arcs.push_back({u, v, a});
      arcs.push_back({v, u, b});
    }
    std::vector<std::array<double, 2>> terminal(n);
    for (int u = 0; u < n; ++u) {
      const int kind = static_cast<int>(random() % 5);
      const double s = kind == 0 ? infinite : (kind == 1 ? 0.0 : capacity(random));
      const double t = kind == 2 ? infinite : (kind == 3 ? 0.0 : capacity(random));
      flow.addTerminal(u, s, t);
      ref.cap[n][u] += s;
      ref.cap[u][n + 1] += t;
      terminal[u] = {s, t};
    }
    const double value = flow.solve();
    const double expected = ref.solve();
    CAPTURE(trial);
    REQUIRE(value == doctest::Approx(expected).epsilon(1e-9));
    // The reported cut has exactly the flow's value.
    double cut = 0;
    for (int u = 0; u < n; ++u) {
      if (flow.sourceSide(u))
        cut += terminal[u][1];
      else
        cut += terminal[u][0];
    }
    for (const Arc& a : arcs)
      if (flow.sourceSide(a.u) && !flow.sourceSide(a.v)) cut += a.c;
    CHECK(cut == doctest::Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("maxflow: a chain's bottleneck decides the flow and the cut") {
  MaxFlow flow(4);
  flow.addTerminal(0, 100, 0);
  flow.addEdge(0, 1, 5, 5);
  flow.addEdge(1, 2, 2, 2);
  flow.addEdge(2, 3, 7, 7);
  flow.addTerminal(3, 0, 100);
  CHECK(flow.solve() == doctest::Approx(2));
  CHECK(flow.sourceSide(0));
  CHECK(flow.sourceSide(1));
  CHECK_FALSE(flow.sourceSide(2));
  CHECK_FALSE(flow.sourceSide(3));
}

TEST_CASE("maxflow: a first sweep along distance hints gives the same flow and an equally cheap cut") {
  std::mt19937 random(777);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(random() % 40);
    const int edges = static_cast<int>(random() % (3 * n + 1));
    MaxFlow plain(static_cast<Index>(n)), ranked(static_cast<Index>(n));
    std::uniform_real_distribution<double> capacity(0, 10);
    struct Arc {
      int u, v;
      double c;
    };
    std::vector<Arc> arcs;
    for (int e = 0; e < edges; ++e) {
      const int u = static_cast<int>(random() % n), v = static_cast<int>(random() % n);
      if (u == v) continue;
      const double a = capacity(random), b = random() % 3 == 0 ? 0.0 : capacity(random);
      plain.addEdge(u, v, a, b);
      ranked.addEdge(u, v, a, b);
      arcs.push_back({u, v, a});
      arcs.push_back({v, u, b});
    }
    std::vector<std::array<double, 2>> terminal(n);
    std::vector<double> towardSink(n), towardSource(n);
    for (int u = 0; u < n; ++u) {
      terminal[u] = {capacity(random), capacity(random)};
      plain.addTerminal(u, terminal[u][0], terminal[u][1]);
      ranked.addTerminal(u, terminal[u][0], terminal[u][1]);
      towardSink[u] = capacity(random);
      towardSource[u] = random() % 7 == 0 ? std::numeric_limits<double>::infinity() : capacity(random);
    }
    ranked.setHints(towardSink, towardSource);
    const double expected = plain.solve();
    CAPTURE(trial);
    REQUIRE(ranked.solve() == doctest::Approx(expected).epsilon(1e-9));
    double cut = 0;
    for (int u = 0; u < n; ++u) cut += ranked.sourceSide(u) ? terminal[u][1] : terminal[u][0];
    for (const Arc& a : arcs)
      if (ranked.sourceSide(a.u) && !ranked.sourceSide(a.v)) cut += a.c;
    CHECK(cut == doctest::Approx(expected).epsilon(1e-9));
  }
}

TEST_CASE("maxflow: the source side is exactly the residual graph's reachable set, with and without hints") {
  // Integer capacities are exact in floating point, so the reachable set of the maximal
  // flow's residual graph (the minimal source set, which every maximum flow shares) can be
  // compared node by node with Edmonds–Karp's. The decomposition's outputs rest on this:
  // which of several equally cheap cuts is taken does not depend on how the flow was found.
  std::mt19937 random(2024);
  const int infinite = 1 << 20;
  for (int trial = 0; trial < 600; ++trial) {
    CAPTURE(trial);
    const int n = 2 + static_cast<int>(random() % (trial < 300 ? 11 : 59));
    const int edges = static_cast<int>(random() % (4 * n + 1));
    std::vector<std::array<int, 4>> arcs;  // u, v, forward, backward
    for (int e = 0; e < edges; ++e) {
      const int u = static_cast<int>(random() % n), v = static_cast<int>(random() % n);
      const int f = random() % 12 == 0 ? infinite : static_cast<int>(random() % 8);
      const int b = random() % 3 == 0 ? 0 : static_cast<int>(random() % 8);
      arcs.push_back({u, v, f, b});
    }
    std::vector<std::array<int, 2>> terminals(n);  // from the source, to the sink
    std::vector<double> towardSink(n), towardSource(n);
    for (int u = 0; u < n; ++u) {
      const int kind = static_cast<int>(random() % 6);
      terminals[u] = {kind == 0 ? infinite : (kind == 1 || kind == 5 ? 0 : static_cast<int>(random() % 6)),
                      kind == 2 ? infinite : (kind == 3 || kind == 5 ? 0 : static_cast<int>(random() % 6))};
      towardSink[u] = random() % 9 == 0 ? std::numeric_limits<double>::infinity() : random() % 20;
      towardSource[u] = random() % 9 == 0 ? std::numeric_limits<double>::infinity() : random() % 20;
    }
    Reference ref(n);
    for (const auto& [u, v, f, b] : arcs)
      if (u != v) {
        ref.cap[u][v] += f;
        ref.cap[v][u] += b;
      }
    for (int u = 0; u < n; ++u) {
      ref.cap[n][u] += terminals[u][0];
      ref.cap[u][n + 1] += terminals[u][1];
    }
    const double expected = ref.solve();
    const std::vector<bool> reachable = ref.reachable();
    for (const bool hints : {false, true}) {
      CAPTURE(hints);
      MaxFlow flow(static_cast<Index>(n));
      for (const auto& [u, v, f, b] : arcs) flow.addEdge(u, v, f, b);
      for (int u = 0; u < n; ++u) flow.addTerminal(u, terminals[u][0], terminals[u][1]);
      if (hints) flow.setHints(towardSink, towardSource);
      REQUIRE(flow.solve() == expected);  // integers: exact
      for (int u = 0; u < n; ++u) {
        CAPTURE(u);
        REQUIRE(flow.sourceSide(u) == reachable[u]);
      }
    }
  }
}
