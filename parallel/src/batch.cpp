// Many decompositions at once, as a pipeline over the meshes sorted by estimated work
// (largest first, so that the batch does not end waiting on one big mesh): load (read,
// segment) and the input's check in parallel → TetGen one mesh at a time → the cut tree,
// the parts and the store in parallel. TetGen runs one at a time in a process anyway (its
// predicates keep static state); as a stage of its own, the threads not running it load
// the next mesh or finish the last one instead of waiting for it. jobs + 1 meshes are in
// flight, so that one can be loaded while one is in TetGen and one finishes. decompose()
// runs with threads = 0, so each mesh's task tree is nested in the batch's arena. Each
// result has a slot of its own, written only by the stages of that mesh.
#include "sealdec/batch.h"

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <new>
#include <numeric>

#include "decompose_stages.h"
#include "sealdec/parallel_decompose.h"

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

  /// One mesh on its way through the pipeline.
  struct Flight {
    std::size_t index = 0;
    std::chrono::steady_clock::time_point start;
    BatchItem storage;
    const BatchItem* item = nullptr;
    DecomposeOptions options;
    detail::PreparedRun prepared;
    bool failed = false;
  };

  /// Runs one stage of a mesh; an exception fails the mesh (its result says why) and the
  /// later stages skip it.
  template <class Stage>
  void guarded(Flight& f, Stage stage) {
    if (f.failed) return;
    BatchResult& result = results[f.index];
    try {
      stage();
      return;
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
    f.failed = true;
    f.prepared = {};
  }

  void load(Flight& f) {
    f.start = std::chrono::steady_clock::now();
    guarded(f, [&] {
      const std::atomic<bool>* cancel = options.decompose.cancel;
      if (cancel && cancel->load(std::memory_order_relaxed))
        throw Error(ErrorCode::Cancelled, "the batch was cancelled before this mesh started");
      f.item = &produce(f.index, f.storage);
      results[f.index].faces = f.item->mesh.numFaces();
      f.options = options.decompose;
      f.options.threads = 0;  // nest in the batch's arena
      f.prepared = detail::checkRun(f.item->mesh, f.item->regions, f.options);
    });
  }

  void tetrahedralize(Flight& f) {
    guarded(f, [&] { detail::tetrahedralizeRun(f.item->regions, f.options, f.prepared); });
  }

  void finish(Flight& f) {
    BatchResult& result = results[f.index];
    guarded(f, [&] {
      Decomposition d = detail::finishRun(f.item->mesh, f.item->regions, std::move(f.prepared), f.options);
      result.parts = d.parts.size();
      if (store) store(f.index, *f.item, d);
      if (keepDecompositions) result.decomposition = std::move(d);
      result.ok = true;
    });
    if (!result.ok) result.decomposition.reset();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - f.start).count();
    if (options.finished) {
      try {
        options.finished(f.index, result);
      } catch (...) {
        // A reporting callback must not stop the other meshes.
      }
    }
  }

  void run() {
    std::size_t jobs = options.jobs ? options.jobs : static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    jobs = std::clamp<std::size_t>(jobs, 1, std::max<std::size_t>(count, 1));
    // One job: one mesh at a time, its task tree on all the arena's threads.
    const std::size_t inFlight = jobs == 1 ? 1 : jobs + 1;
    std::size_t next = 0;
    tbb::parallel_pipeline(
        inFlight,
        tbb::make_filter<void, Flight*>(tbb::filter_mode::serial_in_order,
                                        [&](tbb::flow_control& control) -> Flight* {
                                          if (next >= count) {
                                            control.stop();
                                            return nullptr;
                                          }
                                          auto* f = new Flight;
                                          f->index = order[next++];
                                          return f;
                                        }) &
            tbb::make_filter<Flight*, Flight*>(tbb::filter_mode::parallel,
                                               [&](Flight* f) {
                                                 load(*f);
                                                 return f;
                                               }) &
            tbb::make_filter<Flight*, Flight*>(tbb::filter_mode::serial_out_of_order,
                                               [&](Flight* f) {
                                                 tetrahedralize(*f);
                                                 return f;
                                               }) &
            tbb::make_filter<Flight*, void>(tbb::filter_mode::parallel, [&](Flight* f) {
              const std::unique_ptr<Flight> owned(f);
              finish(*f);
            }));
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
