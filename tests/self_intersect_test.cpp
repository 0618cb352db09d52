// Tests of the exact predicates (sealdec/predicates.h) and of self-intersection detection
// (sealdec/self_intersect.h).

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "check/predicates.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"

using namespace sealdec;

namespace {

/// An axis-aligned box as a closed mesh: vertex i is corner (i & 1, i & 2, i & 4) of
/// [lo, hi]; faces outward and CCW, two per side in the order bottom (z = lo), top,
/// x = lo, x = hi, y = lo, y = hi. The bottom's diagonal runs from corner 0 to corner 3
/// (lo.x, lo.y) → (hi.x, hi.y); so does the top's (corner 4 to corner 7).
void appendBox(TriMesh& mesh, Vec3 lo, Vec3 hi) {
  const Index o = mesh.numVertices();
  for (Index i = 0; i < 8; ++i) {
    mesh.points.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  }
  const Triangle faces[12] = {{0, 3, 1}, {0, 2, 3}, {4, 5, 7}, {4, 7, 6}, {0, 4, 6}, {0, 6, 2},
                              {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3}};
  for (const Triangle& f : faces) mesh.faces.push_back({f[0] + o, f[1] + o, f[2] + o});
}

TriMesh box(Vec3 lo, Vec3 hi) {
  TriMesh mesh;
  appendBox(mesh, lo, hi);
  return mesh;
}

TriMesh octahedron() {
  TriMesh m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

/// The unit cube with its top replaced by four triangles fanned around vertex 8 at
/// `apex`: faces 0–1 bottom, 2–9 sides, 10–13 the fan (y = 0 side first, then x = 1,
/// y = 1, x = 0).
TriMesh cubeWithFanTop(Vec3 apex) {
  TriMesh m = box({0, 0, 0}, {1, 1, 1});
  m.faces.erase(m.faces.begin() + 2, m.faces.begin() + 4);  // the two top triangles
  m.points.push_back(apex);
  m.faces.push_back({4, 5, 8});
  m.faces.push_back({5, 7, 8});
  m.faces.push_back({7, 6, 8});
  m.faces.push_back({6, 4, 8});
  return m;
}

TriMesh twoTriangles(Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 e, Vec3 f) {
  TriMesh m;
  m.points = {a, b, c, d, e, f};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

using Pairs = std::vector<std::array<Index, 2>>;

int naiveOrient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const double v = tetVolume(a, b, c, d);
  return (v > 0) - (v < 0);
}

}  // namespace

// --- Predicates ----------------------------------------------------------------------

TEST_CASE("self_intersect: orient3d sign convention and permutations") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  CHECK(orient3d(a, b, c, {0, 0, 1}) == 1);  // on the side of (b − a) × (c − a)
  CHECK(orient3d(a, b, c, {0.3, 0.3, -2}) == -1);
  CHECK(orient3d(a, b, c, {5, -7, 0}) == 0);
  CHECK(orient3d(b, a, c, {0, 0, 1}) == -1);
  CHECK(orient3d(b, c, a, {0, 0, 1}) == 1);
  CHECK(orient2d(0, 0, 1, 0, 0, 1) == 1);
  CHECK(orient2d(0, 0, 0, 1, 1, 0) == -1);
  CHECK(orient2d(0, 0, 1, 1, 3, 3) == 0);
  // orient2dProjected is the sign of one normal component.
  const Vec3 p{0.1, 0.2, 0.3}, q{0.7, -0.4, 0.9}, r{-0.5, 0.6, 0.25};
  const Vec3 n = cross(q - p, r - p);
  for (int k = 0; k < 3; ++k) CHECK(orient2dProjected(p, q, r, k) == ((n[k] > 0) - (n[k] < 0)));
}

TEST_CASE("self_intersect: orient3d is exact on a near-degenerate grid where doubles fail") {
  // Plane x = y through three points; queries d = (0.5 + i·u, 0.5 + j·u, 0.25) with u
  // the spacing of doubles near 0.5. The exact orientation is sign(j − i) (the normal
  // of (p1, p2, p3) is 108·(−1, 1, 0)); evaluating the determinant in doubles gets many
  // of these wrong (Shewchuk's classic example, lifted to 3D).
  const Vec3 p1{12, 12, 1}, p2{24, 24, 3}, p3{18, 18, -7};
  const double u = std::ldexp(1.0, -53);
  int naiveWrong = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Vec3 d{0.5 + i * u, 0.5 + j * u, 0.25};
      const int expected = (j > i) - (j < i);
      REQUIRE(orient3d(p1, p2, p3, d) == expected);
      REQUIRE(detail::orient3dExact(p1, p2, p3, d) == expected);
      REQUIRE(orient3d(p2, p1, p3, d) == -expected);
      REQUIRE(orient3d(d, p1, p2, p3) == -expected);  // an odd permutation
      if (naiveOrient3d(p1, p2, p3, d) != expected) ++naiveWrong;
    }
  }
  MESSAGE("naive double evaluation wrong on " << naiveWrong << " of 4096 points");
  CHECK(naiveWrong > 0);

  // The 2D original.
  int naive2dWrong = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const double ax = 0.5 + i * u, ay = 0.5 + j * u;
      const int expected = (j > i) - (j < i);  // left of the line y = x through (12,12), (24,24)
      REQUIRE(orient2d(12, 12, 24, 24, ax, ay) == expected);
      REQUIRE(orient2d(ax, ay, 12, 12, 24, 24) == expected);
      const double naive = (12 - ax) * (24 - ay) - (12 - ay) * (24 - ax);
      if (((naive > 0) - (naive < 0)) != expected) ++naive2dWrong;
    }
  }
  CHECK(naive2dWrong > 0);
}

TEST_CASE("self_intersect: orient3d agrees with integer determinants, zeros included") {
  // Small integer coordinates: doubles are exact, the determinant fits in 64 bits, and
  // coplanar quadruples are frequent.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(-3, 3);
  auto rnd = [&] { return Vec3{double(coord(rng)), double(coord(rng)), double(coord(rng))}; };
  int zeros = 0;
  for (int t = 0; t < 20000; ++t) {
    const Vec3 a = rnd(), b = rnd(), c = rnd(), d = rnd();
    const std::int64_t e1[3] = {std::int64_t(b.x - a.x), std::int64_t(b.y - a.y), std::int64_t(b.z - a.z)};
    const std::int64_t e2[3] = {std::int64_t(c.x - a.x), std::int64_t(c.y - a.y), std::int64_t(c.z - a.z)};
    const std::int64_t e3[3] = {std::int64_t(d.x - a.x), std::int64_t(d.y - a.y), std::int64_t(d.z - a.z)};
    const std::int64_t det = e3[0] * (e1[1] * e2[2] - e1[2] * e2[1]) + e3[1] * (e1[2] * e2[0] - e1[0] * e2[2]) +
                             e3[2] * (e1[0] * e2[1] - e1[1] * e2[0]);
    const int expected = (det > 0) - (det < 0);
    zeros += expected == 0;
    REQUIRE(orient3d(a, b, c, d) == expected);
    REQUIRE(detail::orient3dExact(a, b, c, d) == expected);
  }
  CHECK(zeros > 1000);

  // Random points: the filtered and the exact evaluation agree, and scaling by a power of
  // two (exact) keeps the sign.
  std::uniform_real_distribution<double> real(-1, 1);
  for (int t = 0; t < 2000; ++t) {
    const Vec3 a{real(rng), real(rng), real(rng)}, b{real(rng), real(rng), real(rng)};
    const Vec3 c{real(rng), real(rng), real(rng)}, d{real(rng), real(rng), real(rng)};
    const int s = detail::orient3dExact(a, b, c, d);
    REQUIRE(orient3d(a, b, c, d) == s);
    const double k = 1024.0;  // scaling by 2^10 is exact and keeps every sign
    REQUIRE(orient3d(a * k, b * k, c * k, d * k) == s);
  }
}

// --- Self-intersection: meshes ------------------------------------------------------

TEST_CASE("self_intersect: clean closed meshes have none") {
  for (const TriMesh& m :
       {box({0, 0, 0}, {1, 1, 1}), octahedron(), cubeWithFanTop({0.5, 0.5, 1}),  // flat fan: coplanar neighbours
        box({0.1, 0.2, 0.3}, {0.7, 0.8, 0.9})}) {
    const SelfIntersectionReport r = findSelfIntersections(m);
    CHECK(r.numPairs == 0);
    CHECK(r.pairs.empty());
    CHECK(r.faces.empty());
    CHECK(r.degenerateFaces == 0);
    CHECK_FALSE(r.intersects());
  }
  // Two disjoint boxes, and two boxes sharing a face plane but not touching.
  TriMesh two = box({0, 0, 0}, {1, 1, 1});
  appendBox(two, {2, 0, 0}, {3, 1, 1});
  CHECK(findSelfIntersections(two).numPairs == 0);
  CHECK(findSelfIntersections(TriMesh{}).numPairs == 0);
}

TEST_CASE("self_intersect: two overlapping boxes") {
  // Box B = [0.25, 0.75] × [0.375, 0.625] × [0.5, 1.5] pokes through the top of the unit
  // cube A. Only A's top (faces 2, 3, split by the diagonal y = x) meets B's sides
  // (faces 16–23), along the rectangle boundary at z = 1. Each side triangle of B holds
  // one half of that side's segment (B's diagonals cross z = 1 at the segment midpoint):
  //   x = 0.25 (16, 17): y > x, only the upper triangle 3;
  //   x = 0.75 (18, 19): y < x, only the lower triangle 2;
  //   y = 0.375: face 20 holds x ∈ [0.5, 0.75] (lower only), face 21 x ∈ [0.25, 0.5]
  //              (crosses y = x at 0.375: both);
  //   y = 0.625: face 22 holds x ∈ [0.25, 0.5] (upper only), face 23 x ∈ [0.5, 0.75]
  //              (crosses y = x at 0.625: both).
  TriMesh m = box({0, 0, 0}, {1, 1, 1});
  appendBox(m, {0.25, 0.375, 0.5}, {0.75, 0.625, 1.5});
  const SelfIntersectionReport r = findSelfIntersections(m);
  const Pairs expected = {{2, 18}, {2, 19}, {2, 20}, {2, 21}, {2, 23}, {3, 16}, {3, 17}, {3, 21}, {3, 22}, {3, 23}};
  CHECK(r.numPairs == 10);
  CHECK(r.pairs == expected);
  CHECK(r.faces == std::vector<Index>{2, 3, 16, 17, 18, 19, 20, 21, 22, 23});
  CHECK_FALSE(r.truncated());

  // The cap keeps the smallest pairs and still counts all; stopAtFirst answers yes/no.
  SelfIntersectOptions capped;
  capped.maxPairs = 3;
  const SelfIntersectionReport c = findSelfIntersections(m, capped);
  CHECK(c.numPairs == 10);
  CHECK(c.pairs == Pairs{{2, 18}, {2, 19}, {2, 20}});
  CHECK(c.faces.size() == 10);
  CHECK(c.truncated());
  SelfIntersectOptions first;
  first.stopAtFirst = true;
  CHECK(findSelfIntersections(m, first).numPairs == 1);

  // The same boxes in the classic configuration, B = A + (0.5, 0.5, 0.5): the result
  // does not depend on the face order.
  TriMesh shifted = box({0, 0, 0}, {1, 1, 1});
  appendBox(shifted, {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5});
  TriMesh reversed = shifted;
  std::reverse(reversed.faces.begin(), reversed.faces.end());
  const SelfIntersectionReport s1 = findSelfIntersections(shifted);
  const SelfIntersectionReport s2 = findSelfIntersections(reversed);
  CHECK(s1.numPairs > 0);
  CHECK(s1.numPairs == s2.numPairs);
  CHECK(s1.faces.size() == s2.faces.size());
}

TEST_CASE("self_intersect: a vertex pushed through the opposite side") {
  // The fan apex moves from the top centre to (0.25, 0.5, −0.5), below the bottom. The
  // fan crosses z = 0 one third of the way from the apex: the rectangle
  // [1/6, 1/2] × [1/3, 2/3]. The bottom's diagonal y = x splits it into face 0 (x > y) and
  // face 1 (y > x): fan face 10 (y = 1/3, x ∈ [1/6, 1/2]) and 11 (x = 1/2) cross the
  // diagonal and meet both; 12 (y = 2/3) and 13 (x = 1/6) meet face 1 only.
  const SelfIntersectionReport r = findSelfIntersections(cubeWithFanTop({0.25, 0.5, -0.5}));
  CHECK(r.numPairs == 6);
  CHECK(r.pairs == Pairs{{0, 10}, {0, 11}, {1, 10}, {1, 11}, {1, 12}, {1, 13}});
  CHECK(r.faces == std::vector<Index>{0, 1, 10, 11, 12, 13});
  // Pushed down but not through: a dent, no intersection.
  CHECK(findSelfIntersections(cubeWithFanTop({0.25, 0.5, 0.5})).numPairs == 0);
  // Pushed exactly onto the bottom: the apex (0.25, 0.5, 0) is interior to face 1, and
  // every fan triangle touches z = 0 at the apex only.
  const SelfIntersectionReport t = findSelfIntersections(cubeWithFanTop({0.25, 0.5, 0}));
  CHECK(t.pairs == Pairs{{1, 10}, {1, 11}, {1, 12}, {1, 13}});
}

// --- Self-intersection: adjacency ---------------------------------------------------

TEST_CASE("self_intersect: faces sharing an edge") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto sharedEdge = [&](Vec3 d) {
    TriMesh m;
    m.points = {a, b, c, d};
    m.faces = {{0, 1, 2}, {1, 0, 3}};
    return findSelfIntersections(m).numPairs;
  };
  CHECK(sharedEdge({0.5, -0.5, 0}) == 0);     // coplanar, unfolded
  CHECK(sharedEdge({0.5, 0.5, 0}) == 1);      // folded flat onto the other face
  CHECK(sharedEdge({3, 0.1, 0}) == 1);        // folded, reaching beyond the other face
  CHECK(sharedEdge({0.5, 0.5, 1e-12}) == 0);  // a sharp fold, but not coplanar
  CHECK(sharedEdge({0.2, 0.3, 1}) == 0);      // an ordinary dihedral
}

TEST_CASE("self_intersect: faces sharing a vertex") {
  const Vec3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0};
  auto sharedVertex = [&](Vec3 p, Vec3 q) {
    TriMesh m;
    m.points = {o, x, y, p, q};
    m.faces = {{0, 1, 2}, {0, 3, 4}};
    return findSelfIntersections(m).numPairs;
  };
  CHECK(sharedVertex({-1, 0, 0}, {0, -1, 1}) == 0);        // touching at the vertex only
  CHECK(sharedVertex({-1, 0.5, 0}, {-1, -1, 0}) == 0);     // coplanar, corners apart
  CHECK(sharedVertex({0, -1, 0}, {-1, 0, 0}) == 0);        // coplanar, corners apart at 90°
  CHECK(sharedVertex({1, 1, -1}, {1, 1, 1}) == 1);         // interiors cross
  CHECK(sharedVertex({1, 1, 0}, {0.2, 2, 0}) == 1);        // coplanar, corners overlap
  CHECK(sharedVertex({0.5, 0.5, 0}, {0.5, 0.5, 1}) == 1);  // an edge lies in the other face
  CHECK(sharedVertex({2, 0, 0}, {0, 0, 1}) == 1);          // an edge runs along the other's edge
  CHECK(sharedVertex({-1, 0, 0}, {0, 0, 1}) == 0);         // edges collinear but opposite
  CHECK(sharedVertex({0.3, 0.3, 1}, {0.1, 0.9, 0}) == 1);  // the far corner touches
  CHECK(sharedVertex({0.5, 0.5, 1}, {1, 1, 0}) == 1);      // an edge from o runs through it
  CHECK(sharedVertex({0.6, 0.6, 1}, {1, 1, 1}) == 0);      // above, meeting at o only

  // Faces that meet at equal coordinates but different vertex indices do intersect.
  const SelfIntersectionReport r = findSelfIntersections(twoTriangles(o, x, y, {0, 0, 0}, {-1, 0, 0}, {0, -1, 1}));
  CHECK(r.numPairs == 1);
}

TEST_CASE("self_intersect: disjoint-index faces and degenerate faces") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  // Crossing, touching at a point, coplanar overlap, coplanar apart.
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.2, 0.2, -1}, {0.2, 0.2, 1}, {2, 2, 0})).numPairs == 1);
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.5, 0.5, 0}, {1, 1, 1}, {1, 1, -1})).numPairs ==
        1);  // touches the hypotenuse
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.1, 0.1, 0}, {0.3, 0.1, 0}, {0.1, 0.3, 0})).numPairs ==
        1);  // coplanar, one inside the other
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.6, 0.6, 0}, {2, 0.6, 0}, {0.6, 2, 0})).numPairs ==
        0);  // coplanar, apart by a hair of 0.1
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.5, 0.5, 0}, {2, 0.5, 0}, {0.5, 2, 0})).numPairs ==
        1);  // coplanar, corner on the hypotenuse
  // A degenerate face (collinear corners) piercing a proper one still counts; it is
  // reported among the degenerate faces.
  const SelfIntersectionReport d =
      findSelfIntersections(twoTriangles(a, b, c, {0.2, 0.2, -1}, {0.2, 0.2, 0}, {0.2, 0.2, 1}));
  CHECK(d.numPairs == 1);
  CHECK(d.degenerateFaces == 1);
  TriMesh bad = box({0, 0, 0}, {1, 1, 1});
  bad.faces.push_back({0, 1, 8});
  CHECK_THROWS_AS(findSelfIntersections(bad), Error);
}

TEST_CASE("self_intersect: near contacts are reported only below the contact tolerance") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  SelfIntersectOptions near;
  near.contactTolerance = 1e-6;
  // Near contacts are looked for within one piece: two faces reaching far off to the side
  // of negative x join twoTriangles' third corners (corner 2 of the first, 5 of the
  // second), away from the other triangle.
  auto count = [&](TriMesh m) {
    if (m.numVertices() == 6) {
      m.points.push_back({-10, -10, 10});
      m.points.push_back({-10, -11, 10});
      m.faces.push_back({2, 6, 7});
      m.faces.push_back({7, 6, 5});
    }
    const SelfIntersectionReport r = findSelfIntersections(m, near);
    return std::pair{r.numPairs, r.nearPairs};
  };
  using P = std::pair<std::size_t, std::size_t>;
  // A corner 1e-7 above the face's interior, then 1e-5 above it; then the same distances
  // between two skew edges (a corner-to-face test alone would miss them), and a crossing
  // pair, which is not a near one.
  CHECK(count(twoTriangles(a, b, c, {0.2, 0.2, 1e-7}, {0.3, 0.2, 1}, {0.2, 0.3, 1})) == P{1, 1});
  CHECK(count(twoTriangles(a, b, c, {0.2, 0.2, 1e-5}, {0.3, 0.2, 1}, {0.2, 0.3, 1})) == P{0, 0});
  const TriMesh skewNear = twoTriangles(a, b, c, {0.5, -0.5, 1e-7}, {0.2, 1.5, 1e-7}, {0.3, 0.5, 1});
  CHECK(count(skewNear) == P{1, 1});
  CHECK(findSelfIntersections(skewNear).numPairs == 0);  // without a tolerance: apart
  CHECK(count(twoTriangles(a, b, c, {0.5, -0.5, 1e-5}, {0.2, 1.5, 1e-5}, {0.3, 0.5, 1})) == P{0, 0});
  CHECK(count(twoTriangles(a, b, c, {0.2, 0.2, -1}, {0.2, 0.2, 1}, {2, 2, 0})) == P{1, 0});
  // Faces sharing a vertex are not near contacts, however close their other corners.
  TriMesh fan;
  fan.points = {a, b, c, {1, 1e-8, 1e-8}};
  fan.faces = {{0, 1, 2}, {0, 3, 2}};
  CHECK(count(fan).second == 0);
  // Separate pieces are not near contacts (each is a solid of its own to decompose()).
  CHECK(findSelfIntersections(twoTriangles(a, b, c, {0.2, 0.2, 1e-7}, {0.3, 0.2, 1}, {0.2, 0.3, 1}), near).numPairs ==
        0);
  // A clean closed mesh has none at a tolerance far below its edges.
  CHECK(count(box({0, 0, 0}, {1, 1, 1})) == P{0, 0});
}

TEST_CASE("self_intersect: exact decisions where doubles are marginal") {
  // Triangle 1 lies in the plane x = y (exactly: each corner has x == y) at decimal
  // coordinates. Triangle 2 lies on the side x > y and reaches the plane at one corner
  // p = (s, s, 0.45), inside triangle 1. With p exactly on the plane the faces touch;
  // one ulp towards x > y they are apart; one ulp the other way they cross.
  const Vec3 a{0.1, 0.1, 0.3}, b{0.7, 0.7, 0.2}, c{0.3, 0.3, 0.9};
  const double s = 0.35;
  auto with = [&](double px) {
    return findSelfIntersections(twoTriangles(a, b, c, {px, s, 0.45}, {1, 0, 0.45}, {1, 0, 0.5})).numPairs;
  };
  CHECK(with(s) == 1);
  CHECK(with(std::nextafter(s, 1.0)) == 0);
  CHECK(with(std::nextafter(s, 0.0)) == 1);

  // The lifted Shewchuk grid: triangle 2's corner d(i, j) is on the plane x = y iff
  // i == j, and on the side x > y iff i > j; the rest of triangle 2 is on the side x < y,
  // so the faces meet iff i >= j.
  const Vec3 p1{-12, -12, -5}, p2{24, 24, -5}, p3{0, 0, 20};
  const double u = std::ldexp(1.0, -53);
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 16; ++j) {
      const Vec3 d{0.5 + i * u, 0.5 + j * u, 0.25};
      const std::size_t n = findSelfIntersections(twoTriangles(p1, p2, p3, d, {0, 5, 0.25}, {0, 5, 1})).numPairs;
      REQUIRE(n == (i >= j ? 1u : 0u));
    }
  }
}

// --- Shared data --------------------------------------------------------------------

namespace {

const std::filesystem::path kPsbDir = std::filesystem::path(SEALDEC_SHARED_DIR) / "psb" / "off";
const bool kHavePsb = std::filesystem::exists(kPsbDir);

/// A minimal OFF reader for the test data (triangles and fans of polygons).
bool readOff(const std::filesystem::path& path, TriMesh& mesh) {
  std::ifstream in(path);
  std::string word;
  auto next = [&]() -> bool {
    while (in >> word) {
      if (word[0] != '#') return true;
      std::getline(in, word);
    }
    return false;
  };
  if (!next() || word != "OFF") return false;
  if (!next()) return false;
  const std::size_t nv = std::stoul(word);
  if (!next()) return false;
  const std::size_t nf = std::stoul(word);
  if (!next()) return false;
  mesh.points.resize(nv);
  for (Vec3& p : mesh.points) {
    for (int k = 0; k < 3; ++k) {
      if (!next()) return false;
      p[k] = std::stod(word);
    }
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (!next()) return false;
    std::vector<Index> poly(std::stoul(word));
    for (Index& v : poly) {
      if (!next()) return false;
      v = static_cast<Index>(std::stoul(word));
    }
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) mesh.faces.push_back({poly[0], poly[i], poly[i + 1]});
  }
  return true;
}

}  // namespace

TEST_CASE("self_intersect: shared PSB meshes" * doctest::skip(!kHavePsb)) {
  // 282 and 302 are the meshes TetGen rejects as self-intersecting; the rest are clean.
  const char* names[] = {"2",   "22",  "42",  "62",  "91",  "120", "131", "153", "162", "189",
                         "202", "222", "242", "282", "302", "338", "360", "367", "382"};
  for (const char* name : names) {
    TriMesh mesh;
    REQUIRE(readOff(kPsbDir / (std::string(name) + ".off"), mesh));
    const SelfIntersectionReport r = findSelfIntersections(mesh);
    const std::string id = name;
    CAPTURE(id);
    if (id == "282" || id == "302") {
      CHECK(r.numPairs > 0);
    } else {
      CHECK(r.numPairs == 0);
    }
    if (id == "282") {
      // The five faces TetGen's own detector (-d) lists for this mesh.
      CHECK(r.faces == std::vector<Index>{21684, 28696, 28704, 48687, 48917});
    }
  }
}
