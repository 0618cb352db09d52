#pragma once
/// @file predicates.h
/// @brief Exact orientation tests for double coordinates: the sign is always the sign of
/// the determinant computed over the reals from the given doubles.
///
/// Each test first evaluates the determinant in floating point (inline) and accepts its
/// sign when it exceeds a static relative error bound times the permanent (Shewchuk's
/// bound `errboundA`, with slack);
/// otherwise it evaluates the determinant exactly with floating-point expansions
/// (two-sum / two-product). There is no global state and no `exactinit()`: the functions
/// are pure and safe to call from any number of threads.
///
/// @note Exactness assumes IEEE-754 doubles rounded to nearest, no overflow and no
/// underflow in products of coordinate differences (|differences| within about
/// [1e-90, 1e90], or zero). Builds with -ffast-math are refused at compile time.

#include <cmath>

#include "sealdec/mesh.h"

#ifdef __FAST_MATH__
#error "sealdec predicates need IEEE-754 arithmetic; do not build with -ffast-math"
#endif

namespace sealdec {

namespace detail {
/// The exact evaluations alone, without the floating-point filter (also used by tests).
int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy);

/// What the filters return when floating point cannot certify the sign.
inline constexpr int kUncertain = 2;
inline constexpr double kUnitRoundoff = 0x1p-53;
// Shewchuk's bounds errboundA are (7 + 56u)u and (3 + 16u)u; one more u of slack keeps
// them valid if a compiler contracts a multiply-add pair into an FMA in an including file.
inline constexpr double kOrient3dBound = 8.0 * kUnitRoundoff;
inline constexpr double kOrient2dBound = 4.0 * kUnitRoundoff;

/// The floating-point stage of orient3d alone: ±1 or 0 when certain, kUncertain otherwise.
/// For callers that can settle a question by other cheap means before paying for the exact
/// evaluation.
inline int orient3dFilter(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  const double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  // Shewchuk's determinant | a−d ; b−d ; c−d |, the negation of our orientation.
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double bound = kOrient3dBound * permanent;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  if (permanent == 0) return 0;  // every product is exactly zero (no underflow assumed)
  return kUncertain;
}

/// The floating-point stage of orient2d alone: ±1 or 0 when certain, kUncertain otherwise.
inline int orient2dFilter(double ax, double ay, double bx, double by, double cx, double cy) {
  const double detLeft = (ax - cx) * (by - cy);
  const double detRight = (ay - cy) * (bx - cx);
  const double det = detLeft - detRight;
  const double sum = std::fabs(detLeft) + std::fabs(detRight);
  const double bound = kOrient2dBound * sum;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (sum == 0) return 0;
  return kUncertain;
}
}  // namespace detail

/// Sign of the signed volume of the tetrahedron (a, b, c, d), i.e. of
/// ((b − a) × (c − a)) · (d − a): +1 when d lies on the side the right-hand normal of
/// the triangle (a, b, c) points to (outside a CCW face of sealdec::TriMesh), −1 on the
/// other side, 0 when the four points are coplanar. Same sign as sealdec::tetVolume.
/// @note This is the negation of Shewchuk's `orient3d(a, b, c, d)`.
inline int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const int s = detail::orient3dFilter(a, b, c, d);
  return s != detail::kUncertain ? s : detail::orient3dExact(a, b, c, d);
}

/// Sign of (b − a) × (c − a) in the plane: +1 when a, b, c turn counter-clockwise,
/// −1 clockwise, 0 when collinear (same convention as Shewchuk's `orient2d`).
inline int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const int s = detail::orient2dFilter(ax, ay, bx, by, cx, cy);
  return s != detail::kUncertain ? s : detail::orient2dExact(ax, ay, bx, by, cx, cy);
}

/// orient2d of a, b, c projected onto the coordinate plane without axis `drop`
/// (0, 1 or 2), using the axes (drop + 1) % 3 and (drop + 2) % 3 in that order, so that
/// the result is exactly the sign of component `drop` of (b − a) × (c − a).
inline int orient2dProjected(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  return orient2d(a[u], a[v], b[u], b[v], c[u], c[v]);
}

}  // namespace sealdec
