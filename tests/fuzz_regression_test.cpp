// Replays the fuzzers' seed corpus and every saved fuzzer finding through the very code the
// fuzz targets run (tests/fuzz/fuzz_targets.h): each input must end in success or a clean
// sealdec::Error, never a crash, a sanitizer report or a broken invariant.
//
// Files: tests/fuzz/corpus/<target>/* (seeds) and tests/fuzz/regressions/<target>-<what>
// (inputs that once crashed, hung or leaked), <target> one of off obj ply stl seg repair decompose.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

using namespace sealdec;
namespace fs = std::filesystem;

namespace {

const fs::path kFuzzDir = fs::path(__FILE__).parent_path() / "fuzz";

/// Runs one input through the target its name starts with; false for an unknown target.
bool replay(const std::string& target, const std::string& bytes) {
  if (target == "off")
    fuzz::runReader(MeshFormat::Off, bytes);
  else if (target == "obj")
    fuzz::runReader(MeshFormat::Obj, bytes);
  else if (target == "ply")
    fuzz::runReader(MeshFormat::Ply, bytes);
  else if (target == "stl")
    fuzz::runReader(MeshFormat::Stl, bytes);
  else if (target == "seg")
    fuzz::runSeg(bytes);
  else if (target == "repair")
    fuzz::runRepair(bytes);
  else if (target == "decompose")
    fuzz::runDecompose(bytes);
  else
    return false;
  return true;
}

std::vector<fs::path> sortedFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != "README.md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("fuzz: every seed of every target is accepted and keeps the invariants") {
  std::map<std::string, int> seeds;
  for (const char* target : {"off", "obj", "ply", "stl", "seg", "repair", "decompose"}) {
    for (const fs::path& file : sortedFiles(kFuzzDir / "corpus" / target)) {
      CAPTURE(file.string());
      const std::string bytes = readFileBytes(file);
      CHECK_NOTHROW(replay(target, bytes));
      ++seeds[target];
      // Seeds are valid files: the readers must accept them, not just fail cleanly.
      if (std::string(target) == "seg")
        CHECK_NOTHROW(readSeg(bytes, file.string()));
      else if (std::string(target) == "repair")
        CHECK_NOTHROW(readOff(bytes, file.string()));
      else if (std::string(target) != "decompose")
        CHECK_NOTHROW(readMeshFromBuffer(bytes, *meshFormatFromPath("x." + std::string(target)), file.string()));
    }
    CAPTURE(target);
    CHECK(seeds[target] >= 1);
  }
}

TEST_CASE("fuzz: seed meshes for decompose are decomposed, the L-prism into two parts") {
  const std::string bytes = readFileBytes(kFuzzDir / "corpus" / "decompose" / "lprism");
  const std::size_t nul = bytes.find('\0');
  const TriMesh mesh = readOff(std::string_view(bytes).substr(0, nul), "lprism").mesh;
  std::vector<std::int32_t> labels(bytes.begin() + nul + 2, bytes.end());
  REQUIRE(labels.size() == mesh.faces.size());
  DecomposeOptions o;
  o.threads = 1;
  const Decomposition d = decompose(mesh, labels, o);
  CHECK(d.parts.size() == 2);
}

TEST_CASE("fuzz: saved fuzzer findings end in success or a clean sealdec::Error") {
  for (const fs::path& file : sortedFiles(kFuzzDir / "regressions")) {
    const std::string name = file.filename().string();
    CAPTURE(name);
    const std::string target = name.substr(0, name.find('-'));
    bool known = false;
    CHECK_NOTHROW(known = replay(target, readFileBytes(file)));
    CHECK(known);
  }
}

TEST_CASE("fuzz: a broken reader invariant is caught by the replay checks") {
  // The checks must be able to fail: a mesh with an index out of range is a Violation.
  TriMesh bad;
  bad.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.faces = {{0, 1, 3}};
  CHECK_THROWS_AS(fuzz::checkMesh(bad), fuzz::Violation);
  bad.faces = {{0, 1, 2}};
  bad.points[1].x = std::nan("");
  CHECK_THROWS_AS(fuzz::checkMesh(bad), fuzz::Violation);
}
