// Thickening: the solid of the points within half the thickness of the surface, for an open
// or double-sided input (RepairMode::Thicken).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "openvdb/openvdb_api.h"
#include "repair/repair_steps.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"

namespace sealdec {
namespace {

using openvdb_module::latticeShift;

/// The unsigned distance to the surface `tree` holds, less `half`, sampled on the lattice of
/// spacing `voxel` around `centre` (shifted by `shift`) in 8³ blocks aligned with OpenVDB's
/// leaf nodes, and its zero isosurface in the input's coordinates. The distance less `half` is
/// 1-Lipschitz, so a block whose centre is farther from the zero set than the band plus the
/// block's half-diagonal holds no band voxel and is skipped (the module's flood fill signs it).
TriMesh thickenOnLattice(const TriangleTree& tree, const Box& bounds, Vec3 centre, double half, double voxel,
                         Vec3 shift) {
  constexpr int kHalfWidth = 3;
  const double band = kHalfWidth * voxel;
  int lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = static_cast<int>(std::floor((bounds.lo[i] - centre[i] - half - shift[i]) / voxel)) - kHalfWidth - 2;
    hi[i] = static_cast<int>(std::ceil((bounds.hi[i] - centre[i] + half - shift[i]) / voxel)) + kHalfWidth + 2;
    lo[i] = static_cast<int>(std::floor(lo[i] / 8.0)) * 8;
  }
  const double skipDistance = band + 3.5 * std::sqrt(3.0) * voxel;
  auto at = [&](int i, int j, int k) { return Vec3{i * voxel + shift.x, j * voxel + shift.y, k * voxel + shift.z}; };
  auto distance = [&](Vec3 relative) {
    const Vec3 p = centre + relative;
    return norm(tree.closest(p).first - p) - half;
  };
  std::vector<openvdb_module::SampleBlock> blocks;
  openvdb_module::SampleBlock block;
  for (int bi = lo[0]; bi <= hi[0]; bi += 8)
    for (int bj = lo[1]; bj <= hi[1]; bj += 8)
      for (int bk = lo[2]; bk <= hi[2]; bk += 8) {
        if (std::abs(distance(at(bi, bj, bk) + Vec3{3.5, 3.5, 3.5} * voxel)) > skipDistance) continue;
        bool anyInBand = false;
        for (int n = 0; n < 512; ++n) {
          const double d = distance(at(bi + (n >> 6), bj + ((n >> 3) & 7), bk + (n & 7)));
          anyInBand |= std::abs(d) < band;
          block.values[n] = static_cast<float>(std::clamp(d, -band, band));
        }
        if (!anyInBand) continue;
        block.origin = {bi, bj, bk};
        blocks.push_back(block);
      }
  const openvdb_module::Isosurface surface =
      openvdb_module::api().meshSampledLevelSet(blocks, voxel, shift, static_cast<float>(band));
  return finishIsosurface(openvdb_module::triangulate(surface, centre), centre);
}

}  // namespace

void thicken(const TriMesh& input, const detail::SurfaceDiagnosis& diagnosis, const RepairOptions& options,
             RepairedSurface& result) {
  const Box bounds = boundingBox(input);
  const double diagonal = bounds.diagonal();
  if (!(diagonal > 0)) throw Error(diagnosis.code, diagnosis.message + "; it is a point and cannot be thickened");
  const double thickness = options.thickness > 0 ? options.thickness : kDefaultThicknessFraction * diagonal;
  const double finest = diagonal / 1024;  // a cap on the lattice: about 1024 voxels across
  const double voxel = options.voxelSize > 0 ? options.voxelSize : std::max(thickness / 2.5, finest);
  if (thickness < 2 * voxel) {
    std::ostringstream msg;
    msg << "repair: a thickness of " << thickness << " is below two voxels (" << 2 * voxel
        << "); give a larger thickness or a smaller voxel";
    throw Error(ErrorCode::InvalidArgument, msg.str());
  }
  const Vec3 centre = (bounds.lo + bounds.hi) * 0.5;
  const TriangleTree tree(input);
  constexpr int kShifts = 4;
  bool found = false;
  for (int shift = 0; shift < kShifts && !found; ++shift) {
    ++result.attempts;
    result.mesh = thickenOnLattice(tree, bounds, centre, thickness / 2, voxel, latticeShift(shift, voxel));
    found = isValidSolid(result.mesh) && !selfIntersects(result.mesh);
  }
  if (!found)
    throw Error(diagnosis.code, diagnosis.message +
                                    "; it cannot be thickened: no lattice gave a closed, manifold, "
                                    "non-self-intersecting surface (" +
                                    std::to_string(result.attempts) + " attempts)");
  // The reference: the surface's area (each side of a double-sided surface counted once)
  // times the thickness, which the shell's rims and folds move by a fraction only.
  const SurfaceOpenness o = measureOpenness(input);
  result.inputVolume = o.surfaceArea * (1 - 0.5 * o.twinnedFraction()) * thickness;
  result.volumeChange = signedVolume(result.mesh) / result.inputVolume - 1;
  if (volumeOutOfLimits(result.volumeChange, /*volumeIsReference=*/false, options)) {
    std::ostringstream msg;
    msg << diagnosis.message << "; it cannot be thickened: the shell's volume is " << 1 + result.volumeChange
        << " times the surface's area times the thickness, beyond the factor of 2 allowed";
    throw Error(diagnosis.code, msg.str());
  }
  result.rebuilt = true;
  result.method = RepairMethod::Thickened;
  result.thickness = thickness;
  result.voxelSize = voxel;
  result.facesTouched = input.numFaces();
  result.facesAdded = result.mesh.numFaces();
  result.inputToSurface = mapFacesToNearest(input, result.mesh);
  result.surfaceToInput = mapFacesToNearest(result.mesh, input);
}

}  // namespace sealdec
