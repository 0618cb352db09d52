#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <tuple>

#include <nlohmann/json.hpp>

#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/helper_programs.h"
#include "sealdec/mesh_io.h"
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
    if (count > bestCount) {
      best = q;
      bestCount = count;
    }
  }
  return best;
}

Vec3 centroid(const TriMesh& m) {
  Vec3 c;
  for (Vec3 p : m.points) c += p;
  return c / static_cast<double>(m.points.size());
}

/// A cut face of `part` (no corner on the input), the largest, or an input face (all three
/// corners on it; for the built-in shapes, whose cut faces meet the surface at one or two
/// corners, that is an input face), the one whose area is nearest `inputArea`. Chosen by
/// area, not by position in the part's list, which follows the tets' numbering.
Index someFace(const TriMesh& input, const TriMesh& part, bool cut, double inputArea) {
  std::set<std::tuple<double, double, double>> in;
  for (Vec3 p : input.points) in.insert({p.x, p.y, p.z});
  Index chosen = kInvalid;
  auto better = [&](Index f) {
    if (chosen == kInvalid) return true;
    return cut ? faceArea(part, f) > faceArea(part, chosen)
               : std::abs(faceArea(part, f) - inputArea) < std::abs(faceArea(part, chosen) - inputArea);
  };
  for (Index f = 0; f < part.numFaces(); ++f) {
    int onInput = 0;
    for (Index v : part.faces[f]) onInput += in.count({part.points[v].x, part.points[v].y, part.points[v].z});
    if (onInput == (cut ? 0 : 3) && better(f)) chosen = f;
  }
  return chosen;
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
      if (p.leakedVolume > 0)
        MESSAGE(p.name << " leaked " << p.leakedVolume << " = " << p.leakedVolume / std::pow(r.voxelSize, 3)
                       << " voxels, tolerance " << p.voxelTolerance);
    }
    for (const OverlapVerdict& o : r.overlaps) worstOverlap = std::max(worstOverlap, o.volume);
    MESSAGE(name << ": " << shape.mesh.numFaces() << " faces, " << parts.size() << " parts, " << r.overlaps.size()
                 << " pairs tested, " << r.seconds << " s; worst |voxel-exact|/(area h) " << worstVoxel
                 << ", worst overlap " << worstOverlap << ", missing " << r.missingVolume << ", extra " << r.extraVolume
                 << " (tolerance " << r.missingTolerance << "), volume error " << r.volumeSumError);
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
    // The input face's hole, of about four voxels, is below the level set's resolution
    // and above the exact-distance fill's.
    const Index face = someFace(f.shape.mesh, parts[0], cutFace, 4 * h * h);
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
        MESSAGE("at 16x the voxel size: |voxel-exact|/(area h) "
                << voxelError(c.parts[0], coarse.voxelSize) << ", voxel test "
                << std::string(c.parts[0].voxelOk ? "passes" : "fails"));
        MESSAGE("deleted " << std::string(cutFace ? "cut" : "input") << " face of area " << deletedArea << " = "
                           << deletedArea / (h * h) << " voxels^2: closure " << r.parts[0].closure
                           << ", |voxel-exact|/(area h) " << voxelError(r.parts[0], h) << ", leaked "
                           << r.parts[0].leakedVolume << " (good part 1: " << voxelError(r.parts[1], h) << ")");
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
  const std::string pair =
      "overlap: part " + std::to_string(std::min(a, b)) + " and part " + std::to_string(std::max(a, b));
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

namespace {

/// The surface of a union of cells of the axis-aligned grid with the given breaks along
/// x, y and z: each cell face between a chosen cell and one that is not, outward, split
/// into two triangles the same way wherever it appears. Surfaces of unions of cells of one
/// grid thus share their faces exactly where they touch, as the parts of a decomposition
/// and its input do.
TriMesh cellsSurface(const std::array<std::vector<double>, 3>& breaks, const std::set<std::array<int, 3>>& cells) {
  TriMesh m;
  std::map<std::array<int, 3>, Index> vertex;
  auto point = [&](std::array<int, 3> g) {
    auto [it, fresh] = vertex.emplace(g, m.numVertices());
    if (fresh) m.points.push_back({breaks[0][g[0]], breaks[1][g[1]], breaks[2][g[2]]});
    return it->second;
  };
  for (const std::array<int, 3>& c : cells) {
    for (int d = 0; d < 3; ++d) {
      for (int side : {0, 1}) {
        std::array<int, 3> next = c;
        next[d] += side ? 1 : -1;
        if (cells.count(next)) continue;
        // The corners of the face across axis d, counter-clockwise around +d.
        const int u = (d + 1) % 3, v = (d + 2) % 3;
        std::array<Index, 4> q;
        for (int n = 0; n < 4; ++n) {
          std::array<int, 3> g = c;
          g[d] += side;
          g[u] += (n == 1 || n == 2);
          g[v] += (n >= 2);
          q[n] = point(g);
        }
        if (side) {
          m.faces.push_back({q[0], q[1], q[2]});
          m.faces.push_back({q[0], q[2], q[3]});
        } else {
          m.faces.push_back({q[0], q[2], q[1]});
          m.faces.push_back({q[0], q[3], q[2]});
        }
      }
    }
  }
  return m;
}

/// A box [0, 1]³ decomposed into a slab `thickness` thick (in x, from x = 0.403, down to
/// z = 0.3037) and the body around it, which holds the slab in a slot; with
/// `shift` > 0 the slab is moved that far along +x, into the body.
struct SlotCase {
  TriMesh input;
  std::vector<TriMesh> parts;  ///< body, slab
};

SlotCase slotCase(double thickness, double shift = 0) {
  const double x0 = 0.403, z0 = 0.3037;
  const std::array<std::vector<double>, 3> breaks{std::vector<double>{0, x0, x0 + thickness, 1},
                                                  std::vector<double>{0, 1}, std::vector<double>{0, z0, 1}};
  std::set<std::array<int, 3>> all, body;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 2; ++k) all.insert({i, 0, k});
  body = all;
  body.erase({1, 0, 1});
  SlotCase c;
  c.input = cellsSurface(breaks, all);
  c.parts = {cellsSurface(breaks, body), cellsSurface(breaks, {{1, 0, 1}})};
  for (Vec3& p : c.parts[1].points) p.x += shift;
  return c;
}

const OverlapVerdict* overlapOf(const VerifyReport& r, Index a, Index b) {
  for (const OverlapVerdict& o : r.overlaps)
    if (o.a == a && o.b == b) return &o;
  return nullptr;
}

}  // namespace

TEST_CASE("verify: a slab about a voxel thick in a slot of its neighbour passes, its overlap refuted exactly") {
  // The body's level set cannot tell the slot from its inside (its sign comes from a flood
  // fill that does not get into a slot that narrow): the voxel test flags the whole slab
  // as overlap, and exact point location at the flagged voxels finds none inside both.
  VerifyOptions o;
  o.voxelSize = 0.01;
  for (double thickness : {0.015, 0.01}) {
    CAPTURE(thickness);
    const SlotCase c = slotCase(thickness);
    const VerifyReport r = verifyDecomposition(c.input, c.parts, o);
    INFO(allFailures(r));
    CHECK(r.ok());
    const OverlapVerdict* pair = overlapOf(r, 0, 1);
    REQUIRE(pair != nullptr);
    MESSAGE("slab " << thickness / o.voxelSize << " voxels thick in a slot: voxel overlap " << pair->volume
                    << " (tolerance " << pair->tolerance << "), " << pair->exact.flaggedVoxels << " voxels flagged, "
                    << pair->exact.confirmedVoxels << " confirmed, " << r.exactSeconds << " s of " << r.seconds);
    CHECK(pair->volume > pair->tolerance);  // what the voxel test alone would fail on
    CHECK(pair->exact.ran);
    CHECK(pair->exact.flaggedVoxels > 0);
    CHECK(pair->exact.confirmedVoxels == 0);
    CHECK(std::string(pair->exact.decidedBy()) == "exact");
    CHECK(pair->ok);
    CHECK(r.faces.ok);
  }
}

TEST_CASE("verify: a box split into a body and a slab about a voxel thick passes, the slab's voxel volume refuted") {
  // levelSetVolume integrates a step smeared over 1.5 voxels, which a slab that thin does
  // not hold: its voxel volume is off by more than the tolerance, and exact point location
  // over the slab's box finds it a simple closed solid.
  VerifyOptions o;
  o.voxelSize = 0.01;
  for (double thickness : {0.015, 0.01}) {
    CAPTURE(thickness);
    const std::array<std::vector<double>, 3> breaks{std::vector<double>{0, 1}, std::vector<double>{0, 1},
                                                    std::vector<double>{0, 0.6837, 0.6837 + thickness}};
    const TriMesh input = cellsSurface(breaks, {{0, 0, 0}, {0, 0, 1}});
    const std::vector<TriMesh> parts{cellsSurface(breaks, {{0, 0, 0}}), cellsSurface(breaks, {{0, 0, 1}})};
    const VerifyReport r = verifyDecomposition(input, parts, o);
    INFO(allFailures(r));
    CHECK(r.ok());
    const PartVerdict& slab = r.parts[1];
    MESSAGE("slab " << thickness / o.voxelSize << " voxels thick on a body: voxel volume " << slab.voxelVolume
                    << " vs exact " << slab.exactVolume << " (tolerance " << slab.voxelTolerance << "), "
                    << slab.voxelVolumeExact.confirmedVoxels << " of " << slab.voxelVolumeExact.flaggedVoxels
                    << " lattice points confirmed, " << r.exactSeconds << " s of " << r.seconds);
    if (thickness == 0.015) {
      // What the voxel test alone fails on.
      CHECK(std::abs(slab.voxelVolume - slab.exactVolume) > slab.voxelTolerance);
    }
    if (slab.voxelVolumeExact.ran) {
      CHECK(slab.voxelVolumeExact.flaggedVoxels > 0);
      CHECK(slab.voxelVolumeExact.confirmedVoxels == 0);
      CHECK(slab.openLines == 0);
    }
    CHECK(slab.voxelOk);
  }
}

TEST_CASE("verify: a slab about a voxel thick pushed into its neighbour fails the overlap test, confirmed exactly") {
  VerifyOptions o;
  o.voxelSize = 0.01;
  for (double thickness : {0.015, 0.01}) {
    CAPTURE(thickness);
    const SlotCase c = slotCase(thickness, 2 * thickness);
    const VerifyReport r = verifyDecomposition(c.input, c.parts, o);
    INFO(allFailures(r));
    const OverlapVerdict* pair = overlapOf(r, 0, 1);
    REQUIRE(pair != nullptr);
    MESSAGE("slab " << thickness / o.voxelSize << " voxels thick, pushed in: " << pair->exact.confirmedVoxels << " of "
                    << pair->exact.flaggedVoxels << " voxels confirmed, volume " << pair->exact.confirmedVolume
                    << " (slab " << r.parts[1].exactVolume << ", tolerance " << pair->tolerance << ")");
    CHECK_FALSE(r.overlapsOk);
    CHECK_FALSE(pair->ok);
    CHECK(pair->exact.ran);
    CHECK(pair->exact.confirmedVolume > pair->tolerance);
    // The whole slab lies in the body: one lattice plane of it at least.
    CHECK(pair->exact.confirmedVolume >= 0.5 * r.parts[1].exactVolume);
    CHECK(hasFailure(r, "overlap: part 0 and part 1"));
    CHECK(r.partsOk);  // both still closed solids of the right volumes
  }
}

TEST_CASE("verify: a gap between a part and its neighbour fails the missing-volume test, confirmed exactly") {
  // A box [0, 1]² × [0, 0.7] split into a body below and a slab 1.5 voxels thick on top,
  // with a gap 1.5 voxels thick between them that no part holds.
  const double h = 0.01, gap = 0.015;
  const std::array<std::vector<double>, 3> breaks{std::vector<double>{0, 1}, std::vector<double>{0, 1},
                                                  std::vector<double>{0, 0.6837, 0.6837 + gap, 0.6837 + gap + 0.015}};
  const TriMesh input = cellsSurface(breaks, {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}});
  const std::vector<TriMesh> parts{cellsSurface(breaks, {{0, 0, 0}}), cellsSurface(breaks, {{0, 0, 2}})};
  VerifyOptions o;
  o.voxelSize = h;
  const VerifyReport r = verifyDecomposition(input, parts, o);
  INFO(allFailures(r));
  MESSAGE("gap of volume " << gap << ": voxel missing volume " << r.missingVolume << ", "
                           << r.missingExact.confirmedVoxels << " of " << r.missingExact.flaggedVoxels
                           << " voxels confirmed (tolerance " << r.missingTolerance << ")");
  CHECK(r.partsOk);
  CHECK_FALSE(r.missingOk);
  CHECK(r.missingExact.ran);
  CHECK(r.missingExact.confirmedVolume > r.missingTolerance);
  CHECK(r.missingExact.confirmedVolume >= 0.5 * gap);
  CHECK(hasFailure(r, "missing volume"));
  CHECK(r.extraVolume == 0);
}

#ifdef SEALDEC_CLI
TEST_CASE(
    "verify: sealdec check says which test decided: the slab in its slot passes by the exact test, pushed in fails") {
  std::string output;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sealdec_verify_cli_slot";
  for (bool pushed : {false, true}) {
    CAPTURE(pushed);
    const SlotCase c = slotCase(0.015, pushed ? 0.03 : 0);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    for (size_t i = 0; i < c.parts.size(); ++i) writeMesh(dir / partFileName(i), c.parts[i]);
    const std::filesystem::path input = dir.string() + "-input.obj";
    writeMesh(input, c.input);
    const std::string cli =
        std::string(SEALDEC_CLI) + " check " + dir.string() + " --input " + input.string() + " --voxel-size 0.01";
    CHECK(run(cli, &output) == (pushed ? 1 : 0));
    INFO(output);
    CHECK(output.find("part-000.obj and part-001.obj: voxel measure") != std::string::npos);
    CHECK(output.find(pushed ? "FAILED (exact)" : "ok (exact)") != std::string::npos);
    CHECK(run(cli + " --json", &output) == (pushed ? 1 : 0));
    const nlohmann::json j = nlohmann::json::parse(output);
    const nlohmann::json& overlaps = j["overlaps"];
    CHECK(overlaps["decided_by"] == "exact");
    REQUIRE(overlaps["flagged"].size() == 1);
    CHECK(overlaps["flagged"][0]["decided_by"] == "exact");
    CHECK(overlaps["flagged"][0]["flagged_voxels"].get<std::uint64_t>() > 0);
    CHECK((overlaps["flagged"][0]["confirmed_voxels"].get<std::uint64_t>() > 0) == pushed);
    CHECK(overlaps["failed"].size() == (pushed ? 1u : 0u));
    CHECK(j["volume_sum"]["decided_by"] == "exact");
    CHECK(j["faces"]["decided_by"] == "exact");
    CHECK(j["parts"][1]["decided_by"]["leak"] == "voxel");
    std::filesystem::remove(input);
  }
  std::filesystem::remove_all(dir);
}
#endif

TEST_CASE("verify: a comb holding eight slabs about a voxel thick passes, its leak and voxel volume refuted exactly") {
  // Each slot of the comb is 1.5 voxels wide: the comb's level set fills them all, so its
  // voxel volume is too large by theirs, and the exact-distance flood fill from outside
  // reaches the lattice plane in each slot, which that level set calls inside.
  const double h = 0.01, width = 0.015;
  std::vector<double> xs{0};
  for (int k = 0; k < 8; ++k) {
    const double x0 = h * (10 + 11 * k) - 0.007;  // a lattice plane 0.7 and 0.8 voxels from the walls
    xs.push_back(x0);
    xs.push_back(x0 + width);
  }
  xs.push_back(1);
  const std::array<std::vector<double>, 3> breaks{xs, std::vector<double>{0, 1}, std::vector<double>{0, 0.3037, 1}};
  std::set<std::array<int, 3>> all, comb;
  for (int i = 0; i + 1 < static_cast<int>(xs.size()); ++i)
    for (int k = 0; k < 2; ++k) all.insert({i, 0, k});
  comb = all;
  std::vector<TriMesh> parts(1);
  for (int k = 0; k < 8; ++k) {
    comb.erase({2 * k + 1, 0, 1});
    parts.push_back(cellsSurface(breaks, {{2 * k + 1, 0, 1}}));
  }
  parts[0] = cellsSurface(breaks, comb);
  VerifyOptions o;
  o.voxelSize = h;
  const VerifyReport r = verifyDecomposition(cellsSurface(breaks, all), parts, o);
  INFO(allFailures(r));
  const PartVerdict& body = r.parts[0];
  MESSAGE("comb: voxel volume " << body.voxelVolume << " vs exact " << body.exactVolume << " (tolerance "
                                << body.voxelTolerance << "), leaked " << body.leakedVolume
                                << "; exact: " << body.voxelVolumeExact.confirmedVoxels << " of "
                                << body.voxelVolumeExact.flaggedVoxels << " and " << body.leakExact.confirmedVoxels
                                << " of " << body.leakExact.flaggedVoxels << " confirmed, " << r.exactSeconds
                                << " s of " << r.seconds);
  CHECK(r.ok());
  CHECK(body.voxelVolumeExact.ran);
  CHECK(body.voxelVolumeExact.confirmedVoxels == 0);
  CHECK(body.leakExact.ran);
  CHECK(body.leakExact.flaggedVoxels > 0);
  CHECK(body.leakExact.confirmedVoxels == 0);
  CHECK(body.ok);
}
