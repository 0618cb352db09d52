// The cut stage on its own: the flow graph of eq. 2–4 on a prism of three tets worked by
// hand, the distance fields against a brute-force shortest-path search, and the merging of
// small regions.

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cut/distance_field.h"
#include "decompose_steps.h"
#include "sealdec/geometry.h"
#include "test_meshes.h"
#include "tet_mesh_builder.h"

using namespace sealdec;

namespace {

/// A triangular prism of height 2 over the right triangle (0,0) (1,0) (0,1), split into the
/// tets T0 = a0 b0 c0 a1, T1 = b0 c0 a1 b1, T2 = c0 a1 b1 c1: a chain T0 – T1 – T2.
test::HandTetMesh prism() {
  const std::vector<Vec3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {1, 0, 2}, {0, 1, 2}};
  return test::handTetMesh(points, {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}});
}

/// The problem of the prism with the bottom cap labelled 0, the top cap 1, the sides 2.
struct PrismProblem {
  test::HandTetMesh mesh = prism();
  DecompositionProblem problem;
  Index bottom = kInvalid, top = kInvalid;  ///< the caps' faces

  explicit PrismProblem(const CutOptions& cut) {
    problem.surface = &mesh.surface;
    problem.tets = mesh.tets;
    problem.cut = cut;
    measureSurface(problem);
    problem.tetLocal = std::make_unique<Index[]>(problem.tets.numTets());  // as prepareSolid sets it with the tets
    std::vector<std::int32_t> labels(mesh.surface.numFaces(), 2);
    for (Index f = 0; f < mesh.surface.numFaces(); ++f) {
      const Vec3 n = faceNormal(mesh.surface, f);
      if (n.z < -0.5) {
        labels[f] = 0;
        bottom = f;
      }
      if (n.z > 0.5) {
        labels[f] = 1;
        top = f;
      }
    }
    DecomposeStats stats;
    setRegions(problem, labels, stats);
  }
};

double triangleArea(Vec3 a, Vec3 b, Vec3 c) { return 0.5 * norm(cross(b - a, c - a)); }

}  // namespace

TEST_CASE("cut graph: eq. 3 and eq. 4 on three tets worked by hand") {
  CutOptions cut;
  cut.surfaceBoundary = SurfaceBoundary::Free;
  cut.surfaceEdgeWeight = 0;  // the E1 arcs and the t-links alone
  PrismProblem pp(cut);
  const DecompositionProblem& p = pp.problem;
  REQUIRE(pp.bottom != kInvalid);
  REQUIRE(pp.top != kInvalid);
  const SubMesh root = rootSubMesh(p);
  const auto pieceOf = [&](Index face) {
    return root.facePiece[static_cast<std::size_t>(std::lower_bound(root.faces.begin(), root.faces.end(), face) -
                                                   root.faces.begin())];
  };
  const CutChoice choice{pieceOf(pp.bottom), pieceOf(pp.top), 0.5};
  const CutGraph graph = buildCutGraph(p, root, choice, runBothInOrder);

  // By hand: the tets' centroids (0.25, 0.25, 0.5), (0.5, 0.25, 1), (0.25, 0.5, 1.5); the
  // shared triangles b0 c0 a1 (area 3/2) and c0 a1 b1 (area √5/2).
  const double d0 = std::sqrt(0.3125), d1 = std::sqrt(0.375);  // T1 to T0, T1 to T2
  const double a01 = 1.5, a12 = std::sqrt(5.0) / 2, mean = (a01 + a12) / 2;
  REQUIRE(triangleArea({1, 0, 0}, {0, 1, 0}, {0, 0, 2}) == doctest::Approx(a01));
  const double lambda = cut.lambda;
  const double c01 = lambda * a01 / (a01 + mean), c12 = lambda * a12 / (a12 + mean);

  REQUIRE(graph.nodes == 3);
  REQUIRE(graph.arcs.size() == 2);  // E1 only: no priced surface edges, no ties in one-face seeds
  for (const FlowEdge& arc : graph.arcs) {
    CHECK(arc.forward == arc.backward);
    const bool first = std::min(arc.u, arc.v) == 0;
    CHECK(std::max(arc.u, arc.v) == (first ? 1u : 2u));
    CHECK(arc.forward == doctest::Approx(first ? c01 : c12));
  }
  // Eq. 3: the fuzzy tet's t-links, its source link d1 / (d0 + d1) (near the source, large).
  CHECK(graph.terminals[1][0] == doctest::Approx(d1 / (d0 + d1)));
  CHECK(graph.terminals[1][1] == doctest::Approx(d0 / (d0 + d1)));
  // The seeds' links are "infinite": above the sum of every finite capacity.
  const double finite = 2 * (c01 + c12) + 1;
  CHECK(graph.terminals[0][0] > finite);
  CHECK(graph.terminals[0][1] == 0);
  CHECK(graph.terminals[2][0] == 0);
  CHECK(graph.terminals[2][1] > finite);
  CHECK(graph.towardSource[1] == doctest::Approx(d0));
  CHECK(graph.towardSink[1] == doctest::Approx(d1));
  CHECK(graph.towardSource[2] == doctest::Approx(d0 + d1));

  // The min cut: T1 with the source costs c12 plus its sink link, with the sink c01 plus its
  // source link; the cheaper one is taken.
  const CutResult result = cutSubMesh(p, root, choice, runBothInOrder);
  const double withSource = c12 + d0 / (d0 + d1), withSink = c01 + d1 / (d0 + d1);
  REQUIRE(withSource < withSink);
  CHECK(result.record.cost == doctest::Approx(withSource));
  CHECK(result.source.tets == std::vector<Index>{0, 1});
  CHECK(result.sink.tets == std::vector<Index>{2});
  CHECK(result.record.regionA == 0);
  CHECK(result.record.regionB == 1);
}

TEST_CASE("distance field: equals a brute-force shortest-path search, settled in ascending order") {
  std::mt19937 random(7);
  for (int round = 0; round < 20; ++round) {
    CAPTURE(round);
    const Index n = 5 + random() % 40;
    // A random directed graph as CSR, some nodes unreachable.
    std::vector<std::vector<std::pair<Index, double>>> out(n);
    std::uniform_real_distribution<double> length(0.1, 3.0);
    for (Index u = 0; u < n; ++u)
      for (int k = 0; k < 3; ++k)
        if (random() % 4) out[u].push_back({static_cast<Index>(random() % n), length(random)});
    std::vector<Index> start{0}, next;
    std::vector<double> lengths;
    for (Index u = 0; u < n; ++u) {
      for (const auto& [v, w] : out[u]) {
        next.push_back(v);
        lengths.push_back(w);
      }
      start.push_back(static_cast<Index>(next.size()));
    }
    const Index first = static_cast<Index>(random() % n);
    const std::vector<Index> sources{first, static_cast<Index>((first + 1 + random() % (n - 1)) % n)};  // distinct

    // Bellman–Ford: n rounds of relaxing every arc.
    std::vector<double> expected(n, std::numeric_limits<double>::infinity());
    for (Index s : sources) expected[s] = 0;
    for (Index round2 = 0; round2 < n; ++round2)
      for (Index u = 0; u < n; ++u)
        for (const auto& [v, w] : out[u]) expected[v] = std::min(expected[v], expected[u] + w);

    const DistanceField field = distanceField(start, next, lengths, sources);
    REQUIRE(field.distance.size() == n);
    std::size_t reached = 0;
    for (Index v = 0; v < n; ++v) {
      CAPTURE(v);
      if (std::isinf(expected[v])) {
        CHECK(std::isinf(field.distance[v]));
      } else {
        ++reached;
        CHECK(field.distance[v] == doctest::Approx(expected[v]).epsilon(1e-12));
      }
    }
    CHECK(field.order.size() == reached);
    for (std::size_t i = 1; i < field.order.size(); ++i)
      CHECK(field.distance[field.order[i - 1]] <= field.distance[field.order[i]]);
  }
}

TEST_CASE("regions: a region below the seed area merges into the neighbour it shares the longest boundary with") {
  const TriMesh cube = test::box();
  // One label per side, and one triangle of the +x side on its own: half a side, below the
  // tenth of the area a seed needs. Its diagonal (√2) borders its side, its unit edges two
  // other sides.
  std::vector<std::int32_t> labels(cube.numFaces());
  Index alone = kInvalid, partner = kInvalid;
  for (Index f = 0; f < cube.numFaces(); ++f) {
    const Vec3 n = faceNormal(cube, f);
    labels[f] = n.x > 0.5 ? 0 : n.x < -0.5 ? 1 : n.y > 0.5 ? 2 : n.y < -0.5 ? 3 : n.z > 0.5 ? 4 : 5;
    if (labels[f] == 0) (alone == kInvalid ? alone : partner) = f;
  }
  labels[alone] = 9;
  DecomposeOptions options;
  options.cut.minSeedAreaFraction = 0.1;
  DecomposeStats stats;
  const auto problem = prepareSolid(cube, options, stats);
  setRegions(*problem, labels, stats);
  CHECK(stats.mergedRegions == 1);
  CHECK(stats.regions == 6);
  CHECK(problem->faceRegion[alone] == problem->faceRegion[partner]);
  CHECK(problem->regionLabel[problem->faceRegion[alone]] == 0);
}
