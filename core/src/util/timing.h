#pragma once
/// @file timing.h
/// @brief Wall-clock seconds for the stage timings of reports and benchmarks.

#include <chrono>

namespace sealdec {

/// Seconds elapsed since `start` on the steady clock.
inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace sealdec
