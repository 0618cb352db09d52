#include <doctest/doctest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <tbb/global_control.h>

#include "check/solid_components.h"
#include "cut/hierarchy.h"
#include "checks.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/helper_programs.h"
#include "sealdec/segment.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "test_meshes.h"
#include "tet/tet_mesh.h"

using namespace sealdec;

namespace {

/// Exactly one part per primitive, each primitive's faces at least 97% (by area) in
/// its own part.
void checkOnePartPerPrimitive(const Shape& shape, const Decomposition& d) {
  REQUIRE(d.parts.size() == shape.primitives.size());
  const std::vector<double> area = faceAreas(shape.mesh);
  std::map<std::pair<int, Index>, double> shared;
  std::vector<double> primitiveArea(shape.primitives.size(), 0);
  for (Index f = 0; f < shape.mesh.numFaces(); ++f) {
    shared[{shape.labels[f], d.facePart[f]}] += area[f];
    primitiveArea[shape.labels[f]] += area[f];
  }
  std::vector<int> partOwner(d.parts.size(), -1);
  for (std::size_t prim = 0; prim < shape.primitives.size(); ++prim) {
    double best = 0;
    Index bestPart = 0;
    for (Index p = 0; p < d.parts.size(); ++p)
      if (shared[{static_cast<int>(prim), p}] > best) {
        best = shared[{static_cast<int>(prim), p}];
        bestPart = p;
      }
    CAPTURE(shape.primitives[prim].name);
    CHECK(best / primitiveArea[prim] >= 0.97);
    CHECK(partOwner[bestPart] == -1);
    partOwner[bestPart] = static_cast<int>(prim);
  }
}

}  // namespace

/// The cup is the shape the method does not yet split as a person would (docs/limits.md:
/// its handle comes off in two pieces and mild creases inside its wall are cut).
static bool splitsByPrimitive(const std::string& name) { return name != "cup"; }

TEST_CASE("decompose: every built-in shape splits into one part per primitive") {
  for (const std::string& name : shapeNames()) {
    const Shape shape = makeShape(name);
    if (shape.primitives.size() < 2 || !splitsByPrimitive(name)) continue;
    CAPTURE(name);
    const Decomposition d = decompose(shape.mesh, overSegment(shape, 4));
    checkSealed(shape.mesh, d);
    checkOnePartPerPrimitive(shape, d);
  }
}

TEST_CASE("decompose: from the bare mesh, VSA and the free rule give one part per primitive") {
  DecomposeOptions options;
  options.cut.surfaceBoundary = SurfaceBoundary::Free;
  for (const std::string& name : shapeNames()) {
    if (!splitsByPrimitive(name)) continue;
    const Shape shape = makeShape(name);
    CAPTURE(name);
    const VsaResult regions = segmentSurface(shape.mesh, {.proxies = 0});
    const Decomposition d = decompose(shape.mesh, regions.labels, options);
    checkSealed(shape.mesh, d);
    checkOnePartPerPrimitive(shape, d);
  }
}

TEST_CASE("decompose: VSA beside TetGen gives what segmenting first gives") {
  DecomposeOptions options;
  options.cut.surfaceBoundary = SurfaceBoundary::Free;
  for (const char* name : {"ant", "tpipe"}) {
    const Shape shape = makeShape(name);
    CAPTURE(name);
    const VsaResult first = segmentSurface(shape.mesh, {.proxies = 0});
    const Decomposition expected = decompose(shape.mesh, first.labels, options);
    for (unsigned threads : {1u, 2u}) {
      options.threads = threads;
      VsaResult segmentation;
      const Decomposition d = decompose(shape.mesh, VsaOptions{.proxies = 0}, options, &segmentation);
      CHECK((segmentation.labels == first.labels));
      CHECK(d.stats.seconds.segment > 0);
      CHECK((d.facePart == expected.facePart));
      REQUIRE(d.parts.size() == expected.parts.size());
      for (std::size_t p = 0; p < d.parts.size(); ++p) CHECK((d.parts[p].mesh.points == expected.parts[p].mesh.points));
      checkSealed(shape.mesh, d);
    }
  }
  // The check's refusal is the error reported, not whatever VSA makes of a broken mesh.
  TriMesh open = makeShape("box").mesh;
  open.faces.pop_back();
  options.repair.mode = RepairMode::Never;
  try {
    decompose(open, VsaOptions{}, options);
    FAIL("an open mesh was decomposed");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::OpenMesh));
  }
}

TEST_CASE("decompose: the free rule never splits the two seed regions of a cut") {
  const Shape shape = makeShape("ant");
  const VsaResult regions = segmentSurface(shape.mesh, {.proxies = 0});
  DecomposeOptions options;
  options.cut.surfaceBoundary = SurfaceBoundary::Free;
  DecomposeStats stats;
  const auto problem = prepareProblem(shape.mesh, regions.labels, options, stats);
  SubMesh sub = rootSubMesh(*problem);
  int cuts = 0;
  // Follow the larger half down the tree for a few cuts.
  for (std::optional<CutChoice> choice; (choice = chooseCut(*problem, sub)) && cuts < 4; ++cuts) {
    std::vector<Index> seedA, seedB;
    for (std::size_t s = 0; s < sub.faces.size(); ++s) {
      if (sub.facePiece[s] == choice->pieceA) seedA.push_back(sub.faces[s]);
      if (sub.facePiece[s] == choice->pieceB) seedB.push_back(sub.faces[s]);
    }
    CutResult result = cutSubMesh(*problem, sub, *choice, runBothInOrder);
    auto holds = [](const SubMesh& half, Index f) {
      return std::binary_search(half.faces.begin(), half.faces.end(), f);
    };
    for (Index f : seedA) CHECK(holds(result.source, f));
    for (Index f : seedB) CHECK(holds(result.sink, f));
    CHECK(result.record.alpha < options.cut.concavity);
    sub = result.source.tets.size() > result.sink.tets.size() ? std::move(result.source) : std::move(result.sink);
  }
  CHECK(cuts >= 2);
}

TEST_CASE("decompose: a convex shape cut into many regions stays one part") {
  const Shape shape = makeShape("sphere");
  const std::vector<std::int32_t> regions = overSegment(shape, 12);
  CHECK(*std::max_element(regions.begin(), regions.end()) >= 8);
  const Decomposition d = decompose(shape.mesh, regions);
  CHECK(d.parts.size() == 1);
  CHECK(d.cuts.empty());
  checkSealed(shape.mesh, d);
  // With no cut the part is the input itself.
  CHECK(d.parts[0].mesh.numFaces() == shape.mesh.numFaces());
  CHECK(d.parts[0].cutArea == 0);
}

TEST_CASE("decompose: outputs are identical with 1 and 2 threads, run after run") {
  const Shape shape = makeShape("ant");
  const std::vector<std::int32_t> regions = overSegment(shape, 4);
  DecomposeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Decomposition a = decompose(shape.mesh, regions, one);
  for (int run = 0; run < 2; ++run) {
    const Decomposition b = decompose(shape.mesh, regions, two);
    REQUIRE(a.parts.size() == b.parts.size());
    CHECK((a.facePart == b.facePart));
    for (std::size_t p = 0; p < a.parts.size(); ++p) {
      CHECK((a.parts[p].mesh.faces == b.parts[p].mesh.faces));
      CHECK((a.parts[p].mesh.points == b.parts[p].mesh.points));
    }
    REQUIRE(a.cuts.size() == b.cuts.size());
    for (std::size_t c = 0; c < a.cuts.size(); ++c) CHECK(a.cuts[c].cost == b.cuts[c].cost);
  }
  // The default path, where the check, VSA and the surface's measures run while TetGen does.
  const Decomposition c = decompose(shape.mesh, VsaOptions{}, one), e = decompose(shape.mesh, VsaOptions{}, two);
  CHECK(c.stats.surfaceChecked);
  REQUIRE(c.parts.size() == e.parts.size());
  CHECK((c.facePart == e.facePart));
  for (std::size_t p = 0; p < c.parts.size(); ++p) {
    CHECK((c.parts[p].mesh.faces == e.parts[p].mesh.faces));
    CHECK((c.parts[p].mesh.points == e.parts[p].mesh.points));
  }
}

TEST_CASE("decompose: the L-bracket's inner crease is the concave boundary cut") {
  const Shape shape = makeShape("lbracket");
  const Decomposition d = decompose(shape.mesh, overSegment(shape, 4));
  REQUIRE(d.cuts.size() == 1);
  CHECK(d.cuts[0].alpha < 0.98);
  CHECK(d.cuts[0].alpha > 0.5);  // a right-angle crease, blended by the meshing
  // The cut surface spans the bracket's cross-section where the two boxes meet.
  for (const Part& part : d.parts) CHECK(part.cutArea > 0.25);
}

TEST_CASE("decompose: smoothing moves only cut vertices and keeps the parts sealed") {
  const Shape shape = makeShape("dumbbell");
  const std::vector<std::int32_t> regions = overSegment(shape, 4);
  DecomposeOptions rough;
  rough.smooth.enabled = false;
  const Decomposition a = decompose(shape.mesh, regions, rough);
  const Decomposition b = decompose(shape.mesh, regions);
  checkSealed(shape.mesh, b);
  REQUIRE(a.parts.size() == b.parts.size());
  CHECK((a.facePart == b.facePart));
  CHECK(b.stats.smoothIterations > 0);
  double roughArea = 0, smoothArea = 0;
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    roughArea += a.parts[p].cutArea;
    smoothArea += b.parts[p].cutArea;
  }
  // The umbrella operator shrinks the jagged cut surfaces.
  CHECK(smoothArea < roughArea);
  // Input points keep their exact coordinates.
  for (const Part& part : b.parts)
    for (std::size_t i = 0; i < part.inputFaces.size(); ++i) {
      const Triangle& in = shape.mesh.faces[part.inputFaces[i]];
      bool found = false;
      for (const Vec3& p : part.mesh.points) found = found || (p == shape.mesh.points[in[0]]);
      CHECK(found);
      if (i > 20) break;
    }
}

TEST_CASE("decompose: refuses inputs that are not closed solids, with the reason") {
  Shape shape = makeShape("sphere");
  std::vector<std::int32_t> regions(shape.mesh.numFaces(), 0);
  TriMesh open = shape.mesh;
  open.faces.pop_back();
  std::vector<std::int32_t> openRegions(open.numFaces(), 0);
  DecomposeOptions refuse;
  refuse.repair.mode = RepairMode::Never;
  try {
    decompose(open, openRegions, refuse);
    FAIL("an open mesh was accepted");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::OpenMesh));
    CHECK(std::string(e.what()).find("3 boundary edges") != std::string::npos);
  }
  std::vector<std::int32_t> tooFew(regions.begin(), regions.end() - 1);
  CHECK_THROWS_AS(decompose(shape.mesh, tooFew), Error);
  DecomposeOptions bad;
  bad.cut.concavity = 2.5;
  CHECK_THROWS_AS(decompose(shape.mesh, regions, bad), Error);
  TriMesh inverted = shape.mesh;
  for (Triangle& t : inverted.faces) std::swap(t[1], t[2]);
  try {
    decompose(inverted, regions, refuse);
    FAIL("an inside-out mesh was accepted");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::BadOrientation));
  }
}

TEST_CASE("decompose: features below TetGen's tolerance are refused before TetGen sees them") {
  // A fuzzer found this tetrahedron: closed, oriented, not self-intersecting, and it
  // killed the process inside TetGen.
  TriMesh tet;
  tet.points = {{0, 0, 0}, {8.9e47, 5, 1}, {0, 1, 0}, {0, 0, 1}};
  tet.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::vector<std::int32_t> regions(4, 0);
  DecomposeOptions refuse;
  refuse.repair.mode = RepairMode::Never;
  try {
    decompose(tet, regions, refuse);
    FAIL("the mesh reached TetGen");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::DegenerateFaces));
    CHECK(std::string(e.what()).find("too small") != std::string::npos);
  }
}

TEST_CASE("decompose: a CheckedSurface spares the check of its own mesh, and of no other") {
  const Shape shape = makeShape("dumbbell");
  const CheckedSurface checked = checkSurface(shape.mesh);
  CHECK(checked.matches(shape.mesh));
  DecomposeOptions vouched;
  vouched.checked = &checked;
  vouched.repair.mode = RepairMode::Never;  // a mesh the certificate does not vouch for is refused
  const Decomposition spared = decompose(shape.mesh, shape.labels, vouched);
  const Decomposition full = decompose(shape.mesh, shape.labels);
  CHECK_FALSE(spared.stats.surfaceChecked);
  CHECK(full.stats.surfaceChecked);
  CHECK(spared.facePart == full.facePart);
  checkSealed(shape.mesh, spared);

  // A mesh that differs by one face's orientation, or one coordinate by one ulp, is not
  // the mesh that passed: decompose() checks it in full and refuses the flipped one.
  TriMesh flipped = shape.mesh;
  std::swap(flipped.faces[7][1], flipped.faces[7][2]);
  CHECK_FALSE(checked.matches(flipped));
  try {
    decompose(flipped, shape.labels, vouched);
    FAIL("a mesh with a flipped face was accepted on another mesh's certificate");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::BadOrientation));
  }
  TriMesh moved = shape.mesh;
  moved.points[3].y = std::nextafter(moved.points[3].y, 1e300);
  CHECK_FALSE(checked.matches(moved));
  CHECK(decompose(moved, shape.labels, vouched).stats.surfaceChecked);

  // checkSurface refuses what decompose() refuses, with the same error.
  try {
    checkSurface(flipped);
    FAIL("checkSurface passed a mesh with a flipped face");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::BadOrientation));
  }
}

namespace {

/// `inner` turned inside out (a cavity's surface faces into the void) and joined to `outer`.
TriMesh withCavity(const TriMesh& outer, TriMesh inner) {
  for (Triangle& t : inner.faces) std::swap(t[1], t[2]);
  return test::join(outer, inner);
}

}  // namespace

TEST_CASE("tetrahedralize: a cavity's void is left without tets") {
  // A box with a box-shaped cavity (off-centre, so that no corners line up), and the same
  // with a small box inside the cavity: TetGen fills every enclosed space; only the
  // solid's tets may stay.
  const TriMesh hollow = withCavity(test::box(), test::box({0.25, 0.3, 0.35}, {0.7, 0.75, 0.8}));
  const TriMesh island = test::join(hollow, test::box({0.4, 0.45, 0.5}, {0.55, 0.6, 0.65}));
  for (const TriMesh* mesh : {&hollow, &island}) {
    const TetMesh tets = tetrahedralize(*mesh);
    double volume = 0;
    for (Index t = 0; t < tets.numTets(); ++t) volume += tets.volume(t);
    CHECK(volume == doctest::Approx(signedVolume(*mesh)).epsilon(1e-12));
    // Every input face is a boundary face of one tet, facing the way the input does
    // (tetrahedralize throws otherwise), and every tet lies in the solid.
    std::vector<Index> all(mesh->numFaces());
    for (Index f = 0; f < mesh->numFaces(); ++f) all[f] = f;
    for (Index t = 0; t < tets.numTets(); ++t)
      CHECK(windingNumber(*mesh, all, tets.centroid(t)) == doctest::Approx(1.0));
    // Nothing but the input's points lies in the void: no Steiner point is left unused.
    std::vector<int> used(tets.points.size(), 0);
    for (const Tet& tet : tets.tets)
      for (Index v : tet) used[v] = 1;
    CHECK(std::count(used.begin(), used.end(), 0) == 0);
  }
  CHECK(signedVolume(hollow) == doctest::Approx(1 - 0.45 * 0.45 * 0.45));
}

TEST_CASE("decompose: a hollow solid gives sealed parts, one of them holding the whole cavity") {
  // The dumbbell with a spherical cavity in its left ball (centre (-2, 0, 0), radius 1).
  const Shape dumbbell = makeShape("dumbbell");
  ShapeOptions coarse;
  coarse.resolution = 16;
  TriMesh ball = makeShape("sphere", coarse).mesh;
  for (Vec3& p : ball.points) p = Vec3{-2, 0.05, 0.1} + p * 0.4;
  const TriMesh hollow = withCavity(dumbbell.mesh, ball);
  const Index firstCavityFace = dumbbell.mesh.numFaces();
  REQUIRE(signedVolume(hollow) < signedVolume(dumbbell.mesh) - 0.2);

  // One part per primitive, as without the cavity: the cavity's wall, concave all over,
  // seeds no cut (else thin skins are peeled off the void).
  const Decomposition d = decompose(hollow, VsaOptions{});
  CHECK(d.parts.size() == 3);
  double volume = 0;
  for (const Part& part : d.parts) {
    CHECK(checkTopology(part.mesh).isClosedSolid());
    volume += signedVolume(part.mesh);
  }
  CHECK(volume == doctest::Approx(signedVolume(hollow)).epsilon(1e-9));
  // The cavity's faces all lie in one part, the left ball's, which is two shells.
  const Index holder = d.facePart[firstCavityFace];
  for (Index f = firstCavityFace; f < hollow.numFaces(); ++f) CHECK(d.facePart[f] == holder);
  CHECK(checkTopology(d.parts[holder].mesh).components == 2);
  CHECK(d.parts[holder].volume < 4.0 / 3 * std::numbers::pi - 0.2);
}

TEST_CASE("tetrahedralize: TetGen runs in this build's worker, where an input it crashes on ends the worker only") {
  const std::string worker = tetgenWorkerPath();
  INFO(worker);
  REQUIRE_FALSE(worker.empty());
  CHECK(std::filesystem::equivalent(worker, SEALDEC_TETGEN_WORKER_FILE));

  // Two overlapping boxes, which decompose() refuses before TetGen: called directly,
  // TetGen finds the intersection and crashes on its own error path (a double free).
  // In this process that would end the test run.
  const TriMesh overlapping = test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  try {
    tetrahedralize(overlapping);
    FAIL("TetGen meshed two overlapping boxes");
  } catch (const Error& e) {
    CHECK((e.code() == ErrorCode::TetgenFailed));
    CHECK(std::string(e.what()).find("TetGen crashed on this input") != std::string::npos);
  }

  // Three nested boxes at decimal corners: a solid with a cavity and an island in it,
  // which every check before TetGen passes. Debian's TetGen 1.5.0 fails an assertion in
  // its point location when it inserts this nearly degenerate point set along its Hilbert
  // curve (the corners lie close to, not on, common planes and spheres); the second try,
  // in random order, meshes it.
  const TriMesh nested = test::join(withCavity(test::box(), test::box({0.2, 0.2, 0.2}, {0.8, 0.8, 0.8})),
                                    test::box({0.4, 0.4, 0.4}, {0.6, 0.6, 0.6}));
  CHECK_NOTHROW(checkSurface(nested));
  const TetMesh tets = tetrahedralize(nested);
  double volume = 0;
  for (Index t = 0; t < tets.numTets(); ++t) volume += tets.volume(t);
  CHECK(volume == doctest::Approx(signedVolume(nested)).epsilon(1e-12));
  const Decomposition d = decompose(nested, VsaOptions{});
  double partsVolume = 0;
  for (const Part& part : d.parts) {
    CHECK(checkTopology(part.mesh).isClosedSolid());
    partsVolume += signedVolume(part.mesh);
  }
  CHECK(partsVolume == doctest::Approx(signedVolume(nested)).epsilon(1e-9));
}

namespace {

/// The TetGen workers this process has started and not yet reaped (children named
/// sealdec-tetgen in /proc).
std::vector<pid_t> tetgenWorkers() {
  std::vector<pid_t> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // pid (comm) state ppid ...
    const std::size_t open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = 0;
    pid_t parent = 0;
    rest >> state >> parent;
    if (parent == ::getpid() && stat.substr(open + 1, close - open - 1) == "sealdec-tetgen")
      found.push_back(std::stoi(name));
  }
  return found;
}

}  // namespace

TEST_CASE("decompose: TetGen starts before the check, and the check's refusal kills it at once") {
  REQUIRE_FALSE(tetgenWorkerPath().empty());
  // Closed, outward and manifold, so TetGen is started; the boxes cross, so the check refuses.
  const TriMesh overlapping = test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
  for (RepairMode mode : {RepairMode::Never, RepairMode::Auto}) {
    CAPTURE(static_cast<int>(mode));
    // When the check starts, TetGen's worker already runs: it is stopped (SIGSTOP) so that
    // it can never answer. Only a kill ends it; a decomposition that waited for it would
    // hang, so a watchdog ends it after a minute, and says so.
    std::vector<pid_t> stopped;
    std::mutex m;
    std::condition_variable done;
    bool finished = false, watchdogFired = false;
    DecomposeOptions options;
    options.repair.mode = mode;
    options.progress = [&](const Progress& p) {
      std::lock_guard<std::mutex> lock(m);
      if (p.stage != Stage::Check || !stopped.empty()) return;  // the input's check only, not the repaired one's
      stopped = tetgenWorkers();
      for (pid_t pid : stopped) ::kill(pid, SIGSTOP);
    };
    std::thread watchdog([&] {
      std::unique_lock<std::mutex> lock(m);
      if (done.wait_for(lock, std::chrono::seconds(60), [&] { return finished; })) return;
      watchdogFired = true;
      for (pid_t pid : stopped) ::kill(pid, SIGKILL);
    });
    std::optional<ErrorCode> code;
    std::optional<Decomposition> d;
    try {
      d = decompose(overlapping, VsaOptions{}, options);
    } catch (const Error& e) {
      code = e.code();
    }
    {
      std::lock_guard<std::mutex> lock(m);
      finished = true;
    }
    done.notify_all();
    watchdog.join();
    CHECK(stopped.size() == 1);  // TetGen was running while the input was checked
    CHECK_FALSE(watchdogFired);  // and was killed, not waited for
    for (pid_t pid : stopped) CHECK((::kill(pid, 0) == -1 && errno == ESRCH));  // and reaped
    if (mode == RepairMode::Never) {
      // The check's error, not TetGen's (which crashes on this input).
      CHECK((code == ErrorCode::SelfIntersecting));
    } else {
      // The refused input goes through the repair, as it would without the overlap.
      REQUIRE(d);
      CHECK((d->repair.method != RepairMethod::None));
      INFO(d->repair.inputProblems);
      CHECK(d->repair.inputProblems.find("cross") != std::string::npos);
      for (const Part& part : d->parts) CHECK(checkTopology(part.mesh).isClosedSolid());
    }
  }
}

TEST_CASE("decompose: progress reports every stage in order, every cut, and nothing left to decide at the end") {
  const Shape shape = makeShape("dumbbell");
  for (unsigned threads : {1u, 2u}) {
    CAPTURE(threads);
    std::mutex m;
    std::vector<Progress> seen;
    DecomposeOptions options;
    options.threads = threads;
    options.progress = [&](const Progress& p) {
      std::lock_guard<std::mutex> lock(m);
      seen.push_back(p);
    };
    const Decomposition d = decompose(shape.mesh, VsaOptions{}, options);
    REQUIRE_FALSE(seen.empty());
    std::vector<Stage> stages;
    for (const Progress& p : seen)
      if (stages.empty() || stages.back() != p.stage) stages.push_back(p.stage);
    // A sound input is checked while TetGen runs, with no repair stage.
    CHECK((stages == std::vector<Stage>{Stage::Check, Stage::Tetrahedralize, Stage::Cut, Stage::Assemble}));
    CHECK((seen.back().stage == Stage::Assemble));
    CHECK(seen.back().cutsMade == d.cuts.size());
    CHECK(seen.back().pending == 0);
    Index cutReports = 0;
    for (const Progress& p : seen) cutReports += (p.stage == Stage::Cut && p.cutsMade > 0) ? 1 : 0;
    CHECK(cutReports == d.cuts.size());
  }
}

TEST_CASE("decompose: a part's candidate is the best-scoring cut along its most concave boundaries") {
  const Shape shape = makeShape("ant");
  const VsaResult regions = segmentSurface(shape.mesh, {.proxies = 0});
  DecomposeOptions options;
  DecomposeStats stats;
  const auto problem = prepareProblem(shape.mesh, regions.labels, options, stats);
  const SubMesh root = rootSubMesh(*problem);
  const std::vector<CutChoice> boundaries = concaveBoundaries(*problem, root);
  // Each of the most concave boundaries cut on its own, scored as the ranking scores it. A
  // cut leaving a side below the minimum part rules out the small side's region.
  struct Scored {
    std::int32_t regionA, regionB;
    double score;
  };
  std::vector<Scored> scored;
  std::vector<Index> refused;
  for (const CutChoice& choice : boundaries) {
    if (scored.size() == 3) break;
    const Index ra = root.pieces[choice.pieceA].region, rb = root.pieces[choice.pieceB].region;
    if (std::count(refused.begin(), refused.end(), ra) || std::count(refused.begin(), refused.end(), rb)) continue;
    const CutResult cut = cutSubMesh(*problem, root, choice, runBothInOrder);
    if (std::min(cut.source.volume, cut.sink.volume) < options.parts.minPart * root.volume) {
      refused.push_back(cut.source.volume < cut.sink.volume ? ra : rb);
      continue;
    }
    CutRecord record = cut.record;
    record.volume[0] = cut.source.volume / root.volume;
    record.volume[1] = cut.sink.volume / root.volume;
    scored.push_back({record.regionA, record.regionB, cutScore(record, root.volume)});
  }
  REQUIRE(scored.size() == 3);
  for (int candidates : {1, 3}) {
    CAPTURE(candidates);
    const auto best = std::max_element(scored.begin(), scored.begin() + candidates,
                                       [](const Scored& a, const Scored& b) { return a.score < b.score; });
    DecomposeOptions asked;
    asked.parts.count = 2;
    asked.parts.candidates = candidates;
    const Decomposition d = decompose(shape.mesh, regions.labels, asked);
    REQUIRE(d.cuts.size() == 1);
    CHECK(d.cuts[0].regionA == best->regionA);
    CHECK(d.cuts[0].regionB == best->regionB);
    CHECK(d.cuts[0].score == doctest::Approx(best->score).epsilon(1e-12));
  }
  // On the ant the best of three is not the most concave boundary's cut, so the two counts
  // choose differently.
  CHECK(std::max(scored[1].score, scored[2].score) > scored[0].score);
}

TEST_CASE("decompose: a cut's halves built later, or with the part's shared arcs, are the ones built at once") {
  const Shape shape = makeShape("ant");
  const VsaResult regions = segmentSurface(shape.mesh, {.proxies = 0});
  DecomposeStats stats;
  const auto problem = prepareProblem(shape.mesh, regions.labels, DecomposeOptions{}, stats);
  const SubMesh root = rootSubMesh(*problem);
  const std::optional<CutChoice> choice = chooseCut(*problem, root);
  REQUIRE(choice);
  const CutResult now = cutSubMesh(*problem, root, *choice, runBothInOrder);
  for (bool withArcs : {false, true}) {
    CAPTURE(withArcs);
    std::optional<SubMeshArcs> arcs;
    if (withArcs) arcs = subMeshArcs(*problem, root);  // claims the root for the cut below
    CutResult later = cutSubMesh(*problem, root, *choice, runBothInOrder, Halves::Later, arcs ? &*arcs : nullptr);
    CHECK(later.source.tets.empty());
    CHECK(later.record.cost == now.record.cost);
    CHECK(later.record.area == now.record.area);
    CHECK(later.record.perimeter == now.record.perimeter);
    CHECK(later.source.volume == now.source.volume);
    CHECK(later.sink.volume == now.sink.volume);
    // Another sub-mesh claims the tets in between, as the cuts of other parts may.
    now.source.claim(*problem);
    buildHalves(*problem, root, later, runBothInOrder);
    for (int side = 0; side < 2; ++side) {
      const SubMesh& a = side == 0 ? now.source : now.sink;
      const SubMesh& b = side == 0 ? later.source : later.sink;
      CHECK(a.tets == b.tets);
      CHECK(a.faces == b.faces);
      CHECK(a.facePiece == b.facePiece);
      CHECK(a.pieces.size() == b.pieces.size());
      CHECK(a.cutRegionPairs == b.cutRegionPairs);
      CHECK(a.depth == b.depth);
    }
    CHECK(!later.source.cutRegionPairs.empty());
  }
}
