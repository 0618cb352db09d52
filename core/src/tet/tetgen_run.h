#pragma once
/// @file tetgen_run.h
/// @brief Running TetGen, in this process (tetrahedralize.cpp) or in its worker process
/// (tetgen_worker_client.cpp); tetrahedralize() turns the output into a TetMesh.

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

// Points and triangles go to TetGen (and to its worker) as arrays of doubles and of
// 32-bit corners.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(std::uint32_t));

/// TetGen's output as plain arrays, from whichever process ran it.
struct TetGenOutput {
  std::vector<Vec3> points;
  std::vector<int> tets;        ///< `corners` per tet
  std::vector<int> neighbours;  ///< 4 per tet, −1 for none
  int corners = 4;
  Index numTets() const {
    return corners > 0 ? static_cast<Index>(tets.size() / static_cast<std::size_t>(corners)) : 0;
  }
};

/// Throws TetgenFailed for TetGen's error code (the int TetGen throws, or the worker's status).
[[noreturn]] void tetgenThrew(int code);

/// TetGen in this process: serialized, and an input it crashes on ends the process.
TetGenOutput tetgenInProcess(const TriMesh& surface, const std::string& switches);

/// The worker's path, found once (empty when no helper folder holds it).
const std::string& workerPath();

/// TetGen in its worker process, started and not yet waited for, so that the caller works
/// on while it runs. The destructor kills and reaps a worker not waited for: a caller that
/// finds meanwhile that it does not want the tets (its check refused the input) stops
/// TetGen at once by dropping the run.
class TetgenWorkerRun {
 public:
  /// Spawns `worker` and sends it the request with `flags` (tetgen_protocol.h).
  TetgenWorkerRun(const std::string& worker, const TriMesh& surface, const std::string& switches, std::uint32_t flags);
  ~TetgenWorkerRun();
  TetgenWorkerRun(const TetgenWorkerRun&) = delete;
  TetgenWorkerRun& operator=(const TetgenWorkerRun&) = delete;

  /// Whether the worker runs (or ran and is not waited for yet).
  bool started() const { return pid_ > 0; }
  /// Whether it could not be set up (no socket): finish() throws TetgenFailed. A worker
  /// that could not be spawned (a sandbox that forbids it) is neither started nor failed.
  bool failed() const { return !failure_.empty(); }
  /// Waits for the reply; nothing when the worker crashed, with `crash` saying how. When
  /// `cancel` becomes true first, throws Cancelled (the destructor kills the worker).
  std::optional<TetGenOutput> finish(const std::atomic<bool>* cancel, std::string& crash);

 private:
  /// Closes the socket and waits for the worker; its wait status.
  int reap();
  std::string worker_;
  std::string failure_;
  int socket_ = -1, errors_ = -1;
  pid_t pid_ = -1;
  bool sent_ = false;
};

/// TetGen started as early as possible: in its worker, where there is one, at once, so
/// that it runs while the caller checks and measures the surface; in this process only
/// when finish() is called (TetGen crashes the process on input it rejects, so it must
/// see only checked input there). Where the worker crashes, finish() tries once more with
/// the points inserted in random order. The crashes seen come from TetGen's point location
/// along its Hilbert-sorted insertion on nearly degenerate point sets: the three nested
/// boxes of the tests crash sorted and mesh unsorted. Unsorted insertion walks farther per
/// point, so it is the second try only. When both crash, the first crash is reported.
/// `surface` must outlive the job; dropping the job unfinished kills its worker.
class TetgenJob {
 public:
  TetgenJob(const TriMesh& surface, std::string switches);
  ~TetgenJob();
  TetgenJob(const TetgenJob&) = delete;
  TetgenJob& operator=(const TetgenJob&) = delete;
  /// Whether TetGen is running in its worker (started and not waited for).
  bool inWorker() const;
  /// TetGen's output; call once. Throws as tetrahedralize() does.
  TetGenOutput finish(const std::atomic<bool>* cancel);

 private:
  const TriMesh& surface_;
  std::string switches_;
  std::unique_ptr<TetgenWorkerRun> first_;
};

/// TetgenJob started and finished at once.
TetGenOutput tetgenInWorkers(const TriMesh& surface, const std::string& switches, const std::atomic<bool>* cancel);

}  // namespace sealdec
