#pragma once
/// @file distance_field.h
/// @brief Multi-source Dijkstra over a graph in CSR form: the distance fields d0 and d1 of
/// eq. 3 over the tets of a sub-mesh (the paper's d(u, N)), and the geodesic distances of
/// the segmentation metrics over a surface's edges.

#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// A distance field and the nodes in the order Dijkstra settled them (ascending
/// distance; unreached nodes are left out).
struct DistanceField {
  std::vector<double> distance;
  std::vector<Index> order;
};

/// Multi-source Dijkstra over the tets of a sub-mesh, edges weighted by the distance
/// between tet centroids (the paper's d(u, N)).
/// The shortest distances from the nearest of `sources` to every node, +∞ where none is
/// reachable, along arcs adjacency[adjacencyStart[u] .. adjacencyStart[u + 1]) of node u
/// with lengths adjacencyLength (same indexing). The sources must be distinct (a source
/// given twice is settled, and listed in `order`, twice).
DistanceField distanceField(const std::vector<Index>& adjacencyStart, const std::vector<Index>& adjacency,
                            const std::vector<double>& adjacencyLength, const std::vector<Index>& sources);

}  // namespace sealdec
