// Tests of the surface repair (sealdec/surface_repair.h, sealdec/local_repair.h): repaired
// meshes are closed solids without self-intersections that decompose() accepts, their volume is
// the input's within 1%, and every input face gets an output face. The local repair keeps every
// face it does not drop exactly, and gives way to the voxel rebuild where it cannot do.

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/segment.h"
#include "sealdec/self_intersect.h"
#include "sealdec/shapes.h"
#include "sealdec/surface_repair.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

using namespace sealdec;

namespace {

/// The method by name, which doctest can print.
std::string method(const RepairedSurface& r) { return toString(r.method); }

/// Merges vertices at identical coordinates (the first index of each position is kept).
TriMesh weld(const TriMesh& mesh) {
  TriMesh out;
  std::map<std::array<double, 3>, Index> index;
  std::vector<Index> remap(mesh.numVertices());
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    const Vec3 p = mesh.points[v];
    const auto [it, inserted] = index.emplace(std::array<double, 3>{p.x, p.y, p.z}, out.numVertices());
    if (inserted) out.points.push_back(p);
    remap[v] = it->second;
  }
  for (const Triangle& t : mesh.faces) out.faces.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return out;
}

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The repaired mesh passes every check decompose() makes before TetGen.
void checkValid(const RepairedSurface& r) {
  const TopologyReport topology = checkTopology(r.mesh);
  INFO(topology.problems());
  CHECK(topology.isClosedSolid());
  CHECK(signedVolume(r.mesh) > 0);
  CHECK_FALSE(findSelfIntersections(r.mesh).intersects());
  CHECK(r.rebuilt);
}

void checkRebuilt(const RepairedSurface& r) {
  checkValid(r);
  CHECK(method(r) == "voxel");
}

/// Both face maps are complete and in range (for "local" and "voxel").
void checkMapping(const TriMesh& input, const RepairedSurface& r) {
  REQUIRE(r.inputToSurface.size() == input.faces.size());
  for (Index f : r.inputToSurface) CHECK(f < r.mesh.numFaces());
  REQUIRE(r.surfaceToInput.size() == r.mesh.faces.size());
  for (Index f : r.surfaceToInput) CHECK(f < input.numFaces());
}

/// A local repair: every input face not dropped is an output face with the same corners at the
/// same coordinates, in the same order; the maps say which; facesTouched counts the others.
void checkLocal(const TriMesh& input, const RepairedSurface& r) {
  checkValid(r);
  CHECK(method(r) == "local");
  checkMapping(input, r);
  std::size_t kept = 0;
  for (Index g = 0; g < r.mesh.numFaces(); ++g) {
    const Index f = r.surfaceToInput[g];
    bool same = true;
    for (int k = 0; k < 3; ++k) same = same && r.mesh.points[r.mesh.faces[g][k]] == input.points[input.faces[f][k]];
    if (!same) continue;
    ++kept;
    CHECK(r.inputToSurface[f] == g);
  }
  CHECK(kept + r.facesTouched == input.numFaces());
  CHECK(r.facesAdded == r.mesh.numFaces() - kept);
}

/// Repairs, checks and reports one case; `referenceVolume` is the volume the repaired solid
/// should have.
RepairedSurface repairCase(const char* name, const TriMesh& input, double referenceVolume,
                           const RepairOptions& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  RepairedSurface r = repairSurface(input, options);
  const double t = seconds(start);
  const double change = signedVolume(r.mesh) / referenceVolume - 1;
  MESSAGE(std::string(name) << ": " << toString(r.method) << ", faces " << input.numFaces() << " -> "
                            << r.mesh.numFaces() << ", touched " << r.facesTouched << ", volume change " << 100 * change
                            << "% (reported " << 100 * r.volumeChange << "%), voxel " << r.voxelSize << ", "
                            << r.attempts << " attempts, " << t << " s; input: " << r.inputProblems
                            << std::string(r.localFailure.empty() ? "" : "; not locally: ") << r.localFailure);
  checkValid(r);
  CHECK(std::abs(change) < 0.01);
  checkMapping(input, r);
  return r;
}

/// The built-in unit sphere, about 2 thousand faces.
TriMesh sphere() {
  ShapeOptions o;
  o.resolution = 24;
  return makeShape("sphere", o).mesh;
}

/// Deletes the faces `remove` flags.
TriMesh withoutFaces(const TriMesh& mesh, const std::vector<char>& remove) {
  TriMesh out;
  out.points = mesh.points;
  for (Index f = 0; f < mesh.numFaces(); ++f)
    if (!remove[f]) out.faces.push_back(mesh.faces[f]);
  return out;
}

/// Flags the faces whose centroid lies within `radius` of `centre`.
std::vector<char> facesNear(const TriMesh& mesh, Vec3 centre, double radius, std::vector<char> flags = {}) {
  flags.resize(mesh.numFaces(), 0);
  for (Index f = 0; f < mesh.numFaces(); ++f)
    if (norm(faceCentroid(mesh, f) - centre) < radius) flags[f] = 1;
  return flags;
}

TriMesh readShared(const std::string& id) {
  return readMesh(std::filesystem::path(SEALDEC_SHARED_DIR) / "psb" / "off" / (id + ".off"));
}

bool haveShared(const std::string& id) {
  return std::filesystem::exists(std::filesystem::path(SEALDEC_SHARED_DIR) / "psb" / "off" / (id + ".off"));
}

}  // namespace

TEST_CASE("repair: a valid closed solid is kept in auto mode and rebuilt in always mode") {
  const TriMesh box = test::box();
  const RepairedSurface kept = repairSurface(box);
  CHECK_FALSE(kept.rebuilt);
  CHECK(method(kept) == "none");
  CHECK(kept.facesTouched == 0);
  CHECK(kept.mesh.faces == box.faces);
  CHECK(kept.mesh.points == box.points);

  RepairOptions always;
  always.mode = RepairMode::Always;
  const RepairedSurface rebuilt = repairSurface(box, always);
  checkRebuilt(rebuilt);
  CHECK(rebuilt.facesTouched == box.faces.size());
  CHECK(std::abs(signedVolume(rebuilt.mesh) - 1) < 0.01);
}

TEST_CASE("repair: never mode refuses what decompose refuses, with the same code") {
  TriMesh open = test::box();
  open.faces.erase(open.faces.begin());
  RepairOptions never;
  never.mode = RepairMode::Never;
  try {
    repairSurface(open, never);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::OpenMesh));
  }
  const TriMesh cubes = test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  try {
    repairSurface(cubes, never);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::SelfIntersecting));
  }
  CHECK_NOTHROW(repairSurface(test::box(), never));
  CHECK_THROWS_AS(repairSurface(TriMesh{}), Error);
  RepairOptions bad;
  bad.voxelSize = -1;
  CHECK_THROWS_AS(repairSurface(open, bad), Error);
}

TEST_CASE("repair: an edge below TetGen's tolerance is collapsed locally; never mode refuses it") {
  const TriMesh tiny = test::splitEdge(test::box(), 1e-10);
  REQUIRE(checkTopology(tiny).isClosedSolid());
  try {
    checkSurface(tiny);
    FAIL("checkSurface passed an edge of 1e-10");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::DegenerateFaces));
  }
  RepairOptions never;
  never.mode = RepairMode::Never;
  CHECK_THROWS_AS(repairSurface(tiny, never), Error);

  // The split point merges into the edge's end: the two slivers on the short edge become
  // degenerate and go, the other two are the box's faces again, and no hole is left. (Two
  // of 14 faces are above the default limit on the share of faces a local repair may
  // touch, which is meant for real meshes.)
  RepairOptions options;
  options.local.maxTouchedFraction = 0.2;
  const RepairedSurface r = repairSurface(tiny, options);
  CHECK(method(r) == "local");
  CHECK(r.verticesMerged == 1);
  CHECK(r.facesTouched == 2);
  CHECK(r.holesFilled == 0);
  CHECK(r.mesh.numFaces() == test::box().numFaces());
  CHECK(r.mesh.numVertices() == test::box().numVertices());
  CHECK_NOTHROW(checkSurface(r.mesh));
  CHECK(std::abs(signedVolume(r.mesh) - 1) < 1e-12);
  CHECK_FALSE(r.checked.has_value());  // a repaired surface is checked by decompose()

  // Above the tolerance nothing is merged: the mesh is valid and kept as it is.
  const TriMesh small = test::splitEdge(test::box(), 1e-6);
  const RepairedSurface kept = repairSurface(small);
  CHECK(method(kept) == "none");
  CHECK(kept.mesh.faces == small.faces);
}

TEST_CASE("repair: faces closer than TetGen's tolerance are refused by the check and repaired") {
  // The unit cube with its top fanned around an apex pushed down to 1e-10 above the
  // bottom: a closed solid, nothing crosses, no short edge, but TetGen would take the
  // apex for a point of the bottom face.
  auto dented = [](double height) {
    TriMesh m = test::box();
    m.faces.erase(m.faces.begin() + 2, m.faces.begin() + 4);  // the top
    m.points.push_back({0.3, 0.4, height});
    for (const Triangle& t : std::vector<Triangle>{{4, 5, 8}, {5, 7, 8}, {7, 6, 8}, {6, 4, 8}}) m.faces.push_back(t);
    return m;
  };
  const TriMesh near = dented(1e-10);
  REQUIRE(checkTopology(near).isClosedSolid());
  REQUIRE(findSelfIntersections(near).numPairs == 0);
  try {
    checkSurface(near);
    FAIL("checkSurface passed faces 1e-10 apart");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::DegenerateFaces));
    CHECK(std::string(e.what()).find("too close") != std::string::npos);
  }
  const RepairedSurface r = repairSurface(near);
  CHECK(r.rebuilt);
  CHECK(r.inputProblems.find("closer than TetGen's tolerance") != std::string::npos);
  CHECK_NOTHROW(checkSurface(r.mesh));
  // The same dent a thousandth of the cube above the bottom is a valid solid.
  CHECK_NOTHROW(checkSurface(dented(1e-3)));
}

TEST_CASE("repair: a kept input comes with decompose()'s certificate, for that mesh only") {
  const TriMesh box = test::box();
  const RepairedSurface kept = repairSurface(box);
  REQUIRE(kept.checked.has_value());
  CHECK(kept.checked->matches(box));
  TriMesh moved = box;
  moved.points[0].x += 1e-3;
  CHECK_FALSE(kept.checked->matches(moved));
  RepairOptions always;
  always.mode = RepairMode::Always;
  CHECK_FALSE(repairSurface(box, always).checked.has_value());
}

TEST_CASE("repair: an open mesh (a box with one face deleted) is closed locally, or by voxels when told") {
  TriMesh open = test::box();
  open.faces.erase(open.faces.begin() + 3);
  // Input volume: the box the faces came from, 1.
  const RepairedSurface r = repairCase("open box", open, 1.0);
  CHECK(std::abs(r.inputVolume - 1) < 1e-12);  // the hole closed by a fan
  checkLocal(open, r);
  CHECK(r.facesTouched == 0);
  CHECK(r.holesFilled == 1);
  CHECK(r.mesh.numFaces() == 12);  // the hole is a quad: two triangles
  CHECK(signedVolume(r.mesh) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.localFailure.empty());

  RepairOptions voxel;
  voxel.tryLocal = false;
  const RepairedSurface v = repairCase("open box, voxel", open, 1.0, voxel);
  CHECK(method(v) == "voxel");
  CHECK(v.facesTouched == open.numFaces());
  CHECK(v.mesh.numFaces() > 12);
}

TEST_CASE("repair: a sphere with holes is filled locally, every other face kept exactly") {
  const TriMesh full = sphere();
  REQUIRE(full.numFaces() > 1500);
  // One face, a patch around a point and a larger patch: three separate holes.
  std::vector<char> remove(full.numFaces(), 0);
  remove[0] = 1;
  remove = facesNear(full, {0, 0, -1}, 0.15, remove);
  remove = facesNear(full, normalized(Vec3{1, 1, 0}), 0.35, remove);
  REQUIRE(std::count(remove.begin(), remove.end(), 1) > 20);
  const TriMesh holed = withoutFaces(full, remove);
  REQUIRE(checkTopology(holed).boundaryEdges > 30);
  const RepairedSurface r = repairCase("holed sphere", holed, signedVolume(full));
  checkLocal(holed, r);
  CHECK(r.facesTouched == 0);
  CHECK(r.holesFilled == 3);
  CHECK(std::abs(r.volumeChange) < 0.01);
  CHECK(signedVolume(r.mesh) / signedVolume(full) == doctest::Approx(1.0).epsilon(0.01));
  // The holes are filled from their own vertices: no vertex is new, and the output is the
  // input's faces first, in input order.
  for (const Vec3& p : r.mesh.points) CHECK(std::abs(norm(p) - 1) < 0.02);
  for (Index f = 0; f < holed.numFaces(); ++f) CHECK(r.inputToSurface[f] == f);
}

TEST_CASE("repair: a hole longer than the dynamic programme's limit is split, then filled") {
  const TriMesh full = sphere();
  // A cap of height about 0.08: the flat fill loses its 0.5% of the volume.
  const TriMesh holed = withoutFaces(full, facesNear(full, {0, 0, 1}, 0.4));
  const double loopEdges = checkTopology(holed).boundaryEdges;
  REQUIRE(loopEdges > 24);
  RepairOptions options;
  options.local.maxDynamicLoop = 8;
  const RepairedSurface r = repairCase("sphere with a cap off, split loops", holed, signedVolume(full), options);
  checkLocal(holed, r);
  CHECK(r.holesFilled == 1);
  CHECK(r.facesAdded == loopEdges - 2);  // a triangulated polygon of k sides: k − 2 triangles
  // The dynamic programme alone gives about the same surface.
  const RepairedSurface whole = repairSurface(holed);
  checkLocal(holed, whole);
  CHECK(whole.facesAdded == loopEdges - 2);
  MESSAGE("fill area: split " << surfaceArea(r.mesh) - surfaceArea(holed) << ", whole "
                              << surfaceArea(whole.mesh) - surfaceArea(holed));
  CHECK(surfaceArea(whole.mesh) <= surfaceArea(r.mesh) * 1.001);
}

TEST_CASE("repair: degenerate and duplicate faces are dropped locally") {
  const TriMesh full = sphere();
  TriMesh bad = full;
  bad.faces.push_back(full.faces[5]);                                           // a duplicate
  bad.faces.push_back({full.faces[7][0], full.faces[7][0], full.faces[7][1]});  // a repeated corner
  const RepairedSurface r = repairCase("sphere with bad faces", bad, signedVolume(full));
  checkLocal(bad, r);
  CHECK(r.facesTouched == 2);
  CHECK(r.facesAdded == 0);
  CHECK((r.mesh.faces == full.faces));
  CHECK(r.inputToSurface[full.numFaces()] == 5);  // the duplicate stands for its original
}

TEST_CASE("repair: a fin on a non-manifold edge of a sphere is cut away locally") {
  const TriMesh full = sphere();
  TriMesh fin = full;
  const Triangle t = full.faces[100];
  const Vec3 tip = faceCentroid(full, 100) + 0.2 * faceNormal(full, 100);
  fin.points.push_back(tip);
  fin.faces.push_back({t[0], t[1], fin.numVertices() - 1});
  REQUIRE(checkTopology(fin).nonManifoldEdges == 1);
  const RepairedSurface r = repairCase("sphere with a fin", fin, signedVolume(full));
  checkLocal(fin, r);
  // The fin and both faces of the sphere on its edge go; the quad hole's fill may restore them.
  CHECK(r.facesTouched >= 1);
  CHECK(r.facesTouched <= 3);
  CHECK(r.inputToSurface[fin.numFaces() - 1] < r.mesh.numFaces());
  CHECK(r.holesFilled == 1);
  CHECK(r.mesh.numFaces() == full.numFaces());
  for (const Vec3& p : r.mesh.points) CHECK_FALSE(p == tip);
}

TEST_CASE("repair: a mesh with a non-manifold edge (two boxes sharing an edge)") {
  const TriMesh two = weld(test::join(test::box({0, 0, 0}, {1, 1, 1}), test::box({1, 1, 0}, {2, 2, 1})));
  REQUIRE(checkTopology(two).nonManifoldEdges == 1);
  // Input volume: the two unit boxes, 2. Locally the edge's faces, then those around its ends
  // (two fans each), go: most of both boxes, far above the 5% limit, so the voxels rebuild it.
  const RepairedSurface r = repairCase("boxes sharing an edge", two, 2.0);
  CHECK(method(r) == "voxel");
  CHECK(r.localFailure.find("dropped") != std::string::npos);
}

TEST_CASE("repair: two overlapping closed cubes in one mesh") {
  const TriMesh cubes = test::join(test::box({0, 0, 0}, {1, 1, 1}), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  // Input volume: the volume of the union, 1 + 1 − 0.5³ (the signed volume of the input, 2,
  // counts the overlap twice). Locally most faces cross: the voxel rebuild makes the union.
  const RepairedSurface r = repairCase("overlapping cubes", cubes, 2 - 0.125);
  CHECK(r.inputIntersectingPairs > 0);
  CHECK(method(r) == "voxel");
  CHECK_FALSE(r.localFailure.empty());
}

TEST_CASE("repair: a sphere with a vertex pushed through its far side is repaired locally") {
  const TriMesh full = sphere();
  Index top = 0;
  for (Index v = 1; v < full.numVertices(); ++v)
    if (full.points[v].z > full.points[top].z) top = v;
  TriMesh spiked = full;
  spiked.points[top] = {0, 0, -1.3};  // its faces now run through the bottom of the sphere
  REQUIRE(findSelfIntersections(spiked).intersects());
  const RepairedSurface r = repairCase("spiked sphere", spiked, signedVolume(full));
  checkLocal(spiked, r);
  CHECK(r.inputIntersectingPairs > 0);
  CHECK(r.facesTouched > 10);  // the spike's faces, the bottom's, their rings
  CHECK(r.facesTouched < spiked.numFaces() / 20);
  CHECK(r.holesFilled >= 2);
}

TEST_CASE("repair: the local repair gives way to the voxel rebuild where it cannot do") {
  // A sphere with its cap off and a box straddling the cap's plane: every fill of the hole
  // crosses the box, and dropping the box changes the volume by its own (about 4%).
  const TriMesh full = sphere();
  const TriMesh holed = withoutFaces(full, facesNear(full, {0, 0, 1}, 0.6));
  double rimZ = -1;  // the highest vertex left: the hole's rim lies below it
  for (Index f = 0; f < holed.numFaces(); ++f)
    for (Index v : holed.faces[f]) rimZ = std::max(rimZ, holed.points[v].z);
  const TriMesh withBox = test::join(holed, test::box({-0.25, -0.25, rimZ - 0.3}, {0.25, 0.25, rimZ + 0.4}));
  REQUIRE_FALSE(findSelfIntersections(withBox).intersects());
  const RepairedSurface r = repairSurface(withBox);
  MESSAGE("sphere cap and box: " << toString(r.method) << "; not locally: " << r.localFailure);
  checkValid(r);
  CHECK(method(r) == "voxel");
  CHECK_FALSE(r.localFailure.empty());
  checkMapping(withBox, r);

  // Never and Always do not try it.
  TriMesh open = test::box();
  open.faces.pop_back();
  RepairOptions always;
  always.mode = RepairMode::Always;
  CHECK(method(repairSurface(open, always)) == "voxel");
}

TEST_CASE("repair: repairLocally on its own reports why it gives up") {
  const TriMesh cubes = test::join(test::box({0, 0, 0}, {1, 1, 1}), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  const LocalRepair local = repairLocally(cubes);
  CHECK_FALSE(local.ok);
  CHECK_FALSE(local.failure.empty());
  // A valid closed solid is its own local repair.
  const LocalRepair same = repairLocally(test::box());
  CHECK(same.ok);
  CHECK(same.facesTouched == 0);
  CHECK((same.mesh.faces == test::box().faces));
  LocalRepairOptions bad;
  bad.maxDynamicLoop = 2;
  CHECK_THROWS_AS(repairLocally(cubes, bad), Error);
}

TEST_CASE("repair: mapFacesToNearest maps a mesh onto itself identically") {
  const TriMesh box = test::box();
  const std::vector<Index> map = mapFacesToNearest(box, box);
  for (Index f = 0; f < box.numFaces(); ++f) CHECK(map[f] == f);
  CHECK_THROWS_AS(mapFacesToNearest(box, TriMesh{}), Error);
}

TEST_CASE("repair: Princeton 282 (self-intersecting) is rebuilt and decomposes into closed parts") {
  if (!haveShared("282")) {
    MESSAGE("skipped: " SEALDEC_SHARED_DIR "/psb/off/282.off is absent");
    return;
  }
  const TriMesh input = readShared("282");
  // Input volume: the input's signed volume (its crossings are a few faces, so their overlap
  // is negligible).
  const RepairedSurface r = repairCase("psb 282", input, signedVolume(input));
  CHECK(r.inputIntersectingPairs == 4);
  // Its four crossings are local: the few faces around them are dropped and refilled.
  CHECK(method(r) == "local");
  if (r.method == RepairMethod::Local) checkLocal(input, r);

  const auto start = std::chrono::steady_clock::now();
  const VsaResult regions = segmentSurface(r.mesh);
  const Decomposition d = decompose(r.mesh, regions.labels);
  MESSAGE("psb 282 rebuilt: " << d.parts.size() << " parts in " << seconds(start) << " s");
  REQUIRE_FALSE(d.parts.empty());
  double volume = 0;
  for (const Part& part : d.parts) {
    CHECK(checkTopology(part.mesh).isClosedSolid());
    volume += part.volume;
  }
  CHECK(std::abs(volume / signedVolume(input) - 1) < 0.01);
}

TEST_CASE("repair: Princeton 302 (self-intersecting) is rebuilt") {
  if (!haveShared("302")) {
    MESSAGE("skipped: " SEALDEC_SHARED_DIR "/psb/off/302.off is absent");
    return;
  }
  const TriMesh input = readShared("302");
  // Input volume: the input's signed volume.
  const RepairedSurface r = repairCase("psb 302", input, signedVolume(input));
  CHECK(r.inputIntersectingPairs == 1282);
  if (r.method == RepairMethod::Local) checkLocal(input, r);
}

TEST_CASE("repair: an inside-out closed solid is flipped, not rebuilt") {
  TriMesh inverted = test::box();
  for (Triangle& t : inverted.faces) std::swap(t[1], t[2]);
  const RepairedSurface r = repairSurface(inverted);
  CHECK(method(r) == "flipped");
  CHECK(r.rebuilt);
  CHECK(r.mesh.points == inverted.points);
  CHECK(checkTopology(r.mesh).isClosedSolid());
  CHECK(signedVolume(r.mesh) == doctest::Approx(1.0));
  CHECK(r.volumeChange == 0);
  RepairOptions never;
  never.mode = RepairMode::Never;
  CHECK_THROWS_AS(repairSurface(inverted, never), Error);
}

TEST_CASE("repair: the rebuild is deterministic") {
  const TriMesh cubes = test::join(test::box({0, 0, 0}, {1, 1, 1}), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  const RepairedSurface a = repairSurface(cubes), b = repairSurface(cubes);
  CHECK(a.mesh.faces == b.mesh.faces);
  CHECK(a.mesh.points == b.mesh.points);
}

TEST_CASE("repair: the local repair is deterministic") {
  const TriMesh full = sphere();
  const TriMesh holed = withoutFaces(full, facesNear(full, {0, 0, 1}, 0.5));
  const RepairedSurface a = repairSurface(holed), b = repairSurface(holed);
  CHECK(method(a) == "local");
  CHECK((a.mesh.faces == b.mesh.faces));
  CHECK((a.mesh.points == b.mesh.points));
  CHECK((a.inputToSurface == b.inputToSurface));
  CHECK((a.surfaceToInput == b.surfaceToInput));
}

namespace {

/// The Error repairSurface throws for `mesh`, with its code and message (Internal when it
/// throws none, which no case below expects).
Error repairError(const TriMesh& mesh, const RepairOptions& options = {}) {
  try {
    repairSurface(mesh, options);
  } catch (const Error& e) {
    return e;
  }
  return Error(ErrorCode::Internal, "no error");
}

/// The code by name, which doctest can print.
std::string code(ErrorCode c) { return toString(c); }

bool has(const Error& e, const std::string& text) { return std::string(e.what()).find(text) != std::string::npos; }

}  // namespace

TEST_CASE("repair: the hole measure is the share of the closed surface the fans add") {
  // A unit box without one side: a 1 × 1 hole on 5 faces of area 1.
  TriMesh tray = test::box();
  tray.faces.erase(tray.faces.begin() + 2, tray.faces.begin() + 4);
  const SurfaceOpenness o = measureOpenness(tray);
  CHECK(o.holes == 1);
  CHECK(o.boundaryEdges == 4);
  CHECK(o.boundaryLength == doctest::Approx(4));
  CHECK(o.holeArea == doctest::Approx(1));
  CHECK(o.holeAreaFraction() == doctest::Approx(1.0 / 6));
  CHECK(o.closedVolume == doctest::Approx(1));
  CHECK(o.twinnedFaces == 0);
  const SurfaceOpenness closed = measureOpenness(test::box());
  CHECK(closed.holes == 0);
  CHECK(closed.holeAreaFraction() == 0);
  // A flat sheet: the fan covers it again, half of the closed surface.
  CHECK(measureOpenness(test::sheet(4, 4, [](double u, double v) {
          return Vec3{u, v, 0};
        })).holeAreaFraction() == doctest::Approx(0.5));
  // Every face of a double-sided surface has its twin, welded by coordinates or not.
  const TriMesh cup = makeDoubleSidedCup(16);
  CHECK(measureOpenness(cup).twinnedFraction() == 1.0);
  TriMesh soup;  // the box's faces each on corners of their own
  const TriMesh both = test::doubleSided(test::box());
  for (const Triangle& t : both.faces) {
    for (Index v : t) soup.points.push_back(both.points[v]);
    const Index n = soup.numVertices();
    soup.faces.push_back({n - 3, n - 2, n - 1});
  }
  CHECK(measureOpenness(soup).twinnedFaces == 24);
  CHECK(measureOpenness(test::box()).twinnedFaces == 0);
}

TEST_CASE("repair: open sheets are refused as open surfaces, not rebuilt into invented solids") {
  TriMesh triangle, quad;
  triangle.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.faces = {{0, 1, 2}};
  quad.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.faces = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<std::pair<const char*, TriMesh>> sheets = {{"one triangle", triangle},
                                                               {"one quad", quad},
                                                               {"height field", test::heightField()},
                                                               {"folded strip", test::foldedStrip()},
                                                               {"channel shell", test::channelShell()}};
  RepairOptions always;
  always.mode = RepairMode::Always;
  for (const auto& [name, mesh] : sheets) {
    INFO(name);
    const double fraction = measureOpenness(mesh).holeAreaFraction();
    CHECK(fraction > RepairOptions{}.maxHoleAreaFraction);
    for (const RepairOptions& options : {RepairOptions{}, always}) {
      const Error e = repairError(mesh, options);
      INFO(e.what());
      CHECK(code(e.code()) == code(ErrorCode::OpenMesh));
      CHECK(has(e, "open surface, not a solid"));
      CHECK(has(e, "above the limit of 30%"));
    }
  }
  // The holes solids have, below the limit, are closed (see the cases above): a box without
  // one side, a sphere without a quarter of its surface.
  TriMesh tray = test::box();
  tray.faces.erase(tray.faces.begin() + 2, tray.faces.begin() + 4);
  CHECK(method(repairSurface(tray)) == "local");
  const TriMesh full = sphere();
  const TriMesh capless = withoutFaces(full, facesNear(full, {0, 0, 1}, 1.0));
  CHECK(measureOpenness(capless).holeAreaFraction() > 0.2);
  checkValid(repairSurface(capless));
}

TEST_CASE("repair: a double-sided surface is refused by default, and thickened when asked") {
  const TriMesh cup = makeDoubleSidedCup(24);
  for (const TriMesh& mesh : {cup, test::doubleSided(test::box()), test::doubleSided(test::heightField())}) {
    const Error e = repairError(mesh);
    INFO(e.what());
    CHECK(code(e.code()) == code(ErrorCode::DegenerateFaces));
    CHECK(has(e, "double-sided (zero-thickness) surface"));
    CHECK(has(e, "--repair thicken"));
  }
  RepairOptions thicken;
  thicken.mode = RepairMode::Thicken;
  thicken.thickness = 0.05;
  const RepairedSurface r = repairSurface(cup, thicken);
  checkValid(r);
  CHECK(method(r) == "thickened");
  CHECK(r.thickness == 0.05);
  checkMapping(cup, r);
  // The cup's walls and bottom (one side each) times the thickness, plus a little at the rim.
  const double area = 2 * std::numbers::pi * 0.5 * 0.8 + std::numbers::pi * 0.25;
  const double volume = signedVolume(r.mesh);
  MESSAGE("thickened cup: " << r.mesh.numFaces() << " faces, volume " << volume << " against " << area * 0.05);
  CHECK(volume == doctest::Approx(area * 0.05).epsilon(0.05));
  CHECK(volume / r.inputVolume - 1 == doctest::Approx(r.volumeChange));
  // Every point of the shell lies within half the thickness (and a voxel) of the cup.
  for (const Vec3& p : r.mesh.points) {
    const double radial = std::hypot(p.x, p.y);
    const double wall = p.z > 0.8 ? std::hypot(radial - 0.5, p.z - 0.8) : std::abs(radial - 0.5);
    const double bottom = radial < 0.5 ? std::abs(p.z) : std::hypot(radial - 0.5, p.z);
    CHECK(std::min(wall, bottom) < 0.025 + r.voxelSize);
  }
  // Thicken keeps a sound solid as it is, and an open sheet becomes a shell too.
  CHECK(method(repairSurface(test::box(), thicken)) == "none");
  checkValid(repairSurface(test::heightField(), thicken));
  thicken.thickness = 1e-6;  // below two voxels of the finest lattice
  CHECK(code(repairError(cup, thicken).code()) == code(ErrorCode::InvalidArgument));
}

TEST_CASE("repair: a rebuild that moves the volume beyond the limit is refused with the input's code") {
  TriMesh open = test::box();
  open.faces.pop_back();
  RepairOptions strict;
  strict.tryLocal = false;
  strict.maxVolumeChange = 1e-6;  // no voxel rebuild of a box stays this close
  strict.maxRefinements = 0;
  const Error e = repairError(open, strict);
  INFO(e.what());
  CHECK(code(e.code()) == code(ErrorCode::OpenMesh));
  CHECK(has(e, "cannot be repaired"));
  CHECK(has(e, "beyond the limit of 0.0001%"));
  // Within the default limit it is taken.
  strict.maxVolumeChange = RepairOptions{}.maxVolumeChange;
  CHECK(method(repairSurface(open, strict)) == "voxel");
}

TEST_CASE("repair: flipped and duplicated faces do not spoil the rebuild's reference volume") {
  // A box with four faces flipped and three duplicated: the rebuild gives the box, and the
  // reference it is held to is the box's volume, not the inconsistent faces' signed sum.
  TriMesh bad = test::box();
  for (Index f : {0u, 3u, 6u, 9u}) std::swap(bad.faces[f][1], bad.faces[f][2]);
  for (Index f : {1u, 4u, 7u}) bad.faces.push_back(bad.faces[f]);
  RepairOptions voxel;
  voxel.tryLocal = false;
  const RepairedSurface r = repairSurface(bad, voxel);
  checkRebuilt(r);
  CHECK(r.inputVolume == doctest::Approx(1));
  CHECK(std::abs(r.volumeChange) < 0.01);
  CHECK(signedVolume(r.mesh) == doctest::Approx(1).epsilon(0.01));
  // And by default.
  const RepairedSurface d = repairSurface(bad);
  checkValid(d);
  CHECK(signedVolume(d.mesh) == doctest::Approx(1).epsilon(0.01));
}

TEST_CASE("repair: meshes too small or too large for double precision get their own code, never Internal") {
  for (const double scale : {1e-105, 1e-200, 1e100, 1e250}) {
    TriMesh box = test::box();
    for (Vec3& p : box.points) p = p * scale;
    const Error e = repairError(box);
    INFO(scale << ": " << e.what());
    CHECK(code(e.code()) == code(ErrorCode::DegenerateFaces));
  }
}
