// The memory model. Fitted to the peak resident memory (/usr/bin/time -v, "Maximum
// resident set size") of `sealdec decompose MESH -o DIR -q`, 48 runs: the built-in shapes
// at resolutions 48 to 300, the 19 shared Princeton meshes, Ant 91 and Machine 338
// subdivided (69k to 276k faces), TetGen's -q at 0, 1.2, 1.5 and 2, -a at 1e-4 and 1e-5,
// 1 to 4 threads. Some of them:
//
//      faces       tets   peak MiB  estimate MiB
//      4,396      8,760         45            60   Bearing 360
//     27,158     46,977         95           142   Table 153
//    276,416    570,059        741          1042   Ant 91 subdivided twice
//    848,276  2,162,105      2,202         3,107   the sphere at resolution 300
//     12,360    444,367        205           329   the ant with -a 1e-5
//     69,104    263,097        209           352   Ant 91 subdivided once, -q 1.2
//
// The least-squares fit of peak = base + perFace·faces + perTet·tets (measured tets) is
// within −14% and +16% of every run. The estimate puts the estimated tets into it and
// multiplies by 1.3: it lies 1.31 to 1.79 times above the measured peaks. The peak grows
// with the surface much more than with the tets, so the estimate stays close even where
// the tet count is only known to within a factor of two.

#include "sealdec/resources.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "sealdec/error.h"
#include "sealdec/geometry.h"

namespace sealdec {
namespace {

// The fit (see the file comment).
constexpr double kBaseBytes = 34.0 * 1024 * 1024;  // the program itself: its libraries' pages
constexpr double kBytesPerFace = 2000;
constexpr double kBytesPerTet = 285;
// The estimate is the fit times this: the fit is within 16% of the runs measured, and
// inputs unlike them (long thin tets, much larger meshes) should still fit under it.
constexpr double kSafety = 1.3;

// Tets per face with TetGen's -q at ratio q: 1.7–2.55 measured at q = 2 (after the 1-to-4
// splits), up to 3.1 at q = 1.5 and 4.7 at q = 1.2. The bound below lies above all of
// them and grows without limit as q nears 1, where TetGen's refinement need not end.
double tetsPerFace(double quality) {
  if (quality <= 0) return 2.6;  // no refinement: 1.8–2.3 measured, splits included
  const double q = std::max(quality, 1.05);
  return 2.6 + 0.6 / (q - 1);
}

// With -a, a tet's volume is at most maxVolume but TetGen's tets average well below it:
// 1.3 to 1.6 tets per maxVolume of the solid were measured, beyond those the surface makes.
constexpr double kTetsPerMaxVolume = 2.5;

}  // namespace

std::uint64_t estimateTetCount(Index faceCount, double volume, const TetOptions& options) {
  double tets = tetsPerFace(options.quality) * faceCount;
  if (options.maxVolume > 0 && std::isfinite(volume)) tets += kTetsPerMaxVolume * std::abs(volume) / options.maxVolume;
  // Far beyond any machine: a count the model cannot tell apart from infinity.
  return tets < 1e18 ? static_cast<std::uint64_t>(std::ceil(tets)) : std::uint64_t{1000000000000000000};
}

std::uint64_t estimatePeakMemory(Index faceCount, double volume, const DecomposeOptions& options) {
  const double tets = static_cast<double>(estimateTetCount(faceCount, volume, options.tet));
  const double bytes = kSafety * (kBaseBytes + kBytesPerFace * faceCount + kBytesPerTet * tets);
  return bytes < 1.8e19 ? static_cast<std::uint64_t>(bytes) : UINT64_MAX;
}

namespace {
// The volume matters only for TetGen's -a; an open or inside-out input has a volume all
// the same (its magnitude is what counts).
double volumeForEstimate(const TriMesh& mesh, const TetOptions& options) {
  return options.maxVolume > 0 ? signedVolume(mesh) : 0;
}
}  // namespace

std::uint64_t estimatePeakMemory(const TriMesh& mesh, const DecomposeOptions& options) {
  return estimatePeakMemory(mesh.numFaces(), volumeForEstimate(mesh, options.tet), options);
}

void checkMemoryLimit(const TriMesh& mesh, const DecomposeOptions& options) {
  if (options.maxMemoryBytes == 0) return;
  const double volume = volumeForEstimate(mesh, options.tet);
  const std::uint64_t need = estimatePeakMemory(mesh.numFaces(), volume, options);
  if (need <= options.maxMemoryBytes) return;
  throw Error(ErrorCode::ResourceLimit, "decomposing " + std::to_string(mesh.numFaces()) + " faces (about " +
                                            std::to_string(estimateTetCount(mesh.numFaces(), volume, options.tet)) +
                                            " tets) would need up to " + formatBytes(need) +
                                            " (estimated), more than the memory limit of " +
                                            formatBytes(options.maxMemoryBytes));
}

std::string formatBytes(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024 && unit < 6) {
    value /= 1024;
    ++unit;
  }
  char text[32];
  if (unit == 0)
    std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(text, sizeof text, value < 10 ? "%.2f %s" : value < 100 ? "%.1f %s" : "%.0f %s", value, kUnits[unit]);
  return text;
}

void tuneProcessAllocator() {
#if defined(__GLIBC__)
  // Served from the heap up to 32 MiB (the most mallopt allows), where glibc mmaps fresh
  // pages from 128 kB on and raises that bound only as far as the blocks freed so far; and
  // trimmed only beyond 16 MiB of free space at the heap's top. Either setting alone made
  // the cuts slower, not faster; a trim threshold of 32 MiB raised Ant 91's peak memory
  // from 49 to 58 MB, one of 256 MiB Machine 338's from 101 to 121 MB (TetGen run in the
  // same process).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 16 << 20);
#endif
}

}  // namespace sealdec
