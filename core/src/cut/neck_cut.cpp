// Necks of a sub-mesh from the cross-section profiles of distance fields (neck_cut.h).

#include "cut/neck_cut.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "cut/distance_field.h"

namespace sealdec {
namespace {

/// The reached node farthest in `distance` (the smallest index among equals), or kInvalid.
Index farthest(const std::vector<double>& distance) {
  Index best = kInvalid;
  for (Index u = 0; u < distance.size(); ++u)
    if (std::isfinite(distance[u]) && (best == kInvalid || distance[u] > distance[best])) best = u;
  return best;
}

/// The most salient neck of one extremity's distance field, if one reaches options.saliency
/// (the nearest of equals).
std::optional<Neck> profileNeck(const DecompositionProblem& p, const SubMesh& sub, std::vector<double> level,
                                const NeckOptions& o, double minSideVolume) {
  const Index end = farthest(level);
  if (end == kInvalid || !(level[end] > 0)) return std::nullopt;
  const int bins = std::max(o.bins, 8);
  const double step = level[end] / bins;
  // The volume per distance step: the level sets' cross-section times the step.
  std::vector<double> volume(bins, 0.0);
  for (Index u = 0; u < sub.tets.size(); ++u)
    if (std::isfinite(level[u]))
      volume[std::min(bins - 1, static_cast<int>(level[u] / step))] += p.tets.volume(sub.tets[u]);
  // Smoothed once ([1 2 1] / 4), so that one step's noise makes no neck.
  std::vector<double> section(bins);
  for (int b = 0; b < bins; ++b)
    section[b] = (volume[std::max(b - 1, 0)] + 2 * volume[b] + volume[std::min(b + 1, bins - 1)]) / 4;
  std::vector<double> widestBefore(bins), widestAfter(bins), volumeBefore(bins);
  double widest = 0, total = 0;
  for (int b = 0; b < bins; ++b) {
    widestBefore[b] = widest;
    volumeBefore[b] = total;
    widest = std::max(widest, section[b]);
    total += volume[b];
  }
  widest = 0;
  for (int b = bins - 1; b >= 0; --b) {
    widestAfter[b] = widest;
    widest = std::max(widest, section[b]);
  }
  std::optional<Neck> neck;
  for (int b = 1; b + 1 < bins; ++b) {
    if (!(section[b] <= section[b - 1] && section[b] <= section[b + 1])) continue;
    const double narrower = std::min(widestBefore[b], widestAfter[b]);
    if (!(narrower > 0)) continue;
    const double saliency = 1 - section[b] / narrower;
    const double near = volumeBefore[b] + volume[b] / 2;
    if (saliency < o.saliency || (neck && saliency <= neck->saliency)) continue;
    if (near < minSideVolume || total - near < minSideVolume) continue;
    if (!neck) neck.emplace();
    neck->saliency = saliency;
    neck->low = (b + 0.5 - o.bandBins) * step;
    neck->high = (b + 0.5 + o.bandBins) * step;
  }
  if (neck) neck->level = std::move(level);
  return neck;
}

}  // namespace

std::vector<Neck> findNecks(const DecompositionProblem& p, const SubMesh& sub, const SubMeshArcs& adj,
                            const NeckOptions& o, double minSideVolume) {
  std::vector<Neck> necks;
  const Index n = static_cast<Index>(sub.tets.size());
  if (n < 16 || o.extremities <= 0 || !(o.saliency > 0)) return necks;
  // The extremities by farthest points: the first is the tet farthest (through the tets)
  // from the one nearest the part's centroid, each next one the farthest from all before.
  Vec3 centre{};
  double volume = 0;
  for (Index t : sub.tets) {
    const double v = p.tets.volume(t);
    centre += p.tets.centroid(t) * v;
    volume += v;
  }
  centre = centre / volume;
  Index start = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (Index u = 0; u < n; ++u) {
    const double d = squaredNorm(p.tets.centroid(sub.tets[u]) - centre);
    if (d < nearest) nearest = d, start = u;
  }
  std::vector<double> gap = distanceField(adj.start, adj.next, adj.length, {start}).distance;
  for (int i = 0; i < o.extremities; ++i) {
    const Index end = farthest(gap);
    if (end == kInvalid) break;
    std::vector<double> level = distanceField(adj.start, adj.next, adj.length, {end}).distance;
    for (Index u = 0; u < n; ++u) gap[u] = std::min(gap[u], level[u]);
    if (std::optional<Neck> neck = profileNeck(p, sub, std::move(level), o, minSideVolume))
      necks.push_back(std::move(*neck));
  }
  std::stable_sort(necks.begin(), necks.end(), [](const Neck& a, const Neck& b) { return a.saliency > b.saliency; });
  if (necks.size() > o.count) necks.resize(o.count);
  return necks;
}

CutResult cutAtNeck(const DecompositionProblem& p, const SubMesh& sub, const SubMeshArcs& adj, const Neck& neck) {
  std::vector<std::uint8_t> side(sub.tets.size());
  for (Index u = 0; u < sub.tets.size(); ++u)
    side[u] = neck.level[u] < neck.low ? 1 : neck.level[u] > neck.high ? 2 : 0;
  CutResult result = cutSubMeshByGraph(p, sub, buildSideCutGraph(p, sub, side, &adj));
  result.record.neck = true;
  result.record.alpha = result.perimeterAlpha;
  return result;
}

}  // namespace sealdec
