#pragma once
/// @file tetgen_run.h
/// @brief Running TetGen, in this process (tetrahedralize.cpp) or in its worker process
/// (tetgen_worker_client.cpp); tetrahedralize() turns the output into a TetMesh.

#include <atomic>
#include <cstdint>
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

/// TetGen in its worker; where it crashes, once more with the points inserted in random
/// order. The crashes seen come from TetGen's point location along its Hilbert-sorted
/// insertion on nearly degenerate point sets: the three nested boxes of the tests crash
/// sorted and mesh unsorted. Unsorted insertion walks farther per point, so it is the
/// second try only. When both crash, the first crash is what is reported.
TetGenOutput tetgenInWorkers(const TriMesh& surface, const std::string& switches, const std::atomic<bool>* cancel);

}  // namespace sealdec
