// Preparing a decomposition and cutting one sub-mesh (§3.2 and §3.3.1 of the paper, with
// the typo in eq. 3 corrected: the sink's t-link of a fuzzy tet is d0 / (d0 + d1)).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>

#include "decompose_steps.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "cut/maxflow.h"
#include "util/timing.h"

namespace sealdec {

void runBothInOrder(const std::function<void()>& a, const std::function<void()>& b) {
  a();
  b();
}

void forEachInOrder(Index n, const std::function<void(Index)>& body) {
  for (Index i = 0; i < n; ++i) body(i);
}

// tetLocal entries are written only by the sub-mesh holding the tet, but a sub-mesh also
// reads the entries of neighbouring tets that another live sub-mesh may be writing:
// relaxed atomic access makes those reads well defined, and contains() is exact whatever
// value it reads.
void SubMesh::claim(const DecompositionProblem& problem) const {
  for (Index i = 0; i < tets.size(); ++i) std::atomic_ref<Index>(problem.tetLocal[tets[i]]).store(i, std::memory_order_relaxed);
}

namespace {

void checkOptions(const DecomposeOptions& options) {
  const CutOptions& c = options.cut;
  auto fail = [](const std::string& what) { throw Error(ErrorCode::InvalidArgument, what); };
  if (!(c.lambda >= 0)) fail("lambda must be >= 0");
  if (!(c.concavity > 0 && c.concavity < 2)) fail("concavity must lie in (0, 2) (units of pi)");
  if (!(c.surfaceEdgeWeight >= 0)) fail("the surface edge weight must be >= 0");
  if (!(c.surfaceEdgeSpread > 0 && c.surfaceEdgeSpread <= 1)) fail("the surface edge spread must lie in (0, 1]");
  if (!(c.surfaceEdgeFloor > 0 && c.surfaceEdgeFloor <= 1)) fail("the surface edge floor must lie in (0, 1]");
  if (!(c.minSeedAreaFraction >= 0 && c.minSeedAreaFraction < 1)) fail("the minimum seed area must lie in [0, 1)");
  if (!(options.tet.quality >= 0) || !(options.tet.maxVolume >= 0)) fail("tet quality and maximum volume must be >= 0");
  if (!(options.smooth.tolerance > 0) || options.smooth.maxIterations < 0) fail("smoothing tolerance must be > 0");
}

void checkLabelCount(const TriMesh& surface, std::span<const std::int32_t> labels) {
  if (labels.size() == surface.faces.size()) return;
  std::ostringstream msg;
  msg << "the segmentation has " << labels.size() << " labels but the mesh has " << surface.faces.size() << " faces";
  throw Error(ErrorCode::InvalidArgument, msg.str());
}

/// Index of face f in a sub-mesh's face list (which is sorted), or kInvalid.
Index faceSlot(const SubMesh& sub, Index f) {
  const auto it = std::lower_bound(sub.faces.begin(), sub.faces.end(), f);
  return it != sub.faces.end() && *it == f ? static_cast<Index>(it - sub.faces.begin()) : kInvalid;
}

/// Groups a sub-mesh's faces into connected pieces of input regions, numbered by their
/// smallest face.
void buildPieces(const DecompositionProblem& p, SubMesh& sub) {
  const Index nf = static_cast<Index>(sub.faces.size());
  sub.facePiece.assign(nf, kInvalid);
  sub.pieces.clear();
  std::vector<Index> stack;
  std::vector<Index> pieceFaces;
  for (Index s = 0; s < nf; ++s) {
    if (sub.facePiece[s] != kInvalid) continue;
    const Index piece = static_cast<Index>(sub.pieces.size());
    const Index region = p.faceRegion[sub.faces[s]];
    RegionPiece rp{region, 0, true};
    Index count = 0;
    sub.facePiece[s] = piece;
    stack.push_back(s);
    while (!stack.empty()) {
      const Index slot = stack.back();
      stack.pop_back();
      const Index f = sub.faces[slot];
      rp.area += p.faceArea[f];
      ++count;
      for (int k = 0; k < 3; ++k) {
        const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
        if (g == kInvalid || p.faceRegion[g] != region) continue;
        const Index gs = faceSlot(sub, g);
        if (gs == kInvalid || sub.facePiece[gs] != kInvalid) continue;
        sub.facePiece[gs] = piece;
        stack.push_back(gs);
      }
    }
    rp.whole = count == p.regionFaceCount[region];
    sub.pieces.push_back(rp);
  }
}

/// A distance field and the nodes in the order Dijkstra settled them (ascending
/// distance; unreached nodes are left out).
struct DistanceField {
  std::vector<double> distance;
  std::vector<Index> order;
};

/// Multi-source Dijkstra over the tets of a sub-mesh, edges weighted by the distance
/// between tet centroids (the paper's d(u, N)).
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

/// Merges every region smaller than `minArea` into the neighbour it shares the longest
/// boundary with, smallest first. Such regions cannot seed a cut; left alone, a thin
/// strip of them along a blended crease would stand between the two large regions whose
/// common boundary is the concave feature. Returns the number of regions merged away.
Index mergeSmallRegions(DecompositionProblem& p, double minArea) {
  const Index nr = static_cast<Index>(p.regionLabel.size());
  const TriMesh& surface = *p.surface;
  std::vector<std::vector<Index>> members(nr);
  for (Index f = 0; f < surface.numFaces(); ++f) members[p.faceRegion[f]].push_back(f);
  std::vector<Index> root(nr);
  for (Index r = 0; r < nr; ++r) root[r] = r;
  auto find = [&](Index r) {
    while (root[r] != r) r = root[r] = root[root[r]];
    return r;
  };
  std::vector<double> area(p.regionArea);
  std::vector<Index> order(nr);
  for (Index r = 0; r < nr; ++r) order[r] = r;
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return area[a] < area[b]; });
  Index merged = 0;
  std::vector<std::pair<Index, double>> shared;
  for (Index r : order) {
    if (find(r) != r || area[r] >= minArea) continue;
    shared.clear();
    for (Index f : members[r])
      for (int k = 0; k < 3; ++k) {
        const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
        if (g == kInvalid) continue;
        const Index q = find(p.faceRegion[g]);
        if (q == r) continue;
        shared.push_back({q, p.edgeLength[p.edges.faceEdges[3 * std::size_t{f} + k]]});
      }
    if (shared.empty()) continue;  // a whole component: nothing to merge into
    std::sort(shared.begin(), shared.end());
    Index best = kInvalid;
    double bestLength = -1;
    for (std::size_t i = 0; i < shared.size();) {
      double length = 0;
      std::size_t j = i;
      for (; j < shared.size() && shared[j].first == shared[i].first; ++j) length += shared[j].second;
      if (length > bestLength) best = shared[i].first, bestLength = length;
      i = j;
    }
    root[r] = best;
    area[best] += area[r];
    members[best].insert(members[best].end(), members[r].begin(), members[r].end());
    members[r].clear();
    ++merged;
  }
  if (merged == 0) return 0;
  // Renumber the surviving regions by their smallest face.
  std::vector<Index> renumber(nr, kInvalid);
  std::vector<std::int32_t> labels;
  std::vector<double> areas;
  for (Index f = 0; f < surface.numFaces(); ++f) {
    const Index q = find(p.faceRegion[f]);
    if (renumber[q] == kInvalid) {
      renumber[q] = static_cast<Index>(labels.size());
      labels.push_back(p.regionLabel[q]);
      areas.push_back(area[q]);
    }
    p.faceRegion[f] = renumber[q];
  }
  p.regionLabel = std::move(labels);
  p.regionArea = std::move(areas);
  return merged;
}

}  // namespace

std::unique_ptr<DecompositionProblem> prepareProblem(const TriMesh& surface, std::span<const std::int32_t> labels,
                                                     const DecomposeOptions& options, DecomposeStats& stats) {
  checkOptions(options);
  checkLabelCount(surface, labels);  // before TetGen, not only in setRegions after it
  std::unique_ptr<DecompositionProblem> problem = prepareSolid(surface, options, stats);
  setRegions(*problem, labels, stats);
  return problem;
}

std::unique_ptr<DecompositionProblem> prepareSolid(const TriMesh& surface, const DecomposeOptions& options,
                                                   DecomposeStats& stats) {
  checkOptions(options);
  auto start = std::chrono::steady_clock::now();
  stats.surfaceChecked = !(options.checked && options.checked->matches(surface));
  if (stats.surfaceChecked) checkSurface(surface);
  stats.seconds.check = secondsSince(start);

  auto problem = std::make_unique<DecompositionProblem>();
  DecompositionProblem& p = *problem;
  p.surface = &surface;
  p.cut = options.cut;
  stats.inputFaces = surface.numFaces();

  start = std::chrono::steady_clock::now();
  p.tets = tetrahedralize(surface, options.tet, options.cancel);
  stats.tetgenTets = p.tets.numTets();
  stats.splitTets = splitMultiSurfaceTets(p.tets);
  stats.tets = p.tets.numTets();
  stats.seconds.tetrahedralize = secondsSince(start);

  start = std::chrono::steady_clock::now();
  p.tetLocal = std::make_unique<Index[]>(p.tets.numTets());
  p.edges = buildEdgeTable(surface);
  p.faceNeighbours = faceNeighbours(p.edges);
  p.faceArea = faceAreas(surface);
  for (double a : p.faceArea) p.totalArea += a;

  const Index ne = p.edges.numEdges();
  p.edgeAngle.resize(ne);
  p.edgeLength.resize(ne);
  double lengthSum = 0;
  for (Index e = 0; e < ne; ++e) {
    const Index f0 = p.edges.edgeFaces[p.edges.faceOffsets[e]];
    const Index f1 = p.edges.edgeFaces[p.edges.faceOffsets[e] + 1];
    const Triangle& t = surface.faces[f0];
    int k = 0;
    while (p.edges.faceEdges[3 * std::size_t{f0} + k] != e) ++k;
    const Vec3 a = surface.points[t[k]], b = surface.points[t[(k + 1) % 3]];
    p.edgeAngle[e] = exteriorDihedralAngle(a, b, faceNormal(surface, f0), faceNormal(surface, f1));
    p.edgeLength[e] = norm(b - a);
    lengthSum += p.edgeLength[e];
  }
  p.meanEdgeLength = ne ? lengthSum / ne : 0;
  return problem;
}

void setRegions(DecompositionProblem& p, std::span<const std::int32_t> labels, DecomposeStats& stats) {
  const TriMesh& surface = *p.surface;
  checkLabelCount(surface, labels);
  // Regions: connected sets of faces with one label, numbered by their smallest face.
  const Index nf = surface.numFaces();
  p.faceRegion.assign(nf, kInvalid);
  std::vector<Index> stack;
  for (Index s = 0; s < nf; ++s) {
    if (p.faceRegion[s] != kInvalid) continue;
    const Index region = static_cast<Index>(p.regionLabel.size());
    p.regionLabel.push_back(labels[s]);
    p.regionArea.push_back(0);
    p.faceRegion[s] = region;
    stack.push_back(s);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      p.regionArea[region] += p.faceArea[f];
      for (int k = 0; k < 3; ++k) {
        const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
        if (g != kInvalid && p.faceRegion[g] == kInvalid && labels[g] == labels[s]) {
          p.faceRegion[g] = region;
          stack.push_back(g);
        }
      }
    }
  }
  stats.mergedRegions = mergeSmallRegions(p, p.cut.minSeedAreaFraction * p.totalArea);
  stats.regions = static_cast<Index>(p.regionLabel.size());
  p.regionFaceCount.assign(p.regionLabel.size(), 0);
  for (Index r : p.faceRegion) ++p.regionFaceCount[r];
  // A region is face-connected, so it lies on one shell of the surface.
  p.regionOnCavity.assign(p.regionLabel.size(), 0);
  Index shells = 0;
  const std::vector<Index> shellOf = faceComponents(surface, p.edges, &shells);
  if (shells < 2) return;
  const std::vector<double> shellVolume = signedVolumes(surface, shellOf, shells);
  for (Index f = 0; f < nf; ++f)
    if (shellVolume[shellOf[f]] < 0) p.regionOnCavity[p.faceRegion[f]] = 1;
}

SubMesh rootSubMesh(const DecompositionProblem& p) {
  SubMesh root;
  root.tets.resize(p.tets.numTets());
  for (Index t = 0; t < p.tets.numTets(); ++t) root.tets[t] = t;
  root.faces.resize(p.surface->faces.size());
  for (Index f = 0; f < p.surface->numFaces(); ++f) root.faces[f] = f;
  buildPieces(p, root);
  return root;
}

std::optional<CutChoice> chooseCut(const DecompositionProblem& p, const SubMesh& sub) {
  // Boundaries between the pieces of this sub-mesh, with the length-weighted mean of
  // the exterior dihedral angle (eq. 1).
  struct Sample {
    Index a, b;
    double angleLength, length;
  };
  std::vector<Sample> samples;
  for (Index s = 0; s < sub.faces.size(); ++s) {
    const Index f = sub.faces[s];
    for (int k = 0; k < 3; ++k) {
      const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
      if (g == kInvalid || g < f) continue;
      const Index gs = faceSlot(sub, g);
      if (gs == kInvalid) continue;
      const Index a = sub.facePiece[s], b = sub.facePiece[gs];
      if (a == b) continue;
      const Index e = p.edges.faceEdges[3 * std::size_t{f} + k];
      samples.push_back({std::min(a, b), std::max(a, b), p.edgeAngle[e] * p.edgeLength[e], p.edgeLength[e]});
    }
  }
  std::sort(samples.begin(), samples.end(), [](const Sample& x, const Sample& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  const bool free = p.cut.surfaceBoundary == SurfaceBoundary::Free;
  auto mayseed = [&](Index piece) {
    return sub.pieces[piece].area >= p.cut.minSeedAreaFraction * p.totalArea && !p.regionOnCavity[sub.pieces[piece].region];
  };
  auto cutBefore = [&](Index ra, Index rb) {
    const std::array<Index, 2> key{std::min(ra, rb), std::max(ra, rb)};
    return std::find(sub.cutRegionPairs.begin(), sub.cutRegionPairs.end(), key) != sub.cutRegionPairs.end();
  };
  std::optional<CutChoice> best;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    double angleLength = 0, length = 0;
    for (; j < samples.size() && samples[j].a == samples[i].a && samples[j].b == samples[i].b; ++j)
      angleLength += samples[j].angleLength, length += samples[j].length;
    const Index a = samples[i].a, b = samples[i].b;
    i = j;
    if (length <= 0) continue;
    const double alpha = angleLength / length / std::numbers::pi;
    if (alpha >= p.cut.concavity || !mayseed(a) || !mayseed(b)) continue;
    if (free && cutBefore(sub.pieces[a].region, sub.pieces[b].region)) continue;
    if (!best || alpha < best->alpha) best = CutChoice{a, b, alpha};
  }
  return best;
}

namespace {

/// Tet adjacency inside a sub-mesh (CSR over local indices), with centroid distances for
/// Dijkstra and the mean area of the triangles its tets share (eq. 4's normalizer).
struct TetAdjacency {
  std::vector<Index> start, next;
  std::vector<double> length;
  double meanSharedArea = 1;
};

TetAdjacency tetAdjacency(const DecompositionProblem& p, const SubMesh& sub) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  std::vector<Vec3> centroid(n);
  for (Index u = 0; u < n; ++u) centroid[u] = T.centroid(sub.tets[u]);
  TetAdjacency adj;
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
      if (v > u) sharedArea += T.faceArea(sub.tets[u], k), ++sharedFaces;
    }
    adj.start[u + 1] = static_cast<Index>(adj.next.size());
  }
  if (sharedFaces) adj.meanSharedArea = sharedArea / sharedFaces;
  return adj;
}

/// The free rule's price of cutting the surface across edge e.
double surfaceEdgeCapacity(const DecompositionProblem& p, Index e) {
  const double pi = std::numbers::pi, c0 = p.cut.surfaceEdgeSpread;
  const double shape = std::clamp((p.edgeAngle[e] - pi * (1 - c0)) / (pi * c0), p.cut.surfaceEdgeFloor, 1.0);
  return p.cut.surfaceEdgeWeight * (p.cut.lambda / 2) * (p.edgeLength[e] / p.meanEdgeLength) * shape;
}

}  // namespace

CutGraph buildCutGraph(const DecompositionProblem& p, const SubMesh& sub, const CutChoice& choice,
                       const RunBoth& runBoth) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  sub.claim(p);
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
  double meanShared = 1;
  {
    const TetAdjacency adj = tetAdjacency(p, sub);
    meanShared = adj.meanSharedArea;
    runBoth([&] { field0 = distanceField(adj.start, adj.next, adj.length, sources); },
            [&] { field1 = distanceField(adj.start, adj.next, adj.length, sinks); });
  }

  // Arcs between tets: E1 (shared triangles), E3 (surface tets tied within a region) and,
  // for the free rule, priced surface edges. ∞ is a capacity above the sum of all
  // finite ones, patched in once that sum is known.
  std::vector<FlowEdge>& arcs = graph.arcs;
  arcs.reserve(2 * std::size_t{n} + sub.faces.size());
  std::vector<std::array<Index, 2>> infinite;
  double finiteSum = 0;
  const double lambda = p.cut.lambda;
  for (Index u = 0; u < n; ++u) {
    for (int k = 0; k < 4; ++k) {
      const Index t = T.neighbour(sub.tets[u], k);
      if (t == kInvalid || !sub.contains(p, t) || local(t) < u) continue;
      const double a = T.faceArea(sub.tets[u], k);
      const double c = lambda * a / (a + meanShared);
      arcs.push_back({u, local(t), c, c});
      finiteSum += 2 * c;
    }
  }
  const bool free = p.cut.surfaceBoundary == SurfaceBoundary::Free;
  for (Index s = 0; s < sub.faces.size(); ++s) {
    const Index f = sub.faces[s];
    for (int k = 0; k < 3; ++k) {
      const Index g = p.faceNeighbours[3 * std::size_t{f} + k];
      if (g == kInvalid || g < f) continue;
      const Index gs = faceSlot(sub, g);
      if (gs == kInvalid) continue;
      const Index u = local(T.faceTet[f]), v = local(T.faceTet[g]);
      const Index pf = sub.facePiece[s], pg = sub.facePiece[gs];
      bool tie;
      if (!free) tie = p.faceRegion[f] == p.faceRegion[g];
      else tie = pf == pg && (pf == choice.pieceA || pf == choice.pieceB);
      if (tie) {
        infinite.push_back({u, v});
      } else if (free && p.cut.surfaceEdgeWeight > 0) {
        const double w = surfaceEdgeCapacity(p, p.edges.faceEdges[3 * std::size_t{f} + k]);
        arcs.push_back({u, v, w, w});
        finiteSum += 2 * w;
      }
    }
  }
  graph.terminals.resize(n);
  for (Index u = 0; u < n; ++u) {
    if (seed[u]) continue;
    const double a = field0.distance[u], b = field1.distance[u];
    if (std::isinf(a) && std::isinf(b)) graph.terminals[u] = {0.5, 0.5};
    else if (std::isinf(a)) graph.terminals[u] = {0, 1};
    else if (std::isinf(b)) graph.terminals[u] = {1, 0};
    else graph.terminals[u] = {b / (a + b), a / (a + b)};
    finiteSum += 1;
  }
  const double inf = 2 * finiteSum + 1;
  for (const auto& [u, v] : infinite) arcs.push_back({u, v, inf, inf});
  for (Index u = 0; u < n; ++u) {
    if (seed[u] == 1) graph.terminals[u] = {inf, 0};
    else if (seed[u] == 2) graph.terminals[u] = {0, inf};
  }
  graph.towardSink = std::move(field1.distance);
  graph.towardSource = std::move(field0.distance);
  graph.sinkOrder = std::move(field1.order);
  graph.sourceOrder = std::move(field0.order);
  return graph;
}

MaxFlow toMaxFlow(CutGraph graph) {
  MaxFlow flow(graph.nodes);
  flow.addEdges(std::move(graph.arcs));
  for (Index u = 0; u < graph.nodes; ++u) flow.addTerminal(u, graph.terminals[u][0], graph.terminals[u][1]);
  flow.setHints(std::move(graph.towardSink), std::move(graph.towardSource), std::move(graph.sinkOrder),
                std::move(graph.sourceOrder));
  return flow;
}

CutResult cutSubMesh(const DecompositionProblem& p, const SubMesh& sub, const CutChoice& choice, const RunBoth& runBoth) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  MaxFlow flow = toMaxFlow(buildCutGraph(p, sub, choice, runBoth));  // claims sub: local() below
  auto local = [&](Index t) { return p.tetLocal[t]; };
  const double cost = flow.solve();

  CutResult result;
  for (SubMesh* half : {&result.source, &result.sink}) {
    half->depth = sub.depth + 1;
    half->cutRegionPairs = sub.cutRegionPairs;
    const Index ra = sub.pieces[choice.pieceA].region, rb = sub.pieces[choice.pieceB].region;
    half->cutRegionPairs.push_back({std::min(ra, rb), std::max(ra, rb)});
  }
  for (Index u = 0; u < n; ++u) (flow.sourceSide(u) ? result.source : result.sink).tets.push_back(sub.tets[u]);
  for (Index f : sub.faces) (flow.sourceSide(local(T.faceTet[f])) ? result.source : result.sink).faces.push_back(f);
  runBoth([&] { buildPieces(p, result.source); }, [&] { buildPieces(p, result.sink); });
  result.record.regionA = p.regionLabel[sub.pieces[choice.pieceA].region];
  result.record.regionB = p.regionLabel[sub.pieces[choice.pieceB].region];
  result.record.alpha = choice.alpha;
  result.record.cost = cost;
  result.record.tets = n;
  result.record.depth = sub.depth;
  return result;
}

}  // namespace sealdec
