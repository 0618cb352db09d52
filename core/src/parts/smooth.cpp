// Umbrella smoothing of the cut surfaces (eq. 5 of the paper) on the shared tet mesh: the
// input surface stays exact, no tet is ever inverted.

#include <algorithm>

#include "parts/parts.h"
#include "sealdec/geometry.h"

namespace sealdec {

Index smoothCuts(TetMesh& mesh, const std::vector<Index>& tetPart, const SmoothOptions& options) {
  const Csr vertexTets = tetsAroundVertices(mesh);
  // Cut faces and, per edge of the cut surfaces, how many cut faces meet there.
  std::vector<std::array<Index, 2>> cutEdges;
  for (Index t = 0; t < mesh.numTets(); ++t)
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(t, k);
      if (n == kInvalid || n < t || tetPart[n] == tetPart[t]) continue;
      const auto f = mesh.faceVertices(t, k);
      for (int c = 0; c < 3; ++c) cutEdges.push_back({std::min(f[c], f[(c + 1) % 3]), std::max(f[c], f[(c + 1) % 3])});
    }
  if (cutEdges.empty()) return 0;
  std::sort(cutEdges.begin(), cutEdges.end());
  struct Edge {
    Index a, b, faces;
  };
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < cutEdges.size();) {
    std::size_t j = i;
    while (j < cutEdges.size() && cutEdges[j] == cutEdges[i]) ++j;
    edges.push_back({cutEdges[i][0], cutEdges[i][1], static_cast<Index>(j - i)});
    i = j;
  }
  cutEdges.clear();
  cutEdges.shrink_to_fit();

  // Neighbours of each movable vertex: along junction curves for I, over the cut
  // surface for R.
  const Index nv = static_cast<Index>(mesh.points.size());
  std::vector<std::vector<Index>> surfaceNbrs, junctionNbrs;
  std::vector<Index> slot(nv, kInvalid), movable;
  auto slotOf = [&](Index v) {
    if (slot[v] == kInvalid) {
      slot[v] = static_cast<Index>(movable.size());
      movable.push_back(v);
      surfaceNbrs.emplace_back();
      junctionNbrs.emplace_back();
    }
    return slot[v];
  };
  double lengthSum = 0;
  for (const Edge& e : edges) {
    lengthSum += norm(mesh.points[e.a] - mesh.points[e.b]);
    for (auto [v, w] : {std::pair{e.a, e.b}, std::pair{e.b, e.a}}) {
      if (v < mesh.inputPoints) continue;
      const Index s = slotOf(v);
      surfaceNbrs[s].push_back(w);
      if (e.faces >= 3) junctionNbrs[s].push_back(w);
    }
  }
  const double meanEdge = lengthSum / static_cast<double>(edges.size());
  const double minVolume = 1e-12 * meanEdge * meanEdge * meanEdge;
  std::vector<std::uint8_t> fixed(movable.size(), 0);
  for (Index s = 0; s < movable.size(); ++s)
    if (!junctionNbrs[s].empty()) {
      if (junctionNbrs[s].size() == 2)
        surfaceNbrs[s] = junctionNbrs[s];
      else
        fixed[s] = 1;
    }

  auto positiveAround = [&](Index v) {
    for (Index t : vertexTets.of(v))
      if (!(mesh.volume(t) > minVolume)) return false;
    return true;
  };
  Index iteration = 0;
  for (; iteration < static_cast<Index>(options.maxIterations); ++iteration) {
    double largest = 0;
    for (Index s = 0; s < movable.size(); ++s) {
      if (fixed[s]) continue;
      const Index v = movable[s];
      Vec3 mean{};
      for (Index w : surfaceNbrs[s]) mean += mesh.points[w];
      mean = mean / static_cast<double>(surfaceNbrs[s].size());
      const Vec3 from = mesh.points[v];
      Vec3 step = mean - from;
      for (int halving = 0; halving <= 4; ++halving, step *= 0.5) {
        mesh.points[v] = from + step;
        if (positiveAround(v)) break;
        mesh.points[v] = from;
      }
      largest = std::max(largest, norm(mesh.points[v] - from));
    }
    if (largest < options.tolerance * meanEdge) {
      ++iteration;
      break;
    }
  }
  return iteration;
}

}  // namespace sealdec
