#include <doctest/doctest.h>

#include <numeric>
#include <random>
#include <vector>

#include "check/solid_components.h"
#include "sealdec/point_location.h"
#include "sealdec/shapes.h"
#include "test_meshes.h"

using namespace sealdec;

TEST_CASE("point location: a box's corners, edges and faces are on it; rays along its edges and diagonals count once") {
  const TriMesh box = test::box();
  const PointLocator locator(box);
  // On the surface: a corner, an edge's midpoint, a face's centre, a point on a face's
  // diagonal (where its two triangles meet).
  for (Vec3 p : {Vec3{1, 1, 1}, Vec3{0.5, 0, 0}, Vec3{0, 0.5, 0.5}, Vec3{0.3, 0.7, 1}, Vec3{1, 0.25, 0.75}}) {
    CAPTURE(p.x);
    CAPTURE(p.y);
    CAPTURE(p.z);
    CHECK(locator.locate(p).onSurface);
  }
  // Off it. The ray from the centre runs through the diagonal of the face x = 1 (y + z =
  // 1), those from (·, 0, 0) and (·, 1, 1) along edges of the box, that from (·, 0, 0.5)
  // in the face y = 0: each must be counted once or not at all, never twice.
  struct Case {
    Vec3 p;
    int winding;
  };
  for (const Case& c : {Case{{0.5, 0.5, 0.5}, 1}, Case{{-1, 0.5, 0.5}, 0}, Case{{2, 0.5, 0.5}, 0}, Case{{-1, 0, 0}, 0},
                        Case{{2, 1, 1}, 0}, Case{{-1, 1, 1}, 0}, Case{{-0.5, 0, 0.5}, 0}, Case{{0.5, 0.25, 0.75}, 1},
                        Case{{0.5, 2, 0.5}, 0}}) {
    CAPTURE(c.p.x);
    CAPTURE(c.p.y);
    CAPTURE(c.p.z);
    const PointPlace place = locator.locate(c.p);
    CHECK_FALSE(place.onSurface);
    CHECK(place.winding == c.winding);
  }
  // Inside out, the winding number is −1; two overlapping boxes give 2 where both are.
  TriMesh flipped = box;
  for (Triangle& t : flipped.faces) std::swap(t[1], t[2]);
  CHECK(PointLocator(flipped).locate({0.5, 0.5, 0.5}).winding == -1);
  const TriMesh two = test::join(box, test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  const PointLocator both(two);
  CHECK(both.locate({0.75, 0.75, 0.75}).winding == 2);
  CHECK(both.locate({0.25, 0.25, 0.25}).winding == 1);
  CHECK(both.locate({1.25, 1.25, 1.25}).winding == 1);
}

TEST_CASE("point location: a row's points in one call, and a line through a hole reported") {
  const TriMesh box = test::box();
  const PointLocator locator(box);
  const std::vector<double> xs{-1, 0, 0.25, 0.5, 1, 1.5};
  std::vector<PointPlace> places(xs.size());
  CHECK(locator.locateRow(0.5, 0.5, xs, places) == 0);
  const std::vector<bool> on{false, true, false, false, true, false};
  const std::vector<int> winding{0, 0, 1, 1, 0, 0};
  for (size_t i = 0; i < xs.size(); ++i) {
    CAPTURE(xs[i]);
    CHECK(places[i].onSurface == on[i]);
    if (!on[i]) CHECK(places[i].winding == winding[i]);
  }
  // Without the two triangles of the face x = 1 the line leaves through the hole: its
  // crossings do not cancel.
  TriMesh open = box;
  open.faces.erase(open.faces.begin() + 10, open.faces.begin() + 12);  // {1, 3, 5}, {3, 7, 5}
  CHECK(PointLocator(open).locateRow(0.5, 0.5, xs, places) != 0);
  CHECK(PointLocator(open).locateRow(0.5, 2, xs, places) == 0);  // a line that misses the box
}

TEST_CASE(
    "point location: agrees with the generalized winding number on a built-in shape, on its vertices' lines too") {
  const Shape shape = makeShape("ant");
  const TriMesh& mesh = shape.mesh;
  const PointLocator locator(mesh);
  std::vector<Index> all(mesh.numFaces());
  std::iota(all.begin(), all.end(), 0);
  const Box& b = locator.box();
  std::mt19937_64 rng(7);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int inside = 0, mismatches = 0, onSurface = 0;
  for (int n = 0; n < 3000; ++n) {
    Vec3 p{uniform(b.lo.x, b.hi.x), uniform(b.lo.y, b.hi.y), uniform(b.lo.z, b.hi.z)};
    // A third of the rays pass exactly through a vertex, in the (y, z) projection.
    if (n % 3 == 0) {
      const Vec3 v = mesh.points[rng() % mesh.points.size()];
      p.y = v.y;
      p.z = v.z;
    }
    const PointPlace place = locator.locate(p);
    if (place.onSurface) {
      ++onSurface;
      continue;
    }
    inside += place.winding != 0;
    const double w = windingNumber(mesh, all, p);
    if (std::abs(w - place.winding) > 0.01) ++mismatches;
  }
  MESSAGE(inside << " of 3000 points inside, " << onSurface << " on the surface");
  CHECK(inside > 100);
  CHECK(mismatches == 0);
}
