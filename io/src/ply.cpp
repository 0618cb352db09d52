// PLY (Stanford polygon file) reader and writer: ascii, binary little- and big-endian.

#include <algorithm>
#include <bit>
#include <string>

#include "io_detail.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

using detail::TextCursor;

namespace {

enum class PlyType { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

bool parseType(std::string_view s, PlyType& type) {
  struct Entry {
    std::string_view name;
    PlyType type;
  };
  static constexpr Entry kTypes[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::Uint8},
      {"uint8", PlyType::Uint8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::Uint16},  {"uint16", PlyType::Uint16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::Uint32},     {"uint32", PlyType::Uint32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const Entry& e : kTypes) {
    if (s == e.name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

std::size_t sizeOf(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::Uint8:
      return 1;
    case PlyType::Int16:
    case PlyType::Uint16:
      return 2;
    case PlyType::Int32:
    case PlyType::Uint32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

bool isFloat(PlyType t) { return t == PlyType::Float32 || t == PlyType::Float64; }

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;  ///< value type (item type for a list)
  bool isList = false;
  PlyType countType = PlyType::Uint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;  ///< header line, for messages
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t bodyOffset = 0;  ///< first byte after the end_header line
  std::size_t bodyLine = 0;    ///< line number of that byte (ascii)
};

Header parseHeader(std::string_view data, const std::string& name) {
  TextCursor in(data, name, '\0');
  if (in.token() != "ply") detail::fail(name, "not a PLY file: it does not start with 'ply'");
  in.skipLine();
  Header h;
  bool haveFormat = false;
  for (;;) {
    if (!in.nextToken()) in.fail("the header has no end_header line");
    const std::string_view keyword = in.token();
    if (keyword == "end_header") {
      in.skipLine();
      h.bodyOffset = static_cast<std::size_t>(in.position() - data.data());
      h.bodyLine = in.line();
      break;
    }
    if (keyword == "comment" || keyword == "obj_info") {
      in.skipLine();
      continue;
    }
    if (keyword == "format") {
      const std::string_view f = in.token();
      if (f == "ascii") {
        h.format = Format::Ascii;
      } else if (f == "binary_little_endian") {
        h.format = Format::BinaryLittle;
      } else if (f == "binary_big_endian") {
        h.format = Format::BinaryBig;
      } else {
        in.fail("unknown PLY format " + detail::quote(f));
      }
      const std::string_view version = in.token();
      if (version != "1.0" && version != "1") in.fail("unsupported PLY version " + detail::quote(version));
      haveFormat = true;
    } else if (keyword == "element") {
      Element e;
      e.name = std::string(in.token());
      if (e.name.empty()) in.fail("element without a name");
      e.line = in.line();
      const std::string_view countText = in.token();
      const auto r = std::from_chars(countText.data(), countText.data() + countText.size(), e.count);
      if (countText.empty() || r.ec != std::errc() || r.ptr != countText.data() + countText.size()) {
        in.fail("bad count " + detail::quote(countText) + " for element '" + e.name + "'");
      }
      h.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (h.elements.empty()) in.fail("property before any element");
      Property p;
      std::string_view t = in.token();
      if (t == "list") {
        p.isList = true;
        const std::string_view ct = in.token();
        if (!parseType(ct, p.countType)) in.fail("unknown list count type " + detail::quote(ct));
        if (isFloat(p.countType)) in.fail("list count type must be an integer type, not " + detail::quote(ct));
        t = in.token();
      }
      if (!parseType(t, p.type)) in.fail("unknown property type " + detail::quote(t));
      p.name = std::string(in.token());
      if (p.name.empty()) in.fail("property without a name");
      h.elements.back().properties.push_back(std::move(p));
    } else {
      in.fail("unexpected " + detail::quote(keyword) + " in the header");
    }
    if (in.moreOnLine()) in.fail("unexpected " + detail::quote(in.peekToken()) + " at the end of the header line");
  }
  if (!haveFormat) detail::fail(name, "the header has no format line");
  return h;
}

/// Where the mesh lives in the header's elements.
struct Layout {
  const Element* vertex = nullptr;
  int xyz[3] = {-1, -1, -1};  ///< property index of x, y, z in the vertex element
  const Element* face = nullptr;
  int indices = -1;  ///< property index of the vertex index list in the face element
};

Layout findLayout(const Header& h, const std::string& name) {
  Layout l;
  for (const Element& e : h.elements) {
    if (e.name == "vertex" && l.vertex == nullptr) l.vertex = &e;
    if (e.name == "face" && l.face == nullptr) l.face = &e;
  }
  if (l.vertex == nullptr) detail::fail(name, "no 'vertex' element in the header");
  if (l.face == nullptr) detail::fail(name, "no 'face' element in the header");
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < l.vertex->properties.size(); ++i) {
      const Property& p = l.vertex->properties[i];
      if (p.name == axes[k]) {
        if (p.isList) detail::failAt(name, l.vertex->line, std::string("vertex property ") + axes[k] + " is a list");
        l.xyz[k] = static_cast<int>(i);
        break;
      }
    }
    if (l.xyz[k] < 0)
      detail::failAt(name, l.vertex->line, std::string("the vertex element has no property ") + axes[k]);
  }
  for (std::size_t i = 0; i < l.face->properties.size(); ++i) {
    const Property& p = l.face->properties[i];
    if (p.name == "vertex_indices" || p.name == "vertex_index") {
      if (!p.isList) detail::failAt(name, l.face->line, "face property " + p.name + " is not a list");
      if (isFloat(p.type)) detail::failAt(name, l.face->line, "face property " + p.name + " has a floating-point type");
      l.indices = static_cast<int>(i);
      break;
    }
  }
  if (l.indices < 0) detail::failAt(name, l.face->line, "the face element has no list property vertex_indices");
  if (l.vertex->count >= kInvalid)
    detail::fail(name, "too many vertices (" + std::to_string(l.vertex->count) + ") for 32-bit indices");
  if (l.face->count == 0) detail::fail(name, "the header declares no faces");
  return l;
}

/// Gathers faces and checks their indices, the same way for every encoding.
class FaceSink {
 public:
  FaceSink(TriMesh& mesh, bool verticesKnown) : mesh_(mesh), verticesKnown_(verticesKnown) {}

  void begin() { corners_.clear(); }
  /// Adds one corner; returns a message if it is invalid (the caller adds the location).
  const char* add(std::int64_t v) {
    if (v < 0) return "negative vertex index";
    if (static_cast<std::uint64_t>(v) >= kInvalid) return "vertex index out of range";
    if (verticesKnown_ && static_cast<std::uint64_t>(v) >= mesh_.points.size()) return "vertex index out of range";
    corners_.push_back(static_cast<Index>(v));
    return nullptr;
  }
  /// Finishes one face; `where` is a line or a face number for the polygon warning.
  void end(std::size_t where) {
    if (corners_.size() == 3) {
      mesh_.faces.push_back({corners_[0], corners_[1], corners_[2]});
    } else {
      const std::size_t fanStart = mesh_.faces.size();
      detail::appendFan(mesh_.faces, corners_.data(), corners_.size());
      polygons.add(where, fanStart, mesh_.faces.size());
    }
  }
  detail::PolygonTally polygons;

 private:
  TriMesh& mesh_;
  bool verticesKnown_;
  std::vector<Index> corners_;
};

std::string indexMessage(const char* problem, std::int64_t v, const TriMesh& mesh) {
  return std::string(problem) + " " + std::to_string(v) + " (" + std::to_string(mesh.points.size()) + " vertices)";
}

// ---------------------------------------------------------------------------------
// ASCII body

void readAsciiBody(std::string_view body, const Header& h, const Layout& l, ReadResult& result,
                   const std::string& name) {
  TextCursor in(body, name, '\0');
  in.setLine(h.bodyLine);
  TriMesh& mesh = result.mesh;
  bool verticesRead = false;
  detail::PolygonTally polygons;

  auto nextValue = [&](const Element& e, std::uint64_t i) {
    if (!in.nextToken()) {
      in.fail("file ends in " + e.name + " " + std::to_string(i) + " of " + std::to_string(e.count));
    }
  };

  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;  // nothing to read, however large the count
    if (&e == l.vertex) {
      mesh.points.reserve(detail::safeReserve(e.count, in.remaining(), 2 * e.properties.size()));
      for (std::uint64_t i = 0; i < e.count; ++i) {
        Vec3 p;
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& prop = e.properties[k];
          if (prop.isList) {
            nextValue(e, i);
            const std::int64_t n = in.integer("a list count");
            if (n < 0) in.fail("negative list count " + std::to_string(n));
            for (std::int64_t j = 0; j < n; ++j) {
              nextValue(e, i);
              in.number("a list value");
            }
            continue;
          }
          nextValue(e, i);
          if (static_cast<int>(k) == l.xyz[0]) {
            p.x = in.coordinate();
          } else if (static_cast<int>(k) == l.xyz[1]) {
            p.y = in.coordinate();
          } else if (static_cast<int>(k) == l.xyz[2]) {
            p.z = in.coordinate();
          } else {
            in.number("a property value");
          }
        }
        mesh.points.push_back(p);
      }
      verticesRead = true;
    } else if (&e == l.face) {
      FaceSink sink(mesh, verticesRead);
      mesh.faces.reserve(detail::safeReserve(e.count, in.remaining(), 8));
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& prop = e.properties[k];
          nextValue(e, i);
          if (!prop.isList) {
            in.number("a property value");
            continue;
          }
          const std::size_t faceLine = in.line();
          const std::int64_t n = in.integer("a list count");
          if (static_cast<int>(k) != l.indices) {
            if (n < 0) in.fail("negative list count " + std::to_string(n));
            for (std::int64_t j = 0; j < n; ++j) {
              nextValue(e, i);
              in.number("a list value");
            }
            continue;
          }
          if (n < 3) in.fail("face with " + std::to_string(n) + " corners (a face needs at least 3)");
          sink.begin();
          for (std::int64_t j = 0; j < n; ++j) {
            nextValue(e, i);
            const std::int64_t v = in.integer("a vertex index");
            if (const char* problem = sink.add(v)) in.fail(indexMessage(problem, v, mesh));
          }
          sink.end(faceLine);
        }
      }
      polygons = sink.polygons;
    } else {
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (const Property& prop : e.properties) {
          nextValue(e, i);
          if (prop.isList) {
            const std::int64_t n = in.integer("a list count");
            if (n < 0) in.fail("negative list count " + std::to_string(n));
            for (std::int64_t j = 0; j < n; ++j) {
              nextValue(e, i);
              in.number("a list value");
            }
          } else {
            in.number("a property value");
          }
        }
      }
    }
  }
  if (in.nextToken())
    in.fail("unexpected " + detail::quote(in.peekToken()) + " after the last element the header declares");
  polygons.finish(result, name, "line");
}

// ---------------------------------------------------------------------------------
// Binary body

class BinaryCursor {
 public:
  BinaryCursor(std::string_view body, bool swap, const std::string& name)
      : p_(reinterpret_cast<const unsigned char*>(body.data())), end_(p_ + body.size()), swap_(swap), name_(name) {}

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  [[noreturn]] void truncated(const Element& e, std::uint64_t i) const {
    detail::fail(name_,
                 "truncated data: file ends in " + e.name + " " + std::to_string(i) + " of " + std::to_string(e.count));
  }
  void need(std::size_t bytes, const Element& e, std::uint64_t i) const {
    if (bytes > remaining()) truncated(e, i);
  }
  void skip(std::size_t bytes) { p_ += bytes; }
  [[noreturn]] void fail(const std::string& message) const { detail::fail(name_, message); }

  /// One value as a double; the caller has checked there are sizeOf(t) bytes.
  double real(PlyType t) {
    switch (t) {
      case PlyType::Int8:
        return get<std::int8_t>();
      case PlyType::Uint8:
        return get<std::uint8_t>();
      case PlyType::Int16:
        return get<std::int16_t>();
      case PlyType::Uint16:
        return get<std::uint16_t>();
      case PlyType::Int32:
        return get<std::int32_t>();
      case PlyType::Uint32:
        return get<std::uint32_t>();
      case PlyType::Float32:
        return get<float>();
      case PlyType::Float64:
        return get<double>();
    }
    return 0;
  }
  /// One integer value (integer types only): every PLY integer type is at most 32 bits
  /// wide, so its value is exact as a double.
  std::int64_t integer(PlyType t) { return static_cast<std::int64_t>(real(t)); }

 private:
  template <class T>
  T get() {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p_, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    p_ += sizeof(T);
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  const unsigned char* p_;
  const unsigned char* end_;
  bool swap_;
  const std::string& name_;
};

/// Bytes of one instance when every property is a scalar, else 0.
std::size_t fixedSize(const Element& e) {
  std::size_t size = 0;
  for (const Property& p : e.properties) {
    if (p.isList) return 0;
    size += sizeOf(p.type);
  }
  return size;
}

/// Fewest bytes one instance can take (lists may be empty).
std::size_t minimumSize(const Element& e) {
  std::size_t size = 0;
  for (const Property& p : e.properties) size += p.isList ? sizeOf(p.countType) : sizeOf(p.type);
  return size;
}

/// Skips a list property; the list count has not been read yet.
void skipList(BinaryCursor& in, const Property& p, const Element& e, std::uint64_t i) {
  in.need(sizeOf(p.countType), e, i);
  const std::int64_t n = in.integer(p.countType);
  if (n < 0) in.fail("negative list count " + std::to_string(n) + " in " + e.name + " " + std::to_string(i));
  const std::uint64_t bytes = static_cast<std::uint64_t>(n) * sizeOf(p.type);
  if (bytes > in.remaining()) in.truncated(e, i);
  in.skip(static_cast<std::size_t>(bytes));
}

void readBinaryBody(std::string_view body, const Header& h, const Layout& l, ReadResult& result,
                    const std::string& name) {
  const bool fileLittle = h.format == Format::BinaryLittle;
  const bool hostLittle = std::endian::native == std::endian::little;
  BinaryCursor in(body, fileLittle != hostLittle, name);
  TriMesh& mesh = result.mesh;
  bool verticesRead = false;
  detail::PolygonTally polygons;

  for (const Element& e : h.elements) {
    if (e.properties.empty()) continue;
    const std::size_t fixed = fixedSize(e);
    if (fixed != 0 && e.count > in.remaining() / fixed) {
      detail::fail(name, "truncated data: the header declares " + std::to_string(e.count) + " " + e.name +
                             " elements of " + std::to_string(fixed) + " bytes but " + std::to_string(in.remaining()) +
                             " bytes remain");
    }
    if (&e == l.vertex) {
      mesh.points.reserve(detail::safeReserve(e.count, in.remaining(), minimumSize(e)));
      for (std::uint64_t i = 0; i < e.count; ++i) {
        double xyz[3] = {0, 0, 0};
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& prop = e.properties[k];
          if (prop.isList) {
            skipList(in, prop, e, i);
            continue;
          }
          in.need(sizeOf(prop.type), e, i);
          const int ik = static_cast<int>(k);
          const int axis = ik == l.xyz[0] ? 0 : ik == l.xyz[1] ? 1 : ik == l.xyz[2] ? 2 : -1;
          if (axis < 0) {
            in.skip(sizeOf(prop.type));
          } else {
            xyz[axis] = in.real(prop.type);
          }
        }
        if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
          detail::fail(name, "vertex " + std::to_string(i) + " has a non-finite coordinate");
        }
        mesh.points.push_back({xyz[0], xyz[1], xyz[2]});
      }
      verticesRead = true;
    } else if (&e == l.face) {
      FaceSink sink(mesh, verticesRead);
      mesh.faces.reserve(detail::safeReserve(e.count, in.remaining(), std::max<std::size_t>(minimumSize(e), 1)));
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& prop = e.properties[k];
          if (!prop.isList) {
            in.need(sizeOf(prop.type), e, i);
            in.skip(sizeOf(prop.type));
            continue;
          }
          if (static_cast<int>(k) != l.indices) {
            skipList(in, prop, e, i);
            continue;
          }
          in.need(sizeOf(prop.countType), e, i);
          const std::int64_t n = in.integer(prop.countType);
          if (n < 3)
            detail::fail(
                name, "face " + std::to_string(i) + " has " + std::to_string(n) + " corners (a face needs at least 3)");
          const std::uint64_t bytes = static_cast<std::uint64_t>(n) * sizeOf(prop.type);
          if (bytes > in.remaining()) in.truncated(e, i);
          sink.begin();
          for (std::int64_t j = 0; j < n; ++j) {
            const std::int64_t v = in.integer(prop.type);
            if (const char* problem = sink.add(v)) {
              detail::fail(name, "face " + std::to_string(i) + ": " + indexMessage(problem, v, mesh));
            }
          }
          sink.end(i);
        }
      }
      polygons = sink.polygons;
    } else {
      for (std::uint64_t i = 0; i < e.count; ++i) {
        if (fixed != 0) {
          // Checked against the remaining bytes above.
          in.skip(static_cast<std::size_t>(e.count - i) * fixed);
          break;
        }
        for (const Property& prop : e.properties) {
          if (prop.isList) {
            skipList(in, prop, e, i);
          } else {
            in.need(sizeOf(prop.type), e, i);
            in.skip(sizeOf(prop.type));
          }
        }
      }
    }
  }
  if (in.remaining() != 0) {
    result.warnings.push_back(name + ": " + std::to_string(in.remaining()) + " bytes after the last element ignored");
  }
  polygons.finish(result, name, "face");
}

}  // namespace

ReadResult readPly(std::string_view data, const std::string& name) {
  ReadResult result;
  if (data.empty()) detail::fail(name, "empty file");
  const Header header = parseHeader(data, name);
  const Layout layout = findLayout(header, name);
  const std::string_view body = data.substr(header.bodyOffset);
  if (header.format == Format::Ascii) {
    readAsciiBody(body, header, layout, result, name);
  } else {
    readBinaryBody(body, header, layout, result, name);
  }
  // A face element before the vertex element could not be range-checked as it was read.
  const std::size_t nv = result.mesh.points.size();
  for (std::size_t f = 0; f < result.mesh.faces.size(); ++f) {
    for (Index v : result.mesh.faces[f]) {
      if (v >= nv) {
        detail::fail(name, "triangle " + std::to_string(f) + " references vertex " + std::to_string(v) +
                               " but there are " + std::to_string(nv) + " vertices");
      }
    }
  }
  return result;
}

std::string encodePly(const TriMesh& mesh, Encoding encoding) {
  detail::checkWritable(mesh);
  const bool binary = encoding == Encoding::Binary;
  // int is what most readers expect; uint only when indices need the 32nd bit.
  const bool wideIndices = mesh.points.size() > static_cast<std::size_t>(INT32_MAX);
  std::string out;
  out += "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by sealdec\nelement vertex ";
  detail::appendUint(out, mesh.points.size());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  detail::appendUint(out, mesh.faces.size());
  out += wideIndices ? "\nproperty list uchar uint vertex_indices\nend_header\n"
                     : "\nproperty list uchar int vertex_indices\nend_header\n";
  if (binary) {
    out.reserve(out.size() + mesh.points.size() * 24 + mesh.faces.size() * 13);
    for (const Vec3& p : mesh.points) {
      detail::putLittle(out, p.x);
      detail::putLittle(out, p.y);
      detail::putLittle(out, p.z);
    }
    for (const Triangle& t : mesh.faces) {
      out += static_cast<char>(3);
      for (Index v : t) detail::putLittle(out, v);
    }
  } else {
    out.reserve(out.size() + mesh.points.size() * 40 + mesh.faces.size() * 24);
    for (const Vec3& p : mesh.points) detail::appendPointLine(out, p);
    for (const Triangle& t : mesh.faces) {
      out += "3 ";
      detail::appendTriangleLine(out, t, 0);
    }
  }
  return out;
}

void writePly(const std::filesystem::path& path, const TriMesh& mesh, Encoding encoding) {
  writeFileBytes(path, encodePly(mesh, encoding));
}

}  // namespace sealdec
