// Uses the installed sealdec package: builds two built-in shapes, decomposes one directly
// and both as a batch, and checks that every shape splits into one part per primitive and
// that the parts are closed solids; with the install prefix as its argument, also that the
// OpenVDB module the shapes needed was loaded from under that prefix, and that the TetGen
// worker is found there. Exits non-zero on any failure.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sealdec/sealdec.h"

namespace {

int failures = 0;

void expect(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "package_example: FAILED: %s\n", what.c_str());
    ++failures;
  }
}

void checkParts(const std::string& name, const sealdec::Decomposition& d, std::size_t primitives) {
  expect(d.parts.size() == primitives,
         name + ": " + std::to_string(d.parts.size()) + " parts, expected " + std::to_string(primitives));
  for (const sealdec::Part& part : d.parts)
    expect(sealdec::checkTopology(part.mesh).isClosedSolid(), name + ": a part is not a closed solid");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const sealdec::Shape dumbbell = sealdec::makeShape("dumbbell");
    const sealdec::Shape bracket = sealdec::makeShape("lbracket");

    // sealdec::io: a mesh file round trip in memory.
    const sealdec::TriMesh back = sealdec::readOff(sealdec::encodeOff(dumbbell.mesh), "dumbbell.off").mesh;
    expect(back.numFaces() == dumbbell.mesh.numFaces(), "OFF round trip keeps the faces");

    // sealdec::parallel: one decomposition.
    const sealdec::Decomposition d = sealdec::decompose(dumbbell.mesh, sealdec::overSegment(dumbbell, 4));
    checkParts("dumbbell", d, dumbbell.primitives.size());

    // ... and a batch of two.
    std::vector<sealdec::BatchItem> items;
    items.push_back({dumbbell.mesh, sealdec::overSegment(dumbbell, 4)});
    items.push_back({bracket.mesh, sealdec::overSegment(bracket, 4)});
    const std::vector<sealdec::BatchResult> results = sealdec::decomposeBatch(items);
    expect(results.size() == 2, "one batch result per item");
    for (std::size_t i = 0; i < results.size() && i < 2; ++i) {
      const std::string name = i == 0 ? "batch dumbbell" : "batch lbracket";
      expect(results[i].ok && results[i].decomposition.has_value(), name + ": " + results[i].message);
      if (results[i].decomposition)
        checkParts(name, *results[i].decomposition, (i == 0 ? dumbbell : bracket).primitives.size());
    }
    if (argc > 1) {
      // Through the run path sealdec::core gave this program, not from sealdec's build tree.
      const std::filesystem::path module = std::filesystem::canonical(sealdec::openVdbModulePath());
      const std::filesystem::path prefix = std::filesystem::canonical(argv[1]);
      const auto [end, unused] = std::mismatch(prefix.begin(), prefix.end(), module.begin(), module.end());
      expect(end == prefix.end(), "the OpenVDB module " + module.string() + " is not under " + prefix.string());
      const std::string workerPath = sealdec::tetgenWorkerPath();
      expect(!workerPath.empty(), "no TetGen worker found");
      if (!workerPath.empty()) {
        const std::filesystem::path worker = std::filesystem::canonical(workerPath);
        const auto [last, rest] = std::mismatch(prefix.begin(), prefix.end(), worker.begin(), worker.end());
        expect(last == prefix.end(), "the TetGen worker " + worker.string() + " is not under " + prefix.string());
      }
    }
  } catch (const sealdec::Error& e) {
    std::fprintf(stderr, "package_example: error: %s\n", e.what());
    return 1;
  }
  if (failures) return 1;
  std::printf("package_example: ok\n");
  return 0;
}
