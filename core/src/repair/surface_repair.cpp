#include "sealdec/surface_repair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <utility>


#include "openvdb/openvdb_api.h"
#include "check/surface_check.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"
#include "util/timing.h"
#include "sealdec/topology.h"

namespace sealdec {

namespace {

void validateIndices(const TriMesh& mesh, const char* what) {
  for (const Vec3& p : mesh.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(ErrorCode::InvalidArgument, std::string(what) + " has non-finite coordinates");
  const Index nv = mesh.numVertices();
  for (const Triangle& t : mesh.faces)
    for (Index v : t)
      if (v >= nv)
        throw Error(ErrorCode::InvalidArgument,
                    std::string(what) + " has a face referring to missing vertex " + std::to_string(v));
}

// ---------------------------------------------------------------------------------------------
// Closing holes. An edge used by an odd number of faces is a boundary edge (parity is what a
// flood fill of the outside needs; orientation does not matter to it). Boundary edges are
// chained into loops and every loop is closed by a fan around its centroid, so that the
// level set's outside cannot leak in through a hole and the signed volume is defined.

TriMesh closeHoles(const TriMesh& mesh) {
  const EdgeTable edges = buildEdgeTable(mesh);
  std::vector<std::array<Index, 2>> boundary;
  for (Index e = 0; e < edges.numEdges(); ++e)
    if (edges.faceCount(e) % 2 == 1) boundary.push_back(edges.vertices[e]);
  TriMesh closed = mesh;
  if (boundary.empty()) return closed;

  // Vertex → incident boundary edges (CSR).
  const Index nv = mesh.numVertices();
  std::vector<Index> offsets(nv + 1, 0);
  for (const auto& e : boundary) ++offsets[e[0] + 1], ++offsets[e[1] + 1];
  for (Index v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  std::vector<Index> incident(offsets[nv]);
  {
    std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
    for (Index e = 0; e < boundary.size(); ++e) {
      incident[fill[boundary[e][0]]++] = e;
      incident[fill[boundary[e][1]]++] = e;
    }
  }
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

/// `mesh` with exact duplicate faces dropped (the same corners, welded by coordinates, in
/// the same cyclic order; the first is kept) and every face-connected piece (across edges
/// of two faces) oriented consistently, the way most of its faces already face (a piece
/// that already is, an inward cavity's included, is left as it is). Neither changes the solid the faces bound; both make the signed volume of
/// the closed result that solid's volume, the reference a rebuild is held to.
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

}  // namespace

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

namespace {

// ---------------------------------------------------------------------------------------------
// A bounding-volume hierarchy over triangles for closest-point queries.

double boxDistanceSquared(const Box& box, Vec3 p) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({box.lo[i] - p[i], 0.0, p[i] - box.hi[i]});
    s += d * d;
  }
  return s;
}

class TriangleTree {
 public:
  explicit TriangleTree(const TriMesh& mesh) : mesh_(mesh), order_(mesh.numFaces()) {
    std::iota(order_.begin(), order_.end(), Index{0});
    centroids_.resize(mesh.numFaces());
    for (Index f = 0; f < mesh.numFaces(); ++f) centroids_[f] = faceCentroid(mesh, f);
    if (!order_.empty()) build(0, static_cast<Index>(order_.size()));
  }

  /// Closest point of the mesh to p and the face it lies on.
  std::pair<Vec3, Index> closest(Vec3 p) const {
    double best = std::numeric_limits<double>::infinity();
    Vec3 point;
    Index face = kInvalid;
    if (!nodes_.empty()) query(0, p, best, point, face);
    return {point, face};
  }

 private:
  struct Node {
    Box box;
    Index begin = 0, end = 0;  ///< leaf range in order_, when left == kInvalid
    Index left = kInvalid, right = kInvalid;
  };

  Index build(Index begin, Index end) {
    const Index id = static_cast<Index>(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (Index i = begin; i < end; ++i) {
      for (Index v : mesh_.faces[order_[i]]) box.extend(mesh_.points[v]);
      centres.extend(centroids_[order_[i]]);
    }
    nodes_[id].box = box;
    if (end - begin <= 4) {
      nodes_[id].begin = begin;
      nodes_[id].end = end;
      return id;
    }
    const Vec3 size = centres.size();
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](Index a, Index b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const Index left = build(begin, mid);
    const Index right = build(mid, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  void query(Index id, Vec3 p, double& best, Vec3& point, Index& face) const {
    const Node& n = nodes_[id];
    if (boxDistanceSquared(n.box, p) >= best) return;
    if (n.left == kInvalid) {
      for (Index i = n.begin; i < n.end; ++i) {
        const Triangle& t = mesh_.faces[order_[i]];
        const Vec3 q = closestPointOnTriangle(p, mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]]);
        const double d = squaredNorm(q - p);
        if (d < best) best = d, point = q, face = order_[i];
      }
      return;
    }
    const double dl = boxDistanceSquared(nodes_[n.left].box, p);
    const double dr = boxDistanceSquared(nodes_[n.right].box, p);
    if (dl <= dr) {
      query(n.left, p, best, point, face);
      query(n.right, p, best, point, face);
    } else {
      query(n.right, p, best, point, face);
      query(n.left, p, best, point, face);
    }
  }

  const TriMesh& mesh_;
  std::vector<Index> order_;
  std::vector<Vec3> centroids_;
  std::vector<Node> nodes_;
};

// ---------------------------------------------------------------------------------------------
// Level set and meshing.

using openvdb_module::latticeShift;

TriMesh finishIsosurface(TriMesh mesh, Vec3 centre);

/// The zero level set of the closed mesh's narrow-band level set, as an outward triangle mesh
/// in the input's coordinates. `centre` is subtracted before converting to single precision.
TriMesh rebuildOnLattice(const TriMesh& closed, Vec3 centre, double voxel, Vec3 shift) {
  std::vector<std::array<float, 3>> points;
  points.reserve(closed.points.size());
  for (const Vec3& p : closed.points) {
    const Vec3 q = p - centre;
    points.push_back({static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)});
  }
  const openvdb_module::Isosurface surface =
      openvdb_module::api().rebuildLevelSet(points, closed.faces, voxel, shift, /*halfWidth=*/3.0f);
  return finishIsosurface(openvdb_module::triangulate(surface, centre), centre);
}

/// A meshed isosurface as a closed outward mesh: bubbles and unused points dropped.
TriMesh finishIsosurface(TriMesh mesh, Vec3 centre) {
  // Drop bubbles: components far below the voxel scale (a ten-thousandth of the volume)
  // are artefacts of the level set, not parts of the solid, and no decomposition of
  // them could be checked.
  {
    const EdgeTable edges = buildEdgeTable(mesh);
    Index count = 0;
    const std::vector<Index> component = faceComponents(mesh, edges, &count);
    if (count > 1) {
      std::vector<double> volume(count, 0.0);
      double total = 0;
      for (Index f = 0; f < mesh.numFaces(); ++f) {
        const Triangle& t = mesh.faces[f];
        const double v = tetVolume(centre, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
        volume[component[f]] += v;
        total += v;
      }
      std::vector<Triangle> kept;
      kept.reserve(mesh.faces.size());
      for (Index f = 0; f < mesh.numFaces(); ++f)
        if (std::abs(volume[component[f]]) >= 1e-4 * std::abs(total)) kept.push_back(mesh.faces[f]);
      mesh.faces = std::move(kept);
    }
  }
  // Drop points no face uses, keeping the order of the rest.
  std::vector<Index> remap(mesh.points.size(), kInvalid);
  for (const Triangle& t : mesh.faces)
    for (Index v : t) remap[v] = 0;
  Index next = 0;
  for (Index v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      mesh.points[next] = mesh.points[v];
      remap[v] = next++;
    }
  mesh.points.resize(next);
  for (Triangle& t : mesh.faces)
    for (Index& v : t) v = remap[v];
  // Orientation from the sign of the enclosed volume, whatever OpenVDB's winding convention.
  if (signedVolume(mesh) < 0)
    for (Triangle& t : mesh.faces) std::swap(t[1], t[2]);
  return mesh;
}

/// Vertex → faces, CSR.
void vertexFaces(const TriMesh& mesh, std::vector<Index>& offsets, std::vector<Index>& faces) {
  offsets.assign(mesh.numVertices() + 1, 0);
  for (const Triangle& t : mesh.faces)
    for (Index v : t) ++offsets[v + 1];
  for (Index v = 0; v < mesh.numVertices(); ++v) offsets[v + 1] += offsets[v];
  faces.resize(offsets.back());
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index f = 0; f < mesh.numFaces(); ++f)
    for (Index v : mesh.faces[f]) faces[fill[v]++] = f;
}

/// Moves each vertex of `mesh` onto the nearest point of `input` when that point is within
/// `maxMove`, the input face there faces the same way as the vertex (so vertices are not
/// pulled onto faces inside the solid, where the input overlaps itself), and every face around
/// the vertex keeps its orientation within 60° of the meshed one and at least a tenth of its
/// area. `only`, when not empty, restricts the moves to the vertices it flags.
void projectOntoInput(TriMesh& mesh, const TriMesh& original, const TriangleTree& tree, const TriMesh& input,
                      double maxMove, const std::vector<char>& only) {
  std::vector<Index> offsets, incident;
  vertexFaces(mesh, offsets, incident);
  std::vector<Vec3> originalCross(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) originalCross[f] = faceCross(original, f);
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    if (!only.empty() && !only[v]) continue;
    Vec3 normal;
    for (Index i = offsets[v]; i < offsets[v + 1]; ++i) normal += originalCross[incident[i]];
    normal = normalized(normal);
    const auto [target, face] = tree.closest(original.points[v]);
    if (face == kInvalid || norm(target - original.points[v]) > maxMove) continue;
    if (dot(faceNormal(input, face), normal) < 0.5) continue;
    const Vec3 before = mesh.points[v];
    mesh.points[v] = target;
    bool ok = true;
    for (Index i = offsets[v]; i < offsets[v + 1] && ok; ++i) {
      const Index f = incident[i];
      const Vec3 c = faceCross(mesh, f), c0 = originalCross[f];
      const double n0 = norm(c0), n1 = norm(c);
      ok = n1 >= 0.1 * n0 && dot(c, c0) >= 0.5 * n0 * n1;
    }
    if (!ok) mesh.points[v] = before;
  }
}

/// A closed solid TetGen can take, but for self-intersections (checked apart, after the
/// projection): a lattice point that volumeToMesh puts next to another can leave an edge
/// below TetGen's tolerance, which decompose() would refuse.
bool isValidSolid(const TriMesh& mesh) {
  if (mesh.faces.empty()) return false;
  const TopologyReport r = checkTopology(mesh);
  return r.isClosedSolid() && signedVolume(mesh) > 0 && !detail::featureSize(mesh).tooSmall();
}

/// Faces that cross, or that TetGen would take for touching.
bool selfIntersects(const TriMesh& mesh, std::vector<Index>* faces = nullptr) {
  SelfIntersectOptions o;
  o.maxPairs = 0;
  o.contactTolerance = detail::contactTolerance(boundingBox(mesh).diagonal());
  o.stopAtFirst = faces == nullptr;
  SelfIntersectionReport r = findSelfIntersections(mesh, o);
  if (faces) *faces = std::move(r.faces);
  return r.intersects();
}

/// Projection, then repairs of what it spoiled: vertices of faces it made intersect go back
/// to where volumeToMesh put them, a few rounds; the unprojected mesh if that does not do.
/// Returns false when even the unprojected mesh intersects itself.
bool projectAndVerify(TriMesh& mesh, const TriangleTree& tree, const TriMesh& input, double voxel, bool project) {
  if (!project) return !selfIntersects(mesh);
  const TriMesh original = mesh;
  projectOntoInput(mesh, original, tree, input, 0.75 * voxel, {});
  for (int round = 0; round < 4; ++round) {
    std::vector<Index> bad;
    if (!selfIntersects(mesh, &bad) && checkTopology(mesh).degenerateFaces == 0) return true;
    // Revert the vertices of the offending faces and of their neighbours.
    std::vector<char> revert(mesh.numVertices(), 0);
    for (Index f : bad)
      for (Index v : mesh.faces[f]) revert[v] = 1;
    std::vector<char> grown = revert;
    for (const Triangle& t : mesh.faces)
      if (revert[t[0]] || revert[t[1]] || revert[t[2]])
        for (Index v : t) grown[v] = 1;
    for (Index v = 0; v < mesh.numVertices(); ++v)
      if (grown[v]) mesh.points[v] = original.points[v];
  }
  mesh = original;
  return !selfIntersects(mesh);
}

// ---------------------------------------------------------------------------------------------
// k-d tree over points for nearest-neighbour queries.

class PointTree {
 public:
  explicit PointTree(std::vector<Vec3> points) : points_(std::move(points)), order_(points_.size()), axis_(points_.size()) {
    std::iota(order_.begin(), order_.end(), Index{0});
    build(0, static_cast<Index>(order_.size()));
  }

  /// Index of the nearest point (ties to the lower index).
  Index nearest(Vec3 p) const {
    double best = std::numeric_limits<double>::infinity();
    Index index = kInvalid;
    query(0, static_cast<Index>(order_.size()), p, best, index);
    return index;
  }

 private:
  void build(Index begin, Index end) {
    if (end - begin <= 1) return;
    Box box;
    for (Index i = begin; i < end; ++i) box.extend(points_[order_[i]]);
    const Vec3 size = box.size();
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    const Index mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](Index a, Index b) {
      return points_[a][axis] < points_[b][axis] || (points_[a][axis] == points_[b][axis] && a < b);
    });
    axis_[mid] = static_cast<unsigned char>(axis);
    build(begin, mid);
    build(mid + 1, end);
  }

  void query(Index begin, Index end, Vec3 p, double& best, Index& index) const {
    if (begin >= end) return;
    const Index mid = begin + (end - begin) / 2;
    const Index i = order_[mid];
    const double d = squaredNorm(points_[i] - p);
    if (d < best || (d == best && i < index)) best = d, index = i;
    if (end - begin == 1) return;
    const int axis = axis_[mid];
    const double delta = p[axis] - points_[i][axis];
    const bool leftFirst = delta <= 0;
    if (leftFirst) query(begin, mid, p, best, index);
    else query(mid + 1, end, p, best, index);
    if (delta * delta <= best) {
      if (leftFirst) query(mid + 1, end, p, best, index);
      else query(begin, mid, p, best, index);
    }
  }

  std::vector<Vec3> points_;
  std::vector<Index> order_;
  std::vector<unsigned char> axis_;
};

/// Sets every kInvalid entry of `map` (one per face of `from`) to the face of `to` whose
/// centroid is nearest (ties to the lower index): a k-d tree over `to`'s centroids, built
/// only when some entry is missing.
void fillNearest(const TriMesh& from, const TriMesh& to, std::vector<Index>& map) {
  if (std::find(map.begin(), map.end(), kInvalid) == map.end()) return;
  std::vector<Vec3> centroids(to.numFaces());
  for (Index f = 0; f < to.numFaces(); ++f) centroids[f] = faceCentroid(to, f);
  const PointTree tree(std::move(centroids));
  for (Index f = 0; f < from.numFaces(); ++f)
    if (map[f] == kInvalid) map[f] = tree.nearest(faceCentroid(from, f));
}

/// Refuses what no repair should turn into a solid: a double-sided (zero-thickness) surface
/// and a surface whose holes would make up more of the closed surface than the limit.
void refuseNonSolid(const SurfaceOpenness& o, const RepairOptions& options) {
  std::ostringstream msg;
  msg.precision(3);
  if (o.twinnedFraction() > options.maxTwinnedFraction) {
    msg << "the mesh is a double-sided (zero-thickness) surface, not a solid: " << o.twinnedFaces << " of " << o.faces
        << " faces (" << 100 * o.twinnedFraction() << "%, above the limit of " << 100 * options.maxTwinnedFraction
        << "%) have a twin on the same corners facing the other way, so it encloses no volume; "
           "repair mode 'thicken' (--repair thicken) rebuilds it as a thin solid";
    throw Error(ErrorCode::DegenerateFaces, msg.str());
  }
  if (o.holeAreaFraction() > options.maxHoleAreaFraction) {
    msg << "the mesh is an open surface, not a solid: closing its " << o.holes << (o.holes == 1 ? " hole" : " holes")
        << " (" << o.boundaryEdges << " boundary edges) would invent " << 100 * o.holeAreaFraction()
        << "% of the closed surface's area, above the limit of " << 100 * options.maxHoleAreaFraction << "%";
    throw Error(ErrorCode::OpenMesh, msg.str());
  }
}

/// A self-intersecting input's signed volume (the integral of its winding number) counts an
/// overlap as often as it is covered and a lobe turned inside out negatively, so the union
/// the rebuild makes may lie on either side of it: within a factor of two (every point covered
/// twice, or a lobe as large as the rest inverted) it is taken.
constexpr double kOverlapFactor = 2.0;

/// Whether a rebuilt volume moved too far from the input's: beyond maxVolumeChange either way
/// when the input's volume is a reference, otherwise beyond a factor of kOverlapFactor.
bool volumeOutOfLimits(double change, bool volumeIsReference, const RepairOptions& options) {
  if (!std::isfinite(change)) return true;
  if (volumeIsReference) return std::abs(change) > options.maxVolumeChange;
  return 1 + change > kOverlapFactor || 1 + change < 1 / kOverlapFactor;
}

// ---------------------------------------------------------------------------------------------
// Thickening: the solid of the points within half the thickness of the surface.

/// The unsigned distance to the surface `tree` holds, less `half`, sampled on the lattice of
/// spacing `voxel` around `centre` (shifted by `shift`) in 8³ blocks aligned with OpenVDB's
/// leaf nodes, and its zero isosurface in the input's coordinates. The distance less `half` is
/// 1-Lipschitz, so a block whose centre is farther from the zero set than the band plus the
/// block's half-diagonal holds no band voxel and is skipped (the module's flood fill signs it).
TriMesh thickenOnLattice(const TriangleTree& tree, const Box& bounds, Vec3 centre, double half, double voxel,
                         Vec3 shift) {
  constexpr int kHalfWidth = 3;
  const double band = kHalfWidth * voxel;
  int lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = static_cast<int>(std::floor((bounds.lo[i] - centre[i] - half - shift[i]) / voxel)) - kHalfWidth - 2;
    hi[i] = static_cast<int>(std::ceil((bounds.hi[i] - centre[i] + half - shift[i]) / voxel)) + kHalfWidth + 2;
    lo[i] = static_cast<int>(std::floor(lo[i] / 8.0)) * 8;
  }
  const double skipDistance = band + 3.5 * std::sqrt(3.0) * voxel;
  auto at = [&](int i, int j, int k) { return Vec3{i * voxel + shift.x, j * voxel + shift.y, k * voxel + shift.z}; };
  auto distance = [&](Vec3 relative) {
    const Vec3 p = centre + relative;
    return norm(tree.closest(p).first - p) - half;
  };
  std::vector<openvdb_module::SampleBlock> blocks;
  openvdb_module::SampleBlock block;
  for (int bi = lo[0]; bi <= hi[0]; bi += 8)
    for (int bj = lo[1]; bj <= hi[1]; bj += 8)
      for (int bk = lo[2]; bk <= hi[2]; bk += 8) {
        if (std::abs(distance(at(bi, bj, bk) + Vec3{3.5, 3.5, 3.5} * voxel)) > skipDistance) continue;
        bool anyInBand = false;
        for (int n = 0; n < 512; ++n) {
          const double d = distance(at(bi + (n >> 6), bj + ((n >> 3) & 7), bk + (n & 7)));
          anyInBand |= std::abs(d) < band;
          block.values[n] = static_cast<float>(std::clamp(d, -band, band));
        }
        if (!anyInBand) continue;
        block.origin = {bi, bj, bk};
        blocks.push_back(block);
      }
  const openvdb_module::Isosurface surface =
      openvdb_module::api().meshSampledLevelSet(blocks, voxel, shift, static_cast<float>(band));
  return finishIsosurface(openvdb_module::triangulate(surface, centre), centre);
}

/// RepairMode::Thicken on an input that is not a valid solid (see RepairOptions::thickness).
void thicken(const TriMesh& input, const detail::SurfaceDiagnosis& diagnosis, const RepairOptions& options,
             RepairedSurface& result) {
  const Box bounds = boundingBox(input);
  const double diagonal = bounds.diagonal();
  if (!(diagonal > 0)) throw Error(diagnosis.code, diagnosis.message + "; it is a point and cannot be thickened");
  const double thickness = options.thickness > 0 ? options.thickness : kDefaultThicknessFraction * diagonal;
  const double finest = diagonal / 1024;  // a cap on the lattice: about 1024 voxels across
  const double voxel = options.voxelSize > 0 ? options.voxelSize : std::max(thickness / 2.5, finest);
  if (thickness < 2 * voxel) {
    std::ostringstream msg;
    msg << "repair: a thickness of " << thickness << " is below two voxels (" << 2 * voxel
        << "); give a larger thickness or a smaller voxel";
    throw Error(ErrorCode::InvalidArgument, msg.str());
  }
  const Vec3 centre = (bounds.lo + bounds.hi) * 0.5;
  const TriangleTree tree(input);
  constexpr int kShifts = 4;
  bool found = false;
  for (int shift = 0; shift < kShifts && !found; ++shift) {
    ++result.attempts;
    result.mesh = thickenOnLattice(tree, bounds, centre, thickness / 2, voxel, latticeShift(shift, voxel));
    found = isValidSolid(result.mesh) && !selfIntersects(result.mesh);
  }
  if (!found)
    throw Error(diagnosis.code, diagnosis.message + "; it cannot be thickened: no lattice gave a closed, manifold, "
                                                    "non-self-intersecting surface (" +
                                    std::to_string(result.attempts) + " attempts)");
  // The reference: the surface's area (each side of a double-sided surface counted once)
  // times the thickness, which the shell's rims and folds move by a fraction only.
  const SurfaceOpenness o = measureOpenness(input);
  result.inputVolume = o.surfaceArea * (1 - 0.5 * o.twinnedFraction()) * thickness;
  result.volumeChange = signedVolume(result.mesh) / result.inputVolume - 1;
  if (volumeOutOfLimits(result.volumeChange, /*volumeIsReference=*/false, options)) {
    std::ostringstream msg;
    msg << diagnosis.message << "; it cannot be thickened: the shell's volume is " << 1 + result.volumeChange
        << " times the surface's area times the thickness, beyond the factor of 2 allowed";
    throw Error(diagnosis.code, msg.str());
  }
  result.rebuilt = true;
  result.method = RepairMethod::Thickened;
  result.thickness = thickness;
  result.voxelSize = voxel;
  result.facesTouched = input.numFaces();
  result.facesAdded = result.mesh.numFaces();
  result.inputToSurface = mapFacesToNearest(input, result.mesh);
  result.surfaceToInput = mapFacesToNearest(result.mesh, input);
}

}  // namespace

const char* toString(RepairMode mode) {
  switch (mode) {
    case RepairMode::Never: return "never";
    case RepairMode::Auto: return "auto";
    case RepairMode::Always: return "always";
    case RepairMode::Thicken: return "thicken";
  }
  return "?";
}

const char* toString(RepairMethod method) {
  switch (method) {
    case RepairMethod::None: return "none";
    case RepairMethod::Flipped: return "flipped";
    case RepairMethod::Local: return "local";
    case RepairMethod::Voxel: return "voxel";
    case RepairMethod::Thickened: return "thickened";
  }
  return "?";
}

namespace {

/// The voxel rebuild of `closed` (the input, cleaned and with its holes closed): the lattice
/// shifts and refinements of the file comment, into result.mesh, volumeChange, voxelSize and
/// attempts. Throws the input's code (Internal for a sound input) when no lattice gives a
/// valid surface or the volume moves beyond the limit.
void rebuildByVoxels(const TriMesh& input, const TriMesh& closed, const detail::SurfaceDiagnosis& diagnosis,
                     const RepairOptions& options, RepairedSurface& result) {
  const Box bounds = boundingBox(closed);
  const Vec3 size = bounds.size();
  const double extent = std::max({size.x, size.y, size.z});
  if (!(extent > 0)) throw Error(ErrorCode::OpenMesh, "the mesh encloses no volume (it is flat)");
  const Vec3 centre = (bounds.lo + bounds.hi) * 0.5;

  double voxel = options.voxelSize;
  if (voxel == 0) {
    const double area = surfaceArea(input);
    // A surface crosses about (|n_x| + |n_y| + |n_z|) · area / h² voxel faces, 1.5 · area / h²
    // on average over orientations, and each crossed voxel face gives two triangles.
    voxel = std::sqrt(3 * area / (options.facesPerInputFace * input.numFaces()));
    voxel = std::min(voxel, extent / options.minVoxelsAcross);
    voxel = std::max(voxel, extent / 2048);  // a hard cap on the lattice
  }

  const TriangleTree tree(closed);
  constexpr int kShifts = 4;
  // The closed input's signed volume is the solid's only where nothing overlaps: not where
  // the input crosses itself, nor where a fan closing a hole crosses the input (a piece that
  // reaches into the hole, which then counts twice).
  const bool volumeIsReference = result.inputVolume > 0 && !selfIntersects(closed);
  bool found = false;
  for (int refinement = 0; refinement <= options.maxRefinements; ++refinement) {
    const double h = voxel / std::pow(1.5, refinement);
    bool valid = false;
    TriMesh mesh;
    for (int shift = 0; shift < kShifts && !valid; ++shift) {
      ++result.attempts;
      try {
        mesh = rebuildOnLattice(closed, centre, h, latticeShift(shift, h));
      } catch (const Error&) {
        throw;  // the module missing, or a cancellation: not the lattice's fault
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception&) {
        continue;  // OpenVDB refusing the lattice (a voxel too small for single precision)
      }
      if (!isValidSolid(mesh)) continue;
      valid = projectAndVerify(mesh, tree, closed, h, options.projectToInput) && isValidSolid(mesh);
    }
    if (!valid) continue;
    const double volume = signedVolume(mesh);
    const double change = result.inputVolume > 0 ? (volume - result.inputVolume) / result.inputVolume : 0;
    if (!found || std::abs(change) < std::abs(result.volumeChange) || !volumeIsReference) {
      result.mesh = std::move(mesh);
      result.volumeChange = change;
      result.voxelSize = h;
      found = true;
    }
    if (!volumeIsReference || std::abs(change) <= options.maxVolumeChange) break;
  }
  // The input's own problem is what the caller is told when its repair fails: a sound input
  // (rebuilt under RepairMode::Always) that no lattice can mesh is the rebuild's failure.
  const ErrorCode failure = diagnosis.valid ? ErrorCode::Internal : diagnosis.code;
  const std::string what = diagnosis.valid ? "repair: " : diagnosis.message + "; it cannot be repaired: ";
  if (!found)
    throw Error(failure, what + "no lattice gave a closed, manifold, non-self-intersecting surface (" +
                             std::to_string(result.attempts) + " attempts)");
  if (volumeOutOfLimits(result.volumeChange, volumeIsReference, options)) {
    std::ostringstream msg;
    if (volumeIsReference)
      msg << what << "the voxel rebuild changed the volume by " << std::showpos << 100 * result.volumeChange
          << std::noshowpos << "%, beyond the limit of " << 100 * options.maxVolumeChange << "%";
    else
      msg << what << "the voxel rebuild changed the volume by a factor of " << 1 + result.volumeChange
          << ", beyond the factor of " << kOverlapFactor
          << " allowed where the input or its hole fills intersect themselves";
    throw Error(failure, msg.str());
  }
}

}  // namespace

RepairedSurface repairSurface(const TriMesh& input, const RepairOptions& options) {
  if (!(options.voxelSize >= 0) || !std::isfinite(options.voxelSize))
    throw Error(ErrorCode::InvalidArgument, "repair: the voxel size must be positive (or 0 to choose it)");
  if (!(options.facesPerInputFace > 0) || !std::isfinite(options.facesPerInputFace))
    throw Error(ErrorCode::InvalidArgument, "repair: facesPerInputFace must be positive");
  if (!(options.thickness >= 0) || !std::isfinite(options.thickness))
    throw Error(ErrorCode::InvalidArgument, "repair: the thickness must be positive (or 0 to choose it)");
  if (options.minVoxelsAcross < 1 || options.maxRefinements < 0 || !(options.maxVolumeChange >= 0))
    throw Error(ErrorCode::InvalidArgument, "repair: minVoxelsAcross must be ≥ 1, maxRefinements and maxVolumeChange ≥ 0");
  validateIndices(input, "the mesh");
  if (input.faces.empty()) throw Error(ErrorCode::OpenMesh, "the mesh has no faces");

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return secondsSince(start); };
  RepairedSurface result;
  const detail::SurfaceDiagnosis diagnosis = detail::diagnoseSurface(input);
  result.checkSeconds = elapsed();
  result.inputProblems = diagnosis.problems;
  result.inputIntersectingPairs = diagnosis.intersectingPairs;
  if (options.mode == RepairMode::Never && !diagnosis.valid) throw Error(diagnosis.code, diagnosis.message);
  if (options.mode != RepairMode::Always && diagnosis.valid) {
    result.mesh = input;
    result.checked = detail::CheckedSurfaceIssuer::issue(input);
    return result;
  }
  if ((options.mode == RepairMode::Auto || options.mode == RepairMode::Thicken) && diagnosis.onlyInsideOut) {
    result.mesh = input;
    for (Triangle& t : result.mesh.faces) std::swap(t[1], t[2]);
    result.inputVolume = -signedVolume(input);
    result.rebuilt = true;
    result.method = RepairMethod::Flipped;
    result.facesTouched = input.numFaces();
    result.seconds = elapsed();
    return result;
  }

  if (options.mode == RepairMode::Thicken && !detail::featureSize(input).tooLarge()) {
    thicken(input, diagnosis, options, result);
    result.seconds = elapsed();
    return result;
  }
  if (detail::featureSize(input).tooLarge())
    throw Error(ErrorCode::DegenerateFaces, "the mesh is too large for double precision (bounding-box diagonal " +
                                                std::to_string(boundingBox(input).diagonal()) +
                                                ", the limit 1e75) and cannot be repaired; scale it down");
  refuseNonSolid(measureOpenness(input), options);
  // Duplicates and misoriented faces are dropped by the local repair but would make the fans'
  // volume count some of the solid twice or with the wrong sign: the rebuild starts from the
  // input without them.
  const TriMesh closed = closeHoles(withoutDuplicatesOriented(input));
  result.inputVolume = std::abs(signedVolume(closed));
  if (!(result.inputVolume > 0))
    throw Error(diagnosis.valid ? ErrorCode::OpenMesh : diagnosis.code,
                (diagnosis.valid ? std::string("the mesh") : diagnosis.message + "; it") +
                    " encloses no volume (its signed volume, holes closed, is 0) and cannot be repaired");
  if (options.mode == RepairMode::Auto && options.tryLocal) {
    LocalRepair local = repairLocally(input, options.local);
    if (local.ok) {
      const double change =
          result.inputVolume > 0 ? (signedVolume(local.mesh) - result.inputVolume) / result.inputVolume : 0;
      if (result.inputVolume > 0 && std::abs(change) <= options.maxVolumeChange) {
        // Dropped input faces go to their nearest output face, fill faces to their nearest
        // input face.
        fillNearest(input, local.mesh, local.inputToSurface);
        fillNearest(local.mesh, input, local.surfaceToInput);
        result.mesh = std::move(local.mesh);
        result.inputToSurface = std::move(local.inputToSurface);
        result.surfaceToInput = std::move(local.surfaceToInput);
        result.rebuilt = true;
        result.method = RepairMethod::Local;
        result.facesTouched = local.facesTouched;
        result.facesAdded = local.facesAdded;
        result.holesFilled = local.holesFilled;
        result.verticesMerged = local.verticesMerged;
        result.volumeChange = change;
        result.seconds = elapsed();
        return result;
      }
      std::ostringstream msg;
      msg << "the volume would change by " << 100 * change << "%, above the limit of "
          << 100 * options.maxVolumeChange << "%";
      local.failure = msg.str();
    }
    result.localFailure = std::move(local.failure);
  }

  rebuildByVoxels(input, closed, diagnosis, options, result);
  result.rebuilt = true;
  result.method = RepairMethod::Voxel;
  result.facesTouched = input.numFaces();
  result.facesAdded = result.mesh.numFaces();
  result.inputToSurface = mapFacesToNearest(input, result.mesh);
  result.surfaceToInput = mapFacesToNearest(result.mesh, input);
  result.seconds = elapsed();
  return result;
}

std::vector<Index> mapFacesToNearest(const TriMesh& input, const TriMesh& rebuilt) {
  validateIndices(input, "the input mesh");
  validateIndices(rebuilt, "the rebuilt mesh");
  if (rebuilt.faces.empty()) throw Error(ErrorCode::InvalidArgument, "mapFacesToNearest: the rebuilt mesh has no faces");
  std::vector<Index> map(input.numFaces(), kInvalid);
  fillNearest(input, rebuilt, map);
  return map;
}

}  // namespace sealdec
