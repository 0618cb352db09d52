// Multi-source Dijkstra (distance_field.h) with a binary heap of (distance, node) pairs and
// lazy deletion: a node is settled at its first pop, later entries for it are stale.

#include "cut/distance_field.h"

#include <functional>
#include <limits>
#include <queue>

namespace sealdec {

DistanceField distanceField(const std::vector<Index>& adjacencyStart, const std::vector<Index>& adjacency,
                            const std::vector<double>& adjacencyLength, const std::vector<Index>& sources) {
  const std::size_t n = adjacencyStart.size() - 1;
  DistanceField field;
  std::vector<double>& dist = field.distance;
  dist.assign(n, std::numeric_limits<double>::infinity());
  field.order.reserve(n);
  using Item = std::pair<double, Index>;
  std::vector<Item> storage;
  storage.reserve(n);
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue(std::greater<Item>{}, std::move(storage));
  for (Index s : sources) {
    dist[s] = 0;
    queue.push({0.0, s});
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    field.order.push_back(u);
    for (Index a = adjacencyStart[u]; a < adjacencyStart[u + 1]; ++a) {
      const Index v = adjacency[a];
      const double nd = d + adjacencyLength[a];
      if (nd < dist[v]) {
        dist[v] = nd;
        queue.push({nd, v});
      }
    }
  }
  return field;
}

}  // namespace sealdec
