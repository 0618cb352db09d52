// OFF reader and writer (Geomview Object File Format, ASCII).

#include <string>

#include "io_detail.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

using detail::TextCursor;

namespace {

// The header keyword is [ST][C][N][4][n]OFF. C, N and ST add values after each vertex's
// coordinates (colour, normal, texture coordinate), which we skip; 4 and n change the
// dimension, which a triangle mesh in 3-space cannot hold.
void parseHeaderKeyword(TextCursor& in, std::vector<std::string>& warnings) {
  const std::string_view head = in.token();
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF") {
    in.fail("not an OFF file: expected the keyword OFF, found " + detail::quote(head));
  }
  std::string_view prefix = head.substr(0, head.size() - 3);
  if (prefix.starts_with("ST")) prefix.remove_prefix(2);
  if (prefix.starts_with("C")) prefix.remove_prefix(1);
  if (prefix.starts_with("N")) prefix.remove_prefix(1);
  if (!prefix.empty()) {
    in.fail("unsupported OFF variant " + detail::quote(head) + " (only 3-dimensional OFF, COFF, NOFF, STOFF)");
  }
  if (head != "OFF") {
    warnings.push_back(in.name() + ": " + std::string(head) + " per-vertex values after x y z ignored");
  }
  // "OFF BINARY" announces binary data after the header line.
  if (in.moreOnLine()) {
    const char* mark = in.position();
    const std::string_view next = in.token();
    if (next == "BINARY") in.fail("binary OFF is not supported");
    in.setPosition(mark);
  }
}

}  // namespace

ReadResult readOff(std::string_view data, const std::string& name) {
  ReadResult result;
  if (data.empty()) detail::fail(name, "empty file");
  TextCursor in(data, name, '#');
  if (!in.nextToken()) in.fail("no content: only whitespace and comments");
  parseHeaderKeyword(in, result.warnings);

  // Counts "V F [E]" on one line (E, the edge count, is ignored: writers disagree on it).
  if (!in.nextToken()) in.fail("file ends before the vertex and face counts");
  const std::int64_t nv = in.integer("the vertex count");
  const std::int64_t nf = in.integer("the face count");
  if (in.moreOnLine()) in.integer("the edge count");
  if (in.moreOnLine()) in.fail("unexpected " + detail::quote(in.peekToken()) + " after the counts");
  if (nv < 0 || nf < 0) in.fail("negative vertex or face count");
  if (static_cast<std::uint64_t>(nv) >= kInvalid)
    in.fail("too many vertices (" + std::to_string(nv) + ") for 32-bit indices");
  if (nf == 0) in.fail("the header declares no faces");

  TriMesh& mesh = result.mesh;
  // Each vertex needs at least "0 0 0\n", each face "3 0 1 2\n": a header claiming
  // billions in a small file reserves only what the bytes can hold, then fails below.
  mesh.points.reserve(detail::safeReserve(static_cast<std::uint64_t>(nv), in.remaining(), 6));
  mesh.faces.reserve(detail::safeReserve(static_cast<std::uint64_t>(nf), in.remaining(), 8));

  std::size_t extraValuesLine = 0;
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!in.nextToken()) in.fail("file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    Vec3 p;
    p.x = in.coordinate();
    p.y = in.coordinate();
    p.z = in.coordinate();
    mesh.points.push_back(p);
    if (in.moreOnLine()) {
      if (extraValuesLine == 0) extraValuesLine = in.line();
      in.skipLine();
    }
  }
  if (extraValuesLine != 0 && result.warnings.empty()) {
    result.warnings.push_back(name + ": values after x y z ignored (first on line " + std::to_string(extraValuesLine) +
                              ")");
  }

  const std::uint64_t vertexCount = static_cast<std::uint64_t>(nv);
  auto readIndex = [&]() -> Index {
    const std::int64_t v = in.integer("a vertex index");
    if (v < 0) in.fail("negative vertex index " + std::to_string(v));
    if (static_cast<std::uint64_t>(v) >= vertexCount) {
      in.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " vertices)");
    }
    return static_cast<Index>(v);
  };

  detail::PolygonTally polygons;
  std::vector<Index> corners;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!in.nextToken()) in.fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::int64_t n = in.integer("a face's corner count");
    if (n < 3) in.fail("face with " + std::to_string(n) + " corners (a face needs at least 3)");
    // Every corner takes at least two bytes: a larger n is a corrupt count, not a face.
    if (static_cast<std::uint64_t>(n) > in.remaining() / 2 + 1) {
      in.fail("face claims " + std::to_string(n) + " corners but the file ends first");
    }
    if (n == 3) {
      const Index a = readIndex();
      const Index b = readIndex();
      const Index c = readIndex();
      mesh.faces.push_back({a, b, c});
    } else {
      corners.clear();
      for (std::int64_t k = 0; k < n; ++k) corners.push_back(readIndex());
      const std::size_t fanStart = mesh.faces.size();
      detail::appendFan(mesh.faces, corners.data(), corners.size());
      polygons.add(in.line(), fanStart, mesh.faces.size());
    }
    // Values after the indices are a face colour.
    if (in.moreOnLine()) in.skipLine();
  }
  if (in.nextToken()) {
    in.fail("unexpected " + detail::quote(in.peekToken()) + " after the " + std::to_string(nv) + " vertices and " +
            std::to_string(nf) + " faces the header declares");
  }
  polygons.finish(result, name, "line");
  return result;
}

std::string encodeOff(const TriMesh& mesh) {
  detail::checkWritable(mesh);
  std::string out;
  // About 3 × 12 characters a vertex and 4 × 7 a face: one allocation for typical data.
  out.reserve(mesh.points.size() * 40 + mesh.faces.size() * 24 + 64);
  out += "OFF\n";
  detail::appendUint(out, mesh.points.size());
  out += ' ';
  detail::appendUint(out, mesh.faces.size());
  out += " 0\n";
  for (const Vec3& p : mesh.points) detail::appendPointLine(out, p);
  for (const Triangle& t : mesh.faces) {
    out += "3 ";
    detail::appendTriangleLine(out, t, 0);
  }
  return out;
}

void writeOff(const std::filesystem::path& path, const TriMesh& mesh) { writeFileBytes(path, encodeOff(mesh)); }

}  // namespace sealdec
