#pragma once
// Where a long run is, on standard error: on a terminal one line redrawn in place (the
// stage, its elapsed time, the cuts made and the sub-meshes still to decide), for logs one
// line per stage (--progress), nothing with --quiet.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "sealdec/decompose.h"

namespace sealdec::cli {

enum class ProgressMode {
  Off,    ///< --quiet, or not a terminal
  Lines,  ///< --progress: one line as each stage starts
  Live,   ///< a terminal: one line redrawn four times a second
};

/// Live on a terminal, Lines when forced, Off when quiet (quiet wins).
ProgressMode progressMode(bool forced, bool quiet);

/// Shows a decomposition's progress while it lives (a ticker thread in Live mode, so that
/// TetGen's stage, which reports nothing while it runs, still shows its elapsed time).
class ProgressDisplay {
 public:
  explicit ProgressDisplay(ProgressMode mode);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// For DecomposeOptions::progress (thread-safe); empty in Off mode.
  std::function<void(const Progress&)> callback();

 private:
  void report(const Progress& p);
  void draw();  // with mutex_ held
  std::string describe() const;

  ProgressMode mode_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point stageStart_ = start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool reported_ = false, stopping_ = false;
  Progress last_;
  std::thread ticker_;
};

}  // namespace sealdec::cli
