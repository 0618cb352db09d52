// libsealdec_openvdb.so: every OpenVDB call sealdec makes, behind the plain table of
// core/src/openvdb/openvdb_api.h. Core loads it with dlopen when a built-in shape, a voxel repair
// or a voxel check first needs it, so that programs which never do are spared loading
// OpenVDB. Its own functions have internal linkage; core reaches them through the table
// sealdec_openvdb_api returns.

#include <mutex>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "openvdb/openvdb_api.h"

namespace sealdec::openvdb_module {

struct Grid {
  openvdb::FloatGrid::Ptr grid;
};

namespace {

void initialize() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr lattice(double voxel, const Vec3& shift) {
  auto transform = openvdb::math::Transform::createLinearTransform(voxel);
  transform->postTranslate(openvdb::Vec3d(shift.x, shift.y, shift.z));
  return transform;
}

Isosurface mesh(const openvdb::FloatGrid& grid) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, triangles, quads, /*isovalue=*/0.0, /*adaptivity=*/0.0);
  Isosurface surface;
  surface.points.reserve(points.size());
  for (const auto& p : points) surface.points.push_back({p.x(), p.y(), p.z()});
  surface.triangles.reserve(triangles.size());
  for (const auto& t : triangles) surface.triangles.push_back({t[0], t[1], t[2]});
  surface.quads.reserve(quads.size());
  for (const auto& q : quads) surface.quads.push_back({q[0], q[1], q[2], q[3]});
  return surface;
}

Isosurface meshSampledLevelSet(const std::vector<SampleBlock>& blocks, double voxel, const Vec3& shift, float band) {
  initialize();
  auto grid = openvdb::FloatGrid::create(band);
  grid->setTransform(lattice(voxel, shift));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto accessor = grid->getAccessor();
  for (const SampleBlock& block : blocks) {
    const auto [bi, bj, bk] = block.origin;
    for (int n = 0; n < 512; ++n) {
      const openvdb::Coord ijk(bi + (n >> 6), bj + ((n >> 3) & 7), bk + (n & 7));
      const float value = block.values[n];
      if (std::abs(value) < band)
        accessor.setValueOn(ijk, value);
      else
        accessor.setValueOff(ijk, value);
    }
  }
  openvdb::tools::signedFloodFill(grid->tree());
  return mesh(*grid);
}

Isosurface rebuildLevelSet(const std::vector<std::array<float, 3>>& points,
                           const std::vector<std::array<Index, 3>>& triangles, double voxel, const Vec3& shift,
                           float halfWidth) {
  initialize();
  std::vector<openvdb::Vec3s> vdbPoints;
  vdbPoints.reserve(points.size());
  for (const auto& p : points) vdbPoints.emplace_back(p[0], p[1], p[2]);
  std::vector<openvdb::Vec3I> vdbTriangles;
  vdbTriangles.reserve(triangles.size());
  for (const auto& t : triangles) vdbTriangles.emplace_back(t[0], t[1], t[2]);
  const auto grid =
      openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*lattice(voxel, shift), vdbPoints, vdbTriangles, halfWidth);
  return mesh(*grid);
}

/// A TriMesh as OpenVDB's MeshDataAdapter: index-space points in double precision,
/// (p − origin) / h, so that meshes far from the world origin keep their precision.
class IndexSpaceMesh {
 public:
  IndexSpaceMesh(const TriMesh& mesh, Vec3 origin, double voxel) : mesh_(mesh), origin_(origin), inv_(1.0 / voxel) {}
  size_t polygonCount() const { return mesh_.faces.size(); }
  size_t pointCount() const { return mesh_.points.size(); }
  size_t vertexCount(size_t) const { return 3; }
  void getIndexSpacePoint(size_t face, size_t corner, openvdb::Vec3d& pos) const {
    const Vec3 p = (mesh_.points[mesh_.faces[face][corner]] - origin_) * inv_;
    pos = openvdb::Vec3d(p.x, p.y, p.z);
  }

 private:
  const TriMesh& mesh_;
  Vec3 origin_;
  double inv_;
};

Grid* levelSet(const TriMesh& mesh, const Vec3& origin, double voxel, float halfWidth) {
  initialize();
  const IndexSpaceMesh adapter(mesh, origin, voxel);
  auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *lattice(voxel, origin), halfWidth, halfWidth);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return new Grid{std::move(grid)};
}

void release(Grid* grid) { delete grid; }
Grid* copy(const Grid& grid) { return new Grid{grid.grid->deepCopy()}; }
Grid* intersection(const Grid& a, const Grid& b) {
  return new Grid{openvdb::tools::csgIntersectionCopy(*a.grid, *b.grid)};
}
Grid* unite(const Grid& a, const Grid& b) { return new Grid{openvdb::tools::csgUnionCopy(*a.grid, *b.grid)}; }
Grid* difference(const Grid& a, const Grid& b) { return new Grid{openvdb::tools::csgDifferenceCopy(*a.grid, *b.grid)}; }

std::uint64_t voxelsBelow(const Grid& grid, float threshold) {
  std::uint64_t count = 0;
  for (auto it = grid.grid->tree().cbeginValueAll(); it; ++it)
    if (*it < threshold) count += it.getVoxelCount();
  return count;
}

double volume(const Grid& grid) {
  if (grid.grid->tree().activeVoxelCount() == 0) return 0;
  return openvdb::tools::levelSetVolume(*grid.grid);
}

void forEachBelow(const Grid& grid, float threshold, void (*visit)(void* context, const int* lo, const int* hi),
                  void* context) {
  for (auto it = grid.grid->tree().cbeginValueAll(); it; ++it) {
    if (!(*it < threshold)) continue;
    openvdb::CoordBBox box;
    it.getBoundingBox(box);
    const int lo[3] = {box.min()[0], box.min()[1], box.min()[2]};
    const int hi[3] = {box.max()[0], box.max()[1], box.max()[2]};
    visit(context, lo, hi);
  }
}

constexpr Api kApi{kApiVersion,  sizeof(Api), meshSampledLevelSet, rebuildLevelSet, levelSet, release,     copy,
                   intersection, unite,       difference,          voxelsBelow,     volume,   forEachBelow};

}  // namespace
}  // namespace sealdec::openvdb_module

extern "C" const sealdec::openvdb_module::Api* sealdec_openvdb_api() { return &sealdec::openvdb_module::kApi; }
