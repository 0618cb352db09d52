#pragma once
// Private helpers shared by the readers and writers of sealdec_io: error messages that
// name file and line, a text cursor over a whole file held in memory, number
// formatting that round-trips, the lines and bytes the writers share, and fan triangulation.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/error.h"
#include "sealdec/mesh.h"
#include "sealdec/mesh_io.h"

namespace sealdec::detail {

/// A token as it may appear inside a one-line message: at most 32 characters, bytes
/// that are not printable ASCII shown as '?', so binary garbage cannot break the line.
inline std::string quote(std::string_view token) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(token.size(), 32);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > n) out += "...";
  out += "'";
  return out;
}

[[noreturn]] inline void fail(const std::string& name, const std::string& message) {
  throw Error(ErrorCode::ParseError, name + ": " + message);
}
[[noreturn]] inline void failAt(const std::string& name, std::size_t line, const std::string& message) {
  throw Error(ErrorCode::ParseError, name + ":" + std::to_string(line) + ": " + message);
}

inline bool isInlineSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool isSpace(char c) { return isInlineSpace(c) || c == '\n'; }

/// Walks a text file held in memory, token by token, counting lines so that every
/// error can say where it is. Numbers are parsed with std::from_chars (no locale, no
/// allocation); a number must end at whitespace, the end, or the comment character.
class TextCursor {
 public:
  /// `comment` starts a comment running to the end of the line; '\0' for none.
  TextCursor(std::string_view data, const std::string& name, char comment)
      : begin_(data.data()), p_(data.data()), end_(data.data() + data.size()), name_(name), comment_(comment) {}

  std::size_t line() const { return line_; }
  /// For a cursor over the body of a file whose header was read separately.
  void setLine(std::size_t line) { line_ = line; }
  const std::string& name() const { return name_; }
  bool atEnd() const { return p_ == end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

  /// Fails at the current line. At the end of a file whose last line is terminated,
  /// that is the last line, not the empty one after it.
  [[noreturn]] void fail(const std::string& message) const {
    const bool afterFinalNewline = p_ == end_ && p_ != begin_ && end_[-1] == '\n' && line_ > 1;
    failAt(name_, afterFinalNewline ? line_ - 1 : line_, message);
  }

  /// Skips whitespace, newlines and comments up to the next token. False at the end.
  bool nextToken() {
    for (;;) {
      while (p_ != end_ && isInlineSpace(*p_)) ++p_;
      if (p_ == end_) return false;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
      } else if (comment_ != '\0' && *p_ == comment_) {
        skipLine();
      } else {
        return true;
      }
    }
  }

  /// Skips spaces on the current line. True if a token follows before the line ends
  /// (a comment counts as the end of the line).
  bool moreOnLine() {
    while (p_ != end_ && isInlineSpace(*p_)) ++p_;
    return p_ != end_ && *p_ != '\n' && !(comment_ != '\0' && *p_ == comment_);
  }

  /// Moves past the next newline (or to the end).
  void skipLine() {
    const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    if (nl == nullptr) {
      p_ = end_;
    } else {
      p_ = static_cast<const char*>(nl) + 1;
      ++line_;
    }
  }

  /// The rest of the current line, without its line end; the cursor moves past it.
  std::string_view restOfLine() {
    const char* start = p_;
    const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    const char* stop = nl ? static_cast<const char*>(nl) : end_;
    p_ = stop;
    std::string_view s(start, static_cast<std::size_t>(stop - start));
    while (!s.empty() && isInlineSpace(s.back())) s.remove_suffix(1);
    return s;
  }

  /// The next token on the current line (empty if the line has no more).
  std::string_view token() {
    if (!moreOnLine()) return {};
    const char* start = p_;
    while (p_ != end_ && !isSpace(*p_) && !(comment_ != '\0' && *p_ == comment_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

  /// A number on the current line; `what` names it in the error if it is missing.
  double number(const char* what) {
    const char* s = startNumber(what);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s, end_, v);
    finishNumber(ptr, ec, what);
    return v;
  }

  /// A coordinate: a number that must be finite.
  double coordinate() {
    const char* start = p_;
    const double v = number("a coordinate");
    if (!std::isfinite(v))
      fail("non-finite coordinate " + quote(std::string_view(start, static_cast<std::size_t>(p_ - start))));
    return v;
  }

  /// A decimal integer on the current line.
  std::int64_t integer(const char* what) {
    const char* s = startNumber(what);
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s, end_, v);
    finishNumber(ptr, ec, what);
    return v;
  }

  /// A decimal integer on the current line that may be followed directly by other
  /// characters (OBJ's "7/3/2"); the caller checks what follows.
  std::int64_t integerPrefix(const char* what) {
    const char* s = startNumber(what);
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s, end_, v);
    if (ec == std::errc::invalid_argument) fail(std::string("expected ") + what + ", found " + quote(peekToken()));
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " out of range: " + quote(peekToken()));
    p_ = ptr;
    return v;
  }
  /// Moves past `c` if it is the next character.
  bool consume(char c) {
    if (p_ != end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }
  /// True if the next character can start a decimal integer.
  bool startsNumber() const { return p_ != end_ && ((*p_ >= '0' && *p_ <= '9') || *p_ == '-' || *p_ == '+'); }
  /// True at whitespace, the end, or a comment.
  bool atDelimiter() const { return p_ == end_ || isSpace(*p_) || (comment_ != '\0' && *p_ == comment_); }

  /// The token at the cursor, for messages (does not move).
  std::string_view peekToken() const {
    const char* q = p_;
    while (q != end_ && isInlineSpace(*q)) ++q;
    const char* start = q;
    while (q != end_ && !isSpace(*q)) ++q;
    return {start, static_cast<std::size_t>(q - start)};
  }

  const char* position() const { return p_; }
  void setPosition(const char* p) { p_ = p; }

 private:
  const char* startNumber(const char* what) {
    if (!moreOnLine()) fail(std::string("expected ") + what + ", found the end of the line");
    const char* s = p_;
    // from_chars takes no leading '+', which some writers emit.
    if (*s == '+' && s + 1 != end_ && s[1] != '-' && s[1] != '+') ++s;
    return s;
  }
  void finishNumber(const char* ptr, std::errc ec, const char* what) {
    const bool delimited = ptr == end_ || isSpace(*ptr) || (comment_ != '\0' && *ptr == comment_);
    if (ec == std::errc::invalid_argument || !delimited) {
      fail(std::string("expected ") + what + ", found " + quote(peekToken()));
    }
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " out of range: " + quote(peekToken()));
    p_ = ptr;
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  const std::string& name_;
  char comment_;
  std::size_t line_ = 1;
};

/// Appends the shortest decimal form that reads back to the same double.
inline void appendDouble(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
inline void appendUint(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// Appends "x y z\n", each coordinate as appendDouble writes it: a vertex line of the text
/// formats (after its keyword, if the format has one).
inline void appendPointLine(std::string& out, const Vec3& p) {
  appendDouble(out, p.x);
  out += ' ';
  appendDouble(out, p.y);
  out += ' ';
  appendDouble(out, p.z);
  out += '\n';
}

/// Appends "a b c\n", the corners of t plus `base` (0 for OFF and PLY, 1 for OBJ): a face
/// line of the text formats (after its keyword or count).
inline void appendTriangleLine(std::string& out, const Triangle& t, std::uint64_t base) {
  appendUint(out, t[0] + base);
  out += ' ';
  appendUint(out, t[1] + base);
  out += ' ';
  appendUint(out, t[2] + base);
  out += '\n';
}

/// Appends v's bytes in little-endian order (the binary PLY and STL layouts).
template <class T>
void putLittle(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

/// Appends the fan v0 v1 v2, v0 v2 v3, ... of a polygon with n >= 3 corners.
inline void appendFan(std::vector<Triangle>& faces, const Index* corners, std::size_t n) {
  for (std::size_t k = 1; k + 1 < n; ++k) faces.push_back({corners[0], corners[k], corners[k + 1]});
}

/// Counts fan-triangulated polygons so that one warning can summarise them, and records
/// their fans so that the reader can say which input face each triangle came from.
struct PolygonTally {
  std::size_t count = 0;
  std::size_t first = 0;  ///< line (text formats) or face number (binary) of the first
  /// (first triangle, end) of each polygon's fan, in file order.
  std::vector<std::pair<std::size_t, std::size_t>> fans;

  void add(std::size_t where, std::size_t fanBegin, std::size_t fanEnd) {
    if (count++ == 0) first = where;
    fans.emplace_back(fanBegin, fanEnd);
  }
  /// Adds the warning and, when there were polygons, ReadResult::polygonOfTriangle.
  void finish(ReadResult& result, const std::string& name, const char* where) const {
    if (count == 0) return;
    result.warnings.push_back(name + ": " + std::to_string(count) + (count == 1 ? " polygon" : " polygons") +
                              " with more than 3 corners fan-triangulated (first at " + where + " " +
                              std::to_string(first) + ")");
    const std::size_t triangles = result.mesh.faces.size();
    result.polygonOfTriangle.resize(triangles);
    Index polygon = 0;
    auto fan = fans.begin();
    for (std::size_t t = 0; t < triangles; ++polygon) {
      const std::size_t end = fan != fans.end() && fan->first == t ? (fan++)->second : t + 1;
      for (; t < end; ++t) result.polygonOfTriangle[t] = polygon;
    }
    result.polygons = polygon;
  }
};

/// Capacity worth reserving for `count` items claimed by a header when each item needs
/// at least `minBytes` of the `available` bytes: never more than the data can hold.
inline std::size_t safeReserve(std::uint64_t count, std::size_t available, std::size_t minBytes) {
  const std::uint64_t cap = available / (minBytes == 0 ? 1 : minBytes);
  return static_cast<std::size_t>(std::min<std::uint64_t>(count, cap));
}

/// Writers refuse meshes that would produce a file no reader accepts.
inline void checkWritable(const TriMesh& mesh) {
  const std::size_t nv = mesh.points.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (Index v : mesh.faces[f]) {
      if (v >= nv) {
        throw Error(ErrorCode::InvalidArgument, "cannot write mesh: face " + std::to_string(f) + " references vertex " +
                                                    std::to_string(v) + " but there are " + std::to_string(nv) +
                                                    " vertices");
      }
    }
  }
}

}  // namespace sealdec::detail
