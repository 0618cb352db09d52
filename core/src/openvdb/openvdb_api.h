#pragma once
// The OpenVDB calls of the built-in shapes, the voxel repair and the voxel check, as plain
// functions in a module of their own (core/src/openvdb/openvdb_module.cpp, built as
// libsealdec_openvdb.so) that core loads with dlopen on first use. Linking OpenVDB costs
// every program that does about 60 ms at start (its library resolves some 69k
// relocations when it is loaded), most of the time outside TetGen on a small mesh; a
// decomposition of a clean mesh never needs it. Shared by core and the module, not
// installed.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec::openvdb_module {

/// A narrow-band level set (an openvdb::FloatGrid), owned by the module: made by its
/// functions, freed by Api::release.
struct Grid;

/// What OpenVDB's mesher (volumeToMesh, isovalue 0, adaptivity 0) gives: points and
/// polygons of the zero isosurface, quads not yet split.
struct Isosurface {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<std::array<Index, 4>> quads;
};

/// 8³ samples of a level set, a block aligned with OpenVDB's leaf nodes: value n lies at
/// lattice point (i + (n >> 6), j + ((n >> 3) & 7), k + (n & 7)) for origin (i, j, k).
struct SampleBlock {
  std::array<int, 3> origin;
  std::array<float, 512> values;
};

/// Bumped whenever Api changes; a module of another version is not used.
inline constexpr std::uint32_t kApiVersion = 2;

struct Api {
  std::uint32_t version;
  std::uint32_t size;  ///< sizeof(Api) as the module was compiled

  /// The level set sampled in `blocks` on the lattice of spacing `voxel` shifted by
  /// `shift`: samples with |value| < band are active, the others inactive; the sign is
  /// then flood-filled into the unsampled space, and the zero isosurface meshed (in world
  /// coordinates).
  Isosurface (*meshSampledLevelSet)(const std::vector<SampleBlock>& blocks, double voxel, const Vec3& shift,
                                    float band);
  /// meshToLevelSet of a closed triangle mesh (single-precision points) on the lattice of
  /// spacing `voxel` shifted by `shift`, half-width `halfWidth` voxels, meshed again.
  Isosurface (*rebuildLevelSet)(const std::vector<std::array<float, 3>>& points,
                                const std::vector<std::array<Index, 3>>& triangles, double voxel, const Vec3& shift,
                                float halfWidth);

  /// meshToVolume of `mesh` on the lattice of spacing `voxel` anchored at `origin`, with
  /// points converted to index space in double precision, half-width `halfWidth` voxels on
  /// both sides; marked as a level set.
  Grid* (*levelSet)(const TriMesh& mesh, const Vec3& origin, double voxel, float halfWidth);
  void (*release)(Grid* grid);
  Grid* (*copy)(const Grid& grid);
  /// CSG of two level sets, as new grids (the operands are kept).
  Grid* (*intersection)(const Grid& a, const Grid& b);
  Grid* (*unite)(const Grid& a, const Grid& b);
  Grid* (*difference)(const Grid& a, const Grid& b);
  /// The number of voxels whose value is below `threshold`, active or not, a tile counted
  /// by its voxels (the background never).
  std::uint64_t (*voxelsBelow)(const Grid& grid, float threshold);
  /// levelSetVolume, 0 for a grid without active voxels.
  double (*volume)(const Grid& grid);
  /// Calls visit(context, lo, hi) with the index-space box (inclusive) of every voxel and
  /// tile whose value is below `threshold`, active or not (the background never).
  void (*forEachBelow)(const Grid& grid, float threshold, void (*visit)(void* context, const int* lo, const int* hi),
                       void* context);
};

/// The isosurface as a triangle mesh, each point moved by `offset` when one is given: of a
/// quad's two diagonals, the one whose worse triangle is better (core/src/openvdb/isosurface.cpp).
TriMesh triangulate(const Isosurface& surface, std::optional<Vec3> offset = std::nullopt);

/// The lattice's offset (in world units, for spacing `voxel`) at the given attempt:
/// irrational fractions of a voxel, so that flat faces at round coordinates do not fall on
/// lattice points; each attempt moves it by golden-ratio steps.
Vec3 latticeShift(int attempt, double voxel);

/// The module's table, loaded on the first call. Thread-safe.
/// @throw Error(ErrorCode::MissingComponent) when libsealdec_openvdb.so cannot be loaded.
const Api& api();

/// Owns a Grid.
class GridHandle {
 public:
  GridHandle() = default;
  explicit GridHandle(Grid* grid) : grid_(grid) {}
  GridHandle(GridHandle&& other) noexcept : grid_(other.grid_) { other.grid_ = nullptr; }
  GridHandle& operator=(GridHandle&& other) noexcept {
    std::swap(grid_, other.grid_);
    return *this;
  }
  GridHandle(const GridHandle&) = delete;
  GridHandle& operator=(const GridHandle&) = delete;
  ~GridHandle() {
    if (grid_) api().release(grid_);
  }
  explicit operator bool() const { return grid_ != nullptr; }
  const Grid& operator*() const { return *grid_; }

 private:
  Grid* grid_ = nullptr;
};

}  // namespace sealdec::openvdb_module
