#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <tuple>

#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/openvdb_module.h"
#include "sealdec/parallel_decompose.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "sealdec/verify.h"
#include "test_meshes.h"

using namespace sealdec;

namespace {

struct Fixture {
  Shape shape;
  Decomposition d;
  std::vector<TriMesh> parts;
};

const Fixture& dumbbell() {
  static const Fixture f = [] {
    Fixture x;
    x.shape = makeShape("dumbbell");
    x.d = decompose(x.shape.mesh, overSegment(x.shape, 4));
    for (const Part& p : x.d.parts) x.parts.push_back(p.mesh);
    return x;
  }();
  return f;
}

bool hasFailure(const VerifyReport& r, const std::string& text) {
  return std::any_of(r.failures.begin(), r.failures.end(),
                     [&](const std::string& s) { return s.find(text) != std::string::npos; });
}

std::string allFailures(const VerifyReport& r) {
  std::string s;
  for (const std::string& f : r.failures) s += f + "\n";
  return s;
}

/// |voxel − exact| of a part in units of area × voxel size.
double voxelError(const PartVerdict& p, double h) { return std::abs(p.voxelVolume - p.exactVolume) / (p.area * h); }

/// Index of a part that shares cut faces with `part` (its neighbour), by shared vertices.
size_t neighbourOf(const std::vector<TriMesh>& parts, size_t part) {
  auto key = [](Vec3 p) { return std::tuple(p.x, p.y, p.z); };
  std::set<std::tuple<double, double, double>> mine;
  for (Vec3 p : parts[part].points) mine.insert(key(p));
  size_t best = part, bestCount = 0;
  for (size_t q = 0; q < parts.size(); ++q) {
    if (q == part) continue;
    size_t count = 0;
    for (Vec3 p : parts[q].points) count += mine.count(key(p));
    if (count > bestCount) best = q, bestCount = count;
  }
  return best;
}

Vec3 centroid(const TriMesh& m) {
  Vec3 c;
  for (Vec3 p : m.points) c += p;
  return c / static_cast<double>(m.points.size());
}

/// A face of `part` that is a cut face (no corner on the input) or an input face (all
/// three corners on it; for the built-in shapes, whose cut faces meet the surface at one
/// or two corners, that is an input face).
Index someFace(const TriMesh& input, const TriMesh& part, bool cut) {
  std::set<std::tuple<double, double, double>> in;
  for (Vec3 p : input.points) in.insert({p.x, p.y, p.z});
  for (Index f = 0; f < part.numFaces(); ++f) {
    int onInput = 0;
    for (Index v : part.faces[f]) onInput += in.count({part.points[v].x, part.points[v].y, part.points[v].z});
    if (onInput == (cut ? 0 : 3)) return f;
  }
  return kInvalid;
}

}  // namespace

TEST_CASE("verify: the OpenVDB module is the one this build made, found through the program's run path") {
  const std::string path = openVdbModulePath();
  INFO(path);
  REQUIRE(std::filesystem::exists(path));
  CHECK(std::filesystem::equivalent(path, SEALDEC_OPENVDB_MODULE_FILE));
  CHECK(openVdbModulePath() == path);  // loaded once
}

TEST_CASE("verify: decompositions of the built-in shapes pass") {
  for (const std::string name : {"dumbbell", "table", "lbracket", "tpipe", "ant"}) {
    CAPTURE(name);
    const Shape shape = makeShape(name);
    const Decomposition d = decompose(shape.mesh, overSegment(shape, 4));
    std::vector<TriMesh> parts;
    for (const Part& p : d.parts) parts.push_back(p.mesh);
    const VerifyReport r = verifyDecomposition(shape.mesh, parts);
    INFO(allFailures(r));
    CHECK(r.ok());
    CHECK(r.parts.size() == d.parts.size());
    double worstVoxel = 0, worstOverlap = 0;
    for (const PartVerdict& p : r.parts) {
      worstVoxel = std::max(worstVoxel, voxelError(p, r.voxelSize));
      CHECK(p.leakedVolume <= p.voxelTolerance);
      if (p.leakedVolume > 0) MESSAGE(p.name << " leaked " << p.leakedVolume << " = " << p.leakedVolume / std::pow(r.voxelSize, 3) << " voxels, tolerance " << p.voxelTolerance);
    }
    for (const OverlapVerdict& o : r.overlaps) worstOverlap = std::max(worstOverlap, o.volume);
    MESSAGE(name << ": " << shape.mesh.numFaces() << " faces, " << parts.size() << " parts, "
                 << r.overlaps.size() << " pairs tested, " << r.seconds << " s; worst |voxel-exact|/(area h) "
                 << worstVoxel << ", worst overlap " << worstOverlap << ", missing " << r.missingVolume
                 << ", extra " << r.extraVolume << " (tolerance " << r.missingTolerance << "), volume error "
                 << r.volumeSumError);
    CHECK(r.faces.ok);
    CHECK(r.faces.cutFaces > 0);
  }
}

TEST_CASE("verify: a face deleted from a part fails, with the topology test on or off") {
  const Fixture& f = dumbbell();
  const double h = verifyDecomposition(f.shape.mesh, f.parts).voxelSize;
  for (bool cutFace : {true, false}) {
    CAPTURE(cutFace);
    std::vector<TriMesh> parts = f.parts;
    const Index face = someFace(f.shape.mesh, parts[0], cutFace);
    REQUIRE(face != kInvalid);
    const double deletedArea = faceArea(parts[0], face);
    parts[0].faces.erase(parts[0].faces.begin() + face);
    for (bool topology : {true, false}) {
      CAPTURE(topology);
      VerifyOptions o;
      o.topology = topology;
      const VerifyReport r = verifyDecomposition(f.shape.mesh, parts, o);
      INFO(allFailures(r));
      CHECK_FALSE(r.ok());
      CHECK(hasFailure(r, "part 0: not closed: vector area"));
      if (topology) CHECK(hasFailure(r, "part 0: not a closed solid"));
      CHECK_FALSE(r.parts[0].ok);
      CHECK(r.parts[1].ok);
      // The cut faces no longer pair up; an input face goes missing.
      CHECK(hasFailure(r, cutFace ? "cut faces are not matched" : "input faces are in no part"));
      // The voxel tests see it too: the level set's flood fill leaks through the larger
      // (cut) face and its volume collapses; the smaller (input) face only lets the
      // exact-distance fill in.
      CHECK_FALSE(r.parts[0].voxelOk);
      CHECK(hasFailure(r, cutFace ? "part 0: voxel volume" : "part 0: a flood fill from outside reaches"));
      if (!topology) {
        // Voxels much larger than the hole do not see it: only the closure test does.
        VerifyOptions coarse = o;
        coarse.voxelSize = 16 * h;
        const VerifyReport c = verifyDecomposition(f.shape.mesh, parts, coarse);
        CHECK(hasFailure(c, "part 0: not closed: vector area"));
        MESSAGE("at 16x the voxel size: |voxel-exact|/(area h) " << voxelError(c.parts[0], coarse.voxelSize)
                                                                 << ", voxel test " << std::string(c.parts[0].voxelOk ? "passes" : "fails"));
        MESSAGE("deleted " << std::string(cutFace ? "cut" : "input") << " face of area " << deletedArea << " = "
                           << deletedArea / (h * h) << " voxels^2: closure " << r.parts[0].closure
                           << ", |voxel-exact|/(area h) " << voxelError(r.parts[0], h) << ", leaked " << r.parts[0].leakedVolume << " (good part 1: "
                           << voxelError(r.parts[1], h) << ")");
      }
    }
  }
}

TEST_CASE("verify: a hole several voxels wide fails the voxel volume test itself") {
  // Remove every face within 4 voxels of a point on part 0: the flood fill that signs the
  // level set leaks through, and the level set's volume collapses.
  const Fixture& f = dumbbell();
  std::vector<TriMesh> parts = f.parts;
  const double h = verifyDecomposition(f.shape.mesh, parts).voxelSize;
  TriMesh& m = parts[0];
  const Vec3 centre = faceCentroid(m, 0);
  std::vector<Triangle> kept;
  for (Index g = 0; g < m.numFaces(); ++g) {
    if (norm(faceCentroid(m, g) - centre) > 4 * h) kept.push_back(m.faces[g]);
  }
  const size_t removed = m.faces.size() - kept.size();
  m.faces = kept;
  VerifyOptions o;
  o.topology = false;
  const VerifyReport r = verifyDecomposition(f.shape.mesh, parts, o);
  INFO(allFailures(r));
  MESSAGE("hole of " << removed << " faces: voxel volume " << r.parts[0].voxelVolume << " vs exact "
                     << r.parts[0].exactVolume << ", |voxel-exact|/(area h) " << voxelError(r.parts[0], h)
                     << ", leaked " << r.parts[0].leakedVolume);
  CHECK(hasFailure(r, "part 0: not closed"));
  CHECK(hasFailure(r, "part 0: voxel volume"));
}

TEST_CASE("verify: a part translated into its neighbour fails the overlap test") {
  const Fixture& f = dumbbell();
  std::vector<TriMesh> parts = f.parts;
  const double h = verifyDecomposition(f.shape.mesh, parts).voxelSize;
  const size_t a = 0, b = neighbourOf(parts, a);
  REQUIRE(b != a);
  const Vec3 step = normalized(centroid(parts[b]) - centroid(parts[a])) * (5 * h);
  for (Vec3& p : parts[a].points) p += step;
  const VerifyReport r = verifyDecomposition(f.shape.mesh, parts);
  INFO(allFailures(r));
  const std::string pair = "overlap: part " + std::to_string(std::min(a, b)) + " and part " +
                           std::to_string(std::max(a, b));
  CHECK(hasFailure(r, pair));
  CHECK(r.parts[a].ok);  // still a closed solid of the right volume
  CHECK_FALSE(r.overlapsOk);
  CHECK(r.volumeSumOk);  // translation keeps the volume
  for (const OverlapVerdict& o : r.overlaps) {
    if (o.a == std::min(a, b) && o.b == std::max(a, b)) {
      MESSAGE("translated by 5 voxels: overlap " << o.volume << " (tolerance " << o.tolerance << ")");
    }
  }
  // The good decomposition's touching pairs give (close to) nothing.
  const VerifyReport good = verifyDecomposition(f.shape.mesh, f.parts);
  for (const OverlapVerdict& o : good.overlaps) CHECK(o.volume <= o.tolerance);
}

TEST_CASE("verify: a part with flipped faces fails, with the topology test on or off") {
  const Fixture& f = dumbbell();
  std::vector<TriMesh> parts = f.parts;
  for (Triangle& t : parts[1].faces) std::swap(t[1], t[2]);
  for (bool topology : {true, false}) {
    CAPTURE(topology);
    VerifyOptions o;
    o.topology = topology;
    const VerifyReport r = verifyDecomposition(f.shape.mesh, parts, o);
    INFO(allFailures(r));
    CHECK(hasFailure(r, "part 1: exact volume"));
    CHECK(hasFailure(r, "part 1: voxel volume"));
    CHECK(hasFailure(r, "volume sum"));
    CHECK(hasFailure(r, "input faces are held reversed"));
    CHECK(r.parts[1].voxelVolume > 0);  // the level set's sign comes from a flood fill
    MESSAGE("flipped part: exact " << r.parts[1].exactVolume << ", voxel " << r.parts[1].voxelVolume);
  }
}

TEST_CASE("verify: a missing part fails the volume, missing-volume and face tests") {
  const Fixture& f = dumbbell();
  std::vector<TriMesh> parts = f.parts;
  parts.erase(parts.begin() + 1);
  const VerifyReport r = verifyDecomposition(f.shape.mesh, parts);
  INFO(allFailures(r));
  CHECK(r.partsOk);
  CHECK(hasFailure(r, "volume sum"));
  CHECK(hasFailure(r, "missing volume"));
  CHECK(hasFailure(r, "input faces are in no part"));
  CHECK(hasFailure(r, "cut faces are not matched"));
  MESSAGE("missing part of volume " << f.d.parts[1].volume << ": missing voxel volume " << r.missingVolume
                                    << " (tolerance " << r.missingTolerance << ")");
}

TEST_CASE("verify: a non-positive voxel size is rejected") {
  const Fixture& f = dumbbell();
  VerifyOptions o;
  o.voxelSize = -1;
  CHECK_THROWS_AS(verifyDecomposition(f.shape.mesh, f.parts, o), Error);
}

#ifdef SEALDEC_CLI
namespace {
int run(const std::string& command, std::string* output) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "sealdec_verify_cli_out.txt";
  const int rc = std::system((command + " > " + out.string() + " 2>&1").c_str());
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  *output = s.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST_CASE("verify: sealdec check passes a written decomposition and fails one with a part file missing") {
  std::string output;
  if (!std::filesystem::exists(SEALDEC_CLI) || run(std::string(SEALDEC_CLI) + " check --help", &output) != 0) {
    MESSAGE("skipped: " << SEALDEC_CLI << " is not built or has no check command yet");
    return;
  }
  const Fixture& f = dumbbell();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sealdec_verify_cli";
  std::filesystem::remove_all(dir);
  RunInfo info;
  info.input = "dumbbell.obj";
  writeDecomposition(dir, f.d, info);
  const std::filesystem::path input = dir.string() + "-input.obj";
  writeMesh(input, f.shape.mesh);
  const std::string cli = std::string(SEALDEC_CLI) + " check " + dir.string() + " --input " + input.string();
  CHECK(run(cli, &output) == 0);
  INFO(output);
  CHECK(output.find("part-000.obj") != std::string::npos);
  CHECK(run(cli + " --json", &output) == 0);
  CHECK(output.find("\"ok\": true") != std::string::npos);

  std::filesystem::remove(dir / partFileName(1));
  CHECK(run(cli, &output) == 1);
  CHECK(output.find(partFileName(1) + ": missing") != std::string::npos);
  CHECK(run(cli + " --json", &output) == 1);
  CHECK(output.find("\"ok\": false") != std::string::npos);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(input);
}
#endif

TEST_CASE("verify: a hollow part's voxel volume leaves its cavity out") {
  // A box with an off-centre box cavity, and with a small box inside the cavity: the
  // level set must count neither the void nor miss the island.
  TriMesh cavity = test::box({0.25, 0.3, 0.35}, {0.7, 0.75, 0.8});
  for (Triangle& t : cavity.faces) std::swap(t[1], t[2]);
  const TriMesh hollow = test::join(test::box(), cavity);
  const TriMesh island = test::join(hollow, test::box({0.4, 0.45, 0.5}, {0.55, 0.6, 0.65}));
  for (const TriMesh* mesh : {&hollow, &island}) {
    const VerifyReport r = verifyDecomposition(*mesh, {*mesh});
    INFO(allFailures(r));
    CHECK(r.ok());
    REQUIRE(r.parts.size() == 1);
    CHECK(r.parts[0].voxelVolume == doctest::Approx(signedVolume(*mesh)).epsilon(0.01));
  }
  // The filled box as the one part of the hollow input: extra volume, the cavity's.
  const VerifyReport filled = verifyDecomposition(hollow, {test::box()});
  CHECK_FALSE(filled.ok());
  CHECK(filled.extraVolume == doctest::Approx(0.45 * 0.45 * 0.45).epsilon(0.05));
}

TEST_CASE("verify: decompose()'s own check passes its results and fails a part broken after the fact") {
  const Fixture& f = dumbbell();
  REQUIRE(f.d.parts.size() >= 2);
  const PartsVerdict good = checkParts(f.shape.mesh, f.d);
  INFO(good.failure);
  CHECK(good.ok);
  CHECK(good.volumeError <= good.tolerance);
  CHECK(good.tolerance < 1e-9 * good.surfaceVolume);
  CHECK_NOTHROW(verifyParts(f.shape.mesh, f.d));

  auto failure = [&](const Decomposition& d) {
    try {
      verifyParts(f.shape.mesh, d);
    } catch (const Error& e) {
      CHECK(std::string(toString(e.code())) == toString(ErrorCode::Internal));
      return std::string(e.what());
    }
    return std::string();
  };
  // A face removed: the part is open (and the volumes no longer add up).
  Decomposition holed = f.d;
  holed.parts[1].mesh.faces.pop_back();
  CHECK(failure(holed).find("part 1 is not a closed solid") != std::string::npos);
  // A part's points moved out by one part in a hundred million: still a closed solid, but the
  // volume is off by far more than rounding.
  Decomposition grown = f.d;
  const Vec3 c = boundingBox(grown.parts[0].mesh).lo;
  for (Vec3& p : grown.parts[0].mesh.points) p = c + (p - c) * (1 + 1e-8);
  CHECK(checkTopology(grown.parts[0].mesh).isClosedSolid());
  CHECK(failure(grown).find("volumes add up to") != std::string::npos);
  // A part turned inside out.
  Decomposition flipped = f.d;
  for (Triangle& t : flipped.parts[0].mesh.faces) std::swap(t[1], t[2]);
  CHECK_FALSE(failure(flipped).empty());
  // No parts at all.
  CHECK(failure(Decomposition{}).find("no parts") != std::string::npos);
}
