#pragma once
// Ctrl-C and SIGTERM for the commands that run long (decompose, batch): the first asks the
// library to stop at its next safe point (DecomposeOptions::cancel), the second ends the
// process at once. Either way the exit status is 20 (cancelled).

#include <atomic>

namespace sealdec::cli {

/// Installs the handlers of SIGINT and SIGTERM and returns the flag the first of them sets,
/// for DecomposeOptions::cancel. A second signal writes "sealdec: cancelled" and ends the
/// process with status 20 without unwinding (an output folder being staged may then remain
/// as a hidden sibling of the target; the target itself is never left half-written).
const std::atomic<bool>& cancelOnInterrupt();

/// Whether an interrupt has asked the run to stop.
bool interrupted();

}  // namespace sealdec::cli
