// decompose()'s check of its own result (verifyParts in sealdec/verify.h): every part a
// closed solid, and the parts' volumes adding up to the surface's within rounding.

#include <cmath>
#include <limits>
#include <sstream>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/topology.h"
#include "sealdec/verify.h"

namespace sealdec {
namespace {

/// Σ |a − o| · |b − o| · |c − o| / 6 over the faces, o the centre of the corners they use (the
/// origin signedVolume takes): each face's term of the signed volume is at most this large,
/// so its rounding error is a few ulps of it.
double volumeTermBound(const TriMesh& mesh) {
  Box box;
  for (const Triangle& t : mesh.faces)
    for (Index v : t) box.extend(mesh.points[v]);
  const Vec3 o = box.empty() ? Vec3{} : (box.lo + box.hi) * 0.5;
  double sum = 0;
  for (const Triangle& t : mesh.faces)
    sum += norm(mesh.points[t[0]] - o) * norm(mesh.points[t[1]] - o) * norm(mesh.points[t[2]] - o) / 6;
  return sum;
}

}  // namespace

PartsVerdict checkParts(const TriMesh& surface, const Decomposition& d) {
  PartsVerdict v;
  auto fail = [&v](const std::string& line) {
    if (v.failure.empty()) v.failure = line;
  };
  if (d.parts.empty()) fail("the decomposition has no parts");
  v.surfaceVolume = signedVolume(surface);
  double bound = volumeTermBound(surface);
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const TriMesh& mesh = d.parts[p].mesh;
    const TopologyReport r = checkTopology(mesh);
    if (!r.isClosedSolid()) fail("part " + std::to_string(p) + " is not a closed solid: " + r.problems());
    const double volume = signedVolume(mesh);
    if (!(volume > 0)) {
      std::ostringstream msg;
      msg << "part " << p << " has volume " << volume << " (it should be positive)";
      fail(msg.str());
    }
    v.partsVolume += volume;
    bound += volumeTermBound(mesh);
  }
  // Input faces keep their coordinates in the parts and a cut face is shared, reversed, by
  // the two parts on either side, with the same corners: in exact arithmetic the parts'
  // volumes add up to the surface's exactly. What is left is the rounding of each face's
  // term of the divergence theorem (a determinant of three differences, a few ulps of the
  // term's bound) and of the compensated sums: 16 ulps of the terms' bounds covers both.
  v.tolerance = 16 * std::numeric_limits<double>::epsilon() * bound;
  v.volumeError = std::abs(v.partsVolume - v.surfaceVolume);
  if (!(v.volumeError <= v.tolerance)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "the parts' volumes add up to " << v.partsVolume << ", the surface's is " << v.surfaceVolume
        << " (difference " << v.volumeError << ", tolerance " << v.tolerance << ")";
    fail(msg.str());
  }
  v.ok = v.failure.empty();
  return v;
}

void verifyParts(const TriMesh& surface, const Decomposition& d) {
  const PartsVerdict v = checkParts(surface, d);
  if (!v.ok) throw Error(ErrorCode::Internal, "the decomposition fails its own check: " + v.failure);
}

}  // namespace sealdec
