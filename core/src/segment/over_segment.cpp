// Over-segmentation of a labelled surface (segment.h): ground-truth labels split into patches,
// as the regions of a decomposition whose parts should follow the labels.

#include <algorithm>
#include <map>
#include <numeric>
#include <string>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/segment.h"
#include "sealdec/topology.h"
#include "util/disjoint_sets.h"

namespace sealdec {

namespace {

/// Spherical k-means of the faces' unit normals, area weighted, with farthest-point seeds
/// starting from the first face: deterministic, and on a primitive's smooth surface the
/// clusters are contiguous caps of the Gauss map, hence mostly connected surface patches.
std::vector<int> clusterNormals(std::span<const Vec3> normals, std::span<const double> areas, int k) {
  const std::size_t n = normals.size();
  std::vector<Vec3> centres{normals[0]};
  std::vector<double> nearest(n);
  for (std::size_t f = 0; f < n; ++f) nearest[f] = dot(normals[f], centres[0]);
  while (static_cast<int>(centres.size()) < k) {
    std::size_t far = 0;
    for (std::size_t f = 1; f < n; ++f)
      if (nearest[f] < nearest[far]) far = f;
    if (nearest[far] > 1 - 1e-12) break;  // fewer distinct normals than clusters
    centres.push_back(normals[far]);
    for (std::size_t f = 0; f < n; ++f) nearest[f] = std::max(nearest[f], dot(normals[f], normals[far]));
  }
  std::vector<int> assignment(n, -1);
  for (int iteration = 0; iteration < 30; ++iteration) {
    bool changed = false;
    for (std::size_t f = 0; f < n; ++f) {
      int best = 0;
      for (int c = 1; c < static_cast<int>(centres.size()); ++c)
        if (dot(normals[f], centres[c]) > dot(normals[f], centres[best])) best = c;
      changed |= assignment[f] != best;
      assignment[f] = best;
    }
    if (!changed) break;
    std::vector<Vec3> sums(centres.size());
    for (std::size_t f = 0; f < n; ++f) sums[assignment[f]] += areas[f] * normals[f];
    for (std::size_t c = 0; c < centres.size(); ++c)
      if (norm(sums[c]) > 0) centres[c] = normalized(sums[c]);
  }
  return assignment;
}

}  // namespace

std::vector<std::int32_t> overSegment(const TriMesh& mesh, std::span<const std::int32_t> labels, int patchesPerLabel) {
  if (labels.size() != mesh.faces.size())
    throw Error(ErrorCode::InvalidArgument, "overSegment: " + std::to_string(labels.size()) + " labels for " +
                                                std::to_string(mesh.faces.size()) + " faces");
  if (patchesPerLabel < 1) throw Error(ErrorCode::InvalidArgument, "overSegment: patchesPerLabel must be at least 1");
  std::int32_t numLabels = 0;
  for (std::int32_t l : labels) {
    if (l < 0) throw Error(ErrorCode::InvalidArgument, "overSegment: negative label");
    numLabels = std::max(numLabels, l + 1);
  }
  const Index numFaces = mesh.numFaces();

  // Normal clusters per label.
  std::vector<std::vector<Index>> facesOf(numLabels);
  for (Index f = 0; f < numFaces; ++f) facesOf[labels[f]].push_back(f);
  std::vector<int> cluster(numFaces, 0);
  for (const std::vector<Index>& faces : facesOf) {
    if (faces.empty()) continue;
    std::vector<Vec3> normals(faces.size());
    std::vector<double> areas(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
      normals[i] = faceNormal(mesh, faces[i]);
      areas[i] = faceArea(mesh, faces[i]);
    }
    const std::vector<int> assignment = clusterNormals(normals, areas, patchesPerLabel);
    for (std::size_t i = 0; i < faces.size(); ++i) cluster[faces[i]] = assignment[i];
  }

  // Connected components of (label, cluster) across manifold edges.
  const EdgeTable edges = buildEdgeTable(mesh);
  const std::vector<Index> neighbours = faceNeighbours(edges);
  auto sameLabel = [&](Index f, Index g) { return labels[f] == labels[g]; };
  DisjointSets sets(numFaces);
  for (Index f = 0; f < numFaces; ++f)
    for (int k = 0; k < 3; ++k) {
      const Index g = neighbours[3 * f + k];
      if (g != kInvalid && g > f && sameLabel(f, g) && cluster[f] == cluster[g]) {
        const Index to = sets.find(f);
        sets.link(sets.find(g), to);
      }
    }

  // Merge fragments too small to be a patch into the same-label neighbour they share most
  // edges with, smallest first so that slivers join their surroundings rather than each other.
  std::vector<Index> size(numFaces, 0);
  std::vector<std::vector<Index>> members(numFaces);  // by root
  for (Index f = 0; f < numFaces; ++f) {
    ++size[sets.find(f)];
    members[sets.find(f)].push_back(f);
  }
  auto threshold = [&](Index f) {
    const std::size_t n = facesOf[labels[f]].size();
    return std::max<std::size_t>(4, n / (20 * static_cast<std::size_t>(patchesPerLabel)));
  };
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<Index> roots;
    for (Index f = 0; f < numFaces; ++f)
      if (sets.find(f) == f && size[f] < threshold(f)) roots.push_back(f);
    std::stable_sort(roots.begin(), roots.end(), [&](Index a, Index b) { return size[a] < size[b]; });
    for (Index root : roots) {
      if (sets.find(root) != root || size[root] >= threshold(root)) continue;
      std::map<Index, Index> shared;  // neighbouring root → shared edges (ordered: deterministic)
      for (Index f : members[root]) {
        for (int k = 0; k < 3; ++k) {
          const Index g = neighbours[3 * f + k];
          if (g != kInvalid && sameLabel(f, g) && sets.find(g) != root) ++shared[sets.find(g)];
        }
      }
      Index target = kInvalid, most = 0;
      for (auto [other, count] : shared)
        if (count > most) {
          target = other;
          most = count;
        }
      if (target == kInvalid) continue;
      sets.link(root, target);
      size[target] += size[root];
      members[target].insert(members[target].end(), members[root].begin(), members[root].end());
      members[root] = {};
      merged = true;
    }
  }

  // Number patches by their smallest face.
  std::vector<std::int32_t> patch(numFaces, -1), idOfRoot(numFaces, -1);
  std::int32_t next = 0;
  for (Index f = 0; f < numFaces; ++f) {
    const Index root = sets.find(f);
    if (idOfRoot[root] < 0) idOfRoot[root] = next++;
    patch[f] = idOfRoot[root];
  }
  return patch;
}

}  // namespace sealdec
