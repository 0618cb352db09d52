#pragma once
/// @file resources.h
/// @brief The memory a decomposition will need, estimated from the input's size and the
/// options before anything is tetrahedralized, so that a run too large for the machine is
/// refused up front instead of being killed halfway; and the allocator's setting that lets
/// the cuts reuse their memory (tuneProcessAllocator).
///
/// The model is fitted to measured peak resident memory of whole `sealdec decompose` runs
/// (read, VSA, decomposition, writing; 4k to 850k faces, see resources.cpp) and scaled to
/// lie at least 30% above every measurement (31% to 79% above them), so that it is a safe
/// bound for one run rather than a prediction.

#include <cstdint>
#include <string>

#include "sealdec/decompose.h"

namespace sealdec {

/// Tets TetGen is expected to make, at most, for a closed surface of `faceCount` faces
/// enclosing `volume` (|signed volume|, in the input's units cubed; used only with
/// TetOptions::maxVolume), after tets holding several input faces are split.
std::uint64_t estimateTetCount(Index faceCount, double volume, const TetOptions& options);

/// An upper bound on the peak resident memory, in bytes, of decomposing a surface of
/// `faceCount` faces enclosing `volume`, including the program's own fixed footprint.
/// The thread count is not a parameter: concurrent cuts work on disjoint halves, and runs
/// with 1 to 4 threads were measured within 6% of each other.
std::uint64_t estimatePeakMemory(Index faceCount, double volume, const DecomposeOptions& options);
std::uint64_t estimatePeakMemory(const TriMesh& mesh, const DecomposeOptions& options);

/// Throws Error(ResourceLimit) when options.maxMemoryBytes is non-zero and
/// estimatePeakMemory(mesh, options) is above it; the message names both.
void checkMemoryLimit(const TriMesh& mesh, const DecomposeOptions& options);

/// Sets the process's allocator (glibc's malloc; elsewhere it does nothing) to keep freed
/// blocks of up to 32 MiB for reuse instead of returning them to the system. Each candidate
/// cut allocates and frees arrays of that size, and with glibc's defaults every cut pays
/// again for their pages: with this the cut stage of the paper's models takes up to a
/// third less time (Octopus 131), at the same peak memory (docs/benchmarks.md, "The
/// allocator").
/// A setting of the whole process, so the library never makes it itself: the sealdec
/// program calls it first thing, and an application (or a Python pipeline,
/// `sealdec.tune_allocator()`) may too.
void tuneProcessAllocator();

/// A byte count for people, in binary units: "812 B", "1.5 KiB", "96.3 MiB", "12.0 GiB".
std::string formatBytes(std::uint64_t bytes);

}  // namespace sealdec
