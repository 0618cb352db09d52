// Part repair: every part one face-connected solid with a manifold boundary. Islands (the
// face-connected components a part holds besides its main one) move to a neighbour; pinches
// (edges with more than two of a part's boundary faces, vertices where they form several
// fans) are resolved by moving tets in or out; parts below the minimum volume merge into
// the neighbour they share the most area with.

#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>

#include "parts/parts.h"
#include "sealdec/error.h"
#include "util/disjoint_sets.h"

namespace sealdec {
namespace {

/// A place where a part's boundary is not a 2-manifold: an edge {a, b} with three or more
/// of the part's boundary faces, or (b == kInvalid) a vertex a whose boundary faces form
/// several fans.
struct Pinch {
  Index part, a, b;
  auto operator<=>(const Pinch&) const = default;
};

/// The pinches at vertex v, of every part with tets around it, appended to `out`. Only
/// the tets around v decide them, so after moves only the vertices of moved tets need
/// looking at again. The edge pinches found are those of edges at v.
void pinchesAt(const TetMesh& mesh, const Csr& vertexTets, const std::vector<Index>& tetPart, Index v,
               std::vector<Pinch>& out) {
  // The boundary faces at v, as (part, the two other vertices), from the faces of the
  // tets around v that contain v (all but the one opposite v).
  struct Face {
    Index part, a, b;
  };
  thread_local std::vector<Face> faces;
  faces.clear();
  for (Index t : vertexTets.of(v)) {
    const Tet& tet = mesh.tets[t];
    for (int k = 0; k < 4; ++k) {
      if (tet[k] == v) continue;
      const Index n = mesh.neighbour(t, k);
      if (n != kInvalid && tetPart[n] == tetPart[t]) continue;
      const auto f = mesh.faceVertices(t, k);
      const int at = f[0] == v ? 0 : f[1] == v ? 1 : 2;
      faces.push_back({tetPart[t], f[(at + 1) % 3], f[(at + 2) % 3]});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.part < y.part; });
  for (std::size_t begin = 0; begin < faces.size();) {
    std::size_t end = begin;
    while (end < faces.size() && faces[end].part == faces[begin].part) ++end;
    const Index part = faces[begin].part;
    const std::span<const Face> fan(faces.data() + begin, end - begin);
    // Edges at v with their face counts: each face has the edges (v, a) and (v, b).
    thread_local std::vector<std::pair<Index, Index>> ends;  // (other vertex, face)
    ends.clear();
    for (Index i = 0; i < fan.size(); ++i) {
      ends.push_back({fan[i].a, i});
      ends.push_back({fan[i].b, i});
    }
    std::sort(ends.begin(), ends.end());
    thread_local DisjointSets fans;
    fans.reset(fan.size());
    for (std::size_t i = 0; i < ends.size();) {
      std::size_t j = i;
      while (j < ends.size() && ends[j].first == ends[i].first) ++j;
      if (j - i > 2)
        out.push_back({part, std::min(v, ends[i].first), std::max(v, ends[i].first)});
      else if (j - i == 2)
        fans.unite(ends[i].second, ends[i + 1].second);
      i = j;
    }
    Index roots = 0;
    for (Index i = 0; i < fan.size(); ++i) roots += fans.find(i) == i;
    if (roots > 1) out.push_back({part, v, kInvalid});
    begin = end;
  }
}

/// The part other than `own` that the tets `forEachTet` lists share the most face area with
/// (the smallest such part on a tie), or kInvalid when they touch no other part.
/// forEachTet(visit) calls visit(t) for each tet.
template <class ForEachTet>
Index mostSharedNeighbour(const TetMesh& mesh, const std::vector<Index>& tetPart, Index own, ForEachTet&& forEachTet) {
  std::map<Index, double> shared;
  forEachTet([&](Index t) {
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(t, k);
      if (n != kInvalid && tetPart[n] != own) shared[tetPart[n]] += mesh.faceArea(t, k);
    }
  });
  Index target = kInvalid;
  double best = -1;
  for (const auto& [part, area] : shared)
    if (area > best) {
      target = part;
      best = area;
    }
  return target;
}

/// Moves tets from one part to another, keeping the list of tets moved since the
/// pinches were last looked for and which parts changed.
struct Moves {
  std::vector<Index>& tetPart;
  std::vector<Index> since;           ///< tets moved since the last look
  std::vector<std::uint8_t> changed;  ///< per part: gained or lost tets since the last look
  Index total = 0;

  /// `counted`: whether it counts in `total` (moves that merge a whole part do not).
  void move(Index t, Index to, bool counted = true) {
    if (tetPart[t] == to) return;
    mark(tetPart[t]);
    mark(to);
    tetPart[t] = to;
    since.push_back(t);
    total += counted;
  }
  void mark(Index part) {
    if (part >= changed.size()) changed.resize(std::size_t{part} + 1, 0);
    changed[part] = 1;
  }
  bool isChanged(Index part) const { return part < changed.size() && changed[part]; }
};

/// Splits every changed part into its face-connected components; each part keeps the
/// component with the most input faces, the others move whole to the neighbouring part
/// they share the most area with (or become parts of their own when they touch no other
/// part: a separate component of the input). Only parts that gained or lost tets can have
/// split, so only their tets are visited (after a flat pass over the part labels).
void mergeIslands(const TetMesh& mesh, Moves& moves, Index& numParts) {
  const std::vector<Index>& tetPart = moves.tetPart;
  const Index nt = mesh.numTets();
  std::vector<Index> tets;  // of the changed parts
  for (Index t = 0; t < nt; ++t)
    if (moves.isChanged(tetPart[t])) tets.push_back(t);
  if (tets.empty()) return;
  std::vector<Index> local(nt, kInvalid);
  for (Index i = 0; i < tets.size(); ++i) local[tets[i]] = i;
  auto localOf = [&](Index t) { return local[t]; };
  DisjointSets sets(tets.size());
  for (Index i = 0; i < tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(tets[i], k);
      if (n != kInvalid && n > tets[i] && tetPart[n] == tetPart[tets[i]]) sets.unite(i, localOf(n));
    }
  // Per component (root = its smallest tet): size and input faces.
  std::vector<Index> surfaceFaces(tets.size(), 0), size(tets.size(), 0);
  for (Index i = 0; i < tets.size(); ++i) {
    const Index r = sets.find(i);
    ++size[r];
    for (int k = 0; k < 4; ++k) surfaceFaces[r] += mesh.surface(tets[i], k) != kInvalid;
  }
  std::vector<Index> keep(numParts, kInvalid);  // kept component per part
  for (Index i = 0; i < tets.size(); ++i) {
    if (sets.find(i) != i) continue;
    Index& k = keep[tetPart[tets[i]]];
    if (k == kInvalid || surfaceFaces[i] > surfaceFaces[k] || (surfaceFaces[i] == surfaceFaces[k] && size[i] > size[k]))
      k = i;
  }
  // Islands move in order of their root; each goes where most of its outer area is.
  std::vector<std::vector<Index>> members;
  std::vector<Index> islandOf(tets.size(), kInvalid);
  for (Index i = 0; i < tets.size(); ++i) {
    const Index r = sets.find(i);
    if (keep[tetPart[tets[i]]] == r) continue;
    if (islandOf[r] == kInvalid) {
      islandOf[r] = static_cast<Index>(members.size());
      members.emplace_back();
    }
    members[islandOf[r]].push_back(tets[i]);
  }
  for (const std::vector<Index>& island : members) {
    Index target = mostSharedNeighbour(mesh, tetPart, tetPart[island.front()], [&](auto visit) {
      for (Index t : island) visit(t);
    });
    if (target == kInvalid) {  // a separate component of the solid: a part of its own
      target = numParts++;
      for (Index t : island) moves.tetPart[t] = target;  // not a move: no pinch can come of it
      continue;
    }
    for (Index t : island) moves.move(t, target);
  }
}

/// Moves tets so that part `part` is not pinched at `pinches` (its edge pinches first).
/// Of the part's tets around a pinch, the face-connected groups other than the largest
/// can move out (each whole, to the part it shares the most area with), or the other
/// parts' tets around the pinch can move in; the option that moves fewer tets wins, ties
/// go to moving in. Tets moved once are not moved again while the other option exists,
/// which keeps two parts from trading the same tets back and forth. Where the part's tets
/// around a pinched vertex are one group already, the others' are filled in.
void resolvePinches(const TetMesh& mesh, const Csr& vertexTets, Moves& moves, Index part,
                    std::span<const Pinch> pinches, std::vector<std::uint8_t>& movedBefore) {
  const std::vector<Index>& tetPart = moves.tetPart;
  // A tet set's face-connected groups, as a group id per entry of `tets` (ascending).
  auto faceGroups = [&](const std::vector<Index>& tets) {
    DisjointSets groups(tets.size());
    for (std::size_t i = 0; i < tets.size(); ++i)
      for (int k = 0; k < 4; ++k) {
        const Index n = mesh.neighbour(tets[i], k);
        const auto it = std::lower_bound(tets.begin(), tets.end(), n);
        if (n != kInvalid && it != tets.end() && *it == n)
          groups.unite(static_cast<Index>(i), static_cast<Index>(it - tets.begin()));
      }
    for (Index i = 0; i < tets.size(); ++i) groups.find(i);
    return groups.parent;
  };
  auto pinchedAt = [&](Index v) {
    std::vector<Pinch> found;
    pinchesAt(mesh, vertexTets, tetPart, v, found);
    return std::any_of(found.begin(), found.end(), [&](const Pinch& p) { return p.part == part; });
  };
  // The part's tets around vertex v are one solid, yet its boundary there has several
  // fans: the other parts' tets around v separate them (the part wraps around them). Fill
  // in all but the largest face-connected group of those, or all of them if that is not
  // enough; the part then meets v in one fan, or holds all tets around it.
  auto fillAround = [&](Index v, const std::vector<Index>& others) {
    const std::vector<Index> group = faceGroups(others);
    std::vector<Index> size(others.size(), 0);
    for (Index g : group) ++size[g];
    const Index largest = static_cast<Index>(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::size_t i = 0; i < others.size(); ++i)
      if (group[i] != largest) {
        moves.move(others[i], part);
        movedBefore[others[i]] = 1;
      }
    if (!pinchedAt(v)) return;
    for (Index t : others) {
      moves.move(t, part);
      movedBefore[t] = 1;
    }
  };
  auto resolve = [&](std::vector<Index> around, Index vertex) {
    std::sort(around.begin(), around.end());
    std::vector<Index> own, others;
    for (Index t : around) (tetPart[t] == part ? own : others).push_back(t);
    if (own.empty()) return;
    const std::vector<Index> group = faceGroups(own);
    std::vector<Index> groupSize(own.size(), 0);
    for (Index g : group) ++groupSize[g];
    Index largest = 0;
    for (Index i = 0; i < own.size(); ++i)
      if (groupSize[i] > groupSize[largest]) largest = i;
    if (groupSize[largest] == own.size()) {
      if (vertex != kInvalid && !others.empty() && pinchedAt(vertex)) fillAround(vertex, others);
      return;  // else resolved by an earlier move
    }

    // Moving out: each smaller group to the part its tets share the most area with.
    std::vector<std::pair<Index, Index>> out;  // (tet, target)
    bool outPossible = true;
    for (Index g = 0; g < own.size() && outPossible; ++g) {
      if (groupSize[g] == 0 || g == largest) continue;
      const Index target = mostSharedNeighbour(mesh, tetPart, part, [&](auto visit) {
        for (std::size_t i = 0; i < own.size(); ++i)
          if (group[i] == g) visit(own[i]);
      });
      if (target == kInvalid) outPossible = false;
      for (std::size_t i = 0; i < own.size(); ++i)
        if (group[i] == g) out.push_back({own[i], target});
    }
    auto tabu = [&](auto&& tets) {
      for (const auto& t : tets)
        if (movedBefore[t]) return true;
      return false;
    };
    std::vector<Index> outTets;
    for (const auto& [t, target] : out) outTets.push_back(t);
    bool fillIn = !outPossible || others.size() <= out.size();
    if (fillIn && tabu(others) && outPossible && !tabu(outTets))
      fillIn = false;
    else if (!fillIn && tabu(outTets) && !tabu(others))
      fillIn = true;
    if (fillIn) {
      for (Index t : others) {
        moves.move(t, part);
        movedBefore[t] = 1;
      }
    } else {
      for (const auto& [t, target] : out) {
        moves.move(t, target);
        movedBefore[t] = 1;
      }
    }
  };
  for (const Pinch& p : pinches) {
    std::vector<Index> around;
    if (p.b != kInvalid) {
      const auto ta = vertexTets.of(p.a), tb = vertexTets.of(p.b);
      std::set_intersection(ta.begin(), ta.end(), tb.begin(), tb.end(), std::back_inserter(around));
    } else {
      const auto tv = vertexTets.of(p.a);
      around.assign(tv.begin(), tv.end());
    }
    resolve(std::move(around), p.b == kInvalid ? p.a : kInvalid);
  }
}

/// Merges part `part` into the neighbour it shares the most area with; false when it has
/// none (a separate component of the solid).
bool mergeIntoNeighbour(const TetMesh& mesh, Moves& moves, Index part) {
  const std::vector<Index>& tetPart = moves.tetPart;
  std::vector<Index> tets;
  for (Index t = 0; t < mesh.numTets(); ++t)
    if (tetPart[t] == part) tets.push_back(t);
  const Index target = mostSharedNeighbour(mesh, tetPart, part, [&](auto visit) {
    for (Index t : tets) visit(t);
  });
  if (target == kInvalid) return false;
  for (Index t : tets) moves.move(t, target, false);
  return true;
}

/// Renumbers parts by the smallest input face each holds, dropping empty ones.
Index renumberParts(const TetMesh& mesh, std::vector<Index>& tetPart, Index numParts) {
  std::vector<Index> order(numParts, kInvalid);
  Index next = 0;
  for (Index f = 0; f < mesh.faceTet.size(); ++f) {
    Index& o = order[tetPart[mesh.faceTet[f]]];
    if (o == kInvalid) o = next++;
  }
  for (Index& p : tetPart) {
    if (order[p] == kInvalid) throw Error(ErrorCode::Internal, "a part holds no input face after repair");
    p = order[p];
  }
  return next;
}

/// The pinches at `vertices` (ascending), sorted by part, edge pinches before vertex
/// pinches, then by vertex; the vertices are looked at through `forEach`.
std::vector<Pinch> findPinches(const TetMesh& mesh, const Csr& vertexTets, const std::vector<Index>& tetPart,
                               std::span<const Index> vertices, const ForEach& forEach) {
  constexpr Index kChunk = 4096;
  const Index chunks = static_cast<Index>((vertices.size() + kChunk - 1) / kChunk);
  std::vector<std::vector<Pinch>> found(chunks);
  forEach(chunks, [&](Index c) {
    const std::size_t end = std::min(vertices.size(), std::size_t{c + 1} * kChunk);
    for (std::size_t i = std::size_t{c} * kChunk; i < end; ++i)
      pinchesAt(mesh, vertexTets, tetPart, vertices[i], found[c]);
  });
  std::vector<Pinch> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  std::sort(all.begin(), all.end(), [](const Pinch& x, const Pinch& y) {
    return std::tuple(x.part, x.b == kInvalid, x.a, x.b) < std::tuple(y.part, y.b == kInvalid, y.a, y.b);
  });
  all.erase(std::unique(all.begin(), all.end()), all.end());  // an edge pinch is found at both ends
  return all;
}

}  // namespace

void repairParts(const TetMesh& mesh, std::vector<Index>& tetPart, Index& numParts, double minPartVolume,
                 const ForEach& forEach, DecomposeStats& stats) {
  const Csr vertexTets = tetsAroundVertices(mesh);
  std::vector<std::uint8_t> movedBefore(mesh.numTets(), 0);
  std::vector<std::uint8_t> keptSmall;  // small separate components, which stay parts
  Moves moves{tetPart, {}, std::vector<std::uint8_t>(numParts, 1)};
  std::vector<Index> look(mesh.points.size());  // vertices to look at for pinches
  std::iota(look.begin(), look.end(), Index{0});
  constexpr int kRounds = 30;
  int round = 0;
  for (;; ++round) {
    mergeIslands(mesh, moves, numParts);
    for (Index t : moves.since) look.insert(look.end(), mesh.tets[t].begin(), mesh.tets[t].end());
    std::sort(look.begin(), look.end());
    look.erase(std::unique(look.begin(), look.end()), look.end());
    moves.since.clear();
    moves.changed.assign(numParts, 0);
    const std::vector<Pinch> pinches = findPinches(mesh, vertexTets, tetPart, look, forEach);
    look.clear();
    // A pinch that the moves below leave as it is must be looked at again.
    for (const Pinch& p : pinches) {
      look.push_back(p.a);
      if (p.b != kInvalid) look.push_back(p.b);
    }
    if (pinches.empty()) {
      // Solids all; now the slivers: the smallest part below the minimum volume merges
      // into its neighbour, and the parts are checked again.
      std::vector<double> volume(numParts, 0.0);
      for (Index t = 0; t < mesh.numTets(); ++t) volume[tetPart[t]] += mesh.volume(t);
      keptSmall.resize(numParts, 0);
      Index smallest = kInvalid;
      for (Index part = 0; part < numParts; ++part)
        if (volume[part] > 0 && volume[part] < minPartVolume && !keptSmall[part] &&
            (smallest == kInvalid || volume[part] < volume[smallest]))
          smallest = part;
      if (smallest == kInvalid) break;
      if (mergeIntoNeighbour(mesh, moves, smallest))
        ++stats.repairMerges;
      else
        keptSmall[smallest] = 1;
      continue;
    }
    if (round < kRounds) {
      for (std::size_t begin = 0; begin < pinches.size();) {
        std::size_t end = begin;
        while (end < pinches.size() && pinches[end].part == pinches[begin].part) ++end;
        resolvePinches(mesh, vertexTets, moves, pinches[begin].part, {pinches.data() + begin, end - begin},
                       movedBefore);
        begin = end;
      }
    } else if (mergeIntoNeighbour(mesh, moves, pinches.front().part)) {
      // Moves did not converge: merge pinched parts into their neighbours. Parts only
      // get fewer, and a single part is the input solid itself, so this ends.
      ++stats.repairMerges;
    }
    if (round > kRounds + static_cast<int>(mesh.numTets())) throw Error(ErrorCode::Internal, "repair did not converge");
  }
  numParts = renumberParts(mesh, tetPart, numParts);
  stats.repairMoves = moves.total;
  stats.repairRounds = static_cast<Index>(round + 1);
}

}  // namespace sealdec
