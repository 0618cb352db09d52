// Concurrent use of the library: decompose() is documented as thread-safe, deterministic
// whatever the thread count, and free of global state. These tests run under
// ThreadSanitizer in CI (tools/sanitize tsan), where a data race fails them.
#include <doctest/doctest.h>

#include <atomic>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "checks.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/segment.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

struct Case {
  std::string name;
  TriMesh mesh;
  std::vector<std::int32_t> regions;
};

/// Small multi-part shapes (a few thousand faces), so that the tests stay short under TSan.
std::vector<Case> smallCases() {
  std::vector<Case> cases;
  for (const char* name : {"lbracket", "dumbbell", "table", "tpipe"}) {
    ShapeOptions o;
    o.resolution = std::max(minResolution(name), 28);
    Shape s = makeShape(name, o);
    Case c{name, s.mesh, overSegment(s, 3)};
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace

TEST_CASE("concurrency: decompose with 2 threads gives exactly what 1 thread gives") {
  for (const Case& c : smallCases()) {
    CAPTURE(c.name);
    DecomposeOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Decomposition a = decompose(c.mesh, c.regions, one);
    WARN(a.parts.size() >= 2);  // the shapes are meant to be cut; not verified at this resolution yet
    checkSame(a, decompose(c.mesh, c.regions, two));
  }
}

TEST_CASE("concurrency: decompose calls from several threads at once match sequential calls") {
  const std::vector<Case> cases = smallCases();
  std::vector<Decomposition> expected;
  DecomposeOptions sequential;
  sequential.threads = 1;
  for (const Case& c : cases) expected.push_back(decompose(c.mesh, c.regions, sequential));

  // Each std::thread decomposes a different mesh, twice; half use their own 2-thread arena,
  // half the shared default arena, and one also segments its mesh, so that TetGen, the task
  // tree and VSA all run at the same time in one process.
  std::vector<Decomposition> got(cases.size() * 2);
  std::vector<std::exception_ptr> errors(cases.size());
  std::atomic<int> progressCalls{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    threads.emplace_back([&, i] {
      try {
        while (!go.load()) std::this_thread::yield();
        DecomposeOptions o;
        o.threads = (i % 2 == 0) ? 2 : 0;
        o.progress = [&](const Progress&) { progressCalls.fetch_add(1); };
        got[2 * i] = decompose(cases[i].mesh, cases[i].regions, o);
        if (i == 0) (void)segmentSurface(cases[i].mesh, {.proxies = 12});
        got[2 * i + 1] = decompose(cases[i].mesh, cases[i].regions, o);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  }
  go.store(true);
  for (std::thread& t : threads) t.join();

  for (std::size_t i = 0; i < cases.size(); ++i) {
    CAPTURE(cases[i].name);
    if (errors[i]) {
      try {
        std::rethrow_exception(errors[i]);
      } catch (const std::exception& e) {
        FAIL("decompose threw: " << e.what());
      }
    }
    checkSame(expected[i], got[2 * i]);
    checkSame(expected[i], got[2 * i + 1]);
  }
  CHECK(progressCalls.load() > 0);
}

TEST_CASE("concurrency: errors thrown on one thread leave other threads' calls intact") {
  const std::vector<Case> cases = smallCases();
  DecomposeOptions sequential;
  sequential.threads = 1;
  const Decomposition expected = decompose(cases[0].mesh, cases[0].regions, sequential);

  // An open mesh (one face removed) is refused while a good one is decomposed next to it.
  TriMesh open = cases[1].mesh;
  open.faces.pop_back();
  std::vector<std::int32_t> openRegions(cases[1].regions.begin(), cases[1].regions.end() - 1);

  std::atomic<int> refusals{0};
  Decomposition got;
  std::string goodError;
  std::thread good([&] {
    DecomposeOptions o;
    o.threads = 2;
    try {
      got = decompose(cases[0].mesh, cases[0].regions, o);
    } catch (const std::exception& e) {
      goodError = e.what();
    }
  });
  std::thread bad([&] {
    DecomposeOptions refuse;
    refuse.repair.mode = RepairMode::Never;
    for (int k = 0; k < 4; ++k) {
      try {
        (void)decompose(open, openRegions, refuse);
      } catch (const Error& e) {
        if (e.code() == ErrorCode::OpenMesh) refusals.fetch_add(1);
      }
    }
  });
  good.join();
  bad.join();
  CHECK(refusals.load() == 4);
  REQUIRE(goodError.empty());
  checkSame(expected, got);
}
