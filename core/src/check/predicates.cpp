/// @file predicates.cpp
/// @brief The exact stage of orient2d / orient3d (the filters are inline in predicates.h):
/// expansion arithmetic on error-free transformations.
///
/// The fallback is non-adaptive (it always computes the whole exact determinant), but its
/// expansions drop zero components, so it stays short in the common case where the
/// coordinate differences are themselves exact.

#include "check/predicates.h"

#include <cmath>

#ifdef __FAST_MATH__
#error "sealdec predicates need IEEE-754 arithmetic; do not build with -ffast-math"
#endif
// Error-free transformations need each operation rounded separately: no fused
// multiply-add contraction in this file (std::fma below is explicit and exact).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace sealdec {
namespace {

// --- Error-free transformations (Shewchuk 1997, Dekker 1971) ------------------------

/// x + y == a + b exactly, x = fl(a + b).
inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

/// As twoSum, valid when |a| >= |b| (or a == 0).
inline void fastTwoSum(double a, double b, double& x, double& y) {
  x = a + b;
  y = b - (x - a);
}

/// x + y == a − b exactly, x = fl(a − b).
inline void twoDiff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

/// x + y == a · b exactly (the fused multiply-add yields the rounding error).
inline void twoProduct(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// --- Expansions ---------------------------------------------------------------------
// An expansion is an array of nonoverlapping doubles in increasing magnitude whose exact
// sum is the value. Zero components are dropped; zero itself is the one-element {0}.
// Its sign is the sign of its last (largest) component.

/// The expansion of a − b (one or two components).
inline int differenceExpansion(double a, double b, double* h) {
  double x, y;
  twoDiff(a, b, x, y);
  if (y == 0) {
    h[0] = x;
    return 1;
  }
  h[0] = y;
  h[1] = x;
  return 2;
}

/// h = e + b. h may be e itself; h needs room for elen + 1 components.
int growExpansion(int elen, const double* e, double b, double* h) {
  double q = b;
  int hn = 0;
  for (int i = 0; i < elen; ++i) {
    double sum, err;
    twoSum(q, e[i], sum, err);
    q = sum;
    if (err != 0) h[hn++] = err;
  }
  if (q != 0 || hn == 0) h[hn++] = q;
  return hn;
}

/// h = e + f, by growing e with each component of f. h may be e itself; it needs room
/// for elen + flen components.
int sumExpansions(int elen, const double* e, int flen, const double* f, double* h) {
  if (h != e) {
    for (int i = 0; i < elen; ++i) h[i] = e[i];
  }
  int hn = elen;
  for (int j = 0; j < flen; ++j) hn = growExpansion(hn, h, f[j], h);
  return hn;
}

/// h = e · b; h (distinct from e) needs room for 2 · elen components.
int scaleExpansion(int elen, const double* e, double b, double* h) {
  if (b == 0) {
    h[0] = 0;
    return 1;
  }
  int hn = 0;
  double q, err;
  twoProduct(e[0], b, q, err);
  if (err != 0) h[hn++] = err;
  for (int i = 1; i < elen; ++i) {
    double p1, p0, sum;
    twoProduct(e[i], b, p1, p0);
    twoSum(q, p0, sum, err);
    if (err != 0) h[hn++] = err;
    fastTwoSum(p1, sum, q, err);
    if (err != 0) h[hn++] = err;
  }
  if (q != 0 || hn == 0) h[hn++] = q;
  return hn;
}

/// h = e · f for short expansions (elen <= 16); h needs room for 2 · elen · flen.
int multiplyExpansions(int elen, const double* e, int flen, const double* f, double* h) {
  double term[32];
  int hn = scaleExpansion(elen, e, f[0], h);
  for (int j = 1; j < flen; ++j) {
    const int tn = scaleExpansion(elen, e, f[j], term);
    hn = sumExpansions(hn, h, tn, term, h);
  }
  return hn;
}

inline void negate(int n, double* e) {
  for (int i = 0; i < n; ++i) e[i] = -e[i];
}

inline int sign(double v) { return (v > 0) - (v < 0); }
inline int expansionSign(int n, const double* e) { return sign(e[n - 1]); }

/// Exact p·q − r·s for two-component-or-shorter expansions p, q, r, s (<= 16 components).
int crossTerm(int pn, const double* p, int qn, const double* q, int rn, const double* r, int sn, const double* s,
              double* h) {
  double left[8], right[8];
  const int ln = multiplyExpansions(pn, p, qn, q, left);
  const int rtn = multiplyExpansions(rn, r, sn, s, right);
  negate(rtn, right);
  return sumExpansions(ln, left, rtn, right, h);
}

/// Shewchuk's orient3d determinant | a−d ; b−d ; c−d |, exactly; returns its sign.
int shewchukOrient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  double adx[2], ady[2], adz[2], bdx[2], bdy[2], bdz[2], cdx[2], cdy[2], cdz[2];
  const int nadx = differenceExpansion(a.x, d.x, adx);
  const int nady = differenceExpansion(a.y, d.y, ady);
  const int nadz = differenceExpansion(a.z, d.z, adz);
  const int nbdx = differenceExpansion(b.x, d.x, bdx);
  const int nbdy = differenceExpansion(b.y, d.y, bdy);
  const int nbdz = differenceExpansion(b.z, d.z, bdz);
  const int ncdx = differenceExpansion(c.x, d.x, cdx);
  const int ncdy = differenceExpansion(c.y, d.y, cdy);
  const int ncdz = differenceExpansion(c.z, d.z, cdz);

  double bc[16], ca[16], ab[16];
  const int nbc = crossTerm(nbdx, bdx, ncdy, cdy, ncdx, cdx, nbdy, bdy, bc);
  const int nca = crossTerm(ncdx, cdx, nady, ady, nadx, adx, ncdy, cdy, ca);
  const int nab = crossTerm(nadx, adx, nbdy, bdy, nbdx, bdx, nady, ady, ab);

  double t1[64], t2[64], t3[64], det[192];
  const int n1 = multiplyExpansions(nbc, bc, nadz, adz, t1);
  const int n2 = multiplyExpansions(nca, ca, nbdz, bdz, t2);
  const int n3 = multiplyExpansions(nab, ab, ncdz, cdz, t3);
  int n = sumExpansions(n1, t1, n2, t2, det);
  n = sumExpansions(n, det, n3, t3, det);
  return expansionSign(n, det);
}

}  // namespace

namespace detail {

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return -shewchukOrient3dExact(a, b, c, d);
}

int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy) {
  double acx[2], acy[2], bcx[2], bcy[2];
  const int nacx = differenceExpansion(ax, cx, acx);
  const int nacy = differenceExpansion(ay, cy, acy);
  const int nbcx = differenceExpansion(bx, cx, bcx);
  const int nbcy = differenceExpansion(by, cy, bcy);
  double det[16];
  const int n = crossTerm(nacx, acx, nbcy, bcy, nacy, acy, nbcx, bcx, det);
  return expansionSign(n, det);
}

}  // namespace detail

}  // namespace sealdec
