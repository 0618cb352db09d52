// The sealdec executable's contract: outputs, exit statuses and one-line errors.
#ifdef SEALDEC_CLI

#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/resources.h"
#include "sealdec/seg_io.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace sealdec;
using test::hiddenSiblings;
using test::Run;
using test::Scratch;
using test::sealdecCli;
using test::slurpFile;

namespace {

/// Runs the CLI with `args` as a child of this process, its output discarded, and returns
/// its exit status and peak resident memory in bytes (from wait4's rusage: the child's
/// own, not this process's).
std::pair<int, std::uint64_t> sealdecCliMeasured(std::vector<std::string> args) {
  args.insert(args.begin(), SEALDEC_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return {-1, 0};
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, static_cast<std::uint64_t>(usage.ru_maxrss) * 1024};
}

}  // namespace

TEST_CASE("cli: info reports a closed solid as JSON and exits 0, a broken mesh exits 1") {
  Scratch s;
  writeOff(s.dir / "box.off", test::box());
  Run r = sealdecCli("info " + s.path("box.off") + " --json", s.dir);
  CHECK(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["vertices"] == 8);
  CHECK(j["faces"] == 12);
  CHECK(j["volume"].get<double>() == doctest::Approx(1.0));
  CHECK(j["area"].get<double>() == doctest::Approx(6.0));
  CHECK(j["closed"] == true);
  CHECK(j["oriented"] == true);
  CHECK(j["manifold"] == true);

  TriMesh open = test::box();
  open.faces.pop_back();
  writeOff(s.dir / "open.off", open);
  r = sealdecCli("info " + s.path("open.off"), s.dir);
  CHECK(r.status == 1);
  CHECK(r.out.find("3 boundary edges") != std::string::npos);
}

TEST_CASE("cli: info reports an inside-out mesh as such and exits 1") {
  Scratch s;
  REQUIRE(sealdecCli("shape box -o " + s.path("box.off"), s.dir).status == 0);
  TriMesh flipped = readMesh(s.dir / "box.off");
  for (Triangle& t : flipped.faces) std::swap(t[1], t[2]);
  writeOff(s.dir / "flipped.off", flipped);

  Run r = sealdecCli("info " + s.path("box.off") + " --json", s.dir);
  CHECK(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["inside_out"] == false);
  CHECK(j["closed_solid"] == true);

  r = sealdecCli("info " + s.path("flipped.off"), s.dir);
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("inside out") != std::string::npos);
  CHECK(r.out.find("a closed solid") == std::string::npos);
  r = sealdecCli("info " + s.path("flipped.off") + " --json", s.dir);
  CHECK(r.status == 1);
  j = nlohmann::json::parse(r.out);
  CHECK(j["volume"].get<double>() < 0);
  CHECK(j["oriented"] == true);  // consistently oriented, all the wrong way
  CHECK(j["inside_out"] == true);
  CHECK(j["closed_solid"] == false);
  CHECK(j["problems"].get<std::string>().find("inside out") != std::string::npos);
}

TEST_CASE("cli: info --self-intersections names crossing faces as a problem and exits 1") {
  Scratch s;
  // Two boxes that overlap, each closed and outward: a topologically clean mesh.
  writeOff(s.dir / "two.off", test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5})));
  // A built-in box with its rightmost vertex pushed through the opposite side.
  REQUIRE(sealdecCli("shape box -o " + s.path("box.off"), s.dir).status == 0);
  TriMesh pushed = readMesh(s.dir / "box.off");
  const Box box = boundingBox(pushed);
  const auto far = std::max_element(pushed.points.begin(), pushed.points.end(),
                                    [](const Vec3& a, const Vec3& b) { return a.x < b.x; });
  far->x = box.lo.x - 0.25 * (box.hi.x - box.lo.x);
  writeOff(s.dir / "pushed.off", pushed);
  for (const std::string name : {"two.off", "pushed.off"}) {
    CAPTURE(name);
    Run r = sealdecCli("info " + s.path(name) + " --self-intersections", s.dir);
    INFO(r.out);
    CHECK(r.status == 1);
    CHECK(r.out.find("a closed solid") == std::string::npos);
    CHECK(r.out.find("problems:") != std::string::npos);
    CHECK(r.out.find("self-intersecting face pairs") != std::string::npos);
    r = sealdecCli("info " + s.path(name) + " --self-intersections --json", s.dir);
    CHECK(r.status == 1);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["self_intersecting_pairs"].get<int>() > 0);
    CHECK(j["closed_solid"] == false);
    CHECK(j["problems"].get<std::string>().find("self-intersecting face pairs") != std::string::npos);
  }
  // Without the search the overlapping boxes are a closed solid by their topology.
  const Run r = sealdecCli("info " + s.path("two.off"), s.dir);
  CHECK(r.status == 0);
  CHECK(r.out.find("a closed solid") != std::string::npos);
}

TEST_CASE("cli: decompose writes closed parts, faces.seg and a report") {
  Scratch s;
  Run r = sealdecCli("shape dumbbell -o " + s.path("d.off") + " --regions " + s.path("d.seg"), s.dir);
  REQUIRE(r.status == 0);
  r = sealdecCli("decompose " + s.path("d.off") + " --seg " + s.path("d.seg") + " -o " + s.path("parts") +
                     " --surface-boundary regions --threads 2",
                 s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const TriMesh input = readMesh(s.dir / "d.off");
  const auto report = nlohmann::json::parse(std::ifstream(s.dir / "parts" / "report.json"));
  REQUIRE(report["parts"].size() == 3);
  double volume = 0;
  for (std::size_t p = 0; p < 3; ++p) {
    const TriMesh part = readMesh(s.dir / "parts" / report["parts"][p]["file"].get<std::string>());
    CHECK(checkTopology(part).isClosedSolid());
    volume += signedVolume(part);
  }
  CHECK(volume == doctest::Approx(signedVolume(input)).epsilon(1e-9));
  const std::vector<std::int32_t> labels = readSeg(s.dir / "parts" / "faces.seg");
  CHECK(labels.size() == input.faces.size());
  CHECK(*std::max_element(labels.begin(), labels.end()) == 2);
  for (const char* stage : {"read", "tetrahedralize", "decompose", "repair", "extract", "smooth", "write"})
    CHECK(report["seconds"].contains(stage));
  CHECK(report["cuts"].size() == 2);
  // No staging folder is left beside the output.
  for (const auto& entry : fs::directory_iterator(s.dir))
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("cli: bad inputs and options end in one line and their own exit status") {
  Scratch s;
  writeOff(s.dir / "box.off", test::box());
  TriMesh open = test::box();
  open.faces.pop_back();
  writeOff(s.dir / "open.off", open);
  writeSeg(s.dir / "short.seg", std::vector<std::int32_t>(5, 0));
  writeSeg(s.dir / "box.seg", std::vector<std::int32_t>(12, 0));

  Run r = sealdecCli("decompose " + s.path("open.off") + " --repair never -o " + s.path("out"), s.dir);
  CHECK(r.status == 10);
  CHECK(r.err.find("not closed") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(s.dir / "out"));

  r = sealdecCli("decompose " + s.path("box.off") + " --seg " + s.path("short.seg") + " -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("5 labels") != std::string::npos);

  r = sealdecCli("decompose " + s.path("box.off") + " --seg " + s.path("box.seg") + " --lambda -1 -o " + s.path("out"),
                 s.dir);
  CHECK(r.status == 2);
  r = sealdecCli(
      "decompose " + s.path("box.off") + " --seg " + s.path("box.seg") + " --concavity 2 -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  r = sealdecCli("decompose " + s.path("box.off") + " --no-such-flag -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  r = sealdecCli("info " + s.path("missing.off"), s.dir);
  CHECK(r.status == 3);
  CHECK(r.err.find("missing.off") != std::string::npos);

  std::ofstream(s.dir / "junk.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  r = sealdecCli("info " + s.path("junk.off"), s.dir);
  CHECK(r.status == 4);
  CHECK(r.err.find("junk.off") != std::string::npos);

  // Two overlapping boxes in one mesh: refused before TetGen sees them.
  writeOff(s.dir / "overlap.off", test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5})));
  writeSeg(s.dir / "overlap.seg", std::vector<std::int32_t>(24, 0));
  r = sealdecCli(
      "decompose " + s.path("overlap.off") + " --seg " + s.path("overlap.seg") + " --repair never -o " + s.path("out"),
      s.dir);
  CHECK(r.status == 14);
  CHECK(r.err.find("pairs of faces cross") != std::string::npos);

  // An output path below a file cannot be created.
  r = sealdecCli("decompose " + s.path("box.off") + " --seg " + s.path("box.seg") + " -o " + s.path("box.off/sub"),
                 s.dir);
  CHECK(r.status == 5);
}

TEST_CASE("cli: bad input never ends in status 70: each kind gets the status of what is wrong with it") {
  Scratch s;
  TriMesh triangle, quad;
  triangle.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.faces = {{0, 1, 2}};
  quad.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.faces = {{0, 1, 2}, {0, 2, 3}};
  TriMesh flat = test::box();  // every face of zero area
  for (Vec3& p : flat.points) p.z = 0;
  TriMesh tiny = test::box(), huge = test::box();
  for (Vec3& p : tiny.points) p = p * 1e-105;
  for (Vec3& p : huge.points) p = p * 1e100;
  TriMesh flipped = test::box();  // misoriented and duplicated faces: repaired, not refused
  for (Index f : {0u, 5u, 10u}) std::swap(flipped.faces[f][1], flipped.faces[f][2]);
  flipped.faces.push_back(flipped.faces[3]);
  struct Case {
    const char* name;
    TriMesh mesh;
    int status;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"triangle", triangle, 10, "open surface, not a solid"},
      {"quad", quad, 10, "open surface, not a solid"},
      {"height-field", test::heightField(), 10, "open surface, not a solid"},
      {"folded-strip", test::foldedStrip(), 10, "open surface, not a solid"},
      {"cup", makeDoubleSidedCup(16), 13, "double-sided (zero-thickness)"},
      {"flat", flat, 13, "encloses no volume"},
      {"tiny", tiny, 13, "bad faces"},
      {"huge", huge, 13, "too large for double precision"},
      {"flipped", flipped, 0, "the surface was rebuilt as a voxel level set"},
  };
  for (const Case& c : cases) {
    writeOff(s.dir / (std::string(c.name) + ".off"), c.mesh);
    const Run r = sealdecCli("decompose " + s.path(std::string(c.name) + ".off") + " -q -o " + s.path("out"), s.dir);
    INFO(std::string(c.name) << ": " << r.err);
    CHECK(r.status == c.status);
    CHECK(r.err.find(c.message) != std::string::npos);
    if (c.status) CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // Files that are not meshes at all: the reader's status.
  std::ofstream(s.dir / "empty.off").flush();
  std::ofstream(s.dir / "nan.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\nnan 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(s.dir / "index.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 9\n";
  std::ofstream(s.dir / "nofaces.off") << "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n";
  for (const char* name : {"empty.off", "nan.off", "index.off", "nofaces.off"}) {
    const Run r = sealdecCli("decompose " + s.path(name) + " -q -o " + s.path("out"), s.dir);
    INFO(name << ": " << r.err);
    CHECK(r.status == 4);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // The double-sided cup thickened: a sealed decomposition of the shell.
  const Run thick =
      sealdecCli("decompose " + s.path("cup.off") + " --repair thicken=0.05 -q -o " + s.path("cup-parts"), s.dir);
  INFO(thick.err);
  REQUIRE(thick.status == 0);
  CHECK(thick.err.find("rebuilt as a shell 0.05 thick") != std::string::npos);
  const Run check = sealdecCli("check " + s.path("cup-parts") + " --input " + s.path("cup.off"), s.dir);
  INFO(check.out);
  CHECK(check.status == 0);
  CHECK(sealdecCli("decompose " + s.path("cup.off") + " --repair thicken=-1 -o " + s.path("x"), s.dir).status == 2);
}

TEST_CASE("cli: by default an open or self-intersecting mesh is rebuilt, decomposed and every face labelled") {
  Scratch s;
  TriMesh open = test::box();
  open.faces.pop_back();
  writeOff(s.dir / "open.off", open);
  Run r = sealdecCli("decompose " + s.path("open.off") + " -o " + s.path("open-parts"), s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  // One hole and nothing else wrong: closed locally, the eleven faces kept.
  CHECK(r.err.find("repaired locally") != std::string::npos);
  CHECK(readSeg(s.dir / "open-parts" / "faces.seg").size() == 11);
  const auto report = nlohmann::json::parse(std::ifstream(s.dir / "open-parts" / "report.json"));
  CHECK(report["repair"]["method"] == "local");

  // Two overlapping cubes: the parts fill their union (1.875) to within 1%.
  writeOff(s.dir / "overlap.off", test::join(test::box(), test::box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5})));
  r = sealdecCli("decompose " + s.path("overlap.off") + " -o " + s.path("overlap-parts"), s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto overlap = nlohmann::json::parse(std::ifstream(s.dir / "overlap-parts" / "report.json"));
  CHECK(overlap["parts_volume"].get<double>() == doctest::Approx(1.875).epsilon(0.01));
  CHECK(readSeg(s.dir / "overlap-parts" / "faces.seg").size() == 24);

  // An edge below TetGen's tolerance (which would make TetGen fail): repaired, not refused;
  // with --repair never, refused with the check's status and one line.
  writeOff(s.dir / "tiny.off", test::splitEdge(test::box(), 1e-10));
  r = sealdecCli("decompose " + s.path("tiny.off") + " -o " + s.path("tiny-parts"), s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto tiny = nlohmann::json::parse(std::ifstream(s.dir / "tiny-parts" / "report.json"));
  CHECK(tiny["repair"]["method"] != "none");
  CHECK(tiny["parts_volume"].get<double>() == doctest::Approx(1).epsilon(0.01));
  CHECK(readSeg(s.dir / "tiny-parts" / "faces.seg").size() == 14);
  r = sealdecCli("decompose " + s.path("tiny.off") + " -o " + s.path("tiny-never") + " --repair never", s.dir);
  CHECK(r.status == 13);
  CHECK(r.err.find("features too small") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

TEST_CASE("cli: OpenVDB is loaded only by the commands and repairs that use it") {
  // The dynamic loader's own log (LD_DEBUG=files, on stderr) names every library it loads.
  Scratch s;
  writeOff(s.dir / "box.off", test::box());
  const std::string log = "export LD_DEBUG=files; ";
  auto loads = [](const Run& r, const std::string& library) {
    std::istringstream lines(r.err);
    for (std::string line; std::getline(lines, line);) {
      const auto file = line.find("file=");
      if (file != std::string::npos && line.find(library, file) != std::string::npos) return true;
    }
    return false;
  };
  auto loadsOpenVdb = [&](const Run& r) { return loads(r, "libopenvdb.so"); };
  auto loadsModule = [&](const Run& r) { return loads(r, "libsealdec_openvdb.so"); };

  Run r = sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("parts"), s.dir, log);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("file=") != std::string::npos);  // the log is there
  CHECK_FALSE(loadsOpenVdb(r));
  CHECK_FALSE(loadsModule(r));

  // The voxel rebuild and the voxel check need it, and find it.
  r = sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("voxel-parts") + " --repair always", s.dir, log);
  INFO(r.err.substr(0, 2000));
  REQUIRE(r.status == 0);
  CHECK(loadsModule(r));
  CHECK(loadsOpenVdb(r));
  r = sealdecCli("check " + s.path("parts") + " --input " + s.path("box.off"), s.dir, log);
  CHECK(r.status == 0);
  CHECK(loadsOpenVdb(r));
}

TEST_CASE("cli: without its OpenVDB module sealdec still decomposes clean meshes, and says what is missing") {
  // A copy of the program away from the build tree: its run path ($ORIGIN/../<libdir>/sealdec)
  // then leads nowhere.
  Scratch s;
  fs::create_directories(s.dir / "bin");
  fs::copy_file(SEALDEC_CLI, s.dir / "bin" / "sealdec");
  writeOff(s.dir / "box.off", test::box());
  const std::string lone = "'" + (s.dir / "bin" / "sealdec").string() + "'";
  auto run = [&](const std::string& args) {
    return std::system(("exec " + lone + " " + args + " > '" + (s.dir / "out.txt").string() + "' 2> '" +
                        (s.dir / "err.txt").string() + "'")
                           .c_str());
  };
  int raw = run("decompose " + s.path("box.off") + " -o " + s.path("parts"));
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 0);
  CHECK(fs::exists(s.dir / "parts" / "report.json"));
  // The loader's last resort is the folder sealdec installs into; a copy there would be found.
  if (fs::exists(SEALDEC_OPENVDB_MODULE_INSTALLED)) return;
  raw = run("shape box -o " + s.path("shape.off"));
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 23);
  const std::string err = slurpFile(s.dir / "err.txt");
  CHECK(err.find("libsealdec_openvdb.so") != std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(s.dir / "shape.off"));
}

TEST_CASE("cli: --max-memory refuses a mesh whose estimated peak is above it, before any output") {
  Scratch s;
  Run r = sealdecCli("shape dumbbell -o " + s.path("d.off"), s.dir);
  REQUIRE(r.status == 0);
  const std::uint64_t need = estimatePeakMemory(readMesh(s.dir / "d.off"), DecomposeOptions{});
  REQUIRE(need > (std::uint64_t{2} << 20));

  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("parts") + " --max-memory 1M", s.dir);
  CHECK(r.status == 22);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.err.find("5596 faces") != std::string::npos);
  CHECK(r.err.find(formatBytes(need)) != std::string::npos);
  CHECK(r.err.find("memory limit of 1.00 MiB") != std::string::npos);
  CHECK(r.err.find("--max-memory") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "parts"));
  CHECK(hiddenSiblings(s.dir, "parts").empty());

  // The limit is compared byte for byte, and K, M, G are binary.
  r = sealdecCli(
      "decompose " + s.path("d.off") + " -o " + s.path("parts") + " --max-memory " + std::to_string(need - 1), s.dir);
  CHECK(r.status == 22);
  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("parts") + " -q --max-memory " + std::to_string(need),
                 s.dir);
  CHECK(r.status == 0);
  CHECK(fs::exists(s.dir / "parts" / "report.json"));
  fs::remove_all(s.dir / "parts");
  r = sealdecCli(
      "decompose " + s.path("d.off") + " -o " + s.path("parts") + " --max-memory " + std::to_string(need >> 10) + "K",
      s.dir);
  CHECK(r.status == (need % 1024 ? 22 : 0));
  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("parts") + " -q --max-memory " +
                     std::to_string((need >> 20) + 1) + "MiB",
                 s.dir);
  CHECK(r.status == 0);
  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("parts") + " -q --max-memory none", s.dir);
  CHECK(r.status == 0);
  for (const char* bad : {"8x", "-1", "M", "1.5", "2..5G"}) {
    CAPTURE(bad);
    r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("bad") + " --max-memory " + bad, s.dir);
    CHECK(r.status == 2);
  }

  // Without --max-memory the limit is the machine's memory: a TetGen volume bound that
  // would ask for some 10^13 tets is refused at once rather than tried.
  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("huge") + " --max-tet-volume 1e-12", s.dir);
  CHECK(r.status == 22);
  CHECK_FALSE(fs::exists(s.dir / "huge"));

  // batch: the mesh fails with its own status in batch.json, the batch exits 1.
  fs::create_directories(s.dir / "in");
  fs::copy_file(s.dir / "d.off", s.dir / "in" / "d.off");
  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("batch") + " -q --max-memory 1M", s.dir);
  CHECK(r.status == 1);
  const auto j = nlohmann::json::parse(slurpFile(s.dir / "batch" / "batch.json"));
  REQUIRE(j["results"].size() == 1);
  CHECK(j["results"][0]["error"] == "resource_limit");
  CHECK(j["results"][0]["exit_status"] == 22);
  CHECK_FALSE(fs::exists(s.dir / "batch" / "d"));
}

#ifdef SEALDEC_SANITIZED
// ASan's shadow memory and quarantine make a run's peak 2-3x the release build's, which is
// what the estimate models.
constexpr bool kSanitizedBuild = true;
#else
constexpr bool kSanitizedBuild = false;
#endif

TEST_CASE("cli: the memory estimate lies above a real run's peak, and not far above it" *
          doctest::skip(kSanitizedBuild)) {
  Scratch s;
  Run r = sealdecCli("shape table --resolution 96 -o " + s.path("t.off"), s.dir);
  REQUIRE(r.status == 0);
  const TriMesh mesh = readMesh(s.dir / "t.off");
  const auto [status, peak] = sealdecCliMeasured(
      {"decompose", (s.dir / "t.off").string(), "-o", (s.dir / "parts").string(), "-q", "--max-memory", "none"});
  REQUIRE(status == 0);
  REQUIRE(peak > 0);
  const std::uint64_t estimate = estimatePeakMemory(mesh, DecomposeOptions{});
  INFO(mesh.numFaces() << " faces: peak " << formatBytes(peak) << ", estimate " << formatBytes(estimate));
  CHECK(estimate >= peak * 1.15);
  CHECK(estimate <= peak * 2.5);
}

TEST_CASE(
    "cli: a full disk ends in one line and exit status 5, with no output, no staging folder, the old output whole") {
  Scratch s;
  Run r = sealdecCli("shape dumbbell -o " + s.path("d.off") + " --regions " + s.path("d.seg"), s.dir);
  REQUIRE(r.status == 0);
  // A file-size limit of 512 bytes with SIGXFSZ ignored: every write past it fails with
  // EFBIG, as on a full disk (the error line itself fits under it).
  const std::string fullDisk = "trap '' XFSZ; ulimit -f 1; ";
  const std::string decompose =
      "decompose " + s.path("d.off") + " --seg " + s.path("d.seg") + " -o " + s.path("parts") + " -q";
  r = sealdecCli(decompose, s.dir, fullDisk);
  CHECK(r.status == 5);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.err.find("cannot write " + (s.dir / "parts").string() + "/part-000.obj") != std::string::npos);
  CHECK(r.err.find("File too large") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "parts"));
  CHECK(hiddenSiblings(s.dir, "parts").empty());

  // Over an earlier output: that output stays as it was, file for file.
  r = sealdecCli(decompose, s.dir);
  REQUIRE(r.status == 0);
  std::map<std::string, std::string> before;
  for (const auto& entry : fs::directory_iterator(s.dir / "parts"))
    before[entry.path().filename().string()] = slurpFile(entry.path());
  r = sealdecCli(decompose, s.dir, fullDisk);
  CHECK(r.status == 5);
  std::map<std::string, std::string> after;
  for (const auto& entry : fs::directory_iterator(s.dir / "parts"))
    after[entry.path().filename().string()] = slurpFile(entry.path());
  CHECK(after == before);
  CHECK(hiddenSiblings(s.dir, "parts").empty());

  // The CLI ignores SIGXFSZ itself: a file-size limit alone does not kill it halfway.
  r = sealdecCli(decompose, s.dir, "ulimit -f 1; ");
  CHECK(r.status == 5);
  CHECK(hiddenSiblings(s.dir, "parts").empty());

  // batch: every mesh fails to write and so does batch.json; nothing is left behind.
  fs::create_directories(s.dir / "in");
  fs::copy_file(s.dir / "d.off", s.dir / "in" / "d.off");
  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("batch") + " -q", s.dir, fullDisk);
  CHECK(r.status == 5);
  CHECK(r.err.find("batch.json") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "batch" / "d"));
  CHECK_FALSE(fs::exists(s.dir / "batch" / "batch.json"));
  CHECK_FALSE(fs::exists(s.dir / "batch" / "batch.json.tmp"));
  CHECK(hiddenSiblings(s.dir / "batch", "d").empty());
}

/// The files of a folder by name, with their bytes; report.json left out (it holds timings).
std::map<std::string, std::string> filesExceptReport(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != "report.json") files[entry.path().filename().string()] = slurpFile(entry.path());
  return files;
}

TEST_CASE("cli: batch in worker processes writes what it writes in threads; a worker that dies fails alone") {
  Scratch s;
  fs::create_directories(s.dir / "in");
  REQUIRE(sealdecCli("shape dumbbell -o " + s.path("in/dumbbell.off"), s.dir).status == 0);
  REQUIRE(sealdecCli("shape lbracket -o " + s.path("in/lbracket.off"), s.dir).status == 0);
  writeOff(s.dir / "in" / "box.off", test::box());
  Run r = sealdecCli("batch " + s.path("in") + " -o " + s.path("procs") + " -q --jobs 2 --workers processes", s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("threads") + " -q --jobs 2 --workers threads", s.dir);
  REQUIRE(r.status == 0);
  const auto procs = nlohmann::json::parse(slurpFile(s.dir / "procs" / "batch.json"));
  const auto threads = nlohmann::json::parse(slurpFile(s.dir / "threads" / "batch.json"));
  CHECK(procs["workers"] == "processes");
  CHECK(threads["workers"] == "threads");
  REQUIRE(procs["results"].size() == 3);
  REQUIRE(threads["results"].size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& p = procs["results"][i];
    const auto& t = threads["results"][i];
    CAPTURE(p["mesh"].get<std::string>());
    CHECK(p["mesh"] == t["mesh"]);
    CHECK(p["status"] == "ok");
    CHECK(p["faces"] == t["faces"]);
    CHECK(p["parts"] == t["parts"]);
    CHECK(p["parts"].get<int>() >= 1);
    const std::string stem = fs::path(p["mesh"].get<std::string>()).stem().string();
    const auto fromProcesses = filesExceptReport(s.dir / "procs" / stem);
    CHECK(fromProcesses.count("faces.seg") == 1);
    CHECK(fromProcesses == filesExceptReport(s.dir / "threads" / stem));
  }
  // The two-primitive shapes really were split (so the comparison above compares cuts).
  CHECK(procs["results"][1]["parts"].get<int>() >= 2);

  // A soft limit of 2 s of CPU per process (SIGXCPU past it): the box's worker finishes
  // within it, the finely voxelized ant's worker does not. With worker processes that
  // mesh fails alone and says how, and a new worker takes the box (one job: the ant,
  // larger, goes first); in threads the whole batch dies with it.
  REQUIRE(sealdecCli("shape ant --resolution 160 -o " + s.path("in/ant.off"), s.dir).status == 0);
  fs::remove(s.dir / "in" / "dumbbell.off");
  fs::remove(s.dir / "in" / "lbracket.off");
  const std::string cpuLimit = "ulimit -S -t 2; ";
  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("limited") + " -q --jobs 1", s.dir, cpuLimit);
  CHECK(r.status == 1);
  const auto limited = nlohmann::json::parse(slurpFile(s.dir / "limited" / "batch.json"));
  REQUIRE(limited["results"].size() == 2);
  const auto& ant = limited["results"][0];
  const auto& box = limited["results"][1];
  CHECK(ant["status"] == "failed");
  CHECK(ant["error"] == "internal");
  CHECK(ant["exit_status"] == 70);
  CHECK(ant["message"].get<std::string>().find("killed by signal " + std::to_string(SIGXCPU)) != std::string::npos);
  CHECK(r.err.find("ant.off: the worker process for this mesh was killed by signal") != std::string::npos);
  CHECK(r.err.find("before it was done") != std::string::npos);
  CHECK(ant["seconds"].get<double>() >= 1.0);  // it ran until the limit ended it
  CHECK_FALSE(fs::exists(s.dir / "limited" / "ant"));
  CHECK(box["status"] == "ok");
  CHECK(fs::exists(s.dir / "limited" / "box" / "faces.seg"));
  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("limited-threads") + " -q --jobs 2 --workers threads", s.dir,
                 cpuLimit);
  CHECK(r.status == -1);  // killed by the signal
  CHECK_FALSE(fs::exists(s.dir / "limited-threads" / "batch.json"));
}

TEST_CASE("cli: a file name that is not UTF-8 and holds a newline is decomposed, alone and in a batch") {
  Scratch s;
  fs::create_directories(s.dir / "in");
  const std::string name =
      "b\xe9"
      "ar\nx";  // Latin-1 'é' and a newline
  writeOff(s.dir / "in" / (name + ".off"), test::box());
  // Through a shell variable: the test's command line cannot quote the newline portably.
  const std::string mesh = "\"$MESH\"";
  const std::string setMesh = "MESH=\"$(printf '" + (s.dir / "in").string() + "/b\\351ar\\nx.off')\"; ";
  Run r = sealdecCli("decompose " + mesh + " -o " + s.path("out") + " -q", s.dir, setMesh);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto report = nlohmann::json::parse(slurpFile(s.dir / "out" / "report.json"));
  // The byte that is not UTF-8 is shown as U+FFFD; the newline is escaped by JSON.
  CHECK(report["input"]["path"].get<std::string>().find("b\xef\xbf\xbd"
                                                        "ar\nx.off") != std::string::npos);
  for (const char* workers : {"processes", "threads"}) {
    CAPTURE(workers);
    const std::string out = std::string("batch-") + workers;
    r = sealdecCli("batch " + s.path("in") + " -o " + s.path(out) + " -q --workers " + workers, s.dir);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(slurpFile(s.dir / out / "batch.json"));
    REQUIRE(j["results"].size() == 1);
    CHECK(j["results"][0]["status"] == "ok");
    CHECK(j["results"][0]["parts"] == 1);
    CHECK(fs::exists(s.dir / out / name / "faces.seg"));
  }
}

#endif  // SEALDEC_CLI
