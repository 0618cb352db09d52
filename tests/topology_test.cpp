#include <doctest/doctest.h>

#include <numbers>

#include "sealdec/geometry.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

using namespace sealdec;

TEST_CASE("topology: a box is a closed oriented manifold of genus 0") {
  const TopologyReport r = checkTopology(test::box());
  CHECK(r.isClosedSolid());
  CHECK(r.edges == 18);
  CHECK(r.eulerCharacteristic == 2);
  CHECK(r.genus() == 0);
  CHECK(r.components == 1);
  CHECK(r.problems().empty());
}

TEST_CASE("topology: a hole gives boundary edges") {
  TriMesh m = test::box();
  m.faces.pop_back();
  const TopologyReport r = checkTopology(m);
  CHECK_FALSE(r.closed());
  CHECK(r.boundaryEdges == 3);
  CHECK(r.genus() == -1);
  CHECK(r.problems().find("3 boundary edges") != std::string::npos);
}

TEST_CASE("topology: a flipped face is found as misoriented edges") {
  TriMesh m = test::box();
  std::swap(m.faces[3][0], m.faces[3][1]);
  const TopologyReport r = checkTopology(m);
  CHECK(r.closed());
  CHECK_FALSE(r.oriented());
  CHECK(r.misorientedEdges == 3);
}

TEST_CASE("topology: two boxes sharing one corner make a bow-tie vertex") {
  TriMesh a = test::box();
  TriMesh b = test::box({1, 1, 1}, {2, 2, 2});
  TriMesh m = test::join(a, b);
  // Weld b's corner (1,1,1) — its vertex 0 — onto a's vertex 7.
  const Index bowtie = 7, duplicate = a.numVertices();
  for (Triangle& t : m.faces)
    for (Index& v : t)
      if (v == duplicate) v = bowtie;
  const TopologyReport r = checkTopology(m);
  CHECK(r.closed());
  CHECK(r.nonManifoldEdges == 0);
  CHECK(r.nonManifoldVertices == 1);
  CHECK(r.unreferencedVertices == 1);
  CHECK_FALSE(r.manifold());
}

TEST_CASE("topology: a duplicate face makes non-manifold edges") {
  TriMesh m = test::box();
  m.faces.push_back(m.faces[0]);
  const TopologyReport r = checkTopology(m);
  CHECK(r.duplicateFaces == 1);
  CHECK(r.nonManifoldEdges == 3);
  CHECK_FALSE(r.isClosedSolid());
}

TEST_CASE("topology: two boxes sharing an edge make a non-manifold edge") {
  TriMesh a = test::box();
  TriMesh b = test::box({1, 1, 0}, {2, 2, 1});
  TriMesh m = test::join(a, b);
  // b's vertices 0 (1,1,0) and 4 (1,1,1) coincide with a's 3 and 7.
  const Index offset = a.numVertices();
  for (Triangle& t : m.faces)
    for (Index& v : t) {
      if (v == offset + 0) v = 3;
      if (v == offset + 4) v = 7;
    }
  const TopologyReport r = checkTopology(m);
  CHECK(r.nonManifoldEdges == 1);
  CHECK_FALSE(r.manifold());
}

TEST_CASE("topology: degenerate faces and components") {
  TriMesh m = test::join(test::box(), test::box({3, 0, 0}, {4, 1, 1}));
  CHECK(checkTopology(m).components == 2);
  CHECK(checkTopology(m).genus() == 0);
  m.faces.push_back({0, 0, 1});
  CHECK(checkTopology(m).degenerateFaces == 1);
}

TEST_CASE("geometry: exact volume and area of a unit cube and a scaled one") {
  CHECK(signedVolume(test::box()) == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(surfaceArea(test::box()) == doctest::Approx(6.0).epsilon(1e-15));
  const TriMesh scaled = test::box({-1, 2, 10}, {2, 4, 10.5});
  CHECK(signedVolume(scaled) == doctest::Approx(3.0 * 2.0 * 0.5).epsilon(1e-14));
  // Far from the origin the volume keeps its precision.
  const TriMesh far = test::box({1e6, 1e6, 1e6}, {1e6 + 1, 1e6 + 1, 1e6 + 1});
  CHECK(signedVolume(far) == doctest::Approx(1.0).epsilon(1e-9));
  TriMesh inverted = test::box();
  for (Triangle& t : inverted.faces) std::swap(t[1], t[2]);
  CHECK(signedVolume(inverted) == doctest::Approx(-1.0));
  // A point no face uses, however far, does not count (it once moved the origin of the sum
  // so far that rounding decided the sign).
  TriMesh stray = test::box();
  stray.points.push_back({3e61, 0, 4});
  CHECK(signedVolume(stray) == doctest::Approx(1.0).epsilon(1e-15));
  stray.points.push_back({-3e61, 0, 4});
  CHECK(signedVolume(stray) == doctest::Approx(1.0).epsilon(1e-15));
}

TEST_CASE("geometry: exterior dihedral angle is above pi at convex edges, below at concave") {
  const double pi = std::numbers::pi;
  // Box edge along +y at x = 1, z = 1: top face normal +z, side face normal +x. In the
  // top face (CCW from above) that edge runs in +y.
  CHECK(exteriorDihedralAngle({1, 0, 1}, {1, 1, 1}, {0, 0, 1}, {1, 0, 0}) == doctest::Approx(1.5 * pi));
  // The same edge seen from an L-bracket's inside corner: normals +z and -x.
  CHECK(exteriorDihedralAngle({1, 0, 1}, {1, 1, 1}, {0, 0, 1}, {-1, 0, 0}) == doctest::Approx(0.5 * pi));
  CHECK(exteriorDihedralAngle({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 1}) == doctest::Approx(pi));
}
