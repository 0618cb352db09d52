#pragma once
// Running a long library call without the GIL while the calling Python thread stays
// responsive: the call runs on a thread of its own, and the caller, between waits of at most
// kPollInterval without the GIL, delivers progress to its callback, asks a cancel object
// (anything with is_set(), like threading.Event) and, in the main thread, lets Python run its
// signal handlers (PyErr_CheckSignals), so that Ctrl-C raises KeyboardInterrupt. Either of
// the last two sets the library's cancel flag; the call is then waited for (the library stops
// at its next cut, or kills TetGen's worker), and the KeyboardInterrupt, or an exception the
// callback or is_set() raised, is raised in place of its result.
//
// The library's threads never touch Python: they only store the latest progress.

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "sealdec/decompose.h"

namespace sealdec::python {

namespace py = pybind11;

inline constexpr std::chrono::milliseconds kPollInterval{20};

/// What the library's side of a polled call sees.
struct PolledContext {
  std::atomic<bool> cancel{false};
  std::atomic<Index> cuts{0}, parts{0};
  std::atomic<unsigned> progressReports{0};
  std::mutex mutex;
  std::condition_variable changed;
  bool done = false;

  /// For DecomposeOptions::progress: keeps the latest counts for the caller.
  void report(const Progress& p) {
    cuts.store(p.cutsMade);
    parts.store(p.partsSoFar);
    progressReports.fetch_add(1);
    changed.notify_all();
  }
};

/// Runs `work(context)` on a thread of its own and returns its result; see the file comment.
/// `progress` (may be None) is called as progress(cuts, parts) in this thread with the
/// latest counts, at most once per poll; `cancel` (may be None) is asked is_set() at every
/// poll. Call with the GIL held.
template <class Work>
auto runPolled(Work&& work, const py::object& progress, const py::object& cancel)
    -> decltype(work(std::declval<PolledContext&>())) {
  using Result = decltype(work(std::declval<PolledContext&>()));
  PolledContext context;
  std::optional<Result> result;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      result.emplace(work(context));
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard lock(context.mutex);
    context.done = true;
    context.changed.notify_all();
  });

  std::optional<py::error_already_set> raised;  // from Python: KeyboardInterrupt, a callback's error
  unsigned delivered = 0;
  auto stop = [&] {
    context.cancel.store(true);
    if (!raised) raised.emplace();
  };
  for (bool finished = false; !finished;) {
    {
      const py::gil_scoped_release release;
      std::unique_lock lock(context.mutex);
      finished = context.changed.wait_for(lock, kPollInterval, [&] {
        return context.done || context.progressReports.load() != delivered;
      }) && context.done;
    }
    const unsigned reports = context.progressReports.load();
    if (!progress.is_none() && reports != delivered && !raised) {
      try {
        progress(context.cuts.load(), context.parts.load());
      } catch (py::error_already_set& e) {
        e.restore();
        stop();
      }
    }
    delivered = reports;
    if (finished || raised) continue;
    if (PyErr_CheckSignals() != 0)
      stop();
    else if (!cancel.is_none()) {
      try {
        if (py::bool_(cancel.attr("is_set")())) context.cancel.store(true);
      } catch (py::error_already_set& e) {
        e.restore();
        stop();
      }
    }
  }
  worker.join();
  if (raised) throw std::move(*raised);
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

}  // namespace sealdec::python
