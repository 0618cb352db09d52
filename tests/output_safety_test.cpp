// What the CLI may write and what it must leave alone, how it stops when interrupted, and
// that the library and the CLI give one result.
#ifdef SEALDEC_CLI

#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_run.h"
#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/seg_io.h"
#include "sealdec/shapes.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace sealdec;
using test::namesIn;
using test::Run;
using test::Scratch;
using test::sealdecCli;
using test::slurpFile;

namespace {

/// Starts the CLI with `args` (no shell), its output into files of `scratch`; returns its pid.
pid_t startCli(std::vector<std::string> args, const fs::path& scratch) {
  args.insert(args.begin(), SEALDEC_CLI);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (scratch / "stdout.txt").string(), err = (scratch / "stderr.txt").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), STDOUT_FILENO);
    ::dup2(::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A solid that takes many seconds to decompose (the ant at 219k faces: TetGen alone about
/// 9 s), so that a signal sent a second or two after the start finds the run at work.
void writeSlowSolid(const fs::path& file) {
  ShapeOptions options;
  options.resolution = 200;
  writeOff(file, makeShape("ant", options).mesh);
}

/// The boundary of a union of unit voxels as quads, each voxel face split into n × n.
TriMesh voxelQuads(const std::vector<std::array<int, 3>>& voxels, int n, std::vector<std::array<Index, 4>>& quads) {
  std::map<std::array<long, 3>, Index> index;
  TriMesh mesh;
  auto vertex = [&](std::array<long, 3> key) {
    auto [it, added] = index.emplace(key, static_cast<Index>(mesh.points.size()));
    if (added) mesh.points.push_back({double(key[0]) / n, double(key[1]) / n, double(key[2]) / n});
    return it->second;
  };
  auto filled = [&](std::array<int, 3> v) { return std::find(voxels.begin(), voxels.end(), v) != voxels.end(); };
  for (const auto& v : voxels)
    for (int axis = 0; axis < 3; ++axis)
      for (int side : {0, 1}) {
        std::array<int, 3> next = v;
        next[axis] += side ? 1 : -1;
        if (filled(next)) continue;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            std::array<std::array<long, 3>, 4> c;
            const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
            for (int k = 0; k < 4; ++k) {
              c[k][axis] = long(v[axis] + side) * n;
              c[k][u] = long(v[u]) * n + i + du[k];
              c[k][w] = long(v[w]) * n + j + dw[k];
            }
            std::array<Index, 4> q{vertex(c[0]), vertex(c[1]), vertex(c[2]), vertex(c[3])};
            if (!side) std::swap(q[1], q[3]);  // outward: +axis side counter-clockwise seen from outside
            quads.push_back(q);
          }
      }
  for (const auto& q : quads) {
    mesh.faces.push_back({q[0], q[1], q[2]});
    mesh.faces.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

}  // namespace

TEST_CASE("output: the input and a foreign file survive -o on their folder, which is refused") {
  Scratch s;
  fs::create_directories(s.dir / "sub");
  writeOff(s.dir / "sub" / "box.off", test::box());
  std::ofstream(s.dir / "sub" / "keep.txt") << "mine\n";
  const Run r = sealdecCli("decompose " + s.path("sub/box.off") + " -o " + s.path("sub"), s.dir);
  CHECK(r.status == 5);
  CHECK(r.err.find("box.off") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(namesIn(s.dir / "sub") == std::vector<std::string>{"box.off", "keep.txt"});
  CHECK(slurpFile(s.dir / "sub" / "keep.txt") == "mine\n");
  // --force does not make the input's folder a target either.
  CHECK(sealdecCli("decompose " + s.path("sub/box.off") + " -o " + s.path("sub") + " --force", s.dir).status == 5);
  CHECK(namesIn(s.dir / "sub") == std::vector<std::string>{"box.off", "keep.txt"});
}

TEST_CASE("output: -o on the working folder, its parent, the root or home is refused before any work") {
  Scratch s;
  fs::create_directories(s.dir / "work");
  writeOff(s.dir / "box.off", test::box());
  std::ofstream(s.dir / "work" / "keep.txt") << "mine\n";
  const std::string cd = "cd " + s.path("work") + " && ";
  for (const char* target : {".", "..", "/", "~"}) {
    CAPTURE(target);
    const Run r = sealdecCli("decompose " + s.path("box.off") + " -o " + target + " --force", s.dir, cd);
    CHECK(r.status == 5);
    CHECK(r.err.find("refusing") != std::string::npos);
  }
  CHECK(namesIn(s.dir / "work") == std::vector<std::string>{"keep.txt"});
  CHECK(namesIn(s.dir) == std::vector<std::string>{"box.off", "stderr.txt", "stdout.txt", "work"});
}

TEST_CASE("output: a folder of foreign files is refused; --force keeps them and replaces only sealdec's") {
  Scratch s;
  writeOff(s.dir / "dumbbell.off", makeShape("dumbbell").mesh);
  writeOff(s.dir / "box.off", test::box());
  fs::create_directories(s.dir / "mine");
  std::ofstream(s.dir / "mine" / "notes.txt") << "mine\n";
  Run r = sealdecCli("decompose " + s.path("dumbbell.off") + " -o " + s.path("mine"), s.dir);
  CHECK(r.status == 5);
  CHECK(r.err.find("notes.txt") != std::string::npos);
  CHECK(r.err.find("--force") != std::string::npos);
  CHECK(namesIn(s.dir / "mine") == std::vector<std::string>{"notes.txt"});

  r = sealdecCli("decompose " + s.path("dumbbell.off") + " -o " + s.path("mine") + " --force -q", s.dir);
  REQUIRE(r.status == 0);
  const std::vector<std::string> three = {"faces.seg",    "notes.txt",    "part-000.obj",
                                          "part-001.obj", "part-002.obj", "report.json"};
  CHECK(namesIn(s.dir / "mine") == three);
  // A second run with fewer parts replaces sealdec's files, stale parts included.
  r = sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("mine") + " --force -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(namesIn(s.dir / "mine") == std::vector<std::string>{"faces.seg", "notes.txt", "part-000.obj", "report.json"});
  CHECK(slurpFile(s.dir / "mine" / "notes.txt") == "mine\n");
  CHECK(test::hiddenSiblings(s.dir, "mine").empty());
}

TEST_CASE("output: an earlier output is replaced as a whole without --force; a look-alike is not") {
  Scratch s;
  writeOff(s.dir / "dumbbell.off", makeShape("dumbbell").mesh);
  writeOff(s.dir / "box.off", test::box());
  REQUIRE(sealdecCli("decompose " + s.path("dumbbell.off") + " -o " + s.path("out") + " -q", s.dir).status == 0);
  CHECK(inspectOutputFolder(s.dir / "out", OutputKind::Decomposition).state == FolderState::SealdecOutput);
  REQUIRE(sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("out") + " -q", s.dir).status == 0);
  CHECK(namesIn(s.dir / "out") == std::vector<std::string>{"faces.seg", "part-000.obj", "report.json"});

  // sealdec's names, but a report.json that is not sealdec's: refused.
  fs::create_directories(s.dir / "fake");
  std::ofstream(s.dir / "fake" / "report.json") << "{\"quarterly\": true}\n";
  std::ofstream(s.dir / "fake" / "part-000.obj") << "v 0 0 0\n";
  CHECK(inspectOutputFolder(s.dir / "fake", OutputKind::Decomposition).state == FolderState::Foreign);
  CHECK(sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("fake"), s.dir).status == 5);
  CHECK(slurpFile(s.dir / "fake" / "report.json") == "{\"quarterly\": true}\n");
  // A file where the folder should be.
  std::ofstream(s.dir / "afile") << "x";
  CHECK(sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("afile"), s.dir).status == 5);
  CHECK(slurpFile(s.dir / "afile") == "x");
}

TEST_CASE("output: single files are replaced only when they hold what the command writes") {
  Scratch s;
  writeOff(s.dir / "box.off", test::box());
  REQUIRE(sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("out") + " -q", s.dir).status == 0);
  Run r = sealdecCli("render " + s.path("out") + " -o " + s.path("x.jpg") + " --size 64x48", s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find(".png") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "x.jpg"));

  std::ofstream(s.dir / "photo.png") << "not a picture of parts";
  r = sealdecCli("render " + s.path("out") + " -o " + s.path("photo.png") + " --size 64x48", s.dir);
  CHECK(r.status == 5);
  CHECK(slurpFile(s.dir / "photo.png") == "not a picture of parts");
  REQUIRE(sealdecCli("render " + s.path("out") + " -o " + s.path("parts.png") + " --size 64x48", s.dir).status == 0);
  CHECK(sealdecCli("render " + s.path("out") + " -o " + s.path("parts.png") + " --size 80x60", s.dir).status == 0);
  CHECK(sealdecCli("render " + s.path("out") + " -o " + s.path("photo.png") + " --size 64x48 --force", s.dir).status ==
        0);
  CHECK(slurpFile(s.dir / "photo.png").starts_with("\x89PNG"));

  std::ofstream(s.dir / "page.html") << "<html>my own page</html>";
  CHECK(sealdecCli("view " + s.path("out") + " -o " + s.path("page.html"), s.dir).status == 5);
  REQUIRE(sealdecCli("view " + s.path("out") + " -o " + s.path("view.html"), s.dir).status == 0);
  CHECK(sealdecCli("view " + s.path("out") + " -o " + s.path("view.html"), s.dir).status == 0);

  // segment never writes over its input, nor over a file that holds no labels.
  CHECK(sealdecCli("segment " + s.path("box.off") + " -o " + s.path("box.off"), s.dir).status == 5);
  CHECK(readMesh(s.dir / "box.off").numFaces() == 12);
  std::ofstream(s.dir / "todo.seg") << "buy milk\n";
  CHECK(sealdecCli("segment " + s.path("box.off") + " -o " + s.path("todo.seg"), s.dir).status == 5);
  CHECK(sealdecCli("segment " + s.path("box.off") + " -o " + s.path("box.seg"), s.dir).status == 0);
  CHECK(sealdecCli("segment " + s.path("box.off") + " -o " + s.path("box.seg"), s.dir).status == 0);
}

TEST_CASE("output: batch refuses a foreign OUTDIR, keeps foreign files under --force, replaces its own output") {
  Scratch s;
  fs::create_directories(s.dir / "in");
  writeOff(s.dir / "in" / "box.off", test::box());
  writeOff(s.dir / "in" / "dumbbell.off", makeShape("dumbbell").mesh);
  fs::create_directories(s.dir / "out");
  std::ofstream(s.dir / "out" / "keep.txt") << "mine\n";
  Run r = sealdecCli("batch " + s.path("in") + " -o " + s.path("out") + " -q", s.dir);
  CHECK(r.status == 5);
  CHECK(r.err.find("keep.txt") != std::string::npos);
  CHECK(namesIn(s.dir / "out") == std::vector<std::string>{"keep.txt"});
  // OUTDIR the input folder itself: refused whatever the flags.
  CHECK(sealdecCli("batch " + s.path("in") + " -o " + s.path("in") + " -q --force", s.dir).status == 5);
  CHECK(namesIn(s.dir / "in") == std::vector<std::string>{"box.off", "dumbbell.off"});

  r = sealdecCli("batch " + s.path("in") + " -o " + s.path("out") + " -q --force", s.dir);
  REQUIRE(r.status == 0);
  CHECK(namesIn(s.dir / "out") == std::vector<std::string>{"batch.json", "box", "dumbbell", "keep.txt"});

  // An earlier batch output is replaced as a whole: a mesh no longer in the batch leaves no folder.
  REQUIRE(sealdecCli("batch " + s.path("in") + " -o " + s.path("again") + " -q", s.dir).status == 0);
  fs::remove(s.dir / "in" / "dumbbell.off");
  REQUIRE(sealdecCli("batch " + s.path("in") + " -o " + s.path("again") + " -q", s.dir).status == 0);
  CHECK(namesIn(s.dir / "again") == std::vector<std::string>{"batch.json", "box"});
}

TEST_CASE("output: an interrupted decompose exits 20 and leaves no target and no staging folder") {
  Scratch s;
  writeSlowSolid(s.dir / "slow.off");
  for (int signals : {1, 2}) {
    CAPTURE(signals);
    std::vector<std::string> args = {"decompose", (s.dir / "slow.off").string(), "-o", (s.dir / "out").string()};
    const pid_t pid = startCli(args, s.dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    for (int k = 0; k < signals; ++k) ::kill(pid, k ? SIGINT : SIGTERM);
    CHECK(waitFor(pid) == 20);
    const std::string err = slurpFile(s.dir / "stderr.txt");
    CHECK(err.find("cancelled") != std::string::npos);
    CHECK_FALSE(fs::exists(s.dir / "out"));
    CHECK(test::hiddenSiblings(s.dir, "out").empty());
  }
}

TEST_CASE("output: an interrupted batch exits 20, says which meshes finished and leaves no empty folder") {
  Scratch s;
  fs::create_directories(s.dir / "in");
  writeOff(s.dir / "in" / "a-box.off", test::box());
  writeSlowSolid(s.dir / "in" / "b-slow.off");
  writeSlowSolid(s.dir / "in" / "c-slow.off");
  for (const std::string workers : {"processes", "threads"}) {
    CAPTURE(workers);
    fs::remove_all(s.dir / "out");
    std::vector<std::string> args = {
        "batch", (s.dir / "in").string(), "-o", (s.dir / "out").string(), "--jobs", "1", "--workers", workers};
    const pid_t pid = startCli(args, s.dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    ::kill(pid, SIGINT);
    CHECK(waitFor(pid) == 20);
    const auto summary = nlohmann::json::parse(slurpFile(s.dir / "out" / "batch.json"));
    std::map<std::string, std::string> status;
    for (const auto& r : summary["results"]) status[fs::path(r["mesh"].get<std::string>()).stem()] = r["status"];
    // The largest start first: the first slow solid is cancelled while it runs, the other
    // meshes before they start.
    CHECK(status["b-slow"] == "cancelled");
    CHECK(status["c-slow"] == "cancelled");
    CHECK(summary["cancelled"].get<int>() + summary["succeeded"].get<int>() == 3);
    for (const auto& e : fs::directory_iterator(s.dir / "out"))
      if (e.is_directory()) CHECK(status[e.path().filename().string()] == "ok");
    CHECK(slurpFile(s.dir / "stderr.txt").find("cancelled") != std::string::npos);
  }
}

TEST_CASE("output: the library's defaults and repair give the CLI's parts byte for byte") {
  Scratch s;
  // A clean solid, and one with holes the repair closes locally.
  TriMesh holed = makeShape("dumbbell").mesh;
  holed.faces.erase(holed.faces.begin() + 100, holed.faces.begin() + 103);
  writeOff(s.dir / "ant.off", makeShape("ant").mesh);
  writeOff(s.dir / "holed.off", holed);
  for (const char* name : {"ant", "holed"}) {
    CAPTURE(name);
    const Run r = sealdecCli("decompose " + s.path(std::string(name) + ".off") + " -o " + s.path(name) + " -q", s.dir);
    REQUIRE(r.status == 0);
    const TriMesh input = readMesh(s.dir / (std::string(name) + ".off"));
    const Decomposition d = decompose(input, VsaOptions{});
    const auto report = nlohmann::json::parse(slurpFile(s.dir / name / "report.json"));
    CHECK(report["repair"]["method"] == toString(d.repair.method));
    REQUIRE(report["parts"].size() == d.parts.size());
    for (std::size_t p = 0; p < d.parts.size(); ++p)
      CHECK(slurpFile(s.dir / name / partFileName(p)) == encodeObj(d.parts[p].mesh));
    const std::vector<std::int32_t> labels = readSeg(s.dir / name / "faces.seg");
    CHECK(std::equal(labels.begin(), labels.end(), d.facePart.begin(), d.facePart.end()));
  }
  CHECK(toString(decompose(holed, VsaOptions{}).repair.method) == std::string("local"));
}

TEST_CASE("output: faces.seg labels a quad file's own faces, in file order") {
  Scratch s;
  // An L of unit cubes, its faces as quads; the same faces as the quads' fan triangles.
  std::vector<std::array<Index, 4>> quads;
  const TriMesh triangles = voxelQuads({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 2, 0}}, 3, quads);
  std::string off = "OFF\n" + std::to_string(triangles.numVertices()) + " " + std::to_string(quads.size()) + " 0\n";
  for (const Vec3& p : triangles.points)
    off += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  for (const auto& q : quads)
    off += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "\n";
  std::ofstream(s.dir / "quads.off") << off;
  writeOff(s.dir / "triangles.off", readMesh(s.dir / "quads.off"));
  Run r = sealdecCli("decompose " + s.path("quads.off") + " -o " + s.path("q") + " -q", s.dir);
  REQUIRE(r.status == 0);
  // One warning of the polygons, not two.
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  REQUIRE(sealdecCli("decompose " + s.path("triangles.off") + " -o " + s.path("t") + " -q", s.dir).status == 0);
  const std::vector<std::int32_t> perQuad = readSeg(s.dir / "q" / "faces.seg");
  const std::vector<std::int32_t> perTriangle = readSeg(s.dir / "t" / "faces.seg");
  REQUIRE(perQuad.size() == quads.size());
  REQUIRE(perTriangle.size() == 2 * quads.size());
  for (std::size_t q = 0; q < quads.size(); ++q) {
    // A quad whose two triangles lie in one part has that part; one split by a cut, the
    // part of one of them.
    CAPTURE(q);
    CHECK((perQuad[q] == perTriangle[2 * q] || perQuad[q] == perTriangle[2 * q + 1]));
    if (perTriangle[2 * q] == perTriangle[2 * q + 1]) CHECK(perQuad[q] == perTriangle[2 * q]);
  }
  CHECK(*std::max_element(perQuad.begin(), perQuad.end()) >= 1);  // the L is cut
  const auto report = nlohmann::json::parse(slurpFile(s.dir / "q" / "report.json"));
  CHECK(report["input"]["faces"] == quads.size());
  // A .seg numbering the quads is taken as the regions.
  r = sealdecCli("decompose " + s.path("quads.off") + " --seg " + s.path("q/faces.seg") + " -o " + s.path("q2") + " -q",
                 s.dir);
  CHECK(r.status == 0);
}

TEST_CASE("cli: a mistyped command or option gets a suggestion; decompose on a folder points to batch") {
  Scratch s;
  writeOff(s.dir / "box.off", test::box());
  Run r = sealdecCli("decompse " + s.path("box.off") + " -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("did you mean 'decompose'") != std::string::npos);
  r = sealdecCli("decompose " + s.path("box.off") + " --proxie 8 -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("did you mean --proxies") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  r = sealdecCli("decompose " + s.path("") + " -o " + s.path("out"), s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("batch") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "out"));
}

TEST_CASE("cli: batch names a failed mesh once") {
  Scratch s;
  fs::create_directories(s.dir / "in");
  writeOff(s.dir / "in" / "box.off", test::box());
  std::ofstream(s.dir / "in" / "broken.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  const Run r = sealdecCli("batch " + s.path("in") + " -o " + s.path("out") + " -q", s.dir);
  CHECK(r.status == 1);
  const std::string name = (s.dir / "in" / "broken.off").string();
  const std::size_t first = r.err.find(name);
  REQUIRE(first != std::string::npos);
  CHECK(r.err.find(name, first + 1) == std::string::npos);
}

TEST_CASE("cli: --progress gives one line per stage on stderr, --quiet none") {
  Scratch s;
  writeOff(s.dir / "d.off", makeShape("dumbbell").mesh);
  Run r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("a") + " --progress", s.dir);
  REQUIRE(r.status == 0);
  // A sound input is checked while TetGen runs: no repair stage.
  for (const char* stage : {"check", "tetrahedralize", "cut: 0 cuts", "assemble: 2 cuts"}) {
    CAPTURE(stage);
    CHECK(r.err.find(stage) != std::string::npos);
  }
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 4);
  r = sealdecCli("decompose " + s.path("d.off") + " -o " + s.path("b") + " --progress -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  CHECK(r.out.empty());
}

#endif  // SEALDEC_CLI
