#include "sealdec/shapes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <string>

#include "openvdb/openvdb_api.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/topology.h"
#include "util/compaction.h"

namespace sealdec {

namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Primitives and the closed-form volumes of the overlaps the shapes are designed around.

ShapePrimitive sphere(std::string name, Vec3 centre, double radius) {
  return {std::move(name), PrimitiveKind::Sphere, centre, centre, radius, 4.0 / 3.0 * kPi * radius * radius * radius};
}

ShapePrimitive box(std::string name, Vec3 lo, Vec3 hi) {
  const Vec3 s = hi - lo;
  return {std::move(name), PrimitiveKind::Box, lo, hi, 0, s.x * s.y * s.z};
}

ShapePrimitive cylinder(std::string name, Vec3 a, Vec3 b, double radius) {
  return {std::move(name), PrimitiveKind::Cylinder, a, b, radius, kPi * radius * radius * norm(b - a)};
}

ShapePrimitive capsule(std::string name, Vec3 a, Vec3 b, double radius) {
  return {std::move(name),
          PrimitiveKind::Capsule,
          a,
          b,
          radius,
          kPi * radius * radius * norm(b - a) + 4.0 / 3.0 * kPi * radius * radius * radius};
}

ShapePrimitive torus(std::string name, Vec3 centre, Vec3 axis, double major, double tube) {
  return {std::move(name),
          PrimitiveKind::Torus,
          centre,
          centre + normalized(axis),
          major,
          2 * kPi * kPi * major * tube * tube,
          tube};
}

/// Volume of the part of a torus (ShapePrimitive of kind Torus, axis along y) inside the
/// infinite cylinder x² + y² < R² around the z axis. In the torus's own coordinates (θ
/// around the ring, φ around the tube, ρ out from the tube's centre line) the points of one
/// (θ, φ) that lie inside the cylinder form at most one interval of ρ, the roots of a
/// quadratic, over which the Jacobian ρ(a + ρ cos φ) integrates in closed form; the smooth
/// remaining double integral is summed by the midpoint rule (to ~1e-9 at 2048²).
double torusInVerticalCylinder(const ShapePrimitive& t, double R) {
  const double a = t.radius, b = t.tube, cx = t.a.x;
  const int n = 2048;
  const double h = 2 * kPi / n;
  auto primitive = [&](double rho, double cosPhi) { return a * rho * rho / 2 + cosPhi * rho * rho * rho / 3; };
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * h, ct = std::cos(theta);
    for (int j = 0; j < n; ++j) {
      const double phi = (j + 0.5) * h, cp = std::cos(phi), sp = std::sin(phi);
      // x = cx + (a + ρ cos φ) cos θ, y = ρ sin φ: x² + y² − R² = Aρ² + Bρ + C.
      const double A = cp * cp * ct * ct + sp * sp, B = 2 * (cx + a * ct) * cp * ct,
                   C = (cx + a * ct) * (cx + a * ct) - R * R;
      const double disc = B * B - 4 * A * C;
      if (disc <= 0 || A <= 0) continue;
      const double lo = std::max(0.0, (-B - std::sqrt(disc)) / (2 * A));
      const double hi = std::min(b, (-B + std::sqrt(disc)) / (2 * A));
      if (hi > lo) sum += primitive(hi, cp) - primitive(lo, cp);
    }
  }
  return sum * h * h;
}

/// Volume of a spherical cap of height h cut from a ball of radius R.
double capVolume(double R, double h) { return kPi * h * h * (3 * R - h) / 3; }

/// Volume of the intersection of two balls of radii R and r whose centres are d apart.
double lensVolume(double R, double r, double d) {
  if (d >= R + r) return 0;
  if (d <= std::abs(R - r)) return 4.0 / 3.0 * kPi * std::pow(std::min(R, r), 3);
  const double s = R + r - d;
  return kPi * s * s * (d * d + 2 * d * (R + r) - 3 * (R - r) * (R - r)) / (12 * d);
}

/// Volume of the part of a ball of radius R inside a cylinder of radius r < R whose axis
/// starts at the ball's centre and leaves the ball: a full disc of radius r out to
/// a = √(R² − r²), then the cap beyond it.
double cylinderFromCentreInBall(double R, double r) {
  const double a = std::sqrt(R * R - r * r);
  return kPi * r * r * a + capVolume(R, R - a);
}

/// Volume of the part of a cylinder of radius r (axis z, starting at z = 0 and rising beyond
/// R) inside a perpendicular cylinder of radius R ≥ r around the x axis, long enough to
/// contain the branch's footprint: ∫∫_{x²+y²<r²} √(R² − y²) dx dy. With y = r sin θ this is
/// 2r² ∫_{−π/2}^{π/2} cos²θ √(R² − r² sin²θ) dθ, a smooth integrand for which composite
/// Simpson with 2000 intervals is exact to ~1e-12 (for r = R, where the integrand is least
/// smooth, it reproduces half of Steinmetz's 16R³/3 to 1e-13).
double branchInCylinder(double R, double r) {
  const int n = 2000;
  const double h = kPi / n;
  auto f = [&](double t) {
    const double c = std::cos(t), s = std::sin(t);
    return c * c * std::sqrt(std::max(0.0, R * R - r * r * s * s));
  };
  double sum = f(-kPi / 2) + f(kPi / 2);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(-kPi / 2 + i * h);
  return 2 * r * r * sum * h / 3;
}

double boxIntersectionVolume(const ShapePrimitive& p, const ShapePrimitive& q) {
  double v = 1;
  for (int i = 0; i < 3; ++i) v *= std::max(0.0, std::min(p.b[i], q.b[i]) - std::max(p.a[i], q.a[i]));
  return v;
}

Box primitiveBounds(const ShapePrimitive& p) {
  Box box;
  switch (p.kind) {
    case PrimitiveKind::Sphere:
      box.extend(p.a - Vec3{p.radius, p.radius, p.radius});
      box.extend(p.a + Vec3{p.radius, p.radius, p.radius});
      break;
    case PrimitiveKind::Box:
      box.extend(p.a);
      box.extend(p.b);
      break;
    case PrimitiveKind::Torus: {
      // Along axis i the ring reaches radius·√(1 − u_i²) and the tube `tube` more.
      const Vec3 u = p.b - p.a;
      Vec3 reach;
      for (int i = 0; i < 3; ++i) reach[i] = p.radius * std::sqrt(std::max(0.0, 1 - u[i] * u[i])) + p.tube;
      box.extend(p.a - reach);
      box.extend(p.a + reach);
      break;
    }
    case PrimitiveKind::Cylinder:
    case PrimitiveKind::Capsule: {
      // A cylinder's disc of radius r perpendicular to u reaches r·√(1 − u_i²) along axis i;
      // the capsule's ends reach r. Both fit in r on every axis.
      const Vec3 r{p.radius, p.radius, p.radius};
      box.extend(p.a - r);
      box.extend(p.a + r);
      box.extend(p.b - r);
      box.extend(p.b + r);
      break;
    }
  }
  return box;
}

// ---------------------------------------------------------------------------------------------
// Shape definitions.

struct ShapeDefinition {
  std::vector<ShapePrimitive> primitives;
  std::vector<ShapePrimitive> carved;  ///< Shape::carved
  double analyticVolume = 0;
  /// The thinnest solid feature and the narrowest gap between distinct parts of the surface
  /// (0 if none), in world units: the minimum resolution gives the first ≥ 3 voxels and the
  /// second ≥ 2, so that the level set resolves both and volumeToMesh yields a manifold.
  double minThickness = 0;
  double minGap = 0;
};

ShapeDefinition defineSphere() {
  ShapeDefinition d;
  d.primitives = {sphere("sphere", {0, 0, 0}, 1.0)};
  d.analyticVolume = d.primitives[0].volume;
  d.minThickness = 2.0;
  return d;
}

ShapeDefinition defineBox() {
  ShapeDefinition d;
  d.primitives = {box("box", {-1, -0.75, -0.5}, {1, 0.75, 0.5})};
  d.analyticVolume = d.primitives[0].volume;
  d.minThickness = 1.0;
  return d;
}

// Two unit balls whose centres are joined by a bar; the bar ends at the centres so each
// overlap is cylinderFromCentreInBall, and the balls are disjoint.
ShapeDefinition defineDumbbell() {
  const double R = 1.0, r = 0.45, c = 2.0;
  ShapeDefinition d;
  d.primitives = {sphere("ball_left", {-c, 0, 0}, R), sphere("ball_right", {c, 0, 0}, R),
                  cylinder("bar", {-c, 0, 0}, {c, 0, 0}, r)};
  d.analyticVolume =
      d.primitives[0].volume + d.primitives[1].volume + d.primitives[2].volume - 2 * cylinderFromCentreInBall(R, r);
  d.minThickness = 2 * r;
  return d;
}

// A slab on four cylindrical legs that rise from the floor to the slab's mid-plane, inset
// from its edges: each leg overlaps the slab in a cylinder of known height, legs are disjoint.
ShapeDefinition defineTable() {
  const double slabLo = 1.6, slabHi = 1.9, legTop = 1.75, r = 0.15;
  ShapeDefinition d;
  d.primitives = {box("top", {-1.5, -1.0, slabLo}, {1.5, 1.0, slabHi})};
  const char* names[4] = {"leg_front_left", "leg_front_right", "leg_back_left", "leg_back_right"};
  const double xs[4] = {1.2, 1.2, -1.2, -1.2}, ys[4] = {0.7, -0.7, 0.7, -0.7};
  for (int i = 0; i < 4; ++i) d.primitives.push_back(cylinder(names[i], {xs[i], ys[i], 0}, {xs[i], ys[i], legTop}, r));
  d.analyticVolume = d.primitives[0].volume + 4 * kPi * r * r * slabLo;
  d.minThickness = std::min(slabHi - slabLo, 2 * r);
  return d;
}

// A horizontal base and an upright plate sharing the corner block [0,0.5]×[0,1]×[0,0.5].
ShapeDefinition defineLBracket() {
  ShapeDefinition d;
  d.primitives = {box("base", {0, 0, 0}, {2, 1, 0.5}), box("upright", {0, 0, 0}, {0.5, 1, 2})};
  d.analyticVolume =
      d.primitives[0].volume + d.primitives[1].volume - boxIntersectionVolume(d.primitives[0], d.primitives[1]);
  d.minThickness = 0.5;
  return d;
}

// A solid main pipe along x and a thinner branch rising along z from the main pipe's axis.
ShapeDefinition defineTPipe() {
  const double R = 0.5, r = 0.35;
  ShapeDefinition d;
  d.primitives = {cylinder("main", {-1.5, 0, 0}, {1.5, 0, 0}, R), cylinder("branch", {0, 0, 0}, {0, 0, 1.5}, r)};
  d.analyticVolume = d.primitives[0].volume + d.primitives[1].volume - branchInCylinder(R, r);
  d.minThickness = 2 * r;
  return d;
}

// Head, thorax and abdomen balls (head and abdomen each overlap the thorax in a lens and are
// disjoint from each other) and six capsule legs that start at the thorax centre and splay
// outwards and down. Two legs' capsules meet only within r / sin(α/2) ≤ 0.42 of the centre
// (α ≥ 39° between neighbouring legs), inside the thorax (radius 0.55), and the legs clear
// head and abdomen by ≥ 0.17; so the union is the balls plus each leg's part outside the
// thorax: its cylinder minus cylinderFromCentreInBall plus its outer half-ball (the inner one
// lies inside the thorax).
ShapeDefinition defineAnt() {
  const double Rt = 0.55, Rh = 0.4, Ra = 0.7, r = 0.14, legLength = 1.4, drop = 0.6;
  const Vec3 thorax{0, 0, 0}, head{0.78, 0, 0.2}, abdomen{-1.1, 0, 0.3};
  ShapeDefinition d;
  d.primitives = {sphere("thorax", thorax, Rt), sphere("head", head, Rh), sphere("abdomen", abdomen, Ra)};
  const char* names[6] = {"leg_front_left",  "leg_middle_left",  "leg_rear_left",
                          "leg_front_right", "leg_middle_right", "leg_rear_right"};
  const double azimuths[6] = {45, 90, 135, -45, -90, -135};
  for (int i = 0; i < 6; ++i) {
    const double t = azimuths[i] * kPi / 180;
    const Vec3 dir = normalized(Vec3{std::cos(t), std::sin(t), -drop});
    d.primitives.push_back(capsule(names[i], thorax, thorax + legLength * dir, r));
  }
  const double legOutside = kPi * r * r * legLength + 2.0 / 3.0 * kPi * r * r * r - cylinderFromCentreInBall(Rt, r);
  d.analyticVolume = d.primitives[0].volume + d.primitives[1].volume + d.primitives[2].volume -
                     lensVolume(Rt, Rh, norm(head - thorax)) - lensVolume(Rt, Ra, norm(abdomen - thorax)) +
                     6 * legOutside;
  d.minThickness = 2 * r;
  d.minGap = 0.17;
  return d;
}

// An open cup: a cylindrical body (radius 0.5, height 1) whose inside is carved away: a
// capsule of radius 0.37 whose round end rests 0.13 above the floor, so that the inside,
// like a real cup's, is smooth and concave all over. A ring handle (a torus around the y
// axis) sits outside; the ring's inner side runs within the wall (0.42 from the axis,
// outside the void), so the union is the shell plus the torus outside the body's cylinder,
// whose overlap torusInVerticalCylinder integrates. The gap between the ring's hole and the
// wall is 0.09. A shape for the rule that thin walls stay whole: people draw body + handle.
ShapeDefinition defineCup() {
  const double R = 0.5, r = 0.37, height = 1.0, floor = 0.13;
  const double major = 0.25, tube = 0.085, inner = 0.42;
  const double bowl = floor + r;  // the centre of the void's round end
  ShapeDefinition d;
  d.primitives = {cylinder("body", {0, 0, 0}, {0, 0, height}, R),
                  torus("handle", {inner + major + tube, 0, 0.5}, {0, 1, 0}, major, tube)};
  d.carved = {capsule("inside", {0, 0, bowl}, {0, 0, height + 0.5}, r)};
  const double inside = 2.0 / 3.0 * kPi * r * r * r + kPi * r * r * (height - bowl);
  d.analyticVolume =
      d.primitives[0].volume - inside + d.primitives[1].volume - torusInVerticalCylinder(d.primitives[1], R);
  d.minThickness = R - r;
  d.minGap = inner + 2 * tube - R;
  return d;
}

struct NamedDefinition {
  const char* name;
  ShapeDefinition (*define)();
};
constexpr NamedDefinition kShapes[] = {
    {"sphere", defineSphere},     {"box", defineBox},     {"dumbbell", defineDumbbell}, {"table", defineTable},
    {"lbracket", defineLBracket}, {"tpipe", defineTPipe}, {"ant", defineAnt},           {"cup", defineCup},
};

constexpr int kMaxResolution = 2048;
constexpr int kFloorResolution = 8;

ShapeDefinition lookup(const std::string& name) {
  for (const NamedDefinition& s : kShapes)
    if (name == s.name) return s.define();
  std::string valid;
  for (const NamedDefinition& s : kShapes) valid += std::string(valid.empty() ? "" : ", ") + s.name;
  throw Error(ErrorCode::InvalidArgument, "unknown shape '" + name + "' (valid: " + valid + ")");
}

Box definitionBounds(const ShapeDefinition& d) {
  Box box;
  for (const ShapePrimitive& p : d.primitives) {
    const Box b = primitiveBounds(p);
    box.extend(b.lo);
    box.extend(b.hi);
  }
  return box;
}

double largestExtent(const Box& box) {
  const Vec3 s = box.size();
  return std::max({s.x, s.y, s.z});
}

int minResolutionOf(const ShapeDefinition& d) {
  const double extent = largestExtent(definitionBounds(d));
  double voxelsNeeded = 3 * extent / d.minThickness;
  if (d.minGap > 0) voxelsNeeded = std::max(voxelsNeeded, 2 * extent / d.minGap);
  return std::max(kFloorResolution, static_cast<int>(std::ceil(voxelsNeeded)));
}

double unionDistance(std::span<const ShapePrimitive> primitives, Vec3 p) {
  double d = std::numeric_limits<double>::infinity();
  for (const ShapePrimitive& q : primitives) d = std::min(d, signedDistance(q, p));
  return d;
}

/// The primitives' union with the carved voids taken out.
struct SolidPrimitives {
  std::span<const ShapePrimitive> primitives, carved;
};

double solidDistance(const SolidPrimitives& solid, Vec3 p) {
  const double d = unionDistance(solid.primitives, p);
  return solid.carved.empty() ? d : std::max(d, -unionDistance(solid.carved, p));
}

// ---------------------------------------------------------------------------------------------
// Meshing.

/// Half-width of the narrow band in voxels: OpenVDB's usual level-set width, enough for
/// volumeToMesh, which reads the signs of a voxel's 8 corners.
constexpr int kHalfWidth = 3;
/// The lattice is shifted (latticeShift) so that no plane of a box (all at round
/// coordinates) falls on lattice points, where a zero sample would put several dual
/// vertices at one position and create zero-area faces. Even so, at rare resolutions two neighbouring cells' dual
/// vertices land on the same point (both cells' edge crossings lie on their shared face), giving a zero-area face. Such
/// a coincidence depends on where the lattice falls, so makeShape retries with other shifts.
constexpr int kLatticeAttempts = 4;

/// Samples the union's signed distance on a narrow-band level set and meshes its zero
/// isosurface. The domain is walked in 8³ blocks aligned with OpenVDB's leaf nodes; since the
/// union distance is 1-Lipschitz, a block whose centre is farther from the surface than the
/// band plus the block's half-diagonal holds no band voxel and is skipped, so the cost follows
/// the surface, not the volume. A block with band voxels is written whole (inactive voxels at
/// ±band), and the module's flood fill gives the skipped interior its negative sign.
openvdb_module::Isosurface sampleAndMesh(const SolidPrimitives& primitives, const Box& bounds, double voxel,
                                         Vec3 shift) {
  const double band = kHalfWidth * voxel;
  int lo[3], hi[3];
  for (int i = 0; i < 3; ++i) {
    lo[i] = static_cast<int>(std::floor((bounds.lo[i] - shift[i]) / voxel)) - kHalfWidth - 2;
    hi[i] = static_cast<int>(std::ceil((bounds.hi[i] - shift[i]) / voxel)) + kHalfWidth + 2;
    lo[i] = static_cast<int>(std::floor(lo[i] / 8.0)) * 8;  // align with leaf nodes
  }
  const double skipDistance = band + 3.5 * std::sqrt(3.0) * voxel;
  auto world = [&](int i, int j, int k) { return Vec3{i * voxel + shift.x, j * voxel + shift.y, k * voxel + shift.z}; };
  std::vector<openvdb_module::SampleBlock> blocks;
  openvdb_module::SampleBlock block;
  for (int bi = lo[0]; bi <= hi[0]; bi += 8)
    for (int bj = lo[1]; bj <= hi[1]; bj += 8)
      for (int bk = lo[2]; bk <= hi[2]; bk += 8) {
        const Vec3 centre = world(bi, bj, bk) + Vec3{3.5, 3.5, 3.5} * voxel;
        if (std::abs(solidDistance(primitives, centre)) > skipDistance) continue;
        bool anyInBand = false;
        for (int n = 0; n < 512; ++n) {
          const double d = solidDistance(primitives, world(bi + (n >> 6), bj + ((n >> 3) & 7), bk + (n & 7)));
          anyInBand |= std::abs(d) < band;
          block.values[n] = static_cast<float>(std::clamp(d, -band, band));
        }
        if (!anyInBand) continue;
        block.origin = {bi, bj, bk};
        blocks.push_back(block);
      }
  return openvdb_module::api().meshSampledLevelSet(blocks, voxel, shift, static_cast<float>(band));
}

/// The isosurface as an outward triangle mesh without unused points.
TriMesh shapeMesh(const openvdb_module::Isosurface& surface) {
  const TriMesh meshed = openvdb_module::triangulate(surface);
  TriMesh mesh = compactMesh(meshed.points, meshed.faces);
  // Orientation follows from the sign of the enclosed volume rather than from OpenVDB's
  // winding convention, so the result is outward whatever that convention is.
  orientOutward(mesh);
  return mesh;
}

/// Moves each vertex onto the union's analytic surface. volumeToMesh at adaptivity 0 puts a
/// vertex at the mean of its cell's edge crossings, which lies inside a convex surface by
/// O(h²/R): a volume deficit of 1.5–2.5% for a leg a few voxels thick. A few Newton steps along
/// the distance gradient (central differences, so the primitive switching across a crease is
/// harmless) remove it; the connectivity, hence the topology, is unchanged. A vertex that would
/// move more than a voxel, or whose move would turn or collapse a face it belongs to, keeps
/// its original position.
void projectOntoSurface(TriMesh& mesh, const SolidPrimitives& primitives, double voxel) {
  const std::vector<Vec3> original = mesh.points;
  const double eps = 1e-4 * voxel;
  for (Vec3& p : mesh.points) {
    Vec3 q = p;
    for (int step = 0; step < 4; ++step) {
      const double d = solidDistance(primitives, q);
      if (std::abs(d) < 1e-9 * voxel) break;
      Vec3 g;
      for (int i = 0; i < 3; ++i) {
        Vec3 plus = q, minus = q;
        plus[i] += eps;
        minus[i] -= eps;
        g[i] = (solidDistance(primitives, plus) - solidDistance(primitives, minus)) / (2 * eps);
      }
      const double g2 = squaredNorm(g);
      if (g2 < 0.25) break;  // on a ridge of the distance field: no reliable direction
      q -= (d / g2) * g;
    }
    if (squaredNorm(q - p) < voxel * voxel) p = q;
  }
  // Undo moves that turn a face by more than ~70° or shrink it below a hundredth of its area;
  // reverting a vertex changes its other faces, so repeat until none is left.
  for (bool reverted = true; reverted;) {
    reverted = false;
    for (const Triangle& t : mesh.faces) {
      const Vec3 before = cross(original[t[1]] - original[t[0]], original[t[2]] - original[t[0]]);
      const Vec3 after = cross(mesh.points[t[1]] - mesh.points[t[0]], mesh.points[t[2]] - mesh.points[t[0]]);
      const double nb = norm(before), na = norm(after);
      if (na >= 0.01 * nb && dot(before, after) >= 0.35 * nb * na) continue;
      for (Index v : t)
        if (!(mesh.points[v] == original[v])) {
          mesh.points[v] = original[v];
          reverted = true;
        }
    }
  }
}

std::vector<std::int32_t> labelFaces(const TriMesh& mesh, std::span<const ShapePrimitive> primitives, double extent) {
  // Coplanar faces of two primitives (the lbracket's shared outer walls) give equal
  // distances up to rounding; a tolerance makes the lower index win them consistently.
  const double tie = 1e-9 * extent;
  std::vector<std::int32_t> labels(mesh.faces.size());
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Vec3 c = faceCentroid(mesh, f);
    double best = std::numeric_limits<double>::infinity();
    std::int32_t label = 0;
    for (std::size_t i = 0; i < primitives.size(); ++i) {
      const double d = signedDistance(primitives[i], c);
      if (d < best - tie) {
        best = d;
        label = static_cast<std::int32_t>(i);
      }
    }
    labels[f] = label;
  }
  return labels;
}

}  // namespace

const char* toString(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::Sphere:
      return "sphere";
    case PrimitiveKind::Box:
      return "box";
    case PrimitiveKind::Cylinder:
      return "cylinder";
    case PrimitiveKind::Capsule:
      return "capsule";
    case PrimitiveKind::Torus:
      return "torus";
  }
  return "unknown";
}

double signedDistance(const ShapePrimitive& q, Vec3 p) {
  switch (q.kind) {
    case PrimitiveKind::Sphere:
      return norm(p - q.a) - q.radius;
    case PrimitiveKind::Box: {
      const Vec3 c = (q.a + q.b) * 0.5, h = (q.b - q.a) * 0.5;
      const Vec3 d{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
      const Vec3 outside{std::max(d.x, 0.0), std::max(d.y, 0.0), std::max(d.z, 0.0)};
      return norm(outside) + std::min(std::max({d.x, d.y, d.z}), 0.0);
    }
    case PrimitiveKind::Cylinder: {
      // A 2D box in (distance from the axis, position along it).
      const Vec3 axis = q.b - q.a;
      const double length = norm(axis);
      const Vec3 u = axis / length;
      const double t = dot(p - q.a, u);
      const double radial = norm(p - q.a - t * u) - q.radius;
      const double along = std::abs(t - 0.5 * length) - 0.5 * length;
      const double ox = std::max(radial, 0.0), oy = std::max(along, 0.0);
      return std::sqrt(ox * ox + oy * oy) + std::min(std::max(radial, along), 0.0);
    }
    case PrimitiveKind::Torus: {
      const Vec3 u = q.b - q.a, d = p - q.a;
      const double along = dot(d, u);
      const double out = norm(d - along * u) - q.radius;
      return std::sqrt(out * out + along * along) - q.tube;
    }
    case PrimitiveKind::Capsule: {
      const Vec3 axis = q.b - q.a;
      const double t = std::clamp(dot(p - q.a, axis) / dot(axis, axis), 0.0, 1.0);
      return norm(p - (q.a + t * axis)) - q.radius;
    }
  }
  return std::numeric_limits<double>::infinity();
}

double signedDistance(const Shape& shape, Vec3 p) { return solidDistance({shape.primitives, shape.carved}, p); }

std::vector<std::string> shapeNames() {
  std::vector<std::string> names;
  for (const NamedDefinition& s : kShapes) names.emplace_back(s.name);
  return names;
}

int minResolution(const std::string& name) { return minResolutionOf(lookup(name)); }

Shape makeShape(const std::string& name, const ShapeOptions& options) {
  ShapeDefinition definition = lookup(name);
  const int minimum = minResolutionOf(definition);
  if (options.resolution < minimum || options.resolution > kMaxResolution)
    throw Error(ErrorCode::InvalidArgument, "shape '" + name + "': resolution " + std::to_string(options.resolution) +
                                                " out of range [" + std::to_string(minimum) + ", " +
                                                std::to_string(kMaxResolution) + "]");
  const Box bounds = definitionBounds(definition);
  const double extent = largestExtent(bounds);
  Shape shape;
  shape.name = name;
  shape.voxelSize = extent / options.resolution;
  for (int attempt = 0;; ++attempt) {
    shape.mesh = shapeMesh(sampleAndMesh({definition.primitives, definition.carved}, bounds, shape.voxelSize,
                                         openvdb_module::latticeShift(attempt, shape.voxelSize)));
    projectOntoSurface(shape.mesh, {definition.primitives, definition.carved}, shape.voxelSize);
    const TopologyReport report = checkTopology(shape.mesh);
    if (report.isClosedSolid()) break;
    if (attempt + 1 == kLatticeAttempts)
      throw Error(ErrorCode::NonManifold, "shape '" + name + "' at resolution " + std::to_string(options.resolution) +
                                              " did not mesh as a closed solid: " + report.problems());
  }
  shape.labels = labelFaces(shape.mesh, definition.primitives, extent);
  shape.primitives = std::move(definition.primitives);
  shape.carved = std::move(definition.carved);
  shape.analyticVolume = definition.analyticVolume;
  return shape;
}

TriMesh makeDoubleSidedCup(int segments) {
  if (segments < 3) throw Error(ErrorCode::InvalidArgument, "makeDoubleSidedCup: at least 3 segments");
  constexpr double kRadius = 0.5, kHeight = 0.8;
  const int rings = segments / 4 + 1;
  TriMesh m;
  m.points.push_back({0, 0, 0});  // the bottom's centre
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      m.points.push_back({kRadius * std::cos(a), kRadius * std::sin(a), kHeight * r / rings});
    }
  auto id = [segments](int r, int s) { return static_cast<Index>(1 + r * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, id(0, s + 1), id(0, s)});  // bottom, facing down
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {  // wall, facing out
      m.faces.push_back({id(r, s), id(r, s + 1), id(r + 1, s + 1)});
      m.faces.push_back({id(r, s), id(r + 1, s + 1), id(r + 1, s)});
    }
  const std::size_t oneSide = m.faces.size();
  for (std::size_t f = 0; f < oneSide; ++f) {
    const Triangle t = m.faces[f];
    m.faces.push_back({t[0], t[2], t[1]});
  }
  return m;
}

}  // namespace sealdec
