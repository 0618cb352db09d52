#include "sealdec/local_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_set>
#include <utility>

#include "check/surface_check.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"
#include "util/compaction.h"
#include "util/csr.h"
#include "util/disjoint_sets.h"

namespace sealdec {
namespace {

std::uint64_t edgeKey(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

/// Every vertex → the lowest index of its cluster: vertices closer than `tolerance` are
/// joined (transitively), identical coordinates always. Points go into a grid of cells
/// `tolerance` wide, sorted by cell, and each is compared with the points of its own and
/// the 26 neighbouring cells; O(n log n) unless many points crowd into one cell.
std::vector<Index> weldMap(const TriMesh& mesh, double tolerance) {
  const Index nv = mesh.numVertices();
  DisjointSets clusters(nv);
  auto join = [&](Index a, Index b) { clusters.unite(a, b); };
  const Box box = boundingBox(mesh);
  // Cells are counted from the box's corner; a tolerance too small for the box (or 0)
  // falls back to identical coordinates.
  const double cell = tolerance > 0 && box.diagonal() / tolerance < 1e15 ? tolerance : 0;
  if (cell == 0) {
    // One cell: sort by coordinates instead and join equal neighbours.
    std::vector<Index> order(nv);
    std::iota(order.begin(), order.end(), Index{0});
    std::sort(order.begin(), order.end(), [&](Index a, Index b) {
      const Vec3 p = mesh.points[a], q = mesh.points[b];
      if (p.x != q.x) return p.x < q.x;
      if (p.y != q.y) return p.y < q.y;
      if (p.z != q.z) return p.z < q.z;
      return a < b;
    });
    for (Index i = 1; i < nv; ++i)
      if (mesh.points[order[i]] == mesh.points[order[i - 1]]) join(order[i], order[i - 1]);
  } else {
    using Key = std::array<std::int64_t, 3>;
    auto keyOf = [&](const Vec3& p) -> Key {
      return {static_cast<std::int64_t>(std::floor((p.x - box.lo.x) / cell)),
              static_cast<std::int64_t>(std::floor((p.y - box.lo.y) / cell)),
              static_cast<std::int64_t>(std::floor((p.z - box.lo.z) / cell))};
    };
    std::vector<std::pair<Key, Index>> sorted(nv);
    for (Index v = 0; v < nv; ++v) sorted[v] = {keyOf(mesh.points[v]), v};
    std::sort(sorted.begin(), sorted.end());
    const double squared = tolerance * tolerance;
    for (const auto& [key, v] : sorted) {
      const Vec3 p = mesh.points[v];
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const Key near{key[0] + dx, key[1] + dy, key[2] + dz};
            auto it = std::lower_bound(sorted.begin(), sorted.end(), std::pair<Key, Index>{near, 0});
            for (; it != sorted.end() && it->first == near; ++it)
              if (it->second > v && squaredNorm(mesh.points[it->second] - p) < squared) join(v, it->second);
          }
    }
  }
  std::vector<Index> rep(nv);
  for (Index v = 0; v < nv; ++v) rep[v] = clusters.find(v);
  return rep;
}

bool runs(const Triangle& t, Index a, Index b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

/// Adds `rings` rings of faces sharing a vertex to `marked`.
void growRings(std::vector<char>& marked, const std::vector<Triangle>& tris, const Csr& around, int rings) {
  for (int r = 0; r < rings; ++r) {
    std::vector<char> grown = marked;
    for (Index f = 0; f < tris.size(); ++f)
      if (marked[f])
        for (Index v : tris[f])
          for (Index i = around.start[v]; i < around.start[v + 1]; ++i) grown[around.items[i]] = 1;
    marked = std::move(grown);
  }
}

/// The faces not dropped, over all the points; the input face of each in `keptFace`.
TriMesh keptFaces(const std::vector<Vec3>& points, const std::vector<Triangle>& tris, const std::vector<char>& drop,
                  std::vector<Index>& keptFace) {
  TriMesh kept;
  kept.points = points;
  for (Index f = 0; f < tris.size(); ++f)
    if (!drop[f]) {
      kept.faces.push_back(tris[f]);
      keptFace.push_back(f);
    }
  return kept;
}

/// Drops faces until the kept ones form an oriented manifold (with boundary): faces on edges
/// with three or more kept faces, both faces of a misoriented edge, all faces around a vertex
/// with more than one fan. Returns false if it did not settle within a bound of passes.
bool dropUntilManifold(const std::vector<Vec3>& points, const std::vector<Triangle>& tris, std::vector<char>& drop) {
  const Index nv = static_cast<Index>(points.size());
  for (int pass = 0; pass < 64; ++pass) {
    std::vector<Index> keptFace;
    const TriMesh kept = keptFaces(points, tris, drop, keptFace);
    const EdgeTable edges = buildEdgeTable(kept);
    bool changed = false;
    for (Index e = 0; e < edges.numEdges(); ++e) {
      const Index n = edges.faceCount(e);
      const Index first = edges.faceOffsets[e];
      bool bad = n >= 3;
      if (n == 2) {
        const auto [a, b] = edges.vertices[e];
        bad = runs(kept.faces[edges.edgeFaces[first]], a, b) == runs(kept.faces[edges.edgeFaces[first + 1]], a, b);
      }
      if (!bad) continue;
      for (Index i = first; i < first + n; ++i) drop[keptFace[edges.edgeFaces[i]]] = 1;
      changed = true;
    }
    if (changed) continue;  // vertex fans are defined once edges are manifold
    // Every face around a pinched vertex (its faces form more than one fan).
    const std::vector<Index> fans = vertexFanCounts(kept, edges);
    const Csr around = facesAroundVertices(nv, kept.faces);
    for (Index v = 0; v < nv; ++v) {
      if (fans[v] < 2) continue;
      for (Index i = around.start[v]; i < around.start[v + 1]; ++i) drop[keptFace[around.items[i]]] = 1;
      changed = true;
    }
    if (!changed) return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Filling one loop. `loop` lists vertices in the order the fill runs them (the reverse of the
// boundary half-edges of the kept faces); a triangle (i, m, j), i < m < j, turns the same way.

class LoopFiller {
 public:
  LoopFiller(const std::vector<Vec3>& points, const std::unordered_set<std::uint64_t>& edges, Index maxDynamic)
      : points_(points), edges_(edges), maxDynamic_(maxDynamic) {}

  /// Appends the fill's triangles to `out`; false when no admissible triangulation exists.
  bool fill(const std::vector<Index>& loop, std::vector<Triangle>& out) {
    const std::size_t k = loop.size();
    if (k < 3) return false;
    if (k <= maxDynamic_) return dynamic(loop, out);
    // Split along the shortest admissible chord between vertices a third to half the loop
    // apart, so that both halves shrink geometrically.
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t gap = k / 3; gap <= k / 2; ++gap) {
        const std::size_t j = (i + gap) % k;
        const double d = squaredNorm(points_[loop[i]] - points_[loop[j]]);
        if (d < best && !taken(loop[i], loop[j])) {
          best = d;
          bi = std::min(i, j);
          bj = std::max(i, j);
        }
      }
    if (!(best < std::numeric_limits<double>::infinity())) return false;
    std::vector<Index> a(loop.begin() + bi, loop.begin() + bj + 1);
    std::vector<Index> b(loop.begin() + bj, loop.end());
    b.insert(b.end(), loop.begin(), loop.begin() + bi + 1);
    // The chord becomes an edge of both halves; it must not be reused as a diagonal elsewhere.
    chords_.insert(edgeKey(loop[bi], loop[bj]));
    return fill(a, out) && fill(b, out);
  }

 private:
  bool dynamic(const std::vector<Index>& w, std::vector<Triangle>& out) const {
    const std::size_t k = w.size();
    Box box;
    for (Index v : w) box.extend(points_[v]);
    const double minCross = 1e-12 * squaredNorm(box.size());  // |cross| = 2 · area
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr double kEdgeWeight = 0.05;
    // A pair (i, j) may be a side of a triangle when it is a loop edge, or a new edge that the
    // mesh does not have yet.
    std::vector<char> admissible(k * k, 0);
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j)
        admissible[i * k + j] = j == i + 1 || (i == 0 && j == k - 1) || !taken(w[i], w[j]);
    std::vector<double> cost(k * k, kInf);
    std::vector<Index> choice(k * k, kInvalid);
    for (std::size_t i = 0; i + 1 < k; ++i) cost[i * k + i + 1] = 0;
    for (std::size_t len = 2; len < k; ++len)
      for (std::size_t i = 0; i + len < k; ++i) {
        const std::size_t j = i + len;
        if (!admissible[i * k + j]) continue;
        const Vec3 pi = points_[w[i]], pj = points_[w[j]];
        const bool chord = !(i == 0 && j == k - 1);
        const double chordCost = chord ? kEdgeWeight * squaredNorm(pj - pi) : 0;
        double best = kInf;
        Index bestM = kInvalid;
        for (std::size_t m = i + 1; m < j; ++m) {
          const double sub = cost[i * k + m] + cost[m * k + j];
          if (!(sub < best)) continue;
          const double c = norm(cross(points_[w[m]] - pi, pj - pi));
          if (!(c > minCross)) continue;
          const double total = sub + 0.5 * c;
          if (total < best) {
            best = total;
            bestM = static_cast<Index>(m);
          }
        }
        if (bestM != kInvalid) {
          cost[i * k + j] = best + chordCost;
          choice[i * k + j] = bestM;
        }
      }
    if (choice[k - 1] == kInvalid) return false;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{0, k - 1}};
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (j - i < 2) continue;
      const Index m = choice[i * k + j];
      out.push_back({w[i], w[m], w[j]});
      stack.push_back({i, m});
      stack.push_back({m, j});
    }
    return true;
  }

  bool taken(Index a, Index b) const {
    const std::uint64_t key = edgeKey(a, b);
    return edges_.count(key) || chords_.count(key);
  }

  const std::vector<Vec3>& points_;
  const std::unordered_set<std::uint64_t>& edges_;  ///< the kept faces' edges
  std::unordered_set<std::uint64_t> chords_;        ///< chords of split loops, so far
  Index maxDynamic_;
};

/// Boundary loops of the kept faces (an oriented manifold with boundary), each in fill order.
/// False when a vertex starts two boundary half-edges (should not happen after
/// dropUntilManifold).
bool boundaryLoops(Index nv, const std::vector<Triangle>& tris, const std::vector<char>& drop,
                   std::vector<std::vector<Index>>& loops) {
  TriMesh kept;
  kept.points.resize(nv);
  for (Index f = 0; f < tris.size(); ++f)
    if (!drop[f]) kept.faces.push_back(tris[f]);
  const EdgeTable edges = buildEdgeTable(kept);
  std::vector<Index> next(nv, kInvalid);
  for (Index e = 0; e < edges.numEdges(); ++e) {
    if (edges.faceCount(e) != 1) continue;
    const Triangle& t = kept.faces[edges.edgeFaces[edges.faceOffsets[e]]];
    auto [a, b] = edges.vertices[e];
    if (!runs(t, a, b)) std::swap(a, b);
    if (next[a] != kInvalid) return false;
    next[a] = b;
  }
  std::vector<char> seen(nv, 0);
  for (Index start = 0; start < nv; ++start) {
    if (next[start] == kInvalid || seen[start]) continue;
    std::vector<Index> loop;
    Index v = start;
    for (; !seen[v]; v = next[v]) {
      if (next[v] == kInvalid) return false;  // an open chain: a misoriented boundary
      seen[v] = 1;
      loop.push_back(v);
    }
    if (v != start) return false;            // the walk ran into another loop
    std::reverse(loop.begin(), loop.end());  // fill order: against the boundary half-edges
    loops.push_back(std::move(loop));
  }
  return true;
}

/// The input's triangles over welded vertices: vertices TetGen would take for one point
/// (closer than `contact`) are one point, the lowest of them. Counts the vertices merged.
std::vector<Triangle> weldedTriangles(const TriMesh& input, double contact, std::size_t& verticesMerged) {
  const std::vector<Index> rep = weldMap(input, contact);
  for (Index v = 0; v < input.numVertices(); ++v)
    if (input.points[rep[v]] != input.points[v]) ++verticesMerged;
  std::vector<Triangle> tris(input.numFaces());
  for (Index f = 0; f < input.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) tris[f][k] = rep[input.faces[f][k]];
  return tris;
}

/// Flags degenerate faces, then duplicates: of faces on the same corners all go when they
/// disagree in orientation, all but the first when they agree.
std::vector<char> degenerateAndDuplicateFaces(const std::vector<Vec3>& points, const std::vector<Triangle>& tris) {
  const Index nf = static_cast<Index>(tris.size());
  std::vector<char> drop(nf, 0);
  TriMesh welded;
  welded.points = points;
  welded.faces = tris;
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || squaredNorm(faceCross(welded, f)) == 0) drop[f] = 1;
  }
  std::vector<std::pair<Triangle, Index>> sorted;
  for (Index f = 0; f < nf; ++f) {
    if (drop[f]) continue;
    Triangle s = tris[f];
    std::sort(s.begin(), s.end());
    sorted.push_back({s, f});
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i + 1;
    while (j < sorted.size() && sorted[j].first == sorted[i].first) ++j;
    if (j - i > 1) {
      const Triangle& first = tris[sorted[i].second];
      bool agree = true;
      for (std::size_t s = i + 1; s < j; ++s) agree = agree && runs(tris[sorted[s].second], first[0], first[1]);
      for (std::size_t s = agree ? i + 1 : i; s < j; ++s) drop[sorted[s].second] = 1;
    }
    i = j;
  }
  return drop;
}

/// Self-intersections (and contacts closer than `contact`) of `mesh`, every pair counted.
SelfIntersectionReport crossingsOf(const TriMesh& mesh, double contact) {
  SelfIntersectOptions si;
  si.maxPairs = 0;
  si.contactTolerance = contact;
  return findSelfIntersections(mesh, si);
}

/// Flags the faces not dropped that cross another of them.
std::vector<char> crossingFaces(const std::vector<Vec3>& points, const std::vector<Triangle>& tris,
                                const std::vector<char>& drop, double contact) {
  std::vector<char> marked(tris.size(), 0);
  std::vector<Index> keptFace;
  const TriMesh kept = keptFaces(points, tris, drop, keptFace);
  for (Index g : crossingsOf(kept, contact).faces) marked[keptFace[g]] = 1;
  return marked;
}

/// Why a filled surface is not a solid TetGen can take, crossings aside; empty when it is.
std::string solidProblem(const TriMesh& candidate) {
  if (candidate.faces.empty()) return "no face is left";
  const TopologyReport topology = checkTopology(candidate);
  if (!topology.isClosedSolid()) return "the filled surface is not a closed solid: " + topology.problems();
  if (!(signedVolume(candidate) > 0)) return "the filled surface encloses no positive volume";
  if (detail::featureSize(candidate).tooSmall()) return "the filled surface has an edge below TetGen's tolerance";
  return {};
}

/// The kept faces in input order, then the fills of `loops`, over the input's points; the
/// input face of each kept one in `candidateInput`. Empty `failure` unless a hole has no
/// admissible triangulation.
TriMesh fillHoles(const std::vector<Vec3>& points, const std::vector<Triangle>& tris, const std::vector<char>& drop,
                  const std::vector<std::vector<Index>>& loops, const LocalRepairOptions& options,
                  std::vector<Index>& candidateInput, std::string& failure) {
  TriMesh candidate;
  candidate.points = points;
  std::unordered_set<std::uint64_t> edges;
  for (Index f = 0; f < tris.size(); ++f) {
    if (drop[f]) continue;
    candidate.faces.push_back(tris[f]);
    candidateInput.push_back(f);
    for (int k = 0; k < 3; ++k) edges.insert(edgeKey(tris[f][k], tris[f][(k + 1) % 3]));
  }
  LoopFiller filler(points, edges, options.maxDynamicLoop);
  for (const std::vector<Index>& loop : loops)
    if (!filler.fill(loop, candidate.faces)) {
      failure = "a hole of " + std::to_string(loop.size()) + " edges has no admissible triangulation";
      break;
    }
  return candidate;
}

/// Flags the input faces the holes grow by after the filled surface crossed itself: the kept
/// faces that cross, and the faces around crossing fills (faces [keptCount, ...) are fills).
std::vector<char> growHoles(const TriMesh& candidate, const SelfIntersectionReport& crossings,
                            const std::vector<Index>& candidateInput, Index keptCount, const Csr& around, Index nf) {
  std::vector<char> more(nf, 0);
  for (Index g : crossings.faces) {
    if (g < keptCount) {
      more[candidateInput[g]] = 1;
      continue;
    }
    for (Index v : candidate.faces[g])
      for (Index f : around.of(v)) more[f] = 1;
  }
  return more;
}

/// A fill face on the corners of a dropped input face, the same way round, is that face
/// restored (a quad hole filled along its old diagonal): it counts as kept and takes the
/// input's corner order. Returns per face of `candidate` the input face it restores, or
/// kInvalid; clears those faces' `drop`.
std::vector<Index> restoreDroppedFaces(const std::vector<Triangle>& tris, std::vector<char>& drop, Index keptCount,
                                       TriMesh& candidate) {
  std::vector<Index> restored(candidate.faces.size(), kInvalid);
  std::vector<std::pair<Triangle, Index>> dropped;
  for (Index f = 0; f < tris.size(); ++f) {
    if (!drop[f]) continue;
    Triangle key = tris[f];
    std::sort(key.begin(), key.end());
    dropped.push_back({key, f});
  }
  std::sort(dropped.begin(), dropped.end());
  for (Index g = keptCount; g < candidate.numFaces(); ++g) {
    Triangle key = candidate.faces[g];
    std::sort(key.begin(), key.end());
    auto it = std::lower_bound(dropped.begin(), dropped.end(), std::pair<Triangle, Index>{key, 0});
    for (; it != dropped.end() && it->first == key; ++it) {
      const Index f = it->second;
      const Triangle& t = tris[f];
      if (!drop[f] || !runs(candidate.faces[g], t[0], t[1])) continue;
      // In the input's corner order, so that the face is the input's exactly.
      candidate.faces[g] = t;
      restored[g] = f;
      drop[f] = 0;
      break;
    }
  }
  return restored;
}

/// The repaired mesh and the maps between its faces and the input's, into `result`.
void takeCandidate(const TriMesh& candidate, const std::vector<Index>& candidateInput, Index keptCount,
                   const std::vector<Index>& restored, Index nf, LocalRepair& result) {
  // Drop the points no face uses, keeping the order of the rest.
  result.mesh = compactMesh(candidate.points, candidate.faces);
  result.inputToSurface.assign(nf, kInvalid);
  result.surfaceToInput.assign(candidate.faces.size(), kInvalid);
  for (Index g = 0; g < keptCount; ++g) {
    result.inputToSurface[candidateInput[g]] = g;
    result.surfaceToInput[g] = candidateInput[g];
  }
  std::size_t restoredCount = 0;
  for (Index g = keptCount; g < candidate.numFaces(); ++g)
    if (restored[g] != kInvalid) {
      result.inputToSurface[restored[g]] = g;
      result.surfaceToInput[g] = restored[g];
      ++restoredCount;
    }
  result.facesAdded = candidate.faces.size() - keptCount - restoredCount;
}

}  // namespace

LocalRepair repairLocally(const TriMesh& input, const LocalRepairOptions& options) {
  if (options.intersectionRings < 0 || options.maxRounds < 0 || options.maxDynamicLoop < 3 ||
      !(options.maxTouchedFraction >= 0))
    throw Error(ErrorCode::InvalidArgument,
                "local repair: rings, rounds and the touched fraction must be ≥ 0, maxDynamicLoop ≥ 3");
  LocalRepair result;
  const Index nv = input.numVertices();
  const Index nf = input.numFaces();
  // Vertices TetGen would take for one point are one point (their edge would make it fail);
  // faces it would take for touching are dropped as crossing faces are.
  const double contact = detail::contactTolerance(boundingBox(input).diagonal());
  const std::vector<Triangle> tris = weldedTriangles(input, contact, result.verticesMerged);
  const std::vector<Vec3>& points = input.points;
  const double maxTouched = options.maxTouchedFraction * nf;

  std::vector<char> drop = degenerateAndDuplicateFaces(points, tris);
  const Csr around = facesAroundVertices(nv, tris);
  // Crossing pairs among the remaining faces, with their rings.
  std::vector<char> marked = crossingFaces(points, tris, drop, contact);
  growRings(marked, tris, around, options.intersectionRings);
  for (Index f = 0; f < nf; ++f) drop[f] = drop[f] || marked[f];

  auto touched = [&] { return static_cast<std::size_t>(std::count(drop.begin(), drop.end(), 1)); };
  for (int round = 0; round <= options.maxRounds; ++round) {
    result.rounds = round + 1;
    if (!dropUntilManifold(points, tris, drop)) {
      result.failure = "the non-manifold edges and vertices did not settle";
      return result;
    }
    result.facesTouched = touched();
    if (result.facesTouched > maxTouched) {
      result.failure = std::to_string(result.facesTouched) + " of " + std::to_string(nf) +
                       " input faces would be dropped, above the limit";
      return result;
    }
    std::vector<std::vector<Index>> loops;
    if (!boundaryLoops(nv, tris, drop, loops)) {
      result.failure = "a boundary loop is not simple";
      return result;
    }
    std::vector<Index> candidateInput;
    TriMesh candidate = fillHoles(points, tris, drop, loops, options, candidateInput, result.failure);
    if (!result.failure.empty()) return result;
    const Index keptCount = static_cast<Index>(candidateInput.size());
    result.failure = solidProblem(candidate);
    if (!result.failure.empty()) return result;
    const SelfIntersectionReport crossings = crossingsOf(candidate, contact);
    if (crossings.intersects()) {
      if (round == options.maxRounds) {
        result.failure = "the filled surface still intersects itself (" + std::to_string(crossings.numPairs) +
                         " pairs) after " + std::to_string(result.rounds) + " rounds";
        return result;
      }
      std::vector<char> more = growHoles(candidate, crossings, candidateInput, keptCount, around, nf);
      growRings(more, tris, around, options.intersectionRings);
      for (Index f = 0; f < nf; ++f) drop[f] = drop[f] || more[f];
      continue;
    }
    const std::vector<Index> restored = restoreDroppedFaces(tris, drop, keptCount, candidate);
    takeCandidate(candidate, candidateInput, keptCount, restored, nf, result);
    result.facesTouched = touched();
    result.holesFilled = loops.size();
    result.ok = true;
    return result;
  }
  result.failure = "no round succeeded";
  return result;
}

}  // namespace sealdec
