// Hole filling and the cleaning before a rebuild: boundary loops closed by fans, exact
// duplicate faces dropped and pieces oriented, and the openness measures the repair decides by.

#include <algorithm>
#include <map>

#include "repair/repair_steps.h"
#include "sealdec/geometry.h"
#include "sealdec/topology.h"
#include "util/csr.h"

namespace sealdec {
namespace {

/// Faces whose corners, welded by exact coordinates, are those of another face taken the
/// other way round (a cyclic order reversed): the two sides of a zero-thickness sheet.
std::size_t facesWithReversedTwin(const TriMesh& mesh) {
  std::map<std::array<double, 3>, Index> weld;
  std::vector<Index> id(mesh.numVertices());
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    const Vec3 p = mesh.points[v];
    id[v] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<Index>(weld.size())).first->second;
  }
  // Each face as its corners rotated to start at the smallest, and its orientation's twin
  // (the same with the last two swapped).
  auto canonical = [](std::array<Index, 3> t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::map<std::array<Index, 3>, std::size_t> count;
  std::vector<std::array<Index, 3>> keys(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Triangle& t = mesh.faces[f];
    keys[f] = canonical({id[t[0]], id[t[1]], id[t[2]]});
    ++count[keys[f]];
  }
  std::size_t twinned = 0;
  for (const auto& k : keys) {
    if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2]) continue;
    if (count.count(canonical({k[0], k[2], k[1]}))) ++twinned;
  }
  return twinned;
}

}  // namespace

TriMesh closeHoles(const TriMesh& mesh) {
  const EdgeTable edges = buildEdgeTable(mesh);
  std::vector<std::array<Index, 2>> boundary;
  for (Index e = 0; e < edges.numEdges(); ++e)
    if (edges.faceCount(e) % 2 == 1) boundary.push_back(edges.vertices[e]);
  TriMesh closed = mesh;
  if (boundary.empty()) return closed;

  // Vertex → incident boundary edges.
  const Csr around = buildCsr(mesh.numVertices(), [&](auto emit) {
    for (Index e = 0; e < boundary.size(); ++e) {
      emit(boundary[e][0], e);
      emit(boundary[e][1], e);
    }
  });
  const std::vector<Index>& offsets = around.start;
  const std::vector<Index>& incident = around.items;
  std::vector<char> used(boundary.size(), 0);
  std::vector<Index> cursor(offsets.begin(), offsets.end() - 1);
  auto nextEdge = [&](Index v) -> Index {
    for (Index& i = cursor[v]; i < offsets[v + 1]; ++i)
      if (!used[incident[i]]) return incident[i];
    return kInvalid;
  };
  std::vector<Index> loop;
  for (Index start = 0; start < boundary.size(); ++start) {
    if (used[start]) continue;
    used[start] = 1;
    loop = {boundary[start][0], boundary[start][1]};
    for (;;) {
      const Index v = loop.back();
      if (v == loop.front()) break;
      const Index e = nextEdge(v);
      if (e == kInvalid) break;  // an open chain (odd-degree vertex): the fan closes it anyway
      used[e] = 1;
      loop.push_back(boundary[e][0] == v ? boundary[e][1] : boundary[e][0]);
    }
    if (loop.back() == loop.front()) loop.pop_back();
    if (loop.size() < 2) continue;
    Vec3 centre;
    for (Index v : loop) centre += mesh.points[v];
    centre = centre / static_cast<double>(loop.size());
    const Index c = closed.numVertices();
    closed.points.push_back(centre);
    // Orient the fan against the face of each boundary edge where that face is known, so that
    // a consistently oriented open mesh becomes a consistently oriented closed one (this makes
    // its signed volume the enclosed volume).
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      closed.faces.push_back({b, a, c});
    }
  }
  // Fix the fans' orientation: each fan as a whole is flipped if most of its edges run the
  // same way as the input face across them.
  const TriMesh& base = mesh;
  const EdgeTable closedEdges = buildEdgeTable(closed);
  const Index firstFan = base.numFaces();
  std::vector<Index> fanStart;  // first face of each fan
  for (Index f = firstFan; f < closed.numFaces(); ++f)
    if (f == firstFan || closed.faces[f][2] != closed.faces[f - 1][2]) fanStart.push_back(f);
  fanStart.push_back(closed.numFaces());
  for (std::size_t k = 0; k + 1 < fanStart.size(); ++k) {
    long vote = 0;
    for (Index f = fanStart[k]; f < fanStart[k + 1]; ++f) {
      const Index e = closedEdges.faceEdges[3 * std::size_t{f}];  // edge b → a
      for (Index s = closedEdges.faceOffsets[e]; s < closedEdges.faceOffsets[e + 1]; ++s) {
        const Index g = closedEdges.edgeFaces[s];
        if (g >= firstFan) continue;
        const Triangle& t = closed.faces[g];
        const Index b = closed.faces[f][0], a = closed.faces[f][1];
        for (int j = 0; j < 3; ++j) {
          if (t[j] == a && t[(j + 1) % 3] == b) ++vote;  // opposite direction: consistent
          if (t[j] == b && t[(j + 1) % 3] == a) --vote;
        }
      }
    }
    if (vote < 0)
      for (Index f = fanStart[k]; f < fanStart[k + 1]; ++f) std::swap(closed.faces[f][0], closed.faces[f][1]);
  }
  return closed;
}

TriMesh withoutDuplicatesOriented(const TriMesh& mesh) {
  std::map<std::array<double, 3>, Index> weld;
  std::vector<Index> id(mesh.numVertices());
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    const Vec3 p = mesh.points[v];
    id[v] = weld.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<Index>(weld.size())).first->second;
  }
  TriMesh out;
  out.points = mesh.points;
  std::map<std::array<Index, 3>, char> seen;
  for (const Triangle& t : mesh.faces) {
    std::array<Index, 3> k{id[t[0]], id[t[1]], id[t[2]]};
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    if (seen.emplace(k, 1).second) out.faces.push_back(t);
  }
  const EdgeTable edges = buildEdgeTable(out);
  // +1 when face f runs its edge k from edges.vertices[e][0] to [1].
  auto direction = [&](Index f, Index e) {
    const Triangle& t = out.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] == edges.vertices[e][0] && t[(k + 1) % 3] == edges.vertices[e][1]) return 1;
    return -1;
  };
  std::vector<int> sign(out.numFaces(), 0);
  std::vector<Index> queue, piece;
  for (Index seed = 0; seed < out.numFaces(); ++seed) {
    if (sign[seed]) continue;
    sign[seed] = 1;
    queue = {seed};
    piece.clear();
    std::size_t flipped = 0;
    while (!queue.empty()) {
      const Index f = queue.back();
      queue.pop_back();
      piece.push_back(f);
      flipped += sign[f] < 0;
      for (int k = 0; k < 3; ++k) {
        const Index e = edges.faceEdges[3 * std::size_t{f} + k];
        if (edges.faceCount(e) != 2) continue;
        const Index a = edges.edgeFaces[edges.faceOffsets[e]], b = edges.edgeFaces[edges.faceOffsets[e] + 1];
        const Index g = a == f ? b : a;
        if (sign[g]) continue;
        // Consistent neighbours run their shared edge opposite ways.
        sign[g] = -sign[f] * direction(f, e) * direction(g, e);
        queue.push_back(g);
      }
    }
    const int keep = 2 * flipped > piece.size() ? -1 : 1;  // the majority's way
    for (Index f : piece)
      if (sign[f] * keep < 0) std::swap(out.faces[f][1], out.faces[f][2]);
  }
  return out;
}

SurfaceOpenness measureOpenness(const TriMesh& mesh) {
  validateIndices(mesh, "the mesh");
  SurfaceOpenness o;
  o.surfaceArea = surfaceArea(mesh);
  const EdgeTable edges = buildEdgeTable(mesh);
  for (Index e = 0; e < edges.numEdges(); ++e)
    if (edges.faceCount(e) % 2 == 1) {
      ++o.boundaryEdges;
      o.boundaryLength += norm(mesh.points[edges.vertices[e][0]] - mesh.points[edges.vertices[e][1]]);
    }
  const TriMesh closed = closeHoles(mesh);
  o.holes = closed.numVertices() - mesh.numVertices();  // one fan centre per hole
  for (Index f = mesh.numFaces(); f < closed.numFaces(); ++f) o.holeArea += 0.5 * norm(faceCross(closed, f));
  o.closedVolume = std::abs(signedVolume(closed));
  o.twinnedFaces = facesWithReversedTwin(mesh);
  o.faces = mesh.numFaces();
  return o;
}

}  // namespace sealdec
