#include "check/surface_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "sealdec/geometry.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"

namespace sealdec {
namespace detail {

FeatureSize featureSize(const TriMesh& mesh) {
  FeatureSize size;
  size.diagonal = boundingBox(mesh).diagonal();
  size.shortestEdge = std::numeric_limits<double>::infinity();
  for (const Triangle& t : mesh.faces)
    for (int k = 0; k < 3; ++k)
      size.shortestEdge = std::min(size.shortestEdge, norm(mesh.points[t[k]] - mesh.points[t[(k + 1) % 3]]));
  return size;
}

double contactTolerance(double diagonal) { return std::isfinite(diagonal) ? kTetGenTolerance * diagonal : 0; }

SurfaceDiagnosis diagnoseSurface(const TriMesh& mesh, bool stopAtFailure) {
  SurfaceDiagnosis d;
  auto fail = [&](ErrorCode code, std::string message) {
    if (!d.valid) return;
    d.valid = false;
    d.code = code;
    d.message = std::move(message);
  };
  auto note = [&](const std::string& problem) { d.problems += (d.problems.empty() ? "" : ", ") + problem; };

  const TopologyReport r = checkTopology(mesh);
  const std::string problems = r.problems();
  if (r.boundaryEdges) fail(ErrorCode::OpenMesh, "the mesh is not closed: " + problems);
  if (r.nonManifoldEdges || r.nonManifoldVertices)
    fail(ErrorCode::NonManifold, "the mesh is not manifold: " + problems);
  if (r.misorientedEdges) fail(ErrorCode::BadOrientation, "the mesh is not consistently oriented: " + problems);
  if (r.degenerateFaces || r.duplicateFaces) fail(ErrorCode::DegenerateFaces, "the mesh has bad faces: " + problems);
  d.problems = problems;
  if (stopAtFailure && !d.valid) return d;
  if (d.valid && signedVolume(mesh) <= 0) {
    fail(ErrorCode::BadOrientation, "the mesh is inside out (its faces point inwards: negative volume)");
    d.problems = "negative volume";
    d.onlyInsideOut = true;
  }
  if (stopAtFailure && !d.valid) return d;
  const FeatureSize size = featureSize(mesh);
  if (size.tooLarge()) {
    std::ostringstream msg;
    msg << "bounding-box diagonal " << size.diagonal;
    fail(ErrorCode::DegenerateFaces,
         "the mesh is too large for double precision: " + msg.str() +
             " (its volume and intersection tests need a diagonal below 1e75; scale it down)");
    note(msg.str());
    d.onlyInsideOut = false;
  } else if (size.tooSmall()) {
    std::ostringstream msg;
    msg << "shortest edge " << size.shortestEdge << ", bounding-box diagonal " << size.diagonal;
    fail(ErrorCode::DegenerateFaces,
         "the mesh has features too small for its size: " + msg.str() + " (TetGen needs a ratio above 1e-8)");
    note(msg.str());
    d.onlyInsideOut = false;
  }
  if (stopAtFailure && !d.valid) return d;
  SelfIntersectOptions siOptions;
  siOptions.maxPairs = 0;
  siOptions.contactTolerance = contactTolerance(size.diagonal);
  const SelfIntersectionReport si = findSelfIntersections(mesh, siOptions);
  const std::size_t crossing = si.numPairs - si.nearPairs;
  d.intersectingPairs = crossing;
  if (si.intersects()) {
    std::ostringstream msg;
    if (crossing) msg << crossing << " pairs of faces cross, ";
    if (si.nearPairs) msg << si.nearPairs << " pairs of faces closer than TetGen's tolerance, ";
    msg << si.faces.size() << " faces involved";
    if (crossing)
      fail(ErrorCode::SelfIntersecting, "the mesh intersects itself: " + msg.str());
    else
      fail(ErrorCode::DegenerateFaces,
           "the mesh has faces too close for its size: " + msg.str() + " (TetGen takes them for touching)");
    note(msg.str());
    d.onlyInsideOut = false;
  }
  if (d.valid) d.problems.clear();
  return d;
}

std::uint64_t surfaceFingerprint(const TriMesh& surface) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  const std::uint64_t sizes[2] = {surface.points.size(), surface.faces.size()};
  mix(sizes, sizeof sizes);
  mix(surface.points.data(), surface.points.size() * sizeof(Vec3));
  mix(surface.faces.data(), surface.faces.size() * sizeof(Triangle));
  return h;
}

}  // namespace detail

bool CheckedSurface::matches(const TriMesh& surface) const {
  return detail::surfaceFingerprint(surface) == fingerprint_;
}

CheckedSurface checkSurface(const TriMesh& surface) {
  for (const Vec3& p : surface.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(ErrorCode::InvalidArgument, "the mesh has non-finite coordinates");
  if (surface.faces.empty()) throw Error(ErrorCode::OpenMesh, "the mesh has no faces");
  // The first failure is all checkSurface() reports: the costly self-intersection test
  // runs only on a mesh that passed the rest.
  const detail::SurfaceDiagnosis d = detail::diagnoseSurface(surface, true);
  if (!d.valid) throw Error(d.code, d.message);
  return detail::CheckedSurfaceIssuer::issue(surface);
}

}  // namespace sealdec
