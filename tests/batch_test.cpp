// decomposeBatch: results in input order and equal to lone decompositions, a failing mesh
// reported while the others go on, stages run per mesh, cancellation, the memory limit
// per mesh; and the CLI's `sealdec batch` (folders, batch.json, exit statuses).

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <span>
#include <sstream>

#include "checks.h"
#include "sealdec/batch.h"
#include "sealdec/decompose.h"
#include "sealdec/mesh_io.h"
#include "sealdec/resources.h"
#include "sealdec/shapes.h"
#include "sealdec/topology.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace sealdec;

namespace {

/// Three shapes of different sizes, smallest first, so that largest-first scheduling
/// runs them out of input order.
std::vector<BatchItem> threeShapes() {
  std::vector<BatchItem> items;
  for (const char* name : {"lbracket", "dumbbell", "table"}) {
    const Shape shape = makeShape(name);
    items.push_back({shape.mesh, overSegment(shape, 4)});
  }
  return items;
}

std::string name(ErrorCode code) { return toString(code); }

BatchItem openBox() {
  BatchItem item{test::box(), {}};
  item.mesh.faces.pop_back();
  item.regions.assign(item.mesh.numFaces(), 0);
  return item;
}

}  // namespace

TEST_CASE("batch: results are in input order and equal to lone decompositions, with 1 and 2 threads") {
  const std::vector<BatchItem> items = threeShapes();
  std::vector<Decomposition> alone;
  for (const BatchItem& item : items) alone.push_back(decompose(item.mesh, item.regions));
  for (unsigned threads : {1u, 2u}) {
    CAPTURE(threads);
    BatchOptions options;
    options.threads = threads;
    std::mutex m;
    std::vector<std::size_t> finished;
    options.finished = [&](std::size_t i, const BatchResult& r) {
      std::lock_guard<std::mutex> lock(m);
      CHECK(r.ok);
      finished.push_back(i);
    };
    const std::vector<BatchResult> results = decomposeBatch(items, options);
    REQUIRE(results.size() == items.size());
    CHECK(std::set<std::size_t>(finished.begin(), finished.end()) == std::set<std::size_t>{0, 1, 2});
    CHECK(finished.size() == 3);
    for (std::size_t i = 0; i < items.size(); ++i) {
      CAPTURE(i);
      REQUIRE(results[i].ok);
      CHECK(results[i].faces == items[i].mesh.numFaces());
      REQUIRE(results[i].decomposition.has_value());
      CHECK(results[i].parts == results[i].decomposition->parts.size());
      CHECK(results[i].seconds > 0);
      checkSame(*results[i].decomposition, alone[i]);
    }
    if (threads == 1) {
      // One thread runs the meshes one by one, largest (most faces) first.
      std::vector<std::size_t> bySize = {0, 1, 2};
      std::stable_sort(bySize.begin(), bySize.end(),
                       [&](auto a, auto b) { return items[a].mesh.numFaces() > items[b].mesh.numFaces(); });
      CHECK(finished == bySize);
    }
  }
}

TEST_CASE(
    "batch: with two jobs, two solids in one mesh, a failing mesh and lone solids come out as decompose() makes them") {
  // Every mesh of a batch comes out as decompose() makes it alone, whatever kind of input
  // it is: one solid, several in one mesh (decomposed solid by solid) or one the check
  // refuses (no repair), with meshes running concurrently.
  DecomposeOptions refuse;
  refuse.repair.mode = RepairMode::Never;
  std::vector<BatchItem> items = threeShapes();
  BatchItem two;
  two.mesh = test::join(items[0].mesh, items[1].mesh);
  for (Vec3& p : std::span(two.mesh.points).subspan(items[0].mesh.numVertices())) p = p + Vec3{100, 0, 0};
  two.regions = items[0].regions;
  const std::int32_t offset = *std::max_element(items[0].regions.begin(), items[0].regions.end()) + 1;
  for (std::int32_t label : items[1].regions) two.regions.push_back(label + offset);
  items.push_back(two);
  items.push_back(openBox());
  std::vector<std::optional<Decomposition>> alone;
  for (const BatchItem& item : items) {
    try {
      alone.push_back(decompose(item.mesh, item.regions, refuse));
    } catch (const Error&) {
      alone.push_back(std::nullopt);
    }
  }
  REQUIRE(alone[3].has_value());
  CHECK(alone[3]->parts.size() == alone[0]->parts.size() + alone[1]->parts.size());
  REQUIRE_FALSE(alone[4].has_value());
  for (unsigned jobs : {2u, 3u}) {
    CAPTURE(jobs);
    BatchOptions options;
    options.jobs = jobs;
    options.threads = 2;
    options.decompose = refuse;
    const std::vector<BatchResult> results = decomposeBatch(items, options);
    REQUIRE(results.size() == items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      CAPTURE(i);
      REQUIRE(results[i].ok == alone[i].has_value());
      if (alone[i]) checkSame(*results[i].decomposition, *alone[i]);
    }
    CHECK(name(results[4].error) == "open_mesh");
  }
}

TEST_CASE("batch: a failing mesh is reported with its error and the others go on") {
  std::vector<BatchItem> items = threeShapes();
  items.insert(items.begin() + 1, openBox());
  BatchItem mismatched = items[0];
  mismatched.regions.pop_back();  // one label short
  items.push_back(mismatched);
  BatchOptions options;
  options.jobs = 2;
  options.threads = 2;
  options.decompose.repair.mode = RepairMode::Never;
  const std::vector<BatchResult> results = decomposeBatch(items, options);
  REQUIRE(results.size() == 5);
  CHECK_FALSE(results[1].ok);
  CHECK(name(results[1].error) == name(ErrorCode::OpenMesh));
  CHECK_FALSE(results[1].message.empty());
  CHECK_FALSE(results[1].decomposition.has_value());
  CHECK_FALSE(results[4].ok);
  CHECK(name(results[4].error) == name(ErrorCode::InvalidArgument));
  for (std::size_t i : {0, 2, 3}) {
    CAPTURE(i);
    CHECK(results[i].ok);
    CHECK(results[i].parts >= 2);
  }
}

TEST_CASE("batch: stages run inside each mesh's task, and a throwing stage fails its mesh only") {
  const std::vector<BatchItem> items = threeShapes();
  std::mutex m;
  std::vector<std::size_t> stored;
  BatchStages stages;
  stages.load = [&](std::size_t i) -> BatchItem {
    if (i == 1) throw Error(ErrorCode::ParseError, "mesh 1: line 3: not a number");
    if (i == 3) throw std::runtime_error("some other failure");
    return items[i % items.size()];
  };
  stages.store = [&](std::size_t i, const BatchItem& item, const Decomposition& d) {
    CHECK(item.mesh.numFaces() == items[i % items.size()].mesh.numFaces());
    CHECK(d.facePart.size() == item.mesh.numFaces());
    if (i == 2) throw Error(ErrorCode::WriteFailed, "out/2: cannot be written");
    std::lock_guard<std::mutex> lock(m);
    stored.push_back(i);
  };
  stages.cost = [](std::size_t i) { return double(i); };
  BatchOptions options;
  options.threads = 2;
  const std::vector<BatchResult> results = decomposeBatch(5, stages, options);
  REQUIRE(results.size() == 5);
  CHECK(results[0].ok);
  CHECK(results[4].ok);
  CHECK(name(results[1].error) == name(ErrorCode::ParseError));
  CHECK(results[1].message == "mesh 1: line 3: not a number");
  CHECK(name(results[2].error) == name(ErrorCode::WriteFailed));
  CHECK(results[2].parts >= 2);  // decomposed, then the store failed
  CHECK(name(results[3].error) == name(ErrorCode::Internal));
  CHECK(results[3].message == "some other failure");
  for (const BatchResult& r : results) CHECK_FALSE(r.decomposition.has_value());
  std::sort(stored.begin(), stored.end());
  CHECK(stored == std::vector<std::size_t>{0, 4});

  CHECK_THROWS_AS(decomposeBatch(2, BatchStages{}, options), Error);
  CHECK(decomposeBatch(0, stages, options).empty());
}

TEST_CASE("batch: a cancelled batch starts no further mesh") {
  const std::vector<BatchItem> items = threeShapes();
  std::atomic<bool> cancel{true};
  BatchOptions options;
  options.decompose.cancel = &cancel;
  const std::vector<BatchResult> results = decomposeBatch(items, options);
  REQUIRE(results.size() == items.size());
  for (const BatchResult& r : results) {
    CHECK_FALSE(r.ok);
    CHECK(name(r.error) == name(ErrorCode::Cancelled));
  }
}

TEST_CASE("batch: a mesh whose estimated memory is above the limit fails alone, the others go on") {
  const std::vector<BatchItem> items = threeShapes();  // lbracket, dumbbell, table
  BatchOptions options;
  options.threads = 2;
  // The limit applies to each mesh: the dumbbell, the smallest, fits under its own estimate.
  options.decompose.maxMemoryBytes = estimatePeakMemory(items[1].mesh, options.decompose);
  REQUIRE(estimatePeakMemory(items[0].mesh, options.decompose) > options.decompose.maxMemoryBytes);
  REQUIRE(estimatePeakMemory(items[2].mesh, options.decompose) > options.decompose.maxMemoryBytes);
  const std::vector<BatchResult> results = decomposeBatch(items, options);
  REQUIRE(results.size() == 3);
  CHECK(results[1].ok);
  CHECK(results[1].parts == 3);
  for (std::size_t i : {0, 2}) {
    CAPTURE(i);
    CHECK_FALSE(results[i].ok);
    CHECK(name(results[i].error) == name(ErrorCode::ResourceLimit));
    CHECK(results[i].message.find("memory limit") != std::string::npos);
    CHECK(results[i].parts == 0);
  }
}

#ifdef SEALDEC_CLI
TEST_CASE("batch: the CLI writes a folder per mesh and batch.json, and exits 1 when a mesh fails") {
  const fs::path dir = fs::temp_directory_path() / ("sealdec-batch-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "in");
  auto write = [](const fs::path& path, const TriMesh& mesh) {
    std::ofstream out(path, std::ios::binary);
    out << encodeOff(mesh);
  };
  write(dir / "in" / "bracket.off", makeShape("lbracket").mesh);
  write(dir / "in" / "dumbbell.off", makeShape("dumbbell").mesh);
  write(dir / "in" / "open.off", openBox().mesh);
  { std::ofstream(dir / "in" / "notes.txt") << "not a mesh\n"; }
  // An earlier batch's output, with a stale folder of the mesh that fails this time.
  fs::create_directories(dir / "out" / "open");
  { std::ofstream(dir / "out" / "batch.json") << R"({"meshes": 1, "succeeded": 1, "failed": 0, "results": []})"; }
  auto run = [&](const std::string& args) {
    const std::string command = std::string(SEALDEC_CLI) + " batch " + args + " > '" + (dir / "stdout.txt").string() +
                                "' 2> '" + (dir / "stderr.txt").string() + "'";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };

  // A path as one shell word. (Built by appending: GCC 12 warns, falsely, of overlapping
  // copies in "'" + std::string&&; its bug 105329.)
  auto quoted = [](const fs::path& path) {
    std::string word(1, '\'');
    word.append(path.string()).push_back('\'');
    return word;
  };

  CHECK(run(quoted(dir / "in") + " -o " + quoted(dir / "out") + " --jobs 2 --repair never") == 1);
  const std::string table = slurp(dir / "stdout.txt");
  CHECK(table.find("open.off") != std::string::npos);
  CHECK(table.find("failed: open_mesh") != std::string::npos);
  CHECK(slurp(dir / "stderr.txt").find("open.off") != std::string::npos);
  CHECK(fs::exists(dir / "out" / "bracket" / "report.json"));
  CHECK(fs::exists(dir / "out" / "dumbbell" / "part-001.obj"));
  CHECK_FALSE(fs::exists(dir / "out" / "open"));
  CHECK_FALSE(fs::exists(dir / "out" / "notes"));
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "batch.json"));
  CHECK(j["meshes"] == 3);
  CHECK(j["succeeded"] == 2);
  CHECK(j["failed"] == 1);
  REQUIRE(j["results"].size() == 3);
  // Folder order: bracket, dumbbell, open.
  for (int i : {0, 1}) {
    CHECK(j["results"][i]["status"] == "ok");
    const fs::path out = j["results"][i]["output"].get<std::string>();
    std::size_t parts = 0;
    for (const auto& entry : fs::directory_iterator(out)) parts += entry.path().extension() == ".obj";
    CHECK(j["results"][i]["parts"] == parts);
    CHECK(parts >= 2);
  }
  CHECK(j["results"][2]["status"] == "failed");
  CHECK(j["results"][2]["error"] == "open_mesh");
  CHECK(j["results"][2]["exit_status"] == 10);

  // A list file, relative to its own folder: all succeed, exit 0.
  {
    std::ofstream(dir / "in" / "list.txt") << "# two meshes\nbracket.off\n\n"
                                           << (dir / "in" / "dumbbell.off").string() << "\n";
  }
  CHECK(run(quoted(dir / "in" / "list.txt") + " -o " + quoted(dir / "out2") + " --jobs 1 -q") == 0);
  CHECK(slurp(dir / "stdout.txt").empty());
  CHECK(nlohmann::json::parse(slurp(dir / "out2" / "batch.json"))["succeeded"] == 2);

  CHECK(run(quoted(dir / "missing") + " -o " + quoted(dir / "out3")) == 3);
  fs::remove_all(dir);
}
#endif
