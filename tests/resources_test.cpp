// The memory estimate and the refusal it drives: monotone in what makes a run larger,
// checked before anything else, and named in the error's message. (That the estimate
// lies above a real run's peak is tested against the CLI in cli_test.cpp.)

#include <doctest/doctest.h>

#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/resources.h"
#include "test_meshes.h"

using namespace sealdec;

TEST_CASE("resources: the estimate grows with the faces, TetGen's refinement and its volume bound") {
  const DecomposeOptions defaults;
  const std::uint64_t small = estimatePeakMemory(10'000, 1.0, defaults);
  const std::uint64_t large = estimatePeakMemory(100'000, 1.0, defaults);
  CHECK(large > small);
  // The per-face cost dominates: ten times the faces is most of ten times the memory.
  CHECK(large > 5 * small);
  CHECK(large < 10 * small);

  DecomposeOptions finer = defaults;
  finer.tet.quality = 1.2;
  CHECK(estimateTetCount(10'000, 1.0, finer.tet) > estimateTetCount(10'000, 1.0, defaults.tet));
  CHECK(estimatePeakMemory(10'000, 1.0, finer) > small);
  DecomposeOptions none = defaults;
  none.tet.quality = 0;
  CHECK(estimateTetCount(10'000, 1.0, none.tet) <= estimateTetCount(10'000, 1.0, defaults.tet));

  // -a: at least one tet per maxVolume of the solid, whatever the surface.
  DecomposeOptions bounded = defaults;
  bounded.tet.maxVolume = 1e-6;
  CHECK(estimateTetCount(100, 1.0, bounded.tet) >= 1'000'000);
  CHECK(estimateTetCount(100, -1.0, bounded.tet) == estimateTetCount(100, 1.0, bounded.tet));
  CHECK(estimateTetCount(100, 0.0, bounded.tet) == estimateTetCount(100, 0.0, defaults.tet));
  // Absurd bounds saturate rather than overflow.
  bounded.tet.maxVolume = 1e-300;
  CHECK(estimatePeakMemory(100, 1.0, bounded) > (std::uint64_t{1} << 60));
}

TEST_CASE("resources: decompose refuses over the limit before checking or tetrahedralizing") {
  // An open box: without the limit it is refused as open (no repair), so the limit's
  // refusal shows that it comes first.
  TriMesh open = test::box();
  open.faces.pop_back();
  const std::vector<std::int32_t> regions(open.numFaces(), 0);
  DecomposeOptions options;
  options.repair.mode = RepairMode::Never;
  options.maxMemoryBytes = 1024;
  try {
    decompose(open, regions, options);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(toString(e.code())) == "resource_limit");
    const std::string message = e.what();
    CHECK(message.find("11 faces") != std::string::npos);
    CHECK(message.find(formatBytes(estimatePeakMemory(open, options))) != std::string::npos);
    CHECK(message.find("memory limit of 1.00 KiB") != std::string::npos);
  }
  options.maxMemoryBytes = 0;  // no limit
  try {
    decompose(open, regions, options);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(std::string(toString(e.code())) == "open_mesh");
  }

  // At or above the estimate, the run goes ahead.
  const TriMesh box = test::box();
  options.maxMemoryBytes = estimatePeakMemory(box, options);
  CHECK(decompose(box, std::vector<std::int32_t>(box.numFaces(), 0), options).parts.size() == 1);
  options.maxMemoryBytes -= 1;
  CHECK_THROWS_AS(decompose(box, std::vector<std::int32_t>(box.numFaces(), 0), options), Error);
}

TEST_CASE("resources: byte counts read as people write them") {
  CHECK(formatBytes(0) == "0 B");
  CHECK(formatBytes(1023) == "1023 B");
  CHECK(formatBytes(1024) == "1.00 KiB");
  CHECK(formatBytes(1536) == "1.50 KiB");
  CHECK(formatBytes(512ull << 20) == "512 MiB");
  CHECK(formatBytes(12ull << 30) == "12.0 GiB");
}

#if defined(__GLIBC__)
#include <malloc.h>

#include <cstdlib>

TEST_CASE("resources: after tuneProcessAllocator a block of 12 MiB comes from the heap and stays there") {
  // glibc's default serves it from fresh mmap'd pages (its threshold rises only as far as
  // the mmap'd blocks freed so far), and a freed one leaves the process: the page faults
  // each candidate cut would pay again.
  tuneProcessAllocator();
  constexpr std::size_t kBytes = 12u << 20;  // between glibc's default bounds and the tuned ones
  const std::size_t mappedBefore = mallinfo2().hblkhd;
  char* block = static_cast<char*>(std::malloc(kBytes));
  REQUIRE(block != nullptr);
  block[0] = block[kBytes - 1] = 1;
  CHECK(mallinfo2().hblkhd == mappedBefore);
  const std::size_t heapBefore = mallinfo2().arena;
  std::free(block);
  CHECK(mallinfo2().arena == heapBefore);  // not trimmed: the next cut reuses the pages
}
#endif
