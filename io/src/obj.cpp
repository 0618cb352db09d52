// Wavefront OBJ reader and writer: geometry only (v and f statements).

#include <string>

#include "io_detail.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

using detail::TextCursor;

namespace {

// Statements that carry no surface geometry; skipped without a word.
bool isQuietlyIgnored(std::string_view keyword) {
  static constexpr std::string_view kQuiet[] = {
      "vt",     "vn",   "vp",   "g",     "o",        "s",        "usemtl",     "mtllib",    "usemap",
      "maplib", "mg",   "lod",  "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "cstype",
      "deg",    "bmat", "step", "curv",  "curv2",    "surf",     "parm",       "trim",      "hole",
      "scrv",   "sp",   "end",  "con",   "ctech",    "stech"};
  for (std::string_view q : kQuiet) {
    if (keyword == q) return true;
  }
  return false;
}

struct IgnoredTally {
  std::size_t count = 0;
  std::size_t firstLine = 0;
  std::string firstKeyword;
};

}  // namespace

ReadResult readObj(std::string_view data, const std::string& name) {
  ReadResult result;
  if (data.empty()) detail::fail(name, "empty file");
  TextCursor in(data, name, '#');
  TriMesh& mesh = result.mesh;

  // Positive indices may in principle point at vertices defined further down, so they
  // are range-checked at the end; the largest one and its line suffice for the message.
  std::uint64_t maxIndex = 0;
  std::size_t maxIndexLine = 0;
  detail::PolygonTally polygons;
  IgnoredTally ignored;
  std::vector<Index> corners;

  while (in.nextToken()) {
    const std::string_view keyword = in.token();
    if (keyword == "v") {
      if (mesh.points.size() >= kInvalid - 1) in.fail("too many vertices for 32-bit indices");
      Vec3 p;
      p.x = in.coordinate();
      p.y = in.coordinate();
      p.z = in.coordinate();
      mesh.points.push_back(p);
      // A fourth value is a weight w or the start of an r g b colour: both ignored.
      in.skipLine();
    } else if (keyword == "f") {
      corners.clear();
      while (in.moreOnLine()) {
        // One corner: v, v/t, v//n or v/t/n. Only v matters; t and n are checked for form.
        const std::int64_t v = in.integerPrefix("a vertex index");
        for (int slash = 0; slash < 2 && in.consume('/'); ++slash) {
          if (in.startsNumber()) in.integerPrefix("a texture or normal index");
        }
        if (!in.atDelimiter()) in.fail("malformed face corner " + detail::quote(in.peekToken()));
        std::uint64_t absolute = 0;
        if (v > 0) {
          absolute = static_cast<std::uint64_t>(v);
        } else if (v < 0) {
          // -1 is the most recently defined vertex.
          const std::int64_t resolved = static_cast<std::int64_t>(mesh.points.size()) + 1 + v;
          if (resolved < 1) {
            in.fail("relative vertex index " + std::to_string(v) + " reaches before the first vertex (" +
                    std::to_string(mesh.points.size()) + " defined so far)");
          }
          absolute = static_cast<std::uint64_t>(resolved);
        } else {
          in.fail("vertex index 0 (OBJ indices start at 1)");
        }
        if (absolute >= kInvalid) in.fail("vertex index " + std::to_string(v) + " out of range");
        if (absolute > maxIndex) {
          maxIndex = absolute;
          maxIndexLine = in.line();
        }
        corners.push_back(static_cast<Index>(absolute - 1));
      }
      if (corners.size() < 3)
        in.fail("face with " + std::to_string(corners.size()) + " corners (a face needs at least 3)");
      if (corners.size() == 3) {
        mesh.faces.push_back({corners[0], corners[1], corners[2]});
      } else {
        const std::size_t fanStart = mesh.faces.size();
        detail::appendFan(mesh.faces, corners.data(), corners.size());
        polygons.add(in.line(), fanStart, mesh.faces.size());
      }
    } else if (isQuietlyIgnored(keyword)) {
      in.skipLine();
    } else {
      // l (polylines), p (points) and anything unknown: not part of a closed surface,
      // but worth a word, since a user may have expected them to matter.
      if (ignored.count++ == 0) {
        ignored.firstLine = in.line();
        ignored.firstKeyword = detail::quote(keyword);
      }
      in.skipLine();
    }
  }

  if (mesh.faces.empty()) detail::fail(name, "no faces (no 'f' statements)");
  if (maxIndex > mesh.points.size()) {
    detail::failAt(name, maxIndexLine,
                   "vertex index " + std::to_string(maxIndex) + " out of range (" + std::to_string(mesh.points.size()) +
                       " vertices)");
  }
  polygons.finish(result, name, "line");
  if (ignored.count != 0) {
    result.warnings.push_back(name + ": " + std::to_string(ignored.count) +
                              " statements other than v and f ignored (first " + ignored.firstKeyword + " on line " +
                              std::to_string(ignored.firstLine) + ")");
  }
  return result;
}

std::string encodeObj(const TriMesh& mesh) {
  detail::checkWritable(mesh);
  std::string out;
  out.reserve(mesh.points.size() * 40 + mesh.faces.size() * 24 + 64);
  for (const Vec3& p : mesh.points) {
    out += "v ";
    detail::appendPointLine(out, p);
  }
  for (const Triangle& t : mesh.faces) {
    out += "f ";
    detail::appendTriangleLine(out, t, 1);
  }
  return out;
}

void writeObj(const std::filesystem::path& path, const TriMesh& mesh) { writeFileBytes(path, encodeObj(mesh)); }

}  // namespace sealdec
