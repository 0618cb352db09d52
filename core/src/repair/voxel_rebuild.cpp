// The voxel rebuild: the input as a narrow-band level set (the OpenVDB module), its zero
// isosurface meshed, projected back onto the input and verified, over lattice shifts and
// refinements until a valid solid within the volume limit comes out.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "openvdb/openvdb_api.h"
#include "repair/repair_steps.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"
#include "util/compaction.h"
#include "util/csr.h"

namespace sealdec {

using openvdb_module::latticeShift;

namespace {

/// The zero level set of the closed mesh's narrow-band level set, as an outward triangle mesh
/// in the input's coordinates. `centre` is subtracted before converting to single precision.
TriMesh rebuildOnLattice(const TriMesh& closed, Vec3 centre, double voxel, Vec3 shift) {
  std::vector<std::array<float, 3>> points;
  points.reserve(closed.points.size());
  for (const Vec3& p : closed.points) {
    const Vec3 q = p - centre;
    points.push_back({static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)});
  }
  const openvdb_module::Isosurface surface =
      openvdb_module::api().rebuildLevelSet(points, closed.faces, voxel, shift, /*halfWidth=*/3.0f);
  return finishIsosurface(openvdb_module::triangulate(surface, centre), centre);
}

}  // namespace

TriMesh finishIsosurface(TriMesh mesh, Vec3 centre) {
  // Drop bubbles: components far below the voxel scale (a ten-thousandth of the volume)
  // are artefacts of the level set, not parts of the solid, and no decomposition of
  // them could be checked.
  {
    const EdgeTable edges = buildEdgeTable(mesh);
    Index count = 0;
    const std::vector<Index> component = faceComponents(mesh, edges, &count);
    if (count > 1) {
      std::vector<double> volume(count, 0.0);
      double total = 0;
      for (Index f = 0; f < mesh.numFaces(); ++f) {
        const Triangle& t = mesh.faces[f];
        const double v = tetVolume(centre, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
        volume[component[f]] += v;
        total += v;
      }
      std::vector<Triangle> kept;
      kept.reserve(mesh.faces.size());
      for (Index f = 0; f < mesh.numFaces(); ++f)
        if (std::abs(volume[component[f]]) >= 1e-4 * std::abs(total)) kept.push_back(mesh.faces[f]);
      mesh.faces = std::move(kept);
    }
  }
  // Unused points dropped; orientation from the sign of the enclosed volume, whatever
  // OpenVDB's winding convention.
  TriMesh compact = compactMesh(mesh.points, mesh.faces);
  orientOutward(compact);
  return compact;
}

namespace {

/// Moves each vertex of `mesh` onto the nearest point of `input` when that point is within
/// `maxMove`, the input face there faces the same way as the vertex (so vertices are not
/// pulled onto faces inside the solid, where the input overlaps itself), and every face around
/// the vertex keeps its orientation within 60° of the meshed one and at least a tenth of its
/// area. `only`, when not empty, restricts the moves to the vertices it flags.
void projectOntoInput(TriMesh& mesh, const TriMesh& original, const TriangleTree& tree, const TriMesh& input,
                      double maxMove, const std::vector<char>& only) {
  const Csr around = facesAroundVertices(mesh.numVertices(), mesh.faces);
  const std::vector<Index>& offsets = around.start;
  const std::vector<Index>& incident = around.items;
  std::vector<Vec3> originalCross(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f) originalCross[f] = faceCross(original, f);
  for (Index v = 0; v < mesh.numVertices(); ++v) {
    if (!only.empty() && !only[v]) continue;
    Vec3 normal;
    for (Index i = offsets[v]; i < offsets[v + 1]; ++i) normal += originalCross[incident[i]];
    normal = normalized(normal);
    const auto [target, face] = tree.closest(original.points[v]);
    if (face == kInvalid || norm(target - original.points[v]) > maxMove) continue;
    if (dot(faceNormal(input, face), normal) < 0.5) continue;
    const Vec3 before = mesh.points[v];
    mesh.points[v] = target;
    bool ok = true;
    for (Index i = offsets[v]; i < offsets[v + 1] && ok; ++i) {
      const Index f = incident[i];
      const Vec3 c = faceCross(mesh, f), c0 = originalCross[f];
      const double n0 = norm(c0), n1 = norm(c);
      ok = n1 >= 0.1 * n0 && dot(c, c0) >= 0.5 * n0 * n1;
    }
    if (!ok) mesh.points[v] = before;
  }
}

/// Projection, then repairs of what it spoiled: vertices of faces it made intersect go back
/// to where volumeToMesh put them, a few rounds; the unprojected mesh if that does not do.
/// Returns false when even the unprojected mesh intersects itself.
bool projectAndVerify(TriMesh& mesh, const TriangleTree& tree, const TriMesh& input, double voxel, bool project) {
  if (!project) return !selfIntersects(mesh);
  const TriMesh original = mesh;
  projectOntoInput(mesh, original, tree, input, 0.75 * voxel, {});
  for (int round = 0; round < 4; ++round) {
    std::vector<Index> bad;
    if (!selfIntersects(mesh, &bad) && checkTopology(mesh).degenerateFaces == 0) return true;
    // Revert the vertices of the offending faces and of their neighbours.
    std::vector<char> revert(mesh.numVertices(), 0);
    for (Index f : bad)
      for (Index v : mesh.faces[f]) revert[v] = 1;
    std::vector<char> grown = revert;
    for (const Triangle& t : mesh.faces)
      if (revert[t[0]] || revert[t[1]] || revert[t[2]])
        for (Index v : t) grown[v] = 1;
    for (Index v = 0; v < mesh.numVertices(); ++v)
      if (grown[v]) mesh.points[v] = original.points[v];
  }
  mesh = original;
  return !selfIntersects(mesh);
}

}  // namespace

bool isValidSolid(const TriMesh& mesh) {
  if (mesh.faces.empty()) return false;
  const TopologyReport r = checkTopology(mesh);
  return r.isClosedSolid() && signedVolume(mesh) > 0 && !detail::featureSize(mesh).tooSmall();
}

bool selfIntersects(const TriMesh& mesh, std::vector<Index>* faces) {
  SelfIntersectOptions o;
  o.maxPairs = 0;
  o.contactTolerance = detail::contactTolerance(boundingBox(mesh).diagonal());
  o.stopAtFirst = faces == nullptr;
  SelfIntersectionReport r = findSelfIntersections(mesh, o);
  if (faces) *faces = std::move(r.faces);
  return r.intersects();
}

void rebuildByVoxels(const TriMesh& input, const TriMesh& closed, const detail::SurfaceDiagnosis& diagnosis,
                     const RepairOptions& options, RepairedSurface& result) {
  const Box bounds = boundingBox(closed);
  const Vec3 size = bounds.size();
  const double extent = std::max({size.x, size.y, size.z});
  if (!(extent > 0)) throw Error(ErrorCode::OpenMesh, "the mesh encloses no volume (it is flat)");
  const Vec3 centre = (bounds.lo + bounds.hi) * 0.5;

  double voxel = options.voxelSize;
  if (voxel == 0) {
    const double area = surfaceArea(input);
    // A surface crosses about (|n_x| + |n_y| + |n_z|) · area / h² voxel faces, 1.5 · area / h²
    // on average over orientations, and each crossed voxel face gives two triangles.
    voxel = std::sqrt(3 * area / (options.facesPerInputFace * input.numFaces()));
    voxel = std::min(voxel, extent / options.minVoxelsAcross);
    voxel = std::max(voxel, extent / 2048);  // a hard cap on the lattice
  }

  const TriangleTree tree(closed);
  constexpr int kShifts = 4;
  // The closed input's signed volume is the solid's only where nothing overlaps: not where
  // the input crosses itself, nor where a fan closing a hole crosses the input (a piece that
  // reaches into the hole, which then counts twice).
  const bool volumeIsReference = result.inputVolume > 0 && !selfIntersects(closed);
  bool found = false;
  for (int refinement = 0; refinement <= options.maxRefinements; ++refinement) {
    const double h = voxel / std::pow(1.5, refinement);
    bool valid = false;
    TriMesh mesh;
    for (int shift = 0; shift < kShifts && !valid; ++shift) {
      ++result.attempts;
      try {
        mesh = rebuildOnLattice(closed, centre, h, latticeShift(shift, h));
      } catch (const Error&) {
        throw;  // the module missing, or a cancellation: not the lattice's fault
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception&) {
        continue;  // OpenVDB refusing the lattice (a voxel too small for single precision)
      }
      if (!isValidSolid(mesh)) continue;
      valid = projectAndVerify(mesh, tree, closed, h, options.projectToInput) && isValidSolid(mesh);
    }
    if (!valid) continue;
    const double volume = signedVolume(mesh);
    const double change = result.inputVolume > 0 ? (volume - result.inputVolume) / result.inputVolume : 0;
    if (!found || std::abs(change) < std::abs(result.volumeChange) || !volumeIsReference) {
      result.mesh = std::move(mesh);
      result.volumeChange = change;
      result.voxelSize = h;
      found = true;
    }
    if (!volumeIsReference || std::abs(change) <= options.maxVolumeChange) break;
  }
  // The input's own problem is what the caller is told when its repair fails: a sound input
  // (rebuilt under RepairMode::Always) that no lattice can mesh is the rebuild's failure.
  const ErrorCode failure = diagnosis.valid ? ErrorCode::Internal : diagnosis.code;
  const std::string what = diagnosis.valid ? "repair: " : diagnosis.message + "; it cannot be repaired: ";
  if (!found)
    throw Error(failure, what + "no lattice gave a closed, manifold, non-self-intersecting surface (" +
                             std::to_string(result.attempts) + " attempts)");
  if (volumeOutOfLimits(result.volumeChange, volumeIsReference, options)) {
    std::ostringstream msg;
    if (volumeIsReference)
      msg << what << "the voxel rebuild changed the volume by " << std::showpos << 100 * result.volumeChange
          << std::noshowpos << "%, beyond the limit of " << 100 * options.maxVolumeChange << "%";
    else
      msg << what << "the voxel rebuild changed the volume by a factor of " << 1 + result.volumeChange
          << ", beyond the factor of " << kOverlapFactor
          << " allowed where the input or its hole fills intersect themselves";
    throw Error(failure, msg.str());
  }
}

}  // namespace sealdec
