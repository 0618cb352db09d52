// One cut of a sub-mesh: its flow graph (cut_graph.cpp) solved by max-flow — exactly, or
// above CutOptions::exactCutTets by the multilevel banded cut (banded_cut.h) — the tets and
// input faces on either side of the cut made the two halves.

#include <algorithm>

#include "cut/banded_cut.h"
#include "cut/regions.h"
#include "decompose_steps.h"

namespace sealdec {

CutResult cutSubMesh(const DecompositionProblem& p, const SubMesh& sub, const CutChoice& choice,
                     const RunBoth& runBoth) {
  const TetMesh& T = p.tets;
  const Index n = static_cast<Index>(sub.tets.size());
  CutGraph graph = buildCutGraph(p, sub, choice, runBoth);  // claims sub: local() below
  auto local = [&](Index t) { return p.tetLocal[t]; };
  const bool banded = p.cut.exactCutTets > 0 && n > p.cut.exactCutTets;
  const CutSolution cut =
      banded ? solveBandedCut(graph, bandedCutOptions(p.cut.exactCutTets)) : solveExactCut(std::move(graph));
  auto sourceSide = [&](Index u) { return cut.sourceSide[u] != 0; };

  CutResult result;
  for (SubMesh* half : {&result.source, &result.sink}) {
    half->depth = sub.depth + 1;
    half->cutRegionPairs = sub.cutRegionPairs;
    half->refusedRegions = sub.refusedRegions;
    const Index ra = sub.pieces[choice.pieceA].region, rb = sub.pieces[choice.pieceB].region;
    half->cutRegionPairs.push_back({std::min(ra, rb), std::max(ra, rb)});
  }
  for (Index u = 0; u < n; ++u) (sourceSide(u) ? result.source : result.sink).tets.push_back(sub.tets[u]);
  for (Index f : sub.faces) (sourceSide(local(T.faceTet[f])) ? result.source : result.sink).faces.push_back(f);
  runBoth([&] { buildPieces(p, result.source); }, [&] { buildPieces(p, result.sink); });
  // The sides' volumes and the cut's area, which rank the cut among all candidates.
  double area = 0;
  for (SubMesh* half : {&result.source, &result.sink}) half->volume = 0;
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
  double perimeter = 0;
  auto sourceFace = [&](Index f) { return sourceSide(local(T.faceTet[f])); };
  forEachSurfaceEdge(p, sub, [&](Index s, Index gs, int k) {
    if (sourceFace(sub.faces[s]) != sourceFace(sub.faces[gs]))
      perimeter += p.edgeLength[p.edges.faceEdges[3 * std::size_t{sub.faces[s]} + k]];
  });
  result.record.perimeter = perimeter;
  result.record.regionA = p.regionLabel[sub.pieces[choice.pieceA].region];
  result.record.regionB = p.regionLabel[sub.pieces[choice.pieceB].region];
  result.record.alpha = choice.alpha;
  result.record.cost = cut.cost;
  result.record.banded = cut.banded;
  result.record.tets = n;
  result.record.depth = sub.depth;
  return result;
}

}  // namespace sealdec
