#pragma once
/// @file checked_surface.h
/// @brief decompose()'s check of its input, and the certificate that a surface passed it.

#include <cstdint>

#include "sealdec/mesh.h"

namespace sealdec {

namespace detail {
struct CheckedSurfaceIssuer;
}

/// Proof that a surface passed decompose()'s input check, for a caller who checks the
/// input itself first (to decide whether to repair it) and would otherwise pay for the
/// check twice: about 1.6 s at a million faces, most of it the self-intersection test.
/// Only checkSurface() and repairSurface() (for an input it keeps as it is) make one. It
/// holds a fingerprint of the surface's points and faces (64 bits, one pass over the
/// arrays to compare), so decompose() takes it only for the surface it was made from and
/// checks any other in full.
class CheckedSurface {
 public:
  /// Whether `surface` has the points and faces of the surface that passed.
  bool matches(const TriMesh& surface) const;

 private:
  // The library's own check (checkSurface, and repairSurface's diagnosis of a valid input)
  // is the only issuer.
  friend struct detail::CheckedSurfaceIssuer;
  explicit CheckedSurface(std::uint64_t fingerprint) : fingerprint_(fingerprint) {}
  std::uint64_t fingerprint_;
};

/// decompose()'s check of its input: a closed, manifold, outward, consistently oriented
/// surface with finite coordinates, no degenerate or duplicate faces, no feature below
/// TetGen's tolerance (1e-8 of the bounding box) and no self-intersection. TetGen would
/// mesh some other inputs wrongly and crash the process on the rest.
/// @throw Error(OpenMesh | NonManifold | BadOrientation | DegenerateFaces |
///              SelfIntersecting | InvalidArgument) with the counts, for the first failure.
CheckedSurface checkSurface(const TriMesh& surface);

}  // namespace sealdec
