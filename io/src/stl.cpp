// STL reader and writer, ASCII and binary. STL stores each triangle's three corners
// separately; the reader welds corners with identical coordinates into shared vertices.

#include <algorithm>
#include <bit>
#include <string>

#include "io_detail.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

using detail::TextCursor;

namespace {

/// Exact welding with an open-addressing hash table over the points seen so far.
/// Vertices are numbered in order of first appearance, so the result does not depend
/// on hashing details. -0 is folded into +0: they are the same point, and keeping them
/// apart would leave a crack in a closed surface.
class Welder {
 public:
  Welder(std::vector<Vec3>& points, std::size_t expectedCorners, const std::string& name)
      : points_(points), name_(name) {
    // A closed triangle mesh has about one vertex per six corners.
    std::size_t cap = 64;
    while (cap < expectedCorners / 3) cap *= 2;
    table_.assign(cap, kInvalid);
  }

  Index add(Vec3 p) {
    if (p.x == 0) p.x = 0;
    if (p.y == 0) p.y = 0;
    if (p.z == 0) p.z = 0;
    const std::size_t mask = table_.size() - 1;
    for (std::size_t h = hash(p) & mask;; h = (h + 1) & mask) {
      const Index slot = table_[h];
      if (slot == kInvalid) {
        if (points_.size() >= kInvalid - 1) detail::fail(name_, "too many vertices for 32-bit indices");
        const Index id = static_cast<Index>(points_.size());
        points_.push_back(p);
        table_[h] = id;
        if (points_.size() * 2 > table_.size()) grow();
        return id;
      }
      if (points_[slot] == p) return slot;
    }
  }

 private:
  static std::size_t hash(const Vec3& p) {
    std::uint64_t h = std::bit_cast<std::uint64_t>(p.x) * 0x9E3779B97F4A7C15ull;
    h ^= std::bit_cast<std::uint64_t>(p.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= std::bit_cast<std::uint64_t>(p.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    // splitmix64 finaliser: low bits depend on all input bits.
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
  void grow() {
    std::vector<Index> bigger(table_.size() * 2, kInvalid);
    const std::size_t mask = bigger.size() - 1;
    for (Index id = 0; id < points_.size(); ++id) {
      std::size_t h = hash(points_[id]) & mask;
      while (bigger[h] != kInvalid) h = (h + 1) & mask;
      bigger[h] = id;
    }
    table_.swap(bigger);
  }

  std::vector<Vec3>& points_;
  const std::string& name_;
  std::vector<Index> table_;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

/// Triangles whose corners welded into fewer than three vertices; kept (the topology
/// check reports degenerate faces) but worth a warning, since they hint at lost precision.
void warnCollapsed(const TriMesh& mesh, std::vector<std::string>& warnings, const std::string& name) {
  std::size_t collapsed = 0;
  for (const Triangle& t : mesh.faces) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++collapsed;
  }
  if (collapsed != 0) {
    warnings.push_back(name + ": " + std::to_string(collapsed) +
                       " triangles have corners that weld to the same vertex");
  }
}

ReadResult readBinaryStl(std::string_view data, const std::string& name) {
  ReadResult result;
  if (data.size() < 84)
    detail::fail(name, "truncated binary STL: " + std::to_string(data.size()) + " bytes, the header alone is 84");
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  const std::uint64_t expected = 84 + 50 * std::uint64_t{n};
  if (data.size() < expected) {
    detail::fail(name, "truncated binary STL: the header declares " + std::to_string(n) + " triangles (" +
                           std::to_string(expected) + " bytes) but the file has " + std::to_string(data.size()) +
                           " bytes");
  }
  if (n == 0) detail::fail(name, "no triangles (the binary STL header declares 0)");
  if (data.size() > expected) {
    result.warnings.push_back(name + ": " + std::to_string(data.size() - expected) +
                              " bytes after the last triangle ignored");
  }
  TriMesh& mesh = result.mesh;
  mesh.faces.reserve(n);
  Welder weld(mesh.points, 3 * std::size_t{n}, name);
  const char* p = data.data() + 84;
  for (std::uint32_t i = 0; i < n; ++i, p += 50) {
    float c[9];
    std::memcpy(c, p + 12, sizeof c);  // skip the stored normal: it is derived data
    if constexpr (std::endian::native == std::endian::big) {
      for (float& v : c) v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(v)));
    }
    for (float v : c) {
      if (!std::isfinite(v)) detail::fail(name, "triangle " + std::to_string(i) + " has a non-finite coordinate");
    }
    Triangle t;
    for (int k = 0; k < 3; ++k) t[k] = weld.add({c[3 * k], c[3 * k + 1], c[3 * k + 2]});
    mesh.faces.push_back(t);
  }
  warnCollapsed(mesh, result.warnings, name);
  return result;
}

ReadResult readAsciiStl(std::string_view data, const std::string& name) {
  ReadResult result;
  TriMesh& mesh = result.mesh;
  TextCursor in(data, name, '\0');
  // "vertex x y z" takes at least 12 bytes, and a facet three of them.
  mesh.faces.reserve(data.size() / 64);
  Welder weld(mesh.points, data.size() / 64, name);
  detail::PolygonTally polygons;
  std::vector<Index> corners;

  auto keyword = [&](const char* what) {
    if (!in.nextToken()) in.fail(std::string("file ends where '") + what + "' was expected");
    const std::string_view t = in.token();
    if (!iequals(t, what)) in.fail(std::string("expected '") + what + "', found " + detail::quote(t));
  };

  keyword("solid");
  in.skipLine();  // the solid's name
  bool sawEnd = false;
  for (;;) {
    if (!in.nextToken()) break;
    const std::size_t line = in.line();
    const std::string_view t = in.token();
    if (iequals(t, "endsolid")) {
      in.skipLine();
      sawEnd = true;
      continue;
    }
    if (iequals(t, "solid")) {  // several solids in one file
      in.skipLine();
      sawEnd = false;
      continue;
    }
    if (!iequals(t, "facet")) in.fail("expected 'facet' or 'endsolid', found " + detail::quote(t));
    if (sawEnd) in.fail("facet after 'endsolid'");
    keyword("normal");
    for (int k = 0; k < 3; ++k) in.number("a normal component");  // derived data; may even be nan
    keyword("outer");
    keyword("loop");
    corners.clear();
    for (;;) {
      if (!in.nextToken()) in.fail("file ends inside a facet");
      const std::string_view v = in.token();
      if (iequals(v, "endloop")) break;
      if (!iequals(v, "vertex")) in.fail("expected 'vertex' or 'endloop', found " + detail::quote(v));
      Vec3 p;
      p.x = in.coordinate();
      p.y = in.coordinate();
      p.z = in.coordinate();
      corners.push_back(weld.add(p));
    }
    keyword("endfacet");
    if (corners.size() < 3) in.fail("facet with " + std::to_string(corners.size()) + " vertices (a facet needs 3)");
    if (corners.size() == 3) {
      mesh.faces.push_back({corners[0], corners[1], corners[2]});
    } else {
      const std::size_t fanStart = mesh.faces.size();
      detail::appendFan(mesh.faces, corners.data(), corners.size());
      polygons.add(line, fanStart, mesh.faces.size());
    }
  }
  if (mesh.faces.empty()) detail::fail(name, "no facets");
  if (!sawEnd) result.warnings.push_back(name + ": no 'endsolid' at the end (file truncated?)");
  polygons.finish(result, name, "line");
  warnCollapsed(mesh, result.warnings, name);
  return result;
}

}  // namespace

ReadResult readStl(std::string_view data, const std::string& name) {
  if (data.empty()) detail::fail(name, "empty file");
  // Binary STL has no magic number, and some binary writers start the 80-byte header
  // with "solid" too. The size formula decides first; then text never holds a NUL byte.
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (84 + 50 * std::uint64_t{n} == data.size()) return readBinaryStl(data, name);
  }
  std::size_t start = 0;
  while (start < data.size() && detail::isSpace(data[start])) ++start;
  const bool solid = data.size() - start >= 5 && iequals(data.substr(start, 5), "solid");
  const bool hasNul = data.substr(0, 1024).find('\0') != std::string_view::npos;
  if (solid && !hasNul) return readAsciiStl(data, name);
  return readBinaryStl(data, name);
}

std::string encodeStl(const TriMesh& mesh, Encoding encoding) {
  detail::checkWritable(mesh);
  std::string out;
  if (encoding == Encoding::Binary) {
    out.reserve(84 + 50 * mesh.faces.size());
    // Must not start with "solid", or readers take the file for ASCII.
    std::string header = "binary STL written by sealdec";
    header.resize(80, ' ');
    out += header;
    detail::putLittle(out, static_cast<std::uint32_t>(mesh.faces.size()));
    for (const Triangle& t : mesh.faces) {
      const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
      const Vec3 nrm = normalized(cross(b - a, c - a));
      for (int k = 0; k < 3; ++k) detail::putLittle(out, static_cast<float>(nrm[k]));
      for (const Vec3& p : {a, b, c}) {
        for (int k = 0; k < 3; ++k) detail::putLittle(out, static_cast<float>(p[k]));
      }
      detail::putLittle(out, std::uint16_t{0});
    }
    return out;
  }
  out.reserve(mesh.faces.size() * 200 + 64);
  out += "solid sealdec\n";
  for (const Triangle& t : mesh.faces) {
    const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
    const Vec3 nrm = normalized(cross(b - a, c - a));
    out += "facet normal ";
    for (int k = 0; k < 3; ++k) {
      detail::appendDouble(out, nrm[k]);
      out += k < 2 ? ' ' : '\n';
    }
    out += " outer loop\n";
    for (const Vec3& p : {a, b, c}) {
      out += "  vertex ";
      for (int k = 0; k < 3; ++k) {
        detail::appendDouble(out, p[k]);
        out += k < 2 ? ' ' : '\n';
      }
    }
    out += " endloop\nendfacet\n";
  }
  out += "endsolid sealdec\n";
  return out;
}

void writeStl(const std::filesystem::path& path, const TriMesh& mesh, Encoding encoding) {
  writeFileBytes(path, encodeStl(mesh, encoding));
}

}  // namespace sealdec
