#pragma once
// What each fuzz target does with one input, shared by the libFuzzer entry points
// (tests/fuzz/fuzz_*.cpp) and the regression test (tests/fuzz_regression_test.cpp), so a
// saved input is replayed exactly as the fuzzer ran it.
//
// Contract checked: every input either succeeds or throws sealdec::Error (for decompose, not
// ErrorCode::Internal, which is a bug whatever the input). A successful
// result must keep the documented invariants (checked below); a violation throws
// Violation, which is not a sealdec::Error, so the fuzzer aborts on it and the regression
// test fails. Crashes, sanitizer reports, leaks and hangs are the fuzzer's to catch.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/local_repair.h"
#include "sealdec/mesh_io.h"
#include "sealdec/seg_io.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"

namespace sealdec::fuzz {

/// A broken invariant on an accepted input: a bug, whatever the input.
struct Violation : std::logic_error {
  using std::logic_error::logic_error;
};

inline void require(bool ok, const std::string& what) {
  if (!ok) throw Violation(what);
}

/// What every reader promises of a mesh it returns.
inline void checkMesh(const TriMesh& m) {
  require(!m.faces.empty(), "a mesh with no faces was accepted");
  for (const Vec3& p : m.points)
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z),
            "a NaN or infinite coordinate was accepted");
  for (const Triangle& t : m.faces)
    for (Index v : t) require(v < m.numVertices(), "a face index out of range was accepted");
}

inline bool sameMesh(const TriMesh& a, const TriMesh& b) { return a.points == b.points && a.faces == b.faces; }

/// The mesh readers. A mesh read back from its own encoding must be the same mesh
/// (exact for OFF, OBJ and PLY; STL welds and rounds, so only its re-read is checked).
inline void runReader(MeshFormat format, std::string_view data) {
  ReadResult r;
  try {
    r = readMeshFromBuffer(data, format, "fuzz");
  } catch (const Error&) {
    return;
  }
  checkMesh(r.mesh);
  switch (format) {
    case MeshFormat::Off:
      require(sameMesh(readOff(encodeOff(r.mesh), "again").mesh, r.mesh), "OFF round trip differs");
      break;
    case MeshFormat::Obj:
      require(sameMesh(readObj(encodeObj(r.mesh), "again").mesh, r.mesh), "OBJ round trip differs");
      break;
    case MeshFormat::Ply:
      require(sameMesh(readPly(encodePly(r.mesh, Encoding::Binary), "again").mesh, r.mesh),
              "binary PLY round trip differs");
      require(sameMesh(readPly(encodePly(r.mesh, Encoding::Ascii), "again").mesh, r.mesh),
              "ASCII PLY round trip differs");
      break;
    case MeshFormat::Stl: {
      const TriMesh again = readStl(encodeStl(r.mesh, Encoding::Ascii), "again").mesh;
      require(again.faces.size() == r.mesh.faces.size(), "ASCII STL round trip lost faces");
      break;
    }
  }
}

/// The .seg reader: labels come back from their own encoding unchanged.
inline void runSeg(std::string_view data) {
  std::vector<std::int32_t> labels;
  try {
    labels = readSeg(data, "fuzz.seg");
  } catch (const Error&) {
    return;
  }
  require(!labels.empty(), "a .seg with no labels was accepted");
  require(readSeg(encodeSeg(labels), "again.seg") == labels, ".seg round trip differs");
}

/// Meshes the repair target accepts: the local repair's checks are O(n log n), but the
/// fuzzer learns more from many small inputs.
inline constexpr Index kRepairMaxFaces = 256;

/// The local surface repair on an OFF mesh: it either gives up with a reason or returns a
/// closed, oriented, manifold, non-self-intersecting surface whose kept faces are the
/// input's exactly and whose face maps are consistent.
inline void runRepair(std::string_view data) {
  TriMesh mesh;
  try {
    mesh = readOff(data, "fuzz.off").mesh;
  } catch (const Error&) {
    return;
  }
  if (mesh.numFaces() > kRepairMaxFaces) return;
  const LocalRepair r = repairLocally(mesh);
  if (!r.ok) {
    require(!r.failure.empty(), "the local repair gave up without a reason");
    return;
  }
  require(r.failure.empty(), "a successful local repair carries a failure");
  require(checkTopology(r.mesh).isClosedSolid(), "the local repair's result is not a closed solid");
  require(signedVolume(r.mesh) > 0, "the local repair's result encloses no positive volume");
  require(!findSelfIntersections(r.mesh).intersects(), "the local repair's result intersects itself");
  require(r.inputToSurface.size() == mesh.faces.size(), "inputToSurface does not cover the input");
  require(r.surfaceToInput.size() == r.mesh.faces.size(), "surfaceToInput does not cover the output");
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Index g = r.inputToSurface[f];
    if (g == kInvalid) continue;
    require(g < r.mesh.numFaces() && r.surfaceToInput[g] == f, "the face maps disagree");
    for (int k = 0; k < 3; ++k)
      require(r.mesh.points[r.mesh.faces[g][k]] == mesh.points[mesh.faces[f][k]], "a kept face moved");
  }
}

/// Meshes the decompose target accepts: bigger ones spend the fuzzer's time in TetGen.
inline constexpr Index kDecomposeMaxFaces = 64;
inline constexpr Index kDecomposeMaxVertices = 64;

/// The whole decompose path on a tiny mesh. The input is an OFF file, optionally followed
/// by a NUL byte and option/label bytes: the first picks the surface-boundary rule,
/// smoothing and TetGen quality; each further byte is the label of one face (mod 8;
/// missing labels are 0).
inline void runDecompose(std::string_view data) {
  const std::size_t nul = data.find('\0');
  const std::string_view off = data.substr(0, nul);
  const std::string_view extra = nul == std::string_view::npos ? std::string_view{} : data.substr(nul + 1);
  TriMesh mesh;
  try {
    mesh = readOff(off, "fuzz.off").mesh;
  } catch (const Error&) {
    return;
  }
  if (mesh.numFaces() > kDecomposeMaxFaces || mesh.numVertices() > kDecomposeMaxVertices) return;

  DecomposeOptions options;
  options.threads = 1;
  const unsigned char flags = extra.empty() ? 0 : static_cast<unsigned char>(extra[0]);
  options.cut.surfaceBoundary = (flags & 1) ? SurfaceBoundary::Free : SurfaceBoundary::Regions;
  options.smooth.enabled = !(flags & 2);
  options.tet.quality = (flags & 4) ? 0.0 : 2.0;
  std::vector<std::int32_t> labels(mesh.numFaces(), 0);
  for (std::size_t f = 0; f < labels.size() && f + 1 < extra.size(); ++f)
    labels[f] = static_cast<unsigned char>(extra[f + 1]) % 8;

  Decomposition d;
  try {
    d = decompose(mesh, labels, options);
  } catch (const Error& e) {
    // decompose() holds its result to verifyParts, which reports a broken one as Internal:
    // whatever the input, that is a bug.
    require(e.code() != ErrorCode::Internal, std::string("internal error: ") + e.what());
    return;
  }
  // Sealed parts that together hold every input face once and the input's volume.
  require(d.facePart.size() == mesh.faces.size(), "facePart does not cover the input");
  require(!d.parts.empty(), "no parts");
  std::vector<int> seen(mesh.faces.size(), 0);
  double volume = 0;
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const Part& part = d.parts[p];
    require(checkTopology(part.mesh).isClosedSolid(), "part " + std::to_string(p) + " is not a closed solid");
    volume += signedVolume(part.mesh);
    for (Index f : part.inputFaces) {
      require(f < seen.size() && d.facePart[f] == p, "inputFaces and facePart disagree");
      ++seen[f];
    }
  }
  for (int s : seen) require(s == 1, "an input face is not in exactly one part");
  const double input = signedVolume(mesh);
  require(std::abs(volume - input) <= 1e-6 * std::abs(input), "part volumes do not sum to the input's");
}

}  // namespace sealdec::fuzz
