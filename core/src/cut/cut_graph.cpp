// The flow graph of one cut (§3.3.1 of the paper, eq. 2–4, with the typo in eq. 3
// corrected: the sink's t-link of a fuzzy tet is d0 / (d0 + d1)).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cut/distance_field.h"
#include "cut/maxflow.h"
#include "cut/regions.h"
#include "decompose_steps.h"

namespace sealdec {
namespace {

void fillTetAdjacency(const DecompositionProblem& p, const SubMesh& sub, SubMeshArcs& adj) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  std::vector<Vec3> centroid(n);
  for (Index u = 0; u < n; ++u) centroid[u] = T.centroid(sub.tets[u]);
  adj.start.assign(std::size_t{n} + 1, 0);
  adj.next.reserve(4 * std::size_t{n});
  adj.length.reserve(4 * std::size_t{n});
  double sharedArea = 0;
  Index sharedFaces = 0;
  for (Index u = 0; u < n; ++u) {
    for (int k = 0; k < 4; ++k) {
      const Index t = T.neighbour(sub.tets[u], k);
      if (t == kInvalid || !sub.contains(p, t)) continue;
      const Index v = p.tetLocal[t];
      adj.next.push_back(v);
      adj.length.push_back(norm(centroid[v] - centroid[u]));
      if (v > u) {
        sharedArea += T.faceArea(sub.tets[u], k);
        ++sharedFaces;
      }
    }
    adj.start[u + 1] = static_cast<Index>(adj.next.size());
  }
  if (sharedFaces) adj.meanSharedArea = sharedArea / sharedFaces;
}

/// The free rule's price of cutting the surface across edge e.
double surfaceEdgeCapacity(const DecompositionProblem& p, Index e) {
  const double pi = std::numbers::pi, c0 = p.cut.surfaceEdgeSpread;
  const double shape = std::clamp((p.edgeAngle[e] - pi * (1 - c0)) / (pi * c0), p.cut.surfaceEdgeFloor, 1.0);
  return p.cut.surfaceEdgeWeight * (p.cut.lambda / 2) * (p.edgeLength[e] / p.meanEdgeLength) * shape;
}

/// Appends eq. 2's E1 arcs of a claimed sub-mesh (one per triangle two of its tets share,
/// λ·a/(a + mean shared area) both ways); returns their summed capacity.
double appendSharedFaceArcs(const DecompositionProblem& p, const SubMesh& sub, double meanShared,
                            std::vector<FlowEdge>& arcs) {
  const TetMesh& T = p.tets;
  double sum = 0;
  for (Index u = 0; u < sub.tets.size(); ++u) {
    for (int k = 0; k < 4; ++k) {
      const Index t = T.neighbour(sub.tets[u], k);
      if (t == kInvalid || !sub.contains(p, t) || p.tetLocal[t] < u) continue;
      const double a = T.faceArea(sub.tets[u], k);
      const double c = p.cut.lambda * a / (a + meanShared);
      arcs.push_back({u, p.tetLocal[t], c, c});
      sum += 2 * c;
    }
  }
  return sum;
}

}  // namespace

SubMeshArcs subMeshArcs(const DecompositionProblem& p, const SubMesh& sub) {
  sub.claim(p);
  SubMeshArcs arcs;
  fillTetAdjacency(p, sub, arcs);
  arcs.sharedFaceArcs.reserve(2 * sub.tets.size() + sub.faces.size());
  arcs.sharedFaceSum = appendSharedFaceArcs(p, sub, arcs.meanSharedArea, arcs.sharedFaceArcs);
  return arcs;
}

CutGraph buildCutGraph(const DecompositionProblem& p, const SubMesh& sub, const CutChoice& choice,
                       const RunBoth& runBoth, const SubMeshArcs* shared) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  // With shared arcs the sub-mesh is claimed already (subMeshArcs), and the cuts of one
  // part that run concurrently only read the claim.
  if (!shared) sub.claim(p);
  auto local = [&](Index t) { return p.tetLocal[t]; };
  CutGraph graph;
  graph.nodes = n;

  // Seeds: the tets holding the faces of the two seed pieces.
  std::vector<std::uint8_t> seed(n, 0);  // 1 = N0 (source), 2 = N1 (sink)
  std::vector<Index> sources, sinks;
  for (Index s = 0; s < sub.faces.size(); ++s) {
    const Index piece = sub.facePiece[s];
    if (piece != choice.pieceA && piece != choice.pieceB) continue;
    const Index u = local(T.faceTet[sub.faces[s]]);
    seed[u] = piece == choice.pieceA ? 1 : 2;
    (piece == choice.pieceA ? sources : sinks).push_back(u);
  }
  DistanceField field0, field1;
  std::optional<SubMeshArcs> own;
  if (!shared) own = subMeshArcs(p, sub);
  const SubMeshArcs& adj = shared ? *shared : *own;
  runBoth([&] { field0 = distanceField(adj.start, adj.next, adj.length, sources); },
          [&] { field1 = distanceField(adj.start, adj.next, adj.length, sinks); });

  // Arcs between tets: E1 (shared triangles), E3 (surface tets tied within a region) and,
  // for the free rule, priced surface edges. ∞ is a capacity above the sum of all
  // finite ones, patched in once that sum is known.
  std::vector<FlowEdge>& arcs = graph.arcs;
  if (own) {
    arcs = std::move(own->sharedFaceArcs);
    own.reset();
  } else {
    arcs.reserve(shared->sharedFaceArcs.size() + sub.faces.size());
    arcs = shared->sharedFaceArcs;
  }
  std::vector<std::array<Index, 2>> infinite;
  double finiteSum = adj.sharedFaceSum;
  const bool free = p.cut.surfaceBoundary == SurfaceBoundary::Free;
  forEachSurfaceEdge(p, sub, [&](Index s, Index gs, int k) {
    const Index f = sub.faces[s], g = sub.faces[gs];
    const Index u = local(T.faceTet[f]), v = local(T.faceTet[g]);
    const Index pf = sub.facePiece[s], pg = sub.facePiece[gs];
    bool tie;
    if (!free)
      tie = p.faceRegion[f] == p.faceRegion[g];
    else
      tie = pf == pg && (pf == choice.pieceA || pf == choice.pieceB);
    if (tie) {
      infinite.push_back({u, v});
    } else if (free && p.cut.surfaceEdgeWeight > 0) {
      const double w = surfaceEdgeCapacity(p, p.edges.faceEdges[3 * std::size_t{f} + k]);
      arcs.push_back({u, v, w, w});
      finiteSum += 2 * w;
    }
  });
  graph.terminals.resize(n);
  for (Index u = 0; u < n; ++u) {
    if (seed[u]) continue;
    const double a = field0.distance[u], b = field1.distance[u];
    if (std::isinf(a) && std::isinf(b))
      graph.terminals[u] = {0.5, 0.5};
    else if (std::isinf(a))
      graph.terminals[u] = {0, 1};
    else if (std::isinf(b))
      graph.terminals[u] = {1, 0};
    else
      graph.terminals[u] = {b / (a + b), a / (a + b)};
    finiteSum += 1;
  }
  const double inf = 2 * finiteSum + 1;
  for (const auto& [u, v] : infinite) arcs.push_back({u, v, inf, inf});
  for (Index u = 0; u < n; ++u) {
    if (seed[u] == 1)
      graph.terminals[u] = {inf, 0};
    else if (seed[u] == 2)
      graph.terminals[u] = {0, inf};
  }
  graph.towardSink = std::move(field1.distance);
  graph.towardSource = std::move(field0.distance);
  graph.sinkOrder = std::move(field1.order);
  graph.sourceOrder = std::move(field0.order);
  return graph;
}

CutGraph buildSideCutGraph(const DecompositionProblem& p, const SubMesh& sub, std::span<const std::uint8_t> side,
                           const SubMeshArcs* shared) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  if (!shared) sub.claim(p);
  auto local = [&](Index t) { return p.tetLocal[t]; };
  CutGraph graph;
  graph.nodes = n;
  double finiteSum = 0;
  if (shared) {
    graph.arcs = shared->sharedFaceArcs;
    finiteSum = shared->sharedFaceSum;
  } else {
    double meanShared = 0;
    Index count = 0;
    for (Index u = 0; u < n; ++u)
      for (int k = 0; k < 4; ++k) {
        const Index t = T.neighbour(sub.tets[u], k);
        if (t == kInvalid || !sub.contains(p, t) || local(t) < u) continue;
        meanShared += T.faceArea(sub.tets[u], k);
        ++count;
      }
    if (count) meanShared /= count;
    finiteSum = appendSharedFaceArcs(p, sub, meanShared, graph.arcs);
  }
  if (p.cut.surfaceBoundary == SurfaceBoundary::Free && p.cut.surfaceEdgeWeight > 0)
    forEachSurfaceEdge(p, sub, [&](Index s, Index gs, int k) {
      const Index u = local(T.faceTet[sub.faces[s]]), v = local(T.faceTet[sub.faces[gs]]);
      const double w = surfaceEdgeCapacity(p, p.edges.faceEdges[3 * std::size_t{sub.faces[s]} + k]);
      graph.arcs.push_back({u, v, w, w});
      finiteSum += 2 * w;
    });
  const double inf = 2 * finiteSum + 1;
  graph.terminals.resize(n);
  for (Index u = 0; u < n; ++u)
    graph.terminals[u] = side[u] == 1   ? std::array<double, 2>{inf, 0}
                         : side[u] == 2 ? std::array<double, 2>{0, inf}
                                        : std::array<double, 2>{0, 0};
  return graph;
}

CutGraph buildPlaneCutGraph(const DecompositionProblem& p, const SubMesh& sub, const CutPlane& plane) {
  sub.claim(p);
  // Tets beyond the band are tied to their side; those inside it are free, so the cut is
  // the least costly surface (eq. 2's E1 terms and the priced surface edges) in the band.
  std::vector<std::uint8_t> side(sub.tets.size(), 0);  // 1 = source, 2 = sink, 0 = in the band
  for (Index u = 0; u < sub.tets.size(); ++u) {
    const double s = dot(plane.normal, p.tets.centroid(sub.tets[u])) - plane.offset;
    side[u] = s < -plane.band ? 1 : s > plane.band ? 2 : 0;
  }
  return buildSideCutGraph(p, sub, side);
}

MaxFlow toMaxFlow(CutGraph graph) {
  MaxFlow flow(graph.nodes);
  flow.addEdges(std::move(graph.arcs));
  for (Index u = 0; u < graph.nodes; ++u) flow.addTerminal(u, graph.terminals[u][0], graph.terminals[u][1]);
  flow.setHints(std::move(graph.towardSink), std::move(graph.towardSource), std::move(graph.sinkOrder),
                std::move(graph.sourceOrder));
  return flow;
}

}  // namespace sealdec
