#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/segment.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

using namespace sealdec;

namespace {

/// Box [0, size] with every side an m × m grid of quads, each split into two triangles:
/// a closed manifold with many coplanar faces per side. `side` receives, per face, the
/// side it lies on (0..5: −x, +x, −y, +y, −z, +z).
TriMesh gridBox(Vec3 size, int m, std::vector<int>* side = nullptr) {
  TriMesh mesh;
  std::map<std::array<int, 3>, Index> vertexOf;
  auto vertex = [&](std::array<int, 3> lattice) {
    auto [it, inserted] = vertexOf.try_emplace(lattice, mesh.numVertices());
    if (inserted) mesh.points.push_back({size.x * lattice[0] / m, size.y * lattice[1] / m, size.z * lattice[2] / m});
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int high = 0; high < 2; ++high) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          Index c[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> l{};
            l[axis] = high * m;
            l[u] = i + di[k];
            l[v] = j + dj[k];
            c[k] = vertex(l);
          }
          // (u, v) is right-handed with the axis, so c0 c1 c2 is CCW seen from +axis.
          Triangle t0{c[0], c[1], c[2]}, t1{c[0], c[2], c[3]};
          if (!high) {
            std::swap(t0[1], t0[2]);
            std::swap(t1[1], t1[2]);
          }
          mesh.faces.push_back(t0);
          mesh.faces.push_back(t1);
          if (side) {
            side->push_back(2 * axis + high);
            side->push_back(2 * axis + high);
          }
        }
    }
  return mesh;
}

/// Number of connected pieces of each label (across edges with exactly two faces).
std::vector<int> piecesPerLabel(const TriMesh& mesh, const std::vector<std::int32_t>& labels, int k) {
  const std::vector<Index> nb = faceNeighbours(buildEdgeTable(mesh));
  std::vector<char> seen(mesh.numFaces(), 0);
  std::vector<int> pieces(k, 0);
  std::vector<Index> stack;
  for (Index s = 0; s < mesh.numFaces(); ++s) {
    if (seen[s]) continue;
    ++pieces[labels[s]];
    seen[s] = 1;
    stack.push_back(s);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const Index g = nb[3 * f + e];
        if (g != kInvalid && !seen[g] && labels[g] == labels[f]) {
          seen[g] = 1;
          stack.push_back(g);
        }
      }
    }
  }
  return pieces;
}

/// Checks the labelling contract: labels 0..K−1, all used, numbered in order of their
/// smallest face, every region connected.
void checkRegions(const TriMesh& mesh, const VsaResult& r) {
  REQUIRE(r.labels.size() == mesh.faces.size());
  REQUIRE(r.proxies >= 1);
  std::int32_t next = 0;
  for (std::int32_t l : r.labels) {
    REQUIRE(l >= 0);
    REQUIRE(l <= next);  // a new label is always the next unused one
    if (l == next) ++next;
  }
  CHECK(next == r.proxies);
  const std::vector<int> pieces = piecesPerLabel(mesh, r.labels, r.proxies);
  for (int p = 0; p < r.proxies; ++p) CHECK(pieces[p] == 1);
}

/// Whether two labellings of the same faces are the same partition.
bool samePartition(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
  if (a.size() != b.size()) return false;
  std::map<std::int32_t, std::int32_t> ab, ba;
  for (std::size_t f = 0; f < a.size(); ++f) {
    auto [i, newA] = ab.try_emplace(a[f], b[f]);
    auto [j, newB] = ba.try_emplace(b[f], a[f]);
    if (i->second != b[f] || j->second != a[f]) return false;
  }
  return true;
}

std::uint64_t lcg(std::uint64_t& state) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return state >> 33;
}

}  // namespace

TEST_CASE("vsa: six L21 proxies on a subdivided box give exactly its six sides") {
  std::vector<int> side;
  const TriMesh mesh = gridBox({2.0, 1.5, 1.0}, 8, &side);
  REQUIRE(checkTopology(mesh).isClosedSolid());
  for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
    const std::string metricName = toString(metric);
    CAPTURE(metricName);
    VsaOptions options;
    options.proxies = 6;
    options.metric = metric;
    const VsaResult r = segmentSurface(mesh, options);
    REQUIRE(r.proxies == 6);
    checkRegions(mesh, r);
    CHECK(samePartition(r.labels, std::vector<std::int32_t>(side.begin(), side.end())));
    CHECK(r.distortion < 1e-12);
    CHECK(r.converged);
  }
}

TEST_CASE("vsa: fewer proxies than sides leave positive distortion, more split sides at zero") {
  const TriMesh mesh = gridBox({2.0, 1.5, 1.0}, 6);
  VsaOptions options;
  options.proxies = 5;
  const VsaResult five = segmentSurface(mesh, options);
  checkRegions(mesh, five);
  // Two sides share a region: its normal deviates from at least one by 45° or more.
  CHECK(five.distortion > 0.5);
  options.proxies = 9;
  const VsaResult nine = segmentSurface(mesh, options);
  CHECK(nine.proxies == 9);
  checkRegions(mesh, nine);
  CHECK(nine.distortion < 1e-12);
}

TEST_CASE("vsa: regions are connected and labels ordered on built-in shapes, both metrics") {
  for (const char* name : {"dumbbell", "ant", "tpipe"}) {
    const Shape shape = makeShape(name);
    for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
      const std::string shapeName = name;
      CAPTURE(shapeName);
      const std::string metricName = toString(metric);
      CAPTURE(metricName);
      VsaOptions options;
      options.metric = metric;
      options.proxies = 30;
      const VsaResult r = segmentSurface(shape.mesh, options);
      CHECK(r.proxies == 30);
      checkRegions(shape.mesh, r);
      CHECK(r.distortion > 0);
      CHECK(r.iterations >= 1);
      CHECK(r.iterations <= options.maxIterations);
    }
  }
}

TEST_CASE("vsa: the same input gives the same labels on every run") {
  const Shape shape = makeShape("table");
  for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
    VsaOptions options;
    options.metric = metric;
    const VsaResult a = segmentSurface(shape.mesh, options);
    const VsaResult b = segmentSurface(shape.mesh, options);
    CHECK(a.labels == b.labels);
    CHECK(a.distortion == b.distortion);
    CHECK(a.iterations == b.iterations);
  }
}

TEST_CASE("vsa: permuting faces and vertices permutes the labels and keeps the regions") {
  const Shape shape = makeShape("ant");
  const TriMesh& mesh = shape.mesh;
  std::uint64_t state = 2024;
  std::vector<Index> facePerm(mesh.numFaces()), vertexPerm(mesh.numVertices());
  std::iota(facePerm.begin(), facePerm.end(), Index{0});
  std::iota(vertexPerm.begin(), vertexPerm.end(), Index{0});
  for (std::size_t i = facePerm.size(); i > 1; --i) std::swap(facePerm[i - 1], facePerm[lcg(state) % i]);
  for (std::size_t i = vertexPerm.size(); i > 1; --i) std::swap(vertexPerm[i - 1], vertexPerm[lcg(state) % i]);
  // Face i of `permuted` is face facePerm[i] of `mesh`; vertex v of `mesh` is vertex
  // vertexPerm[v] of `permuted`.
  TriMesh permuted;
  permuted.points.resize(mesh.points.size());
  for (Index v = 0; v < mesh.numVertices(); ++v) permuted.points[vertexPerm[v]] = mesh.points[v];
  for (Index i = 0; i < mesh.numFaces(); ++i) {
    const Triangle t = mesh.faces[facePerm[i]];
    permuted.faces.push_back({vertexPerm[t[0]], vertexPerm[t[1]], vertexPerm[t[2]]});
  }
  for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
    const std::string metricName = toString(metric);
    CAPTURE(metricName);
    VsaOptions options;
    options.metric = metric;
    options.proxies = 40;
    const VsaResult a = segmentSurface(mesh, options);
    const VsaResult b = segmentSurface(permuted, options);
    std::vector<std::int32_t> back(mesh.numFaces());
    for (Index i = 0; i < mesh.numFaces(); ++i) back[facePerm[i]] = b.labels[i];
    CHECK(a.proxies == b.proxies);
    CHECK(samePartition(a.labels, back));
    CHECK(a.distortion == b.distortion);
    CHECK(a.labels != back);  // the labels themselves follow the new face order
  }
}

TEST_CASE("vsa: distortion decreases as proxies are added") {
  const Shape shape = makeShape("dumbbell");
  for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
    const std::string metricName = toString(metric);
    CAPTURE(metricName);
    double previous = std::numeric_limits<double>::infinity();
    for (int k : {4, 8, 16, 32, 64}) {
      CAPTURE(k);
      VsaOptions options;
      options.metric = metric;
      options.proxies = k;
      const VsaResult r = segmentSurface(shape.mesh, options);
      CHECK(r.proxies == k);
      CHECK(r.distortion < previous);
      previous = r.distortion;
    }
  }
}

TEST_CASE("vsa: L21 follows orientation, L2 does not") {
  // A thin slab: its two large sides are parallel planes with opposite normals, 0.02
  // apart. L21 must tell them apart; L2, which measures distance to a plane only, may
  // give both sides one region, at a small distortion.
  const TriMesh mesh = gridBox({1.0, 1.0, 0.02}, 6);
  VsaOptions options;
  options.proxies = 2;
  const VsaResult l21 = segmentSurface(mesh, options);
  options.metric = VsaMetric::L2;
  const VsaResult l2 = segmentSurface(mesh, options);
  checkRegions(mesh, l21);
  checkRegions(mesh, l2);
  // Under L21, a region with both large sides (area 1 each, normals opposite) would cost
  // at least 2 (|n − N|² ≥ 2 on one of them), so the two are in different regions.
  std::vector<int> side;
  gridBox({1.0, 1.0, 0.02}, 6, &side);
  std::set<std::int32_t> low, high;
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    if (side[f] == 4) low.insert(l21.labels[f]);
    if (side[f] == 5) high.insert(l21.labels[f]);
  }
  REQUIRE(low.size() == 1);
  REQUIRE(high.size() == 1);
  CHECK(*low.begin() != *high.begin());
  CHECK(l21.distortion < 2.0);
  // L2 with two planes fits the slab within its thickness: distortion ≤ area × 0.02².
  CHECK(l2.distortion < 2.2 * 0.02 * 0.02);
}

TEST_CASE("vsa: every connected component gets a proxy") {
  const TriMesh a = gridBox({1, 1, 1}, 4);
  TriMesh b = gridBox({1, 2, 1}, 4);
  for (Vec3& p : b.points) p += Vec3{5, 0, 0};
  const TriMesh both = test::join(a, b);
  VsaOptions options;
  options.proxies = 1;
  VsaResult r = segmentSurface(both, options);
  CHECK(r.proxies == 2);
  checkRegions(both, r);
  for (Index f = 0; f < both.numFaces(); ++f) CHECK(r.labels[f] == (f < a.numFaces() ? 0 : 1));
  options.proxies = 12;
  r = segmentSurface(both, options);
  CHECK(r.proxies == 12);
  checkRegions(both, r);
  CHECK(r.distortion < 1e-12);  // 6 sides each
}

TEST_CASE("vsa: proxy count is capped by the face count, zero picks the auto rule") {
  VsaOptions options;
  options.proxies = 10;
  const TriMesh tet = test::tetrahedron();
  const VsaResult r = segmentSurface(tet, options);
  CHECK(r.proxies == 4);
  checkRegions(tet, r);
  CHECK(r.distortion < 1e-12);

  CHECK(autoProxyCount(0) == 0);
  CHECK(autoProxyCount(4) == 4);
  CHECK(autoProxyCount(1000) == 25);
  CHECK(autoProxyCount(4000) == 50);
  CHECK(autoProxyCount(20000) == 50);
  CHECK(autoProxyCount(50000) == 50);
  CHECK(autoProxyCount(100000) == 60);
  for (Index n = 100; n < 4000000; n = n * 3 / 2) CHECK(autoProxyCount(n) <= autoProxyCount(n * 3 / 2));
  const Shape shape = makeShape("sphere");
  options.proxies = 0;
  const VsaResult autoResult = segmentSurface(shape.mesh, options);
  CHECK(autoResult.proxies == autoProxyCount(shape.mesh.numFaces()));
  checkRegions(shape.mesh, autoResult);
}

TEST_CASE("vsa: invalid arguments are rejected") {
  const TriMesh mesh = test::box();
  VsaOptions options;
  options.proxies = -1;
  CHECK_THROWS_AS(segmentSurface(mesh, options), Error);
  options = {};
  options.maxIterations = -1;
  CHECK_THROWS_AS(segmentSurface(mesh, options), Error);
  options = {};
  options.insertionGrowth = std::nan("");
  CHECK_THROWS_AS(segmentSurface(mesh, options), Error);
  CHECK_THROWS_AS(segmentSurface(TriMesh{}), Error);
  TriMesh bad = mesh;
  bad.faces[3][1] = 99;
  try {
    segmentSurface(bad);
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(std::string(toString(e.code())) == toString(ErrorCode::InvalidArgument));
  }
}

TEST_CASE("vsa: on the lbracket a region boundary runs along the concave crease") {
  const Shape shape = makeShape("lbracket");
  const TriMesh& mesh = shape.mesh;
  const EdgeTable edges = buildEdgeTable(mesh);
  const std::vector<Index> nb = faceNeighbours(edges);
  for (VsaMetric metric : {VsaMetric::L21, VsaMetric::L2}) {
    const std::string metricName = toString(metric);
    CAPTURE(metricName);
    VsaOptions options;
    options.metric = metric;
    options.proxies = 20;
    const VsaResult r = segmentSurface(mesh, options);
    checkRegions(mesh, r);
    // Faces on a region boundary, then that set grown by one ring of edge neighbours.
    std::vector<char> boundary(mesh.numFaces(), 0), near(mesh.numFaces(), 0);
    for (Index f = 0; f < mesh.numFaces(); ++f)
      for (int k = 0; k < 3; ++k)
        if (nb[3 * f + k] != kInvalid && r.labels[nb[3 * f + k]] != r.labels[f]) boundary[f] = 1;
    for (Index f = 0; f < mesh.numFaces(); ++f) {
      near[f] |= boundary[f];
      for (int k = 0; k < 3; ++k)
        if (nb[3 * f + k] != kInvalid && boundary[nb[3 * f + k]]) near[f] = 1;
    }
    // Concave edges (the crease x = 0.5, z = 0.5, chamfered over a few edges).
    double creaseLength = 0, nearLength = 0;
    for (Index e = 0; e < edges.numEdges(); ++e) {
      if (edges.faceCount(e) != 2) continue;
      const Index f0 = edges.edgeFaces[edges.faceOffsets[e]], f1 = edges.edgeFaces[edges.faceOffsets[e] + 1];
      // Orient the edge as it runs in f0.
      const Triangle& t = mesh.faces[f0];
      Index from = edges.vertices[e][0], to = edges.vertices[e][1];
      for (int k = 0; k < 3; ++k)
        if (t[k] == edges.vertices[e][1] && t[(k + 1) % 3] == edges.vertices[e][0]) std::swap(from, to);
      const double psi =
          exteriorDihedralAngle(mesh.points[from], mesh.points[to], faceNormal(mesh, f0), faceNormal(mesh, f1));
      if (psi > 0.9 * std::numbers::pi) continue;
      const Vec3 mid = (mesh.points[from] + mesh.points[to]) * 0.5;
      CHECK(std::abs(mid.x - 0.5) < 0.15);  // the only concave feature is the crease
      CHECK(std::abs(mid.z - 0.5) < 0.15);
      const double length = norm(mesh.points[to] - mesh.points[from]);
      creaseLength += length;
      if (near[f0] || near[f1]) nearLength += length;
    }
    REQUIRE(creaseLength > 0.9);  // the crease is 1 long
    CHECK(nearLength >= 0.9 * creaseLength);
  }
}

TEST_CASE("vsa: local insertion and one-at-a-time insertion keep the contract") {
  const Shape shape = makeShape("ant");
  TriMesh reversed = shape.mesh;
  std::reverse(reversed.faces.begin(), reversed.faces.end());
  for (int variant = 0; variant < 2; ++variant) {
    CAPTURE(variant);
    VsaOptions options;
    options.proxies = 25;
    if (variant == 0) options.localInsertion = true;
    if (variant == 1) options.insertionGrowth = 0;
    const VsaResult r = segmentSurface(shape.mesh, options);
    CHECK(r.proxies == 25);
    checkRegions(shape.mesh, r);
    const VsaResult back = segmentSurface(reversed, options);
    std::vector<std::int32_t> unreversed(back.labels.rbegin(), back.labels.rend());
    CHECK(samePartition(r.labels, unreversed));
    CHECK(r.distortion == back.distortion);
  }
}
