// Many decompositions at once. `jobs` mesh loops run as tasks of one task_group; each
// takes the next mesh from a shared counter over the meshes sorted by estimated work
// (largest first, so that the batch does not end waiting on one big mesh) and runs its
// load, decompose and store in place. decompose() is called with threads = 0, so its task
// tree is nested in the batch's arena: a thread whose loop has run out of meshes, or that
// waits inside its own mesh's tree, steals from the trees of the meshes still running.
// Each result has a slot of its own, written by the one task that ran the mesh.

#include "sealdec/batch.h"

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <new>
#include <numeric>

#include "sealdec/decompose.h"
#include "util/timing.h"

namespace sealdec {
namespace {

/// How the runner gets mesh i: fills `storage` (or not) and returns the item to use.
using Produce = std::function<const BatchItem&(std::size_t index, BatchItem& storage)>;
using Store = std::function<void(std::size_t, const BatchItem&, const Decomposition&)>;

struct Runner {
  std::size_t count;
  const Produce& produce;
  const Store& store;
  const std::vector<std::size_t>& order;
  const BatchOptions& options;
  bool keepDecompositions;
  std::vector<BatchResult>& results;
  std::atomic<std::size_t> next{0};

  void runOne(std::size_t index) {
    BatchResult& result = results[index];
    const auto start = std::chrono::steady_clock::now();
    try {
      const std::atomic<bool>* cancel = options.decompose.cancel;
      if (cancel && cancel->load(std::memory_order_relaxed))
        throw Error(ErrorCode::Cancelled, "the batch was cancelled before this mesh started");
      BatchItem storage;
      const BatchItem& item = produce(index, storage);
      result.faces = item.mesh.numFaces();
      DecomposeOptions decomposeOptions = options.decompose;
      decomposeOptions.threads = 0;  // nest in the batch's arena
      if (item.checked) decomposeOptions.checked = &*item.checked;
      Decomposition d = item.regions.empty() && !item.mesh.faces.empty()
                            ? decompose(item.mesh, options.vsa, decomposeOptions)
                            : decompose(item.mesh, item.regions, decomposeOptions);
      result.parts = d.parts.size();
      if (store) store(index, item, d);
      if (keepDecompositions) result.decomposition = std::move(d);
      result.ok = true;
    } catch (const Error& e) {
      result.error = e.code();
      result.message = e.what();
    } catch (const std::bad_alloc&) {
      result.error = ErrorCode::Internal;
      result.outOfMemory = true;
      result.message = "out of memory";
    } catch (const std::exception& e) {
      result.error = ErrorCode::Internal;
      result.message = e.what();
    } catch (...) {
      result.error = ErrorCode::Internal;
      result.message = "unknown exception";
    }
    if (!result.ok) result.decomposition.reset();
    result.seconds = secondsSince(start);
    if (options.finished) {
      try {
        options.finished(index, result);
      } catch (...) {
        // A reporting callback must not stop the other meshes.
      }
    }
  }

  void loop() {
    for (;;) {
      const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
      if (k >= count) return;
      runOne(order[k]);
    }
  }

  void run() {
    std::size_t jobs = options.jobs ? options.jobs : static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    jobs = std::clamp<std::size_t>(jobs, 1, std::max<std::size_t>(count, 1));
    tbb::task_group group;
    for (std::size_t j = 1; j < jobs; ++j) group.run([this] { loop(); });
    loop();
    group.wait();
  }
};

std::vector<BatchResult> runBatch(std::size_t count, const Produce& produce, const Store& store,
                                  const std::function<double(std::size_t)>& cost, const BatchOptions& options,
                                  bool keepDecompositions) {
  std::vector<BatchResult> results(count);
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (cost) {
    std::vector<double> estimate(count);
    for (std::size_t i = 0; i < count; ++i) estimate[i] = cost(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return estimate[a] > estimate[b]; });
  }
  Runner runner{count, produce, store, order, options, keepDecompositions, results};
  if (options.threads == 0) {
    runner.run();
  } else {
    tbb::task_arena arena(static_cast<int>(options.threads));
    arena.execute([&] { runner.run(); });
  }
  return results;
}

}  // namespace

std::vector<BatchResult> decomposeBatch(std::span<const BatchItem> items, const BatchOptions& options) {
  const Produce produce = [items](std::size_t i, BatchItem&) -> const BatchItem& { return items[i]; };
  const auto cost = [items](std::size_t i) { return static_cast<double>(items[i].mesh.numFaces()); };
  return runBatch(items.size(), produce, Store{}, cost, options, true);
}

std::vector<BatchResult> decomposeBatch(std::size_t count, const BatchStages& stages, const BatchOptions& options) {
  if (!stages.load) throw Error(ErrorCode::InvalidArgument, "decomposeBatch: stages.load is required");
  const Produce produce = [&stages](std::size_t i, BatchItem& storage) -> const BatchItem& {
    storage = stages.load(i);
    return storage;
  };
  return runBatch(count, produce, stages.store, stages.cost, options, false);
}

}  // namespace sealdec
