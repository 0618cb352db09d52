/// @file self_intersect.cpp
/// @brief Self-intersection detection: a BVH over face boxes, and exact triangle–triangle
/// tests that know what adjacent faces are allowed to share.
///
/// The triangle–triangle test rests on one fact: if two closed triangles meet, some edge
/// of one meets the other (an extreme point of their convex intersection lies on the
/// boundary of one of them). So every test reduces to closed segment–triangle tests,
/// decided by orient3d, and by orient2d in a coordinate projection when the segment lies
/// in the triangle's plane. Adjacent faces are tested for contact beyond the shared
/// vertex or edge only (see the header for the rules).

#include "sealdec/self_intersect.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>

#include "check/predicates.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "util/disjoint_sets.h"

namespace sealdec {
namespace {

// --- Exact geometric tests -----------------------------------------------------------

struct Pt2 {
  double x, y;
};

inline Pt2 project(const Vec3& p, int drop) { return {p[(drop + 1) % 3], p[(drop + 2) % 3]}; }

inline int o2(const Pt2& a, const Pt2& b, const Pt2& c) { return orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

/// x lies in the bounding box of segment pq (x is known to be collinear with p, q).
inline bool inSegmentBox(const Pt2& p, const Pt2& q, const Pt2& x) {
  return std::min(p.x, q.x) <= x.x && x.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= x.y &&
         x.y <= std::max(p.y, q.y);
}

/// Closed segments pq and rs in the plane have a common point.
bool segmentsIntersect2d(const Pt2& p, const Pt2& q, const Pt2& r, const Pt2& s) {
  const int d1 = o2(p, q, r), d2 = o2(p, q, s);
  const int d3 = o2(r, s, p), d4 = o2(r, s, q);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && inSegmentBox(p, q, r)) || (d2 == 0 && inSegmentBox(p, q, s)) ||
         (d3 == 0 && inSegmentBox(r, s, p)) || (d4 == 0 && inSegmentBox(r, s, q));
}

/// Closed segment pq meets closed triangle abc, all in one plane; `drop` is an axis in
/// whose projection abc is not degenerate.
bool coplanarSegmentTriangle(const Vec3& p3, const Vec3& q3, const Vec3& a3, const Vec3& b3, const Vec3& c3, int drop) {
  const Pt2 p = project(p3, drop), q = project(q3, drop);
  const Pt2 a = project(a3, drop), b = project(b3, drop), c = project(c3, drop);
  const int s = o2(a, b, c);  // nonzero
  auto inside = [&](const Pt2& x) { return o2(a, b, x) != -s && o2(b, c, x) != -s && o2(c, a, x) != -s; };
  if (inside(p) || inside(q)) return true;
  return segmentsIntersect2d(p, q, a, b) || segmentsIntersect2d(p, q, b, c) || segmentsIntersect2d(p, q, c, a);
}

/// Closed segment pq meets the closed, non-degenerate triangle abc. sp, sq are the
/// orientations of p and q against the triangle's plane (orient3d(a, b, c, ·)).
bool segmentTriangle(const Vec3& p, const Vec3& q, int sp, int sq, const Vec3& a, const Vec3& b, const Vec3& c,
                     int drop) {
  if (sp == sq && sp != 0) return false;  // strictly on one side
  if (sp == 0 && sq == 0) return coplanarSegmentTriangle(p, q, a, b, c, drop);
  // pq crosses or touches the plane at one point; it is in the triangle iff the line pq
  // passes the three edges on the same side.
  const int s1 = orient3d(p, q, a, b);
  const int s2 = orient3d(p, q, b, c);
  const int s3 = orient3d(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

/// The segment from v towards x, with x in the plane of the non-degenerate triangle
/// (v, c, d), enters that triangle beyond v: x − v points into the triangle's corner at v.
bool entersCorner(const Vec3& v, const Vec3& c, const Vec3& d, const Vec3& x, int drop) {
  const int s = orient2dProjected(v, c, d, drop);
  return orient2dProjected(v, c, x, drop) != -s && orient2dProjected(v, x, d, drop) != -s;
}

/// All three filtered orientations of q[] against the plane of p[] are certainly
/// nonzero and of one sign.
inline bool certainlyOneSide(const Vec3* p, const Vec3* q) {
  const int s0 = detail::orient3dFilter(p[0], p[1], p[2], q[0]);
  if (s0 == 0 || s0 == detail::kUncertain) return false;
  return detail::orient3dFilter(p[0], p[1], p[2], q[1]) == s0 && detail::orient3dFilter(p[0], p[1], p[2], q[2]) == s0;
}

/// The line through p[i], p[j] has p's third corner on one side and all of q strictly
/// on the other side, in the projection without axis `drop`.
inline bool edgeSeparates2d(const Pt2* p, int i, int j, const Pt2* q) {
  const int s = o2(p[i], p[j], p[3 - i - j]);
  if (s == 0) return false;
  return o2(p[i], p[j], q[0]) == -s && o2(p[i], p[j], q[1]) == -s && o2(p[i], p[j], q[2]) == -s;
}

/// The projections of the two triangles along axis `drop` are disjoint (an edge of one
/// separates them), so the triangles are. Sound for any axis, decisive for coplanar ones.
bool separatedInProjection(const Vec3* p3, const Vec3* q3, int drop) {
  const Pt2 p[3] = {project(p3[0], drop), project(p3[1], drop), project(p3[2], drop)};
  const Pt2 q[3] = {project(q3[0], drop), project(q3[1], drop), project(q3[2], drop)};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (edgeSeparates2d(p, i, j, q) || edgeSeparates2d(q, i, j, p)) return true;
  }
  return false;
}

/// Triangles without a common vertex index meet anywhere. A degenerate triangle
/// (drop < 0) is the union of its edges, tested against the other triangle.
bool disjointFacesIntersect(const Vec3* p, int dropP, const Vec3* q, int dropQ) {
  if (dropP < 0 && dropQ < 0) return false;  // two segments: not tested (see header)
  // Cheap certificates of disjointness first: one triangle strictly on one side of the
  // other's plane (filtered), or separated in a projection (the near-coplanar case).
  if (dropP >= 0 && certainlyOneSide(p, q)) return false;
  if (dropQ >= 0 && certainlyOneSide(q, p)) return false;
  if (separatedInProjection(p, q, dropP >= 0 ? dropP : dropQ)) return false;

  int oq[3] = {0, 0, 0}, op[3] = {0, 0, 0};
  if (dropP >= 0) {
    for (int i = 0; i < 3; ++i) oq[i] = orient3d(p[0], p[1], p[2], q[i]);
    if (oq[0] == oq[1] && oq[1] == oq[2] && oq[0] != 0) return false;
  }
  if (dropQ >= 0) {
    for (int i = 0; i < 3; ++i) op[i] = orient3d(q[0], q[1], q[2], p[i]);
    if (op[0] == op[1] && op[1] == op[2] && op[0] != 0) return false;
  }
  if (dropP >= 0) {
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (segmentTriangle(q[i], q[j], oq[i], oq[j], p[0], p[1], p[2], dropP)) return true;
    }
  }
  if (dropQ >= 0) {
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (segmentTriangle(p[i], p[j], op[i], op[j], q[0], q[1], q[2], dropQ)) return true;
    }
  }
  return false;
}

/// In the projection without `drop`, where (v, a, b) is a proper triangle: the corners
/// of (v, a, b) and (v, c, d) at v overlap beyond v. False when (v, c, d) projects to a
/// segment (no conclusion is drawn from it then).
bool cornersOverlap2d(const Vec3& v3, const Vec3& a3, const Vec3& b3, const Vec3& c3, const Vec3& d3, int drop,
                      bool& decided) {
  const Pt2 v = project(v3, drop), a = project(a3, drop), b = project(b3, drop);
  const Pt2 c = project(c3, drop), d = project(d3, drop);
  const int s1 = o2(v, a, b), s2 = o2(v, c, d);
  decided = s1 != 0 && s2 != 0;
  if (!decided) return false;
  // Two convex corners with a common apex overlap iff a bounding ray of one lies in the
  // other (closed).
  auto rayIn = [](const Pt2& apex, const Pt2& from, const Pt2& to, int s, const Pt2& x) {
    return o2(apex, from, x) != -s && o2(apex, x, to) != -s;
  };
  return rayIn(v, a, b, s1, c) || rayIn(v, a, b, s1, d) || rayIn(v, c, d, s2, a) || rayIn(v, c, d, s2, b);
}

/// Non-degenerate triangles (v, a, b) and (v, c, d) sharing the vertex v meet elsewhere.
bool sharedVertexIntersect(const Vec3& v, const Vec3& a, const Vec3& b, int drop1, const Vec3& c, const Vec3& d,
                           int drop2) {
  // Cheap certificates first: one face minus v strictly on one side of the other's plane
  // (filtered), or corners at v disjoint in the projection where face 1 is proper (two
  // triangles whose projections meet only at v's image meet only at v).
  {
    const int fa = detail::orient3dFilter(v, c, d, a);
    if (fa != 0 && fa != detail::kUncertain && detail::orient3dFilter(v, c, d, b) == fa) {
      return false;
    }
    const int fc = detail::orient3dFilter(v, a, b, c);
    if (fc != 0 && fc != detail::kUncertain && detail::orient3dFilter(v, a, b, d) == fc) {
      return false;
    }
    bool decided = false;
    if (!cornersOverlap2d(v, a, b, c, d, drop1, decided) && decided) return false;
  }
  const int oa = orient3d(v, c, d, a), ob = orient3d(v, c, d, b);
  if (oa == ob && oa != 0) return false;
  const int oc = orient3d(v, a, b, c), od = orient3d(v, a, b, d);
  if (oc == od && oc != 0) return false;
  // A common point other than v lies on an edge of one face and in the other: on an edge
  // opposite v, or on an edge from v that then lies in the other face's plane.
  if (segmentTriangle(a, b, oa, ob, v, c, d, drop2)) return true;
  if (segmentTriangle(c, d, oc, od, v, a, b, drop1)) return true;
  if (oa == 0 && entersCorner(v, c, d, a, drop2)) return true;
  if (ob == 0 && entersCorner(v, c, d, b, drop2)) return true;
  if (oc == 0 && entersCorner(v, a, b, c, drop1)) return true;
  if (od == 0 && entersCorner(v, a, b, d, drop1)) return true;
  return false;
}

/// Non-degenerate triangles (u, w, a) and (u, w, c) sharing the edge uw meet beyond it
/// iff they are coplanar and on the same side of the edge's line.
bool sharedEdgeIntersect(const Vec3& u, const Vec3& w, const Vec3& a, const Vec3& c, int drop1) {
  // Same side in face 1's projection first: exact, cheap, and it settles the usual case
  // (a and c on opposite sides), coplanar or not.
  if (orient2dProjected(u, w, a, drop1) != orient2dProjected(u, w, c, drop1)) return false;
  return orient3d(u, w, a, c) == 0;
}

/// An axis whose coordinate projection keeps the triangle non-degenerate (the normal's
/// largest component when that is exactly nonzero), or -1 when the corners are collinear.
int projectionAxis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  const double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return m[i] > m[j]; });
  for (int k : order) {
    if (orient2dProjected(a, b, c, k) != 0) return k;
  }
  return -1;
}

// --- Near contacts ------------------------------------------------------------------

/// Squared distance between the segments pq and rs (Ericson 5.1.9).
double squaredSegmentDistance(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  const Vec3 d1 = q - p, d2 = s - r, w = p - r;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, w);
  double t1 = 0, t2 = 0;
  if (a <= 0 && e <= 0) return squaredNorm(w);
  if (a <= 0) {
    t2 = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, w);
    if (e <= 0) {
      t1 = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2), denominator = a * e - b * b;
      t1 = denominator > 0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t2 = (b * t1 + f) / e;
      if (t2 < 0) {
        t2 = 0;
        t1 = std::clamp(-c / a, 0.0, 1.0);
      } else if (t2 > 1) {
        t2 = 1;
        t1 = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return squaredNorm(p + d1 * t1 - (r + d2 * t2));
}

/// Whether two triangles that do not intersect come closer than sqrt(squared): their
/// distance is attained at a corner of one against the other or between two edges.
bool closerThan(const Vec3* p, const Vec3* q, double squared) {
  for (int i = 0; i < 3; ++i)
    if (squaredNorm(p[i] - closestPointOnTriangle(p[i], q[0], q[1], q[2])) < squared ||
        squaredNorm(q[i] - closestPointOnTriangle(q[i], p[0], p[1], p[2])) < squared)
      return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (squaredSegmentDistance(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3]) < squared) return true;
  return false;
}

// --- Bounding-volume hierarchy -------------------------------------------------------

/// A box in single precision, rounded outwards from the double coordinates so that it
/// contains the face: box tests stay conservative (they only select pairs to test).
struct Aabb {
  float lo[3], hi[3];
};

inline float roundDown(double x) {
  if (!(x > -std::numeric_limits<float>::max())) return -std::numeric_limits<float>::infinity();
  if (x > std::numeric_limits<float>::max()) return std::numeric_limits<float>::max();
  const float f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

inline float roundUp(double x) {
  if (!(x < std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
  if (x < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::max();
  const float f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

inline bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] && a.lo[2] <= b.hi[2] &&
         b.lo[2] <= a.hi[2];
}

inline void merge(Aabb& a, const Aabb& b) {
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = std::min(a.lo[k], b.lo[k]);
    a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
}

inline float halfArea(const Aabb& a) {
  const float dx = a.hi[0] - a.lo[0], dy = a.hi[1] - a.lo[1], dz = a.hi[2] - a.lo[2];
  return dx * dy + dy * dz + dz * dx;
}

constexpr Index kLeafSize = 4;

struct Node {
  Aabb box;
  Index start = 0;  ///< leaf: first slot in the face order
  Index count = 0;  ///< leaf: number of faces; 0 for an inner node
  Index right = 0;  ///< inner node: the right child (the left child is the next node)
};

class Detector {
 public:
  Detector(const TriMesh& mesh, const SelfIntersectOptions& options) : mesh_(mesh), options_(options) {}

  SelfIntersectionReport run() {
    const Index n = mesh_.numFaces();
    const Index nv = mesh_.numVertices();
    SelfIntersectionReport report;
    if (n == 0) return report;

    // Validate, classify, and order the faces along a Morton curve; then lay out the
    // per-face data in that (slot) order so leaves read contiguous memory.
    std::vector<signed char> drops(n);
    for (Index f = 0; f < n; ++f) {
      const Triangle& t = mesh_.faces[f];
      for (Index v : t) {
        if (v >= nv) {
          throw Error(ErrorCode::InvalidArgument, "face " + std::to_string(f) + " refers to vertex " +
                                                      std::to_string(v) + " of " + std::to_string(nv));
        }
      }
      const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
      drops[f] = static_cast<signed char>(
          repeated ? -1 : projectionAxis(mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]]));
      if (drops[f] < 0) ++report.degenerateFaces;
    }
    sortByMortonCode();

    slotFaces_.resize(n);
    slotBoxes_.resize(n);
    slotDrops_.resize(n);
    for (Index s = 0; s < n; ++s) {
      const Index f = faceOf(s);
      const Triangle& t = slotFaces_[s] = mesh_.faces[f];
      slotDrops_[s] = drops[f];
      const Vec3 &a = mesh_.points[t[0]], &b = mesh_.points[t[1]], &c = mesh_.points[t[2]];
      // Grown by the contact tolerance, so that faces closer than it have overlapping boxes.
      const double grow = options_.contactTolerance > 0 ? options_.contactTolerance : 0;
      for (int k = 0; k < 3; ++k) {
        slotBoxes_[s].lo[k] = roundDown(std::min({a[k], b[k], c[k]}) - grow);
        slotBoxes_[s].hi[k] = roundUp(std::max({a[k], b[k], c[k]}) + grow);
      }
    }
    if (options_.contactTolerance > 0) {
      // Pieces joined through shared vertices (union-find, the lowest vertex the root).
      DisjointSets pieces(nv);
      for (const Triangle& t : mesh_.faces)
        for (int k = 1; k < 3; ++k) pieces.unite(t[0], t[k]);
      slotPiece_.resize(n);
      for (Index s = 0; s < n; ++s) slotPiece_[s] = pieces.find(slotFaces_[s][0]);
    }
    nodes_.reserve(2 * (n / kLeafSize + 1));
    build(0, n);
    involved_.assign(n, 0);

    selfTraverse(0);

    report.numPairs = numPairs_;
    report.nearPairs = nearPairs_;
    report.pairs.resize(kept_.size());
    for (std::size_t i = kept_.size(); i-- > 0;) {
      report.pairs[i] = kept_.top();
      kept_.pop();
    }
    for (Index f = 0; f < n; ++f) {
      if (involved_[f]) report.faces.push_back(f);
    }
    return report;
  }

 private:
  /// Builds the subtree over slots [begin, end) of faces sorted by Morton code: split where
  /// the highest bit in which the range's codes differ changes (an octree-like spatial
  /// split), or in the middle when all codes are equal. Boxes are merged bottom-up.
  Index build(Index begin, Index end) {
    const Index id = static_cast<Index>(nodes_.size());
    nodes_.emplace_back();
    if (end - begin <= kLeafSize) {
      Aabb box = slotBoxes_[begin];
      for (Index i = begin + 1; i < end; ++i) merge(box, slotBoxes_[i]);
      nodes_[id].box = box;
      nodes_[id].start = begin;
      nodes_[id].count = end - begin;
      return id;
    }
    const std::uint64_t first = keys_[begin] >> 32, last = keys_[end - 1] >> 32;
    Index mid = begin + (end - begin) / 2;
    if (first != last) {
      // The first slot whose code has the top differing bit set.
      const int bit = 63 - std::countl_zero(first ^ last);
      const std::uint64_t prefix = (last >> bit) << bit;
      mid = static_cast<Index>(std::lower_bound(keys_.begin() + begin, keys_.begin() + end, prefix << 32) -
                               keys_.begin());
    }
    const Index left = build(begin, mid);
    const Index right = build(mid, end);
    Aabb box = nodes_[left].box;
    merge(box, nodes_[right].box);
    nodes_[id].box = box;
    nodes_[id].right = right;
    return id;
  }

  Index faceOf(Index slot) const { return static_cast<Index>(keys_[slot] & 0xffffffffu); }

  /// keys_[f] = (Morton code of the face's box centre) << 32 | f, sorted ascending
  /// (least-significant-digit radix sort: stable, so equal codes stay in face order).
  void sortByMortonCode() {
    const Index n = mesh_.numFaces();
    auto centre = [&](Index f, int k) {
      const Triangle& t = mesh_.faces[f];
      const double a = mesh_.points[t[0]][k], b = mesh_.points[t[1]][k], c = mesh_.points[t[2]][k];
      return 0.5 * (std::min({a, b, c}) + std::max({a, b, c}));
    };
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::numeric_limits<double>::infinity();
      hi[k] = -std::numeric_limits<double>::infinity();
    }
    for (Index f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) {
        const double c = centre(f, k);
        lo[k] = std::min(lo[k], c);
        hi[k] = std::max(hi[k], c);
      }
    }
    double scale[3];
    for (int k = 0; k < 3; ++k) scale[k] = hi[k] > lo[k] ? 1023.0 / (hi[k] - lo[k]) : 0.0;
    auto spread = [](std::uint64_t v) {  // 10 bits → every third bit
      v = (v | (v << 16)) & 0x030000FFull;
      v = (v | (v << 8)) & 0x0300F00Full;
      v = (v | (v << 4)) & 0x030C30C3ull;
      v = (v | (v << 2)) & 0x09249249ull;
      return v;
    };
    keys_.resize(n);
    for (Index f = 0; f < n; ++f) {
      std::uint64_t code = 0;
      for (int k = 0; k < 3; ++k) {
        const double q = std::clamp((centre(f, k) - lo[k]) * scale[k], 0.0, 1023.0);
        code |= spread(static_cast<std::uint64_t>(q)) << (2 - k);
      }
      keys_[f] = code << 32 | f;
    }
    std::vector<std::uint64_t> tmp(n);
    for (int shift = 32; shift < 62; shift += 10) {
      Index count[1025] = {};
      for (std::uint64_t key : keys_) ++count[((key >> shift) & 1023) + 1];
      for (int d = 0; d < 1024; ++d) count[d + 1] += count[d];
      for (std::uint64_t key : keys_) tmp[count[(key >> shift) & 1023]++] = key;
      keys_.swap(tmp);
    }
  }

  void selfTraverse(Index id) {
    if (done_) return;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (Index i = node.start; i < node.start + node.count; ++i) {
        for (Index j = i + 1; j < node.start + node.count; ++j) testSlots(i, j);
      }
      return;
    }
    selfTraverse(id + 1);
    selfTraverse(node.right);
    crossTraverse(id + 1, node.right);
  }

  void crossTraverse(Index a, Index b) {
    if (done_) return;
    const Node& na = nodes_[a];
    const Node& nb = nodes_[b];
    if (!overlaps(na.box, nb.box)) return;
    const bool leafA = na.count > 0, leafB = nb.count > 0;
    if (leafA && leafB) {
      for (Index i = na.start; i < na.start + na.count; ++i) {
        for (Index j = nb.start; j < nb.start + nb.count; ++j) testSlots(i, j);
      }
      return;
    }
    if (leafA || (!leafB && halfArea(nb.box) > halfArea(na.box))) {
      crossTraverse(a, b + 1);
      crossTraverse(a, nb.right);
    } else {
      crossTraverse(a + 1, b);
      crossTraverse(na.right, b);
    }
  }

  void testSlots(Index i, Index j) {
    if (done_ || !overlaps(slotBoxes_[i], slotBoxes_[j])) return;
    if (!facesIntersect(i, j)) {
      if (!(options_.contactTolerance > 0) || !nearContact(i, j)) return;
      ++nearPairs_;
    }
    Index f = faceOf(i), g = faceOf(j);
    if (f > g) std::swap(f, g);
    ++numPairs_;
    involved_[f] = involved_[g] = 1;
    const std::array<Index, 2> pair{f, g};
    if (kept_.size() < options_.maxPairs) {
      kept_.push(pair);
    } else if (options_.maxPairs > 0 && pair < kept_.top()) {
      kept_.pop();
      kept_.push(pair);
    }
    if (options_.stopAtFirst) done_ = true;
  }

  bool facesIntersect(Index i, Index j) const {
    const Triangle& f = slotFaces_[i];
    const Triangle& g = slotFaces_[j];
    const int dropF = slotDrops_[i], dropG = slotDrops_[j];
    int fPos[3], gPos[3], shared = 0;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        if (f[a] == g[b] && shared < 3) {
          fPos[shared] = a;
          gPos[shared] = b;
          ++shared;
        }
      }
    }
    const std::vector<Vec3>& pts = mesh_.points;
    if (shared == 0) {
      const Vec3 p[3] = {pts[f[0]], pts[f[1]], pts[f[2]]};
      const Vec3 q[3] = {pts[g[0]], pts[g[1]], pts[g[2]]};
      return disjointFacesIntersect(p, dropF, q, dropG);
    }
    if (dropF < 0 || dropG < 0) return false;  // degenerate adjacency: not tested
    if (shared == 1) {
      const Vec3& v = pts[f[fPos[0]]];
      return sharedVertexIntersect(v, pts[f[(fPos[0] + 1) % 3]], pts[f[(fPos[0] + 2) % 3]], dropF,
                                   pts[g[(gPos[0] + 1) % 3]], pts[g[(gPos[0] + 2) % 3]], dropG);
    }
    if (shared == 2) {
      const Vec3& u = pts[f[fPos[0]]];
      const Vec3& w = pts[f[fPos[1]]];
      const Vec3& a = pts[f[3 - fPos[0] - fPos[1]]];
      const Vec3& c = pts[g[3 - gPos[0] - gPos[1]]];
      return sharedEdgeIntersect(u, w, a, c, dropF);
    }
    return true;  // the same three vertices
  }

  /// Faces of one piece, sharing no vertex, closer than the contact tolerance (they do
  /// not intersect).
  bool nearContact(Index i, Index j) const {
    if (slotPiece_[i] != slotPiece_[j]) return false;
    const Triangle& f = slotFaces_[i];
    const Triangle& g = slotFaces_[j];
    for (Index a : f)
      for (Index b : g)
        if (a == b) return false;
    const std::vector<Vec3>& pts = mesh_.points;
    const Vec3 p[3] = {pts[f[0]], pts[f[1]], pts[f[2]]};
    const Vec3 q[3] = {pts[g[0]], pts[g[1]], pts[g[2]]};
    return closerThan(p, q, options_.contactTolerance * options_.contactTolerance);
  }

  const TriMesh& mesh_;
  const SelfIntersectOptions& options_;
  std::vector<std::uint64_t> keys_;  ///< Morton code << 32 | face, in slot order
  std::vector<Node> nodes_;
  std::vector<Triangle> slotFaces_;
  std::vector<Aabb> slotBoxes_;
  std::vector<signed char> slotDrops_;
  std::vector<Index> slotPiece_;                    ///< with a contact tolerance: the face's vertex-connected piece
  std::vector<unsigned char> involved_;             ///< by face
  std::priority_queue<std::array<Index, 2>> kept_;  ///< the smallest pairs, largest on top
  std::size_t numPairs_ = 0, nearPairs_ = 0;
  bool done_ = false;
};

}  // namespace

SelfIntersectionReport findSelfIntersections(const TriMesh& mesh, const SelfIntersectOptions& options) {
  return Detector(mesh, options).run();
}

}  // namespace sealdec
