// The regions R of the input surface (connected faces with one label, the small ones merged
// into a neighbour), their pieces in a sub-mesh, and the choice of the next cut: the
// concave boundary between two pieces with the smallest mean exterior dihedral angle α_ij
// (eq. 1, §3.2 of the paper).

#include "cut/regions.h"

#include <algorithm>
#include <numbers>
#include <sstream>
#include <tuple>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "util/disjoint_sets.h"

namespace sealdec {

void checkLabelCount(const TriMesh& surface, std::span<const std::int32_t> labels) {
  if (labels.size() == surface.faces.size()) return;
  std::ostringstream msg;
  msg << "the segmentation has " << labels.size() << " labels but the mesh has " << surface.faces.size() << " faces";
  throw Error(ErrorCode::InvalidArgument, msg.str());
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

namespace {

/// Merges every region smaller than `minArea` into the neighbour it shares the longest
/// boundary with, smallest first. Such regions cannot seed a cut; left alone, a thin
/// strip of them along a blended crease would stand between the two large regions whose
/// common boundary is the concave feature. Returns the number of regions merged away.
Index mergeSmallRegions(DecompositionProblem& p, double minArea) {
  const Index nr = static_cast<Index>(p.regionLabel.size());
  const TriMesh& surface = *p.surface;
  std::vector<std::vector<Index>> members(nr);
  for (Index f = 0; f < surface.numFaces(); ++f) members[p.faceRegion[f]].push_back(f);
  DisjointSets regions(nr);
  auto find = [&](Index r) { return regions.find(r); };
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
      if (length > bestLength) {
        best = shared[i].first;
        bestLength = length;
      }
      i = j;
    }
    regions.link(r, best);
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
  for (Index t = 0; t < p.tets.numTets(); ++t) {
    root.tets[t] = t;
    root.volume += p.tets.volume(t);
  }
  root.faces.resize(p.surface->faces.size());
  for (Index f = 0; f < p.surface->numFaces(); ++f) root.faces[f] = f;
  buildPieces(p, root);
  return root;
}

std::vector<CutChoice> seedBoundaries(const DecompositionProblem& p, const SubMesh& sub, double concavity,
                                      const std::function<double(Index edge)>& edgeValue) {
  const double limit = concavity > 0 ? concavity : p.cut.concavity;
  // Boundaries between the pieces of this sub-mesh, with the length-weighted mean of
  // the exterior dihedral angle (eq. 1).
  struct Sample {
    Index a, b;
    double angleLength, valueLength, length;
  };
  std::vector<Sample> samples;
  forEachSurfaceEdge(p, sub, [&](Index s, Index gs, int k) {
    const Index a = sub.facePiece[s], b = sub.facePiece[gs];
    if (a == b) return;
    const Index e = p.edges.faceEdges[3 * std::size_t{sub.faces[s]} + k];
    const double length = p.edgeLength[e];
    samples.push_back(
        {std::min(a, b), std::max(a, b), p.edgeAngle[e] * length, edgeValue ? edgeValue(e) * length : 0.0, length});
  });
  std::sort(samples.begin(), samples.end(),
            [](const Sample& x, const Sample& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  const bool free = p.cut.surfaceBoundary == SurfaceBoundary::Free;
  auto mayseed = [&](Index piece) {
    return sub.pieces[piece].area >= p.cut.minSeedAreaFraction * p.totalArea &&
           !p.regionOnCavity[sub.pieces[piece].region];
  };
  auto listed = [](const std::vector<std::array<Index, 2>>& pairs, Index ra, Index rb) {
    const std::array<Index, 2> key{std::min(ra, rb), std::max(ra, rb)};
    return std::find(pairs.begin(), pairs.end(), key) != pairs.end();
  };
  std::vector<CutChoice> boundaries;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    double angleLength = 0, valueLength = 0, length = 0;
    for (; j < samples.size() && samples[j].a == samples[i].a && samples[j].b == samples[i].b; ++j) {
      angleLength += samples[j].angleLength;
      valueLength += samples[j].valueLength;
      length += samples[j].length;
    }
    const Index a = samples[i].a, b = samples[i].b;
    i = j;
    if (length <= 0) continue;
    const double alpha = angleLength / length / std::numbers::pi;
    if (alpha >= limit || !mayseed(a) || !mayseed(b)) continue;
    const Index ra = sub.pieces[a].region, rb = sub.pieces[b].region;
    if (free && listed(sub.cutRegionPairs, ra, rb)) continue;
    if (sub.refuses(ra) || sub.refuses(rb)) continue;
    boundaries.push_back(CutChoice{a, b, alpha, valueLength / length});
  }
  return boundaries;
}

std::vector<CutChoice> concaveBoundaries(const DecompositionProblem& p, const SubMesh& sub, double concavity) {
  std::vector<CutChoice> boundaries = seedBoundaries(p, sub, concavity);
  std::sort(boundaries.begin(), boundaries.end(), [](const CutChoice& a, const CutChoice& b) {
    return std::tie(a.alpha, a.pieceA, a.pieceB) < std::tie(b.alpha, b.pieceA, b.pieceB);
  });
  return boundaries;
}

std::optional<CutChoice> chooseCut(const DecompositionProblem& p, const SubMesh& sub, double concavity) {
  const std::vector<CutChoice> boundaries = concaveBoundaries(p, sub, concavity);
  if (boundaries.empty()) return std::nullopt;
  return boundaries.front();
}

}  // namespace sealdec
