#pragma once
// decompose()'s check of its input, in one place: checkSurface() throws its first failure,
// the repair reads the whole diagnosis (to decide what to repair and to report it), and
// the local and voxel repairs hold their results to the same feature-size limit.

#include <cstdint>
#include <string>

#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/mesh.h"

namespace sealdec::detail {

/// TetGen's relative tolerance: it takes points closer than this fraction of the bounding
/// box's diagonal for one point, and an input edge that short makes it fail, which kills
/// the process (Debian's build exits on the error).
inline constexpr double kTetGenTolerance = 1e-8;

/// The shortest edge of a mesh against its bounding box.
struct FeatureSize {
  double shortestEdge = 0;
  double diagonal = 0;
  /// TetGen would fail on the mesh: an edge below kTetGenTolerance of the diagonal, or a
  /// diagonal too large (tooLarge).
  bool tooSmall() const { return tooLarge() || shortestEdge < kTetGenTolerance * diagonal; }
  /// A diagonal of kMaxDiagonal or more: the volume and intersection tests multiply up to
  /// four coordinate differences, which overflow double precision past about 1e77.
  bool tooLarge() const { return !(diagonal < kMaxDiagonal); }
  static constexpr double kMaxDiagonal = 1e75;
};
FeatureSize featureSize(const TriMesh& mesh);
/// The distance below which TetGen takes two faces for touching: kTetGenTolerance of the
/// diagonal (for findSelfIntersections' contactTolerance). Measured on Hand 189 with a
/// vertex moved next to the nearest face outside its neighbourhood: TetGen moved it at
/// 7e-9 of the diagonal and kept it at 1e-8.
double contactTolerance(double diagonal);

/// The outcome of decompose()'s input check, every check run (the repair reports all the
/// problems), `code` and `message` those of the first failure in checkSurface()'s order:
/// topology (open, non-manifold, misoriented, degenerate or duplicate faces), inside out,
/// edges below TetGen's tolerance, self-intersection, faces closer than that tolerance
/// (DegenerateFaces when nothing crosses). Coordinates must be finite and
/// indices valid; a mesh without faces is the caller's case. With `stopAtFailure` the
/// checks after the first failure are skipped (`problems` then names only what was run).
struct SurfaceDiagnosis {
  bool valid = true;
  ErrorCode code = ErrorCode::Internal;
  std::string message;                ///< the Error checkSurface() throws
  std::string problems;               ///< every problem found, one line (empty when valid)
  std::size_t intersectingPairs = 0;  ///< crossing pairs (near contacts not counted)
  bool onlyInsideOut = false;         ///< a valid closed solid but for its faces pointing inwards
};
SurfaceDiagnosis diagnoseSurface(const TriMesh& mesh, bool stopAtFailure = false);

/// 64-bit fingerprint of a mesh's points and faces (FNV-1a over the arrays).
std::uint64_t surfaceFingerprint(const TriMesh& surface);

/// Issues CheckedSurface certificates for surfaces the library has diagnosed valid.
struct CheckedSurfaceIssuer {
  static CheckedSurface issue(const TriMesh& surface) { return CheckedSurface(surfaceFingerprint(surface)); }
};

}  // namespace sealdec::detail
