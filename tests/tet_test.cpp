// The tet stage on its own: TetGen's switches and the 1-to-4 split of the tets that hold
// several input faces.

#include <doctest/doctest.h>

#include <set>

#include "sealdec/decompose.h"
#include "sealdec/geometry.h"
#include "tet/tet_mesh.h"
#include "tet_mesh_builder.h"

using namespace sealdec;

TEST_CASE("tetgen switches: always p, Y, z, Q, n; q and a only when asked for") {
  TetOptions options;
  options.quality = 0;
  CHECK(tetgenSwitches(options) == "pYzQn");
  options.quality = 1.5;
  CHECK(tetgenSwitches(options) == "pYzQnq1.5");
  options.maxVolume = 0.25;
  CHECK(tetgenSwitches(options) == "pYzQnq1.5a0.25");
  options.quality = 0;
  CHECK(tetgenSwitches(options) == "pYzQna0.25");
  // Full precision: a bound TetGen reads back as it was given.
  options.maxVolume = 1.0 / 3;
  CHECK(tetgenSwitches(options) == "pYzQna0.33333333333333331");
}

TEST_CASE("split 1-to-4: a tet with four input faces becomes four, each holding one, the same solid") {
  test::HandTetMesh h = test::handTetMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2, 3}});
  TetMesh& m = h.tets;
  const double volume = m.volume(0);
  REQUIRE(h.surface.numFaces() == 4);
  CHECK(splitMultiSurfaceTets(m) == 1);
  REQUIRE(m.numTets() == 4);
  REQUIRE(m.points.size() == 5);
  CHECK(m.points[4] == Vec3{0.25, 0.25, 0.25});  // the centroid
  double sum = 0;
  std::set<Index> faces;
  for (Index t = 0; t < m.numTets(); ++t) {
    CAPTURE(t);
    CHECK(m.volume(t) > 0);
    sum += m.volume(t);
    int held = 0;
    for (int k = 0; k < 4; ++k) {
      const Index f = m.surface(t, k);
      const Index n = m.neighbour(t, k);
      if (f != kInvalid) {
        ++held;
        faces.insert(f);
        CHECK(m.faceTet[f] == t);
        CHECK(n == kInvalid);
        // The input face, the same way round.
        const auto tf = m.faceVertices(t, k);
        const Triangle& in = h.surface.faces[f];
        const int r = static_cast<int>(std::find(tf.begin(), tf.end(), in[0]) - tf.begin());
        REQUIRE(r < 3);
        CHECK(tf[(r + 1) % 3] == in[1]);
        CHECK(tf[(r + 2) % 3] == in[2]);
      } else {
        // An inner face: its neighbour is another child and points back across the same face.
        REQUIRE(n != kInvalid);
        int back = 0;
        for (int j = 0; j < 4; ++j) back += m.neighbour(n, j) == t;
        CHECK(back == 1);
      }
    }
    CHECK(held == 1);
  }
  CHECK(faces.size() == 4);
  CHECK(sum == doctest::Approx(volume));
}

TEST_CASE("split 1-to-4: a neighbour of a split tet is relinked to the child on its side") {
  // Two tets on the triangle 0 1 2, apexes 3 above and 4 below: each holds three input faces.
  test::HandTetMesh h =
      test::handTetMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.2, 0.2, -1}}, {{0, 1, 2, 3}, {0, 2, 1, 4}});
  TetMesh& m = h.tets;
  CHECK(splitMultiSurfaceTets(m) == 2);
  REQUIRE(m.numTets() == 8);
  for (Index t = 0; t < m.numTets(); ++t)
    for (int k = 0; k < 4; ++k) {
      const Index n = m.neighbour(t, k);
      if (n == kInvalid) continue;
      int back = 0;
      for (int j = 0; j < 4; ++j) back += m.neighbour(n, j) == t;
      CAPTURE(t);
      CHECK(back == 1);
      // The face across is the same triangle seen from both sides.
      std::array<Index, 3> a = m.faceVertices(t, k), b{};
      for (int j = 0; j < 4; ++j)
        if (m.neighbour(n, j) == t) b = m.faceVertices(n, j);
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      CHECK(a == b);
    }
}
