#pragma once
/// @file mesh.h
/// @brief The plain data every module exchanges: points, triangle meshes, tetrahedral meshes.

#include <array>
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <limits>
#include <vector>

namespace sealdec {

/// One index type for vertices, faces and tets: 32 bits keep large meshes compact.
using Index = std::uint32_t;
/// The "no such element" sentinel (a missing neighbour, an unassigned label).
inline constexpr Index kInvalid = std::numeric_limits<Index>::max();

/// A point or vector in 3-space.
struct Vec3 {
  double x = 0, y = 0, z = 0;

  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
  friend Vec3 operator*(double s, Vec3 a) { return a * s; }
  friend Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
  Vec3& operator+=(Vec3 b) {
    x += b.x;
    y += b.y;
    z += b.z;
    return *this;
  }
  Vec3& operator-=(Vec3 b) {
    x -= b.x;
    y -= b.y;
    z -= b.z;
    return *this;
  }
  Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
inline double squaredNorm(Vec3 a) { return dot(a, a); }
/// a / |a|, or the zero vector when |a| = 0.
inline Vec3 normalized(Vec3 a) {
  const double n = norm(a);
  return n > 0 ? a / n : Vec3{};
}

using Triangle = std::array<Index, 3>;
using Tet = std::array<Index, 4>;

/// A triangle mesh. Faces are counter-clockwise seen from outside the solid, so that
/// the right-hand normal (b − a) × (c − a) points outwards.
struct TriMesh {
  std::vector<Vec3> points;
  std::vector<Triangle> faces;

  Index numVertices() const { return static_cast<Index>(points.size()); }
  Index numFaces() const { return static_cast<Index>(faces.size()); }
};

/// Axis-aligned bounding box; empty when lo > hi.
struct Box {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};

  bool empty() const { return lo.x > hi.x; }
  void extend(Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  Vec3 size() const { return empty() ? Vec3{} : hi - lo; }
  double diagonal() const { return norm(size()); }
};

}  // namespace sealdec
