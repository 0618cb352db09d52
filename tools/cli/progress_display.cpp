#include "progress_display.h"

#include <unistd.h>

#include <cstdio>

namespace sealdec::cli {
namespace {

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ProgressMode progressMode(bool forced, bool quiet) {
  if (quiet) return ProgressMode::Off;
  if (forced) return ProgressMode::Lines;
  return isatty(STDERR_FILENO) ? ProgressMode::Live : ProgressMode::Off;
}

ProgressDisplay::ProgressDisplay(ProgressMode mode) : mode_(mode) {
  if (mode_ != ProgressMode::Live) return;
  ticker_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (reported_) draw();
      wake_.wait_for(lock, std::chrono::milliseconds(250));
    }
  });
}

ProgressDisplay::~ProgressDisplay() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  if (mode_ == ProgressMode::Live && reported_) std::fprintf(stderr, "\n");
}

std::function<void(const Progress&)> ProgressDisplay::callback() {
  if (mode_ == ProgressMode::Off) return {};
  return [this](const Progress& p) { report(p); };
}

void ProgressDisplay::report(const Progress& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool newStage = !reported_ || p.stage != last_.stage;
  if (newStage) stageStart_ = std::chrono::steady_clock::now();
  last_ = p;
  reported_ = true;
  if (mode_ == ProgressMode::Lines && newStage) {
    std::fprintf(stderr, "sealdec: %7.2f s  %s\n", seconds(stageStart_ - start_), describe().c_str());
    std::fflush(stderr);
  }
  if (mode_ == ProgressMode::Live) draw();
}

std::string ProgressDisplay::describe() const {
  std::string text = toString(last_.stage);
  if (last_.stage == Stage::Cut || last_.stage == Stage::Assemble) {
    text += ": " + std::to_string(last_.cutsMade) + (last_.cutsMade == 1 ? " cut" : " cuts");
    if (last_.stage == Stage::Cut) text += ", " + std::to_string(last_.pending) + " to decide";
  }
  return text;
}

void ProgressDisplay::draw() {
  const auto now = std::chrono::steady_clock::now();
  // \033[K clears what a longer earlier line left.
  std::fprintf(stderr, "\rsealdec: %s (%.1f s, %.1f s in all)\033[K", describe().c_str(), seconds(now - stageStart_),
               seconds(now - start_));
  std::fflush(stderr);
}

}  // namespace sealdec::cli
