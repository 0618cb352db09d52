// repairSurface: the diagnosis of the input, then the repair it calls for (a flip, the local
// repair, the voxel rebuild or thickening) and the maps between input and repaired faces.

#include "sealdec/surface_repair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "repair/repair_steps.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "util/spatial_tree.h"
#include "util/timing.h"

namespace sealdec {

void validateIndices(const TriMesh& mesh, const char* what) {
  for (const Vec3& p : mesh.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(ErrorCode::InvalidArgument, std::string(what) + " has non-finite coordinates");
  const Index nv = mesh.numVertices();
  for (const Triangle& t : mesh.faces)
    for (Index v : t)
      if (v >= nv)
        throw Error(ErrorCode::InvalidArgument,
                    std::string(what) + " has a face referring to missing vertex " + std::to_string(v));
}

namespace {

/// Sets every kInvalid entry of `map` (one per face of `from`) to the face of `to` whose
/// centroid is nearest (ties to the lower index): a k-d tree over `to`'s centroids, built
/// only when some entry is missing.
void fillNearest(const TriMesh& from, const TriMesh& to, std::vector<Index>& map) {
  if (std::find(map.begin(), map.end(), kInvalid) == map.end()) return;
  std::vector<Vec3> centroids(to.numFaces());
  for (Index f = 0; f < to.numFaces(); ++f) centroids[f] = faceCentroid(to, f);
  const PointTree tree(std::move(centroids));
  for (Index f = 0; f < from.numFaces(); ++f)
    if (map[f] == kInvalid) map[f] = tree.nearest(faceCentroid(from, f));
}

/// Refuses what no repair should turn into a solid: a double-sided (zero-thickness) surface
/// and a surface whose holes would make up more of the closed surface than the limit.
void refuseNonSolid(const SurfaceOpenness& o, const RepairOptions& options) {
  std::ostringstream msg;
  msg.precision(3);
  if (o.twinnedFraction() > options.maxTwinnedFraction) {
    msg << "the mesh is a double-sided (zero-thickness) surface, not a solid: " << o.twinnedFaces << " of " << o.faces
        << " faces (" << 100 * o.twinnedFraction() << "%, above the limit of " << 100 * options.maxTwinnedFraction
        << "%) have a twin on the same corners facing the other way, so it encloses no volume; "
           "repair mode 'thicken' (--repair thicken) rebuilds it as a thin solid";
    throw Error(ErrorCode::DegenerateFaces, msg.str());
  }
  if (o.holeAreaFraction() > options.maxHoleAreaFraction) {
    msg << "the mesh is an open surface, not a solid: closing its " << o.holes << (o.holes == 1 ? " hole" : " holes")
        << " (" << o.boundaryEdges << " boundary edges) would invent " << 100 * o.holeAreaFraction()
        << "% of the closed surface's area, above the limit of " << 100 * options.maxHoleAreaFraction << "%";
    throw Error(ErrorCode::OpenMesh, msg.str());
  }
}

}  // namespace

bool volumeOutOfLimits(double change, bool volumeIsReference, const RepairOptions& options) {
  if (!std::isfinite(change)) return true;
  if (volumeIsReference) return std::abs(change) > options.maxVolumeChange;
  return 1 + change > kOverlapFactor || 1 + change < 1 / kOverlapFactor;
}

const char* toString(RepairMode mode) {
  switch (mode) {
    case RepairMode::Never:
      return "never";
    case RepairMode::Auto:
      return "auto";
    case RepairMode::Always:
      return "always";
    case RepairMode::Thicken:
      return "thicken";
  }
  return "?";
}

const char* toString(RepairMethod method) {
  switch (method) {
    case RepairMethod::None:
      return "none";
    case RepairMethod::Flipped:
      return "flipped";
    case RepairMethod::Local:
      return "local";
    case RepairMethod::Voxel:
      return "voxel";
    case RepairMethod::Thickened:
      return "thickened";
  }
  return "?";
}

namespace {

void checkRepairOptions(const RepairOptions& options) {
  if (!(options.voxelSize >= 0) || !std::isfinite(options.voxelSize))
    throw Error(ErrorCode::InvalidArgument, "repair: the voxel size must be positive (or 0 to choose it)");
  if (!(options.facesPerInputFace > 0) || !std::isfinite(options.facesPerInputFace))
    throw Error(ErrorCode::InvalidArgument, "repair: facesPerInputFace must be positive");
  if (!(options.thickness >= 0) || !std::isfinite(options.thickness))
    throw Error(ErrorCode::InvalidArgument, "repair: the thickness must be positive (or 0 to choose it)");
  if (options.minVoxelsAcross < 1 || options.maxRefinements < 0 || !(options.maxVolumeChange >= 0))
    throw Error(ErrorCode::InvalidArgument,
                "repair: minVoxelsAcross must be ≥ 1, maxRefinements and maxVolumeChange ≥ 0");
}

/// The local repair (RepairMode::Auto), into `result` when it gives a solid within the
/// volume limit; otherwise false, with why in result.localFailure.
bool tryLocalRepair(const TriMesh& input, const RepairOptions& options, RepairedSurface& result) {
  LocalRepair local = repairLocally(input, options.local);
  if (local.ok) {
    const double change =
        result.inputVolume > 0 ? (signedVolume(local.mesh) - result.inputVolume) / result.inputVolume : 0;
    if (result.inputVolume > 0 && std::abs(change) <= options.maxVolumeChange) {
      // Dropped input faces go to their nearest output face, fill faces to their nearest
      // input face.
      fillNearest(input, local.mesh, local.inputToSurface);
      fillNearest(local.mesh, input, local.surfaceToInput);
      result.mesh = std::move(local.mesh);
      result.inputToSurface = std::move(local.inputToSurface);
      result.surfaceToInput = std::move(local.surfaceToInput);
      result.rebuilt = true;
      result.method = RepairMethod::Local;
      result.facesTouched = local.facesTouched;
      result.facesAdded = local.facesAdded;
      result.holesFilled = local.holesFilled;
      result.verticesMerged = local.verticesMerged;
      result.volumeChange = change;
      return true;
    }
    std::ostringstream msg;
    msg << "the volume would change by " << 100 * change << "%, above the limit of " << 100 * options.maxVolumeChange
        << "%";
    local.failure = msg.str();
  }
  result.localFailure = std::move(local.failure);
  return false;
}

}  // namespace

RepairedSurface repairSurface(const TriMesh& input, const RepairOptions& options) {
  checkRepairOptions(options);
  validateIndices(input, "the mesh");
  if (input.faces.empty()) throw Error(ErrorCode::OpenMesh, "the mesh has no faces");

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return secondsSince(start); };
  RepairedSurface result;
  const detail::SurfaceDiagnosis diagnosis = detail::diagnoseSurface(input);
  result.checkSeconds = elapsed();
  result.inputProblems = diagnosis.problems;
  result.inputIntersectingPairs = diagnosis.intersectingPairs;
  if (options.mode == RepairMode::Never && !diagnosis.valid) throw Error(diagnosis.code, diagnosis.message);
  if (options.mode != RepairMode::Always && diagnosis.valid) {
    result.mesh = input;
    result.checked = detail::CheckedSurfaceIssuer::issue(input);
    return result;
  }
  if ((options.mode == RepairMode::Auto || options.mode == RepairMode::Thicken) && diagnosis.onlyInsideOut) {
    result.mesh = input;
    for (Triangle& t : result.mesh.faces) std::swap(t[1], t[2]);
    result.inputVolume = -signedVolume(input);
    result.rebuilt = true;
    result.method = RepairMethod::Flipped;
    result.facesTouched = input.numFaces();
    result.seconds = elapsed();
    return result;
  }

  if (options.mode == RepairMode::Thicken && !detail::featureSize(input).tooLarge()) {
    thicken(input, diagnosis, options, result);
    result.seconds = elapsed();
    return result;
  }
  if (detail::featureSize(input).tooLarge())
    throw Error(ErrorCode::DegenerateFaces, "the mesh is too large for double precision (bounding-box diagonal " +
                                                std::to_string(boundingBox(input).diagonal()) +
                                                ", the limit 1e75) and cannot be repaired; scale it down");
  refuseNonSolid(measureOpenness(input), options);
  // Duplicates and misoriented faces are dropped by the local repair but would make the fans'
  // volume count some of the solid twice or with the wrong sign: the rebuild starts from the
  // input without them.
  const TriMesh closed = closeHoles(withoutDuplicatesOriented(input));
  result.inputVolume = std::abs(signedVolume(closed));
  if (!(result.inputVolume > 0))
    throw Error(diagnosis.valid ? ErrorCode::OpenMesh : diagnosis.code,
                (diagnosis.valid ? std::string("the mesh") : diagnosis.message + "; it") +
                    " encloses no volume (its signed volume, holes closed, is 0) and cannot be repaired");
  if (options.mode == RepairMode::Auto && options.tryLocal && tryLocalRepair(input, options, result)) {
    result.seconds = elapsed();
    return result;
  }

  rebuildByVoxels(input, closed, diagnosis, options, result);
  result.rebuilt = true;
  result.method = RepairMethod::Voxel;
  result.facesTouched = input.numFaces();
  result.facesAdded = result.mesh.numFaces();
  result.inputToSurface = mapFacesToNearest(input, result.mesh);
  result.surfaceToInput = mapFacesToNearest(result.mesh, input);
  result.seconds = elapsed();
  return result;
}

std::vector<Index> mapFacesToNearest(const TriMesh& input, const TriMesh& rebuilt) {
  validateIndices(input, "the input mesh");
  validateIndices(rebuilt, "the rebuilt mesh");
  if (rebuilt.faces.empty())
    throw Error(ErrorCode::InvalidArgument, "mapFacesToNearest: the rebuilt mesh has no faces");
  std::vector<Index> map(input.numFaces(), kInvalid);
  fillNearest(input, rebuilt, map);
  return map;
}

}  // namespace sealdec
