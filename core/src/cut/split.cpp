// One cut of a sub-mesh: its flow graph (cut_graph.cpp) solved by max-flow — exactly, or
// above CutOptions::exactCutTets by the multilevel banded cut (banded_cut.h) — the tets and
// input faces on either side of the cut made the two halves.

#include <algorithm>
#include <numbers>

#include "cut/banded_cut.h"
#include "cut/regions.h"
#include "util/disjoint_sets.h"
#include "decompose_steps.h"

namespace sealdec {

namespace {

/// The figures that rank a solved cut of a sub-mesh's graph (claimed): the sides'
/// volumes (in the halves, whose arrays stay empty), the cut's area and perimeter; the
/// sides themselves kept for buildHalves.
CutResult measureCut(const DecompositionProblem& p, const SubMesh& sub, CutSolution cut) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  auto local = [&](Index t) { return p.tetLocal[t]; };
  auto sourceSide = [&](Index u) { return cut.sourceSide[u] != 0; };
  CutResult result;
  double area = 0;
  for (Index u = 0; u < n; ++u) {
    const Index t = sub.tets[u];
    const bool source = sourceSide(u);
    (source ? result.source : result.sink).volume += T.volume(t);
    if (!source) continue;
    for (int k = 0; k < 4; ++k) {
      const Index v = T.neighbour(t, k);
      if (v != kInvalid && sub.contains(p, v) && !sourceSide(local(v))) area += T.faceArea(t, k);
    }
  }
  result.record.area = area;
  // Where the cut meets the surface: the edges between input faces on either side.
  double perimeter = 0, angleLength = 0;
  auto sourceFace = [&](Index f) { return sourceSide(local(T.faceTet[f])); };
  forEachSurfaceEdge(p, sub, [&](Index s, Index gs, int k) {
    if (sourceFace(sub.faces[s]) == sourceFace(sub.faces[gs])) return;
    const Index e = p.edges.faceEdges[3 * std::size_t{sub.faces[s]} + k];
    perimeter += p.edgeLength[e];
    angleLength += p.edgeAngle[e] * p.edgeLength[e];
  });
  result.record.perimeter = perimeter;
  result.perimeterAlpha = perimeter > 0 ? angleLength / perimeter / std::numbers::pi : 1.0;
  result.record.cost = cut.cost;
  result.record.banded = cut.banded;
  result.record.tets = n;
  result.record.depth = sub.depth;
  result.sourceSide = std::move(cut.sourceSide);
  result.refusedBefore = sub.refusedRegions.size();
  return result;
}

/// measureCut with the halves built.
CutResult splitSubMesh(const DecompositionProblem& p, const SubMesh& sub, CutSolution cut, const RunBoth& runBoth) {
  CutResult result = measureCut(p, sub, std::move(cut));
  buildHalves(p, sub, result, runBoth);
  return result;
}

CutSolution solveCut(const DecompositionProblem& p, CutGraph graph) {
  const bool banded = p.cut.exactCutTets > 0 && graph.nodes > p.cut.exactCutTets;
  return banded ? solveBandedCut(graph, bandedCutOptions(p.cut.exactCutTets)) : solveExactCut(std::move(graph));
}

}  // namespace

Index tetComponents(const DecompositionProblem& p, const SubMesh& sub, std::span<const std::uint8_t> side,
                    std::vector<Index>& component) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  DisjointSets sets(n);
  for (Index u = 0; u < n; ++u)
    for (int k = 0; k < 4; ++k) {
      const Index t = T.neighbour(sub.tets[u], k);
      if (t == kInvalid || !sub.contains(p, t)) continue;
      const Index v = p.tetLocal[t];
      if (v > u && (side.empty() || side[u] == side[v])) sets.unite(u, v);
    }
  return sets.numberSets(component);  // by smallest local tet
}

std::optional<CutResult> splitOffComponent(const DecompositionProblem& p, const SubMesh& sub, const RunBoth& runBoth) {
  sub.claim(p);
  std::vector<Index> component;
  if (tetComponents(p, sub, {}, component) < 2) return std::nullopt;
  CutSolution cut;
  cut.sourceSide.resize(component.size());
  for (std::size_t u = 0; u < component.size(); ++u) cut.sourceSide[u] = component[u] == 0;
  CutResult result = splitSubMesh(p, sub, std::move(cut), runBoth);
  result.record.regionA = result.record.regionB = -1;
  result.record.alpha = 1;
  result.record.convexity = true;
  return result;
}

CutResult cutSubMesh(const DecompositionProblem& p, const SubMesh& sub, const CutChoice& choice, const RunBoth& runBoth,
                     Halves halves, const SubMeshArcs* shared) {
  CutResult result = measureCut(p, sub, solveCut(p, buildCutGraph(p, sub, choice, runBoth, shared)));  // claims sub
  const Index ra = sub.pieces[choice.pieceA].region, rb = sub.pieces[choice.pieceB].region;
  result.cutRegions = {std::min(ra, rb), std::max(ra, rb)};
  result.record.regionA = p.regionLabel[ra];
  result.record.regionB = p.regionLabel[rb];
  result.record.alpha = choice.alpha;
  if (halves == Halves::Now) buildHalves(p, sub, result, runBoth);
  return result;
}

CutResult cutSubMeshByGraph(const DecompositionProblem& p, const SubMesh& sub, CutGraph graph) {
  CutResult result = measureCut(p, sub, solveExactCut(std::move(graph)));
  result.record.regionA = result.record.regionB = -1;
  return result;
}

void buildHalves(const DecompositionProblem& p, const SubMesh& sub, CutResult& result, const RunBoth& runBoth) {
  if (result.halvesBuilt) return;
  sub.claim(p);
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  auto sourceSide = [&](Index u) { return result.sourceSide[u] != 0; };
  for (SubMesh* half : {&result.source, &result.sink}) {
    half->depth = sub.depth + 1;
    half->cutRegionPairs = sub.cutRegionPairs;
    if (result.cutRegions[0] != kInvalid) half->cutRegionPairs.push_back(result.cutRegions);
    half->refusedRegions.assign(sub.refusedRegions.begin(),
                                sub.refusedRegions.begin() + std::min(result.refusedBefore, sub.refusedRegions.size()));
  }
  for (Index u = 0; u < n; ++u) (sourceSide(u) ? result.source : result.sink).tets.push_back(sub.tets[u]);
  for (Index f : sub.faces) (sourceSide(p.tetLocal[T.faceTet[f]]) ? result.source : result.sink).faces.push_back(f);
  runBoth([&] { buildPieces(p, result.source); }, [&] { buildPieces(p, result.sink); });
  result.sourceSide = {};
  result.halvesBuilt = true;
}

CutResult cutSubMeshAlongPlane(const DecompositionProblem& p, const SubMesh& sub, const CutPlane& plane,
                               const RunBoth& runBoth) {
  // Exact at any size: the banded cut coarsens along buildCutGraph's distance fields,
  // which this graph has not.
  CutResult result = splitSubMesh(p, sub, solveExactCut(buildPlaneCutGraph(p, sub, plane)), runBoth);  // claims sub
  result.record.regionA = result.record.regionB = -1;
  result.record.alpha = 1;
  result.record.convexity = true;
  return result;
}

}  // namespace sealdec
