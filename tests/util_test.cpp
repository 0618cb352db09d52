// The shared helpers of core/src/util against brute force: the spatial trees, the disjoint
// sets, the CSR builder and the compaction of a face list.

#include <doctest/doctest.h>

#include <limits>
#include <random>
#include <vector>

#include "sealdec/geometry.h"
#include "test_meshes.h"
#include "util/compaction.h"
#include "util/csr.h"
#include "util/disjoint_sets.h"
#include "util/spatial_tree.h"

using namespace sealdec;

TEST_CASE("spatial trees: closest points and nearest points as a search of every face and point finds them") {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> coordinate(-2, 2);
  TriMesh mesh = test::box();
  for (Vec3& p : mesh.points) p = p * 1.5 + Vec3{0.1, -0.2, 0.3};
  const TriangleTree triangles(mesh);
  // Points on a coarse lattice, so that many queries have several nearest points.
  std::vector<Vec3> points;
  for (int i = 0; i < 300; ++i)
    points.push_back({std::round(coordinate(random)), std::round(coordinate(random)), std::round(coordinate(random))});
  const PointTree nearest(points);
  for (int q = 0; q < 500; ++q) {
    CAPTURE(q);
    const Vec3 p{coordinate(random), coordinate(random), coordinate(random)};
    double best = std::numeric_limits<double>::infinity();
    for (Index f = 0; f < mesh.numFaces(); ++f) {
      const Triangle& t = mesh.faces[f];
      best = std::min(
          best, squaredNorm(closestPointOnTriangle(p, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]) - p));
    }
    const auto [point, face] = triangles.closest(p);
    REQUIRE(face != kInvalid);
    CHECK(squaredNorm(point - p) == best);
    Index expected = 0;
    for (Index i = 1; i < points.size(); ++i)
      if (squaredNorm(points[i] - p) < squaredNorm(points[expected] - p)) expected = i;
    CHECK(nearest.nearest(p) == expected);  // the lowest index among the nearest
    CHECK(nearest.nearest(points[q % points.size()]) <= q % points.size());
  }
  CHECK(PointTree({}).nearest({0, 0, 0}) == kInvalid);
}

TEST_CASE("disjoint sets: unions under the smallest member, as a flood fill groups them") {
  std::mt19937 random(5);
  const Index n = 200;
  DisjointSets sets(n);
  std::vector<std::vector<Index>> adjacent(n);
  for (int k = 0; k < 150; ++k) {
    const Index a = random() % n, b = random() % n;
    sets.unite(a, b);
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<Index> component(n, kInvalid);
  for (Index s = 0; s < n; ++s) {
    if (component[s] != kInvalid) continue;
    std::vector<Index> stack{s};
    component[s] = s;  // s is the smallest of its component: components are found in order
    while (!stack.empty()) {
      const Index v = stack.back();
      stack.pop_back();
      for (Index w : adjacent[v])
        if (component[w] == kInvalid) {
          component[w] = s;
          stack.push_back(w);
        }
    }
  }
  for (Index v = 0; v < n; ++v) CHECK(sets.find(v) == component[v]);
}

TEST_CASE("csr: the items of each key in the order they were listed") {
  const std::vector<std::pair<Index, Index>> pairs{{2, 10}, {0, 11}, {2, 12}, {3, 13}, {0, 14}, {2, 15}};
  const Csr csr = buildCsr(5, [&](auto emit) {
    for (const auto& [key, item] : pairs) emit(key, item);
  });
  REQUIRE(csr.start.size() == 6);
  CHECK(std::vector<Index>(csr.of(0).begin(), csr.of(0).end()) == std::vector<Index>{11, 14});
  CHECK(csr.of(1).empty());
  CHECK(std::vector<Index>(csr.of(2).begin(), csr.of(2).end()) == std::vector<Index>{10, 12, 15});
  CHECK(std::vector<Index>(csr.of(3).begin(), csr.of(3).end()) == std::vector<Index>{13});
  CHECK(csr.of(4).empty());
}

TEST_CASE("compaction: the points no face uses go, the others keep their order, either way it runs") {
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i) points.push_back({double(i), double(i % 3), 0});
  // Few faces over many points (the sorted way) and many faces over few (the table).
  const std::vector<Triangle> few{{30, 7, 12}, {12, 7, 3}};
  const TriMesh a = compactMesh(points, few);
  CHECK(a.points == std::vector<Vec3>{points[3], points[7], points[12], points[30]});
  CHECK(a.faces == std::vector<Triangle>{{3, 1, 2}, {2, 1, 0}});
  std::vector<Triangle> many;
  for (Index i = 0; i < 20; ++i) many.push_back({(i * 7) % 40, (i * 7 + 2) % 40, (i * 7 + 4) % 40});
  const TriMesh b = compactMesh(points, many);
  REQUIRE(b.faces.size() == many.size());
  for (std::size_t f = 0; f < many.size(); ++f)
    for (int k = 0; k < 3; ++k) CHECK(b.points[b.faces[f][k]] == points[many[f][k]]);
  for (std::size_t i = 1; i < b.points.size(); ++i) CHECK(b.points[i - 1].x < b.points[i].x);  // order kept
  TriMesh inward = test::box();
  for (Triangle& t : inward.faces) std::swap(t[1], t[2]);
  orientOutward(inward);
  CHECK(signedVolume(inward) > 0);
}
