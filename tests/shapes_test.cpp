#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"

using namespace sealdec;

namespace {

const std::vector<std::string> kRequired = {"sphere", "box", "dumbbell", "table", "lbracket", "tpipe", "ant"};

/// Volume of the union by stratified sampling, one jittered point per cell of a lattice `n`
/// cells across the largest extent: an estimate independent of both the inclusion–exclusion
/// formulas and the meshing. The jitter (a fixed LCG) removes the bias a regular lattice has
/// on axis-aligned faces.
double sampledVolume(const Shape& shape, int n) {
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  Box box = boundingBox(shape.mesh);
  const Vec3 pad = Vec3{1, 1, 1} * (2 * shape.voxelSize);
  box.lo -= pad;
  box.hi += pad;
  const Vec3 s = box.size();
  const double h = std::max({s.x, s.y, s.z}) / n;
  const int nx = static_cast<int>(std::ceil(s.x / h)), ny = static_cast<int>(std::ceil(s.y / h)),
            nz = static_cast<int>(std::ceil(s.z / h));
  long inside = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        inside += signedDistance(shape, box.lo + Vec3{i + uniform(), j + uniform(), k + uniform()} * h) < 0;
  return inside * h * h * h;
}

}  // namespace

TEST_CASE("shapes: names include every built-in shape and unknown names are rejected") {
  const std::vector<std::string> names = shapeNames();
  for (const std::string& name : kRequired) CHECK(std::find(names.begin(), names.end(), name) != names.end());
  try {
    makeShape("teapot");
    FAIL("expected an error");
  } catch (const Error& e) {
    CHECK(std::string(toString(e.code())) == toString(ErrorCode::InvalidArgument));
    CHECK(std::string(e.what()).find("dumbbell") != std::string::npos);
  }
  CHECK_THROWS_AS(minResolution("teapot"), Error);
}

TEST_CASE("shapes: every shape is a closed solid with its analytic volume and all primitives") {
  for (const std::string& name : shapeNames()) {
    CAPTURE(name);
    const Shape shape = makeShape(name);
    const TopologyReport report = checkTopology(shape.mesh);
    CAPTURE(report.problems());
    CHECK(report.isClosedSolid());
    CHECK(report.components == 1);
    CHECK(report.genus() == (name == "cup" ? 1 : 0));  // the cup's handle is a ring
    CHECK(report.unreferencedVertices == 0);
    const double volume = signedVolume(shape.mesh);
    CHECK(volume > 0);
    CHECK(std::abs(volume - shape.analyticVolume) < 0.02 * shape.analyticVolume);

    REQUIRE(shape.labels.size() == shape.mesh.faces.size());
    std::vector<int> facesPerPrimitive(shape.primitives.size(), 0);
    for (std::int32_t l : shape.labels) {
      REQUIRE(l >= 0);
      REQUIRE(l < static_cast<std::int32_t>(shape.primitives.size()));
      ++facesPerPrimitive[l];
    }
    for (std::size_t i = 0; i < shape.primitives.size(); ++i) {
      CAPTURE(shape.primitives[i].name);
      CHECK(facesPerPrimitive[i] > 0);
    }
    // Each face lies on its primitive's surface, or (inside it) on a carved void's, up to
    // the meshing error.
    for (Index f = 0; f < shape.mesh.numFaces(); ++f) {
      const Vec3 c = faceCentroid(shape.mesh, f);
      double d = signedDistance(shape.primitives[shape.labels[f]], c);
      for (const ShapePrimitive& v : shape.carved) d = std::max(d, -signedDistance(v, c));
      if (std::abs(d) >= shape.voxelSize) {
        CHECK(std::abs(d) < shape.voxelSize);
        break;
      }
    }
  }
}

TEST_CASE("shapes: analytic volumes agree with sampling the primitives") {
  for (const std::string& name : shapeNames()) {
    CAPTURE(name);
    const Shape shape = makeShape(name, {minResolution(name)});
    const double sampled = sampledVolume(shape, 120);
    CHECK(std::abs(sampled - shape.analyticVolume) < 0.004 * shape.analyticVolume);
  }
}

TEST_CASE("shapes: two builds are identical") {
  for (const char* name : {"ant", "lbracket"}) {
    const Shape a = makeShape(name), b = makeShape(name);
    CHECK(a.mesh.points == b.mesh.points);
    CHECK(a.mesh.faces == b.mesh.faces);
    CHECK(a.labels == b.labels);
    CHECK(overSegment(a) == overSegment(b));
  }
  // volumeToMesh runs on TBB; its output must not depend on the thread count.
  Shape serial;
  tbb::task_arena(1).execute([&] { serial = makeShape("table"); });
  const Shape threaded = makeShape("table");
  CHECK(serial.mesh.points == threaded.mesh.points);
  CHECK(serial.mesh.faces == threaded.mesh.faces);
}

TEST_CASE("shapes: higher resolution gives more faces and a closer volume") {
  const Shape coarse = makeShape("dumbbell", {32});
  const Shape medium = makeShape("dumbbell", {64});
  const Shape fine = makeShape("dumbbell", {128});
  CHECK(coarse.mesh.numFaces() < medium.mesh.numFaces());
  CHECK(medium.mesh.numFaces() < fine.mesh.numFaces());
  auto error = [](const Shape& s) { return std::abs(signedVolume(s.mesh) - s.analyticVolume); };
  CHECK(error(fine) < error(coarse));
  CHECK(checkTopology(fine.mesh).isClosedSolid());
}

TEST_CASE("shapes: every accepted low resolution meshes as a closed solid") {
  // makeShape verifies the topology itself and throws otherwise; the lowest resolutions
  // are where thin legs and narrow gaps would first go wrong.
  for (const std::string& name : shapeNames()) {
    const int lowest = minResolution(name);
    for (int resolution = lowest; resolution < lowest + 12; ++resolution) {
      CAPTURE(name);
      CAPTURE(resolution);
      CHECK_NOTHROW(makeShape(name, {resolution}));
    }
  }
  // At this resolution the first lattice puts two dual vertices of the ant on one point
  // (a zero-area face); makeShape must recover by meshing a shifted lattice.
  CHECK(checkTopology(makeShape("ant", {82}).mesh).isClosedSolid());
}

TEST_CASE("shapes: resolutions out of range are rejected") {
  for (int resolution : {minResolution("ant") - 1, 0, -5, 100000}) {
    CAPTURE(resolution);
    try {
      makeShape("ant", {resolution});
      FAIL("expected an error");
    } catch (const Error& e) {
      CHECK(std::string(toString(e.code())) == toString(ErrorCode::InvalidArgument));
    }
  }
}

TEST_CASE("shapes: over-segmentation gives connected patches within one primitive") {
  for (const std::string& name : shapeNames()) {
    CAPTURE(name);
    const Shape shape = makeShape(name);
    const std::vector<std::int32_t> patches = overSegment(shape);
    REQUIRE(patches.size() == shape.mesh.faces.size());
    const std::int32_t count = *std::max_element(patches.begin(), patches.end()) + 1;
    CHECK(count > static_cast<std::int32_t>(shape.primitives.size()));

    // Ids are 0..count−1, numbered by smallest face, each within one primitive.
    std::vector<std::int32_t> labelOf(count, -1);
    std::int32_t seen = -1;
    for (Index f = 0; f < shape.mesh.numFaces(); ++f) {
      const std::int32_t p = patches[f];
      REQUIRE(p >= 0);
      if (labelOf[p] < 0) {
        CHECK(p == seen + 1);
        seen = std::max(seen, p);
        labelOf[p] = shape.labels[f];
      }
      CHECK(labelOf[p] == shape.labels[f]);
    }

    // Each patch is one face-connected piece.
    const std::vector<Index> neighbours = faceNeighbours(buildEdgeTable(shape.mesh));
    std::vector<char> reached(shape.mesh.numFaces(), 0);
    std::vector<char> patchStarted(count, 0);
    for (Index start = 0; start < shape.mesh.numFaces(); ++start) {
      if (reached[start]) continue;
      CHECK_MESSAGE(!patchStarted[patches[start]], "patch ", patches[start], " is disconnected");
      patchStarted[patches[start]] = 1;
      std::vector<Index> stack{start};
      reached[start] = 1;
      while (!stack.empty()) {
        const Index f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const Index g = neighbours[3 * f + k];
          if (g != kInvalid && !reached[g] && patches[g] == patches[f]) {
            reached[g] = 1;
            stack.push_back(g);
          }
        }
      }
    }

    // More clusters per primitive give more patches.
    const std::vector<std::int32_t> finer = overSegment(shape, 8);
    CHECK(*std::max_element(finer.begin(), finer.end()) + 1 > count);
  }
}

TEST_CASE("shapes: over-segmentation rejects bad input") {
  const Shape shape = makeShape("sphere", {16});
  std::vector<std::int32_t> labels(shape.mesh.faces.size(), 0);
  CHECK_THROWS_AS(overSegment(shape.mesh, labels, 0), Error);
  labels[0] = -1;
  CHECK_THROWS_AS(overSegment(shape.mesh, labels, 4), Error);
  labels.pop_back();
  CHECK_THROWS_AS(overSegment(shape.mesh, labels, 4), Error);
  // A single patch per label is the labelling itself.
  const std::vector<std::int32_t> one = overSegment(shape, 1);
  CHECK(std::all_of(one.begin(), one.end(), [](std::int32_t p) { return p == 0; }));
}

TEST_CASE("shapes: the double-sided cup has every face twice, facing both ways, and encloses nothing") {
  const TriMesh cup = makeDoubleSidedCup(16);
  const int rings = 16 / 4 + 1;
  CHECK(cup.numFaces() == 2 * 16 * (2 * rings + 1));
  const TopologyReport r = checkTopology(cup);
  CHECK(r.boundaryEdges == 0);  // the rim's edges have two faces, one per side
  CHECK(r.nonManifoldEdges > 0);
  CHECK(std::abs(signedVolume(cup)) < 1e-12);
  const std::size_t half = cup.numFaces() / 2;
  for (std::size_t f = 0; f < half; ++f) {
    const Triangle a = cup.faces[f], b = cup.faces[f + half];
    CHECK((b == Triangle{a[0], a[2], a[1]}));
  }
  // One side alone is the open cup: its area is the wall's and the bottom's.
  TriMesh side = cup;
  side.faces.resize(half);
  CHECK(checkTopology(side).boundaryEdges == 16);
  CHECK(surfaceArea(side) == doctest::Approx(2 * 3.14159265 * 0.5 * 0.8 + 3.14159265 * 0.25).epsilon(0.03));
  CHECK_THROWS_AS(makeDoubleSidedCup(2), Error);
}
