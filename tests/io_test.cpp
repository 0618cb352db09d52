// Tests of the io module: mesh and label files, their round trips and every way a file
// can be wrong.

#include <doctest/doctest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "sealdec/error.h"
#include "sealdec/mesh.h"
#include "sealdec/mesh_io.h"
#include "sealdec/seg_io.h"

namespace fs = std::filesystem;
using namespace sealdec;

namespace {

/// A fresh directory under the system's temp directory, removed with its content.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path =
        fs::temp_directory_path() / ("sealdec_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path file(const std::string& name) const { return path / name; }
};

fs::path writeBytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(out.good());
  return path;
}

/// Runs `f`, which must throw sealdec::Error with `code` and a message containing every
/// string in `parts`. Returns the message for further checks.
std::string expectError(const std::function<void()>& f, ErrorCode code, const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const Error& e) {
    const std::string msg = e.what();
    INFO("message: " << msg);
    CHECK(std::string(toString(e.code())) == toString(code));
    for (const std::string& part : parts) CHECK(msg.find(part) != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
    return msg;
  } catch (const std::exception& e) {
    FAIL("expected sealdec::Error, got std::exception: " << e.what());
    return {};
  }
  FAIL("expected sealdec::Error, nothing was thrown");
  return {};
}

/// Reads a file that must be rejected with ParseError; the message must name the file
/// and, for text formats, contain ":line:".
void expectParseError(const fs::path& path, int line = 0) {
  std::vector<std::string> parts = {path.filename().string()};
  if (line > 0) parts.push_back(path.filename().string() + ":" + std::to_string(line) + ":");
  expectError([&] { readMesh(path); }, ErrorCode::ParseError, parts);
}

/// A closed tetrahedron with coordinates that stress round-tripping: non-terminating
/// binary fractions, a subnormal, a huge and a tiny magnitude, a negative zero.
TriMesh trickyTetrahedron() {
  TriMesh m;
  m.points = {{0.1, 1.0 / 3.0, -2.0 / 7.0},
              {1e308, 5e-324, -0.0},
              {123456789.123456789, -1e-300, 0.30000000000000004},
              {std::nextafter(1.0, 2.0), -1.7976931348623157e308, 2.2250738585072014e-308}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

/// The same shape with float-representable coordinates (binary STL stores floats).
TriMesh floatTetrahedron() {
  TriMesh m;
  m.points = {{0.25, 0.5, -1.0}, {1.5, 0.0, 0.0}, {0.0, 2.0, 0.125}, {-0.75, 0.5, 3.0}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

void checkSameBits(const TriMesh& a, const TriMesh& b) {
  REQUIRE(a.points.size() == b.points.size());
  REQUIRE(a.faces.size() == b.faces.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      INFO("vertex " << i << " axis " << k);
      // Bitwise, so that -0 and subnormals really survive.
      CHECK(std::bit_cast<std::uint64_t>(a.points[i][k]) == std::bit_cast<std::uint64_t>(b.points[i][k]));
    }
  }
  for (std::size_t f = 0; f < a.faces.size(); ++f) CHECK(a.faces[f] == b.faces[f]);
}

std::string offOf(const std::string& body) { return "OFF\n" + body; }

template <class T>
void put(std::string& out, T v, bool big = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

/// A binary STL of `mesh` written by hand (independent of the writer under test).
std::string handBinaryStl(const std::vector<std::array<Vec3, 3>>& tris) {
  std::string s(80, ' ');
  put(s, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) put(s, 0.0f);
    for (const Vec3& p : t) {
      for (int k = 0; k < 3; ++k) put(s, static_cast<float>(p[k]));
    }
    put(s, std::uint16_t{0});
  }
  return s;
}

}  // namespace

// ------------------------------------------------------------------------------------
// Round trips

TEST_CASE("io: round trip OFF, OBJ, PLY binary and ASCII are bit-exact") {
  TempDir dir;
  const TriMesh m = trickyTetrahedron();
  struct Case {
    const char* file;
    WriteOptions options;
  };
  const Case cases[] = {{"t.off", {}},
                        {"t.obj", {}},
                        {"t.ply", {Encoding::Binary}},
                        {"ta.ply", {Encoding::Ascii}},
                        {"ta.stl", {Encoding::Ascii}}};
  for (const Case& c : cases) {
    CAPTURE(c.file);
    const fs::path path = dir.file(c.file);
    writeMesh(path, m, c.options);
    const ReadResult r = readMeshWithWarnings(path);
    CHECK(r.warnings.empty());
    if (std::string(c.file).ends_with(".stl")) {
      // Welding numbers vertices by first appearance: 0 2 1 3 for this face order.
      // -0 welds to +0, so compare values and the face structure after renumbering.
      REQUIRE(r.mesh.points.size() == 4);
      REQUIRE(r.mesh.faces.size() == 4);
      const Index order[4] = {0, 2, 1, 3};
      for (Index i = 0; i < 4; ++i) CHECK(r.mesh.points[i] == m.points[order[i]]);
      for (std::size_t f = 0; f < 4; ++f) {
        for (int k = 0; k < 3; ++k) CHECK(order[r.mesh.faces[f][k]] == m.faces[f][k]);
      }
    } else {
      checkSameBits(m, r.mesh);
    }
  }
}

TEST_CASE("io: round trip binary STL welds corners back into shared vertices") {
  TempDir dir;
  const TriMesh m = floatTetrahedron();
  const fs::path path = dir.file("t.stl");
  writeStl(path, m);
  CHECK(fs::file_size(path) == 84 + 50 * 4);
  const TriMesh r = readMesh(path);
  REQUIRE(r.points.size() == 4);  // 12 corners weld to 4 vertices
  REQUIRE(r.faces.size() == 4);
  for (std::size_t f = 0; f < 4; ++f) {
    for (int k = 0; k < 3; ++k) CHECK(r.points[r.faces[f][k]] == m.points[m.faces[f][k]]);
  }
  // First-appearance numbering: face 0 is (0 2 1) in the source.
  CHECK(r.faces[0] == Triangle{0, 1, 2});
}

TEST_CASE("io: STL welding folds -0 into +0 and keeps distinct close points apart") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  const Vec3 a2{-0.0, 0, -0.0};                     // same point as a
  const Vec3 c2{0, std::nextafter(1.0f, 2.0f), 0};  // one float ulp from c
  const ReadResult r = readStl(handBinaryStl({{a, b, c}, {a2, c2, b}}), "w.stl");
  CHECK(r.mesh.points.size() == 4);
  CHECK(r.mesh.faces[1][0] == 0);
  CHECK(r.mesh.faces[1][1] == 3);
  CHECK(r.mesh.faces[1][2] == 1);
}

TEST_CASE("io: encode/decode round trip over buffers for a larger mesh") {
  // A grid-like triangulated patch with unreferenced vertex at the end: kept.
  TriMesh m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 300; ++i) m.points.push_back({u(rng), u(rng), u(rng)});
  for (Index i = 0; i + 2 < 299; ++i) m.faces.push_back({i, i + 1, i + 2});
  checkSameBits(m, readOff(encodeOff(m), "m.off").mesh);
  checkSameBits(m, readObj(encodeObj(m), "m.obj").mesh);
  checkSameBits(m, readPly(encodePly(m, Encoding::Binary), "m.ply").mesh);
  checkSameBits(m, readPly(encodePly(m, Encoding::Ascii), "m.ply").mesh);
  CHECK(readOff(encodeOff(m), "m.off").mesh.points.size() == 300);
}

TEST_CASE("io: dispatch by extension is case-insensitive, and an explicit format overrides") {
  TempDir dir;
  const TriMesh m = floatTetrahedron();
  writeBytes(dir.file("UP.OFF"), encodeOff(m));
  writeBytes(dir.file("Mixed.Obj"), encodeObj(m));
  writeBytes(dir.file("x.PlY"), encodePly(m));
  writeBytes(dir.file("mesh.txt"), encodeOff(m));
  CHECK(meshFormatFromPath("a/b.STL") == MeshFormat::Stl);
  CHECK(!meshFormatFromPath("a/b.off.gz").has_value());
  CHECK(readMesh(dir.file("UP.OFF")).faces.size() == 4);
  CHECK(readMesh(dir.file("Mixed.Obj")).faces.size() == 4);
  CHECK(readMesh(dir.file("x.PlY")).faces.size() == 4);
  CHECK(readMesh(dir.file("mesh.txt"), MeshFormat::Off).faces.size() == 4);
  expectError([&] { readMesh(dir.file("mesh.txt")); }, ErrorCode::InvalidArgument, {"mesh.txt", "extension"});
  expectError([&] { writeMesh(dir.file("out.xyz"), m); }, ErrorCode::InvalidArgument, {"out.xyz"});
}

// ------------------------------------------------------------------------------------
// Reader details

TEST_CASE("io: fan triangulation of a quad and a pentagon, with a warning") {
  TempDir dir;
  const std::string off = offOf(
      "# a quad and a pentagon\n6 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n"
      "4 0 1 2 3\n5 0 1 4 5 2\n");
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 1 2 5 6 3\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n4 0 1 2 3\n5 0 1 4 5 2\n";
  const std::vector<Triangle> expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {0, 4, 5}, {0, 5, 2}};
  for (const auto& [file, text] : {std::pair{"p.off", off}, {"p.obj", obj}, {"p.ply", ply}}) {
    CAPTURE(file);
    const ReadResult r = readMeshWithWarnings(writeBytes(dir.file(file), text));
    CHECK(r.mesh.faces == expected);
    REQUIRE(r.warnings.size() == 1);
    CHECK(r.warnings[0].find(file) != std::string::npos);
    CHECK(r.warnings[0].find("2 polygons") != std::string::npos);
    CHECK(r.warnings[0].find("fan-triangulated") != std::string::npos);
  }
}

TEST_CASE("io: OBJ corner forms, relative indices and ignored statements") {
  const std::string obj =
      "# comment\nmtllib m.mtl\no thing\ng group\ns 1\nusemtl red\n"
      "v 0 0 0\nv 1 0 0 1.0\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvt 1 0\nvn 0 0 1\n"
      "f 1/1/1 2/2/1 3/1/1\n"
      "v 0 0 1\n"
      "f 1//1 -1//1 2//1   # trailing comment\n"
      "f -4/1 -2/2 -3/1\r\n"
      "l 1 2\n";
  const ReadResult r = readObj(obj, "forms.obj");
  REQUIRE(r.mesh.points.size() == 4);
  CHECK(r.mesh.points[1] == Vec3{1, 0, 0});
  CHECK(r.mesh.points[2] == Vec3{0, 1, 0});
  const std::vector<Triangle> expected = {{0, 1, 2}, {0, 3, 1}, {0, 2, 1}};
  CHECK(r.mesh.faces == expected);
  REQUIRE(r.warnings.size() == 1);  // the 'l' statement
  CHECK(r.warnings[0].find("'l'") != std::string::npos);
  CHECK(r.warnings[0].find("line 17") != std::string::npos);
}

TEST_CASE("io: OFF variants, comments, colours, CRLF and unreferenced vertices") {
  const std::string off =
      "COFF\r\n# comment line\r\n\r\n5 2 0 # counts\r\n"
      "0 0 0 255 0 0 255\r\n1 0 0 255 0 0 255\r\n0 1 0 0 0 0 0\r\n0 0 1 1 1 1 1\r\n9 9 9 0 0 0 0\r\n"
      "3 0 2 1 0.5 0.5 0.5\r\n3 0 1 3\r\n";
  const ReadResult r = readOff(off, "c.off");
  CHECK(r.mesh.points.size() == 5);  // vertex 4 is unreferenced and kept
  CHECK(r.mesh.points[4] == Vec3{9, 9, 9});
  const std::vector<Triangle> expected = {{0, 2, 1}, {0, 1, 3}};
  CHECK(r.mesh.faces == expected);
  CHECK(r.warnings.size() == 1);
  // Counts on the keyword's line, a plus sign and exponents.
  const ReadResult r2 = readOff("OFF 3 1 0\n+1e0 -2.5E-1 .5\n0 0 0\n1 1 1\n3 0 1 2\n", "one.off");
  CHECK(r2.mesh.points[0] == Vec3{1, -0.25, 0.5});
  CHECK(r2.mesh.faces.size() == 1);
  // Edge count omitted.
  CHECK(readOff("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "two.off").mesh.faces.size() == 1);
}

TEST_CASE("io: PLY property types, other elements and big-endian binary") {
  // Vertex: uchar colour before x, double y, int z, normals after; face: flags before
  // the index list, uint8/uint32 list named vertex_index; an edge element in between.
  auto header = [](const char* format) {
    return std::string("ply\nformat ") + format +
           " 1.0\ncomment test\nobj_info none\nelement vertex 4\nproperty uchar red\nproperty float x\n"
           "property double y\nproperty int z\nproperty list uchar float extra\nproperty float nx\n"
           "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
           "element face 2\nproperty ushort flags\nproperty list uint8 uint32 vertex_index\n"
           "property list uchar float texcoord\nelement empty 1000000000000\nend_header\n";
  };
  const std::vector<Vec3> pts = {{0.5, -1.25, 3}, {1, 0, 0}, {0, 1, 0}, {0, 0, -7}};
  const std::vector<Triangle> faces = {{0, 1, 2}, {0, 3, 1}};

  std::string ascii = header("ascii");
  for (const Vec3& p : pts)
    ascii += "200 " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(static_cast<int>(p.z)) +
             " 2 0.1 0.2 9\n";
  ascii += "0 1\n2 3\n";
  ascii += "7 3 0 1 2 2 0.5 0.5\n7 3 0 3 1 0\n";
  const ReadResult ra = readPly(ascii, "a.ply");
  CHECK(ra.mesh.points == pts);
  CHECK(ra.mesh.faces == faces);

  for (bool big : {false, true}) {
    CAPTURE(big);
    std::string bin = header(big ? "binary_big_endian" : "binary_little_endian");
    for (const Vec3& p : pts) {
      put(bin, std::uint8_t{200}, big);
      put(bin, static_cast<float>(p.x), big);
      put(bin, p.y, big);
      put(bin, static_cast<std::int32_t>(p.z), big);
      put(bin, std::uint8_t{1}, big);
      put(bin, 0.5f, big);
      put(bin, 9.0f, big);
    }
    for (int e = 0; e < 2; ++e) {
      put(bin, std::int32_t{0}, big);
      put(bin, std::int32_t{1}, big);
    }
    for (const Triangle& t : faces) {
      put(bin, std::uint16_t{7}, big);
      put(bin, std::uint8_t{3}, big);
      for (Index v : t) put(bin, static_cast<std::uint32_t>(v), big);
      put(bin, std::uint8_t{1}, big);
      put(bin, 0.25f, big);
    }
    const ReadResult rb = readPly(bin, "b.ply");
    CHECK(rb.mesh.points == pts);
    CHECK(rb.mesh.faces == faces);
    CHECK(rb.warnings.empty());
  }
}

TEST_CASE("io: ASCII STL with uppercase keywords, several solids and a polygon facet") {
  const std::string stl =
      "solid one\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
      "  endloop\n endfacet\nendsolid one\n"
      "SOLID two\nFACET NORMAL nan nan nan\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 1 1 0\nVERTEX 0 1 0\n"
      "ENDLOOP\nENDFACET\nENDSOLID two\n";
  const ReadResult r = readStl(stl, "u.stl");
  CHECK(r.mesh.points.size() == 4);
  const std::vector<Triangle> expected = {{0, 1, 2}, {0, 1, 3}, {0, 3, 2}};
  CHECK(r.mesh.faces == expected);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].find("fan-triangulated") != std::string::npos);
}

TEST_CASE("io: binary STL whose header starts with 'solid' is still binary") {
  std::string s = handBinaryStl({{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}}});
  std::memcpy(s.data(), "solid fooled you", 16);
  const ReadResult r = readStl(s, "b.stl");
  CHECK(r.mesh.faces.size() == 1);
  CHECK(r.mesh.points[1] == Vec3{1, 0, 0});
}

// ------------------------------------------------------------------------------------
// Bad inputs: every reader failure is an Error naming the file (and the line)

TEST_CASE("io: missing file is FileNotFound naming the file") {
  TempDir dir;
  for (const char* name : {"absent.off", "absent.obj", "absent.ply", "absent.stl"}) {
    expectError([&] { readMesh(dir.file(name)); }, ErrorCode::FileNotFound, {name});
  }
  expectError([&] { readSeg(dir.file("absent.seg")); }, ErrorCode::FileNotFound, {"absent.seg"});
  expectError([&] { readMesh(dir.path / "sub.off"); }, ErrorCode::FileNotFound, {"sub.off"});
  fs::create_directory(dir.path / "isdir.off");
  expectError([&] { readMesh(dir.path / "isdir.off"); }, ErrorCode::FileNotFound, {"isdir.off", "directory"});
}

TEST_CASE("io: empty files are ParseError") {
  TempDir dir;
  for (const char* name : {"empty.off", "empty.obj", "empty.ply", "empty.stl"}) {
    CAPTURE(name);
    expectParseError(writeBytes(dir.file(name), ""));
  }
  expectError([&] { readSeg(writeBytes(dir.file("empty.seg"), "")); }, ErrorCode::ParseError, {"empty.seg", "empty"});
  // Whitespace and comments only.
  expectParseError(writeBytes(dir.file("blank.off"), "\n# nothing\n\n"), 3);
  expectParseError(writeBytes(dir.file("blank.obj"), "# nothing\n\n"));
}

TEST_CASE("io: zero faces is ParseError") {
  TempDir dir;
  expectParseError(writeBytes(dir.file("nf.off"), "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), 2);
  expectParseError(writeBytes(dir.file("nf.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n"));
  expectParseError(writeBytes(dir.file("nf.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 0\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0\n"));
  expectParseError(writeBytes(dir.file("nf.stl"), handBinaryStl({})));
  expectParseError(writeBytes(dir.file("nfa.stl"), "solid x\nendsolid x\n"));
}

TEST_CASE("io: truncated data is ParseError with the line") {
  TempDir dir;
  // Fewer vertices than declared: the file ends on line 4.
  std::string msg = expectError([&] { readMesh(writeBytes(dir.file("tv.off"), "OFF\n4 1 0\n0 0 0\n1 0 0\n")); },
                                ErrorCode::ParseError, {"tv.off:4:", "2 of 4 vertices"});
  // Fewer faces than declared.
  expectError([&] { readMesh(writeBytes(dir.file("tf.off"), "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")); },
              ErrorCode::ParseError, {"tf.off:6:", "1 of 2 faces"});
  // A face cut short mid-line.
  expectParseError(writeBytes(dir.file("tl.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1"), 6);
  // A vertex with two coordinates.
  expectParseError(writeBytes(dir.file("tc.off"), "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"), 4);
  expectParseError(writeBytes(dir.file("tc.obj"), "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n"), 2);
  // PLY ascii: declared 3 vertices, 2 given.
  const std::string plyHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expectParseError(writeBytes(dir.file("t.ply"), plyHead + "0 0 0\n1 0 0\n"), 11);
  // PLY binary: cut in the middle of the face list.
  TriMesh m = floatTetrahedron();
  std::string bin = encodePly(m);
  expectError([&] { readMesh(writeBytes(dir.file("tb.ply"), bin.substr(0, bin.size() - 5))); }, ErrorCode::ParseError,
              {"tb.ply", "truncated"});
  expectError([&] { readMesh(writeBytes(dir.file("tv.ply"), bin.substr(0, bin.size() - 60))); }, ErrorCode::ParseError,
              {"tv.ply", "truncated"});
  // Binary STL: one byte short.
  std::string stl = encodeStl(m);
  expectError([&] { readMesh(writeBytes(dir.file("t.stl"), stl.substr(0, stl.size() - 1))); }, ErrorCode::ParseError,
              {"t.stl", "truncated"});
  // ASCII STL cut inside a facet.
  expectParseError(writeBytes(dir.file("ta.stl"), "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"), 4);
  (void)msg;
}

TEST_CASE("io: wrong counts and malformed headers are ParseError with the line") {
  TempDir dir;
  // More data than the header declares.
  expectParseError(writeBytes(dir.file("more.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"), 7);
  // Junk in the counts.
  expectParseError(writeBytes(dir.file("junk.off"), "OFF\n3 x 0\n0 0 0\n"), 2);
  expectParseError(writeBytes(dir.file("neg.off"), "OFF\n-3 1 0\n0 0 0\n"), 2);
  expectParseError(writeBytes(dir.file("kw.off"), "OFX\n3 1 0\n"), 1);
  expectParseError(writeBytes(dir.file("4d.off"), "4OFF\n3 1 0\n"), 1);
  // A face claiming two corners.
  expectParseError(writeBytes(dir.file("two.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), 6);
  expectParseError(writeBytes(dir.file("two.obj"), "v 0 0 0\nv 1 0 0\nf 1 2\n"), 3);
  // Junk after a number.
  expectParseError(writeBytes(dir.file("glued.off"), "OFF\n3 1 0\n0 0 0\n1 0 0x\n0 1 0\n3 0 1 2\n"), 4);
  expectParseError(writeBytes(dir.file("corner.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/x 3\n"), 4);
  // PLY header problems.
  expectParseError(writeBytes(dir.file("noend.ply"), "ply\nformat ascii 1.0\nelement vertex 1\n"));
  expectParseError(writeBytes(dir.file("notply.ply"), "plx\n"));
  expectParseError(
      writeBytes(dir.file("type.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"), 4);
  expectParseError(writeBytes(dir.file("noz.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0\n3 0 0 0\n"),
                   3);
  // PLY ascii: data after the last element.
  expectParseError(writeBytes(dir.file("extra.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
                   14);
  // STL keyword out of place.
  expectParseError(writeBytes(dir.file("kw.stl"), "solid a\nfacet normal 0 0 1\nouter lop\n"), 3);
}

TEST_CASE("io: NaN and infinite coordinates are ParseError") {
  TempDir dir;
  expectParseError(writeBytes(dir.file("nan.off"), "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), 4);
  expectParseError(writeBytes(dir.file("inf.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n"), 5);
  expectParseError(writeBytes(dir.file("big.off"), "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n"), 4);
  expectParseError(writeBytes(dir.file("nan.obj"), "v 0 0 0\nv 1 0 0\nv 0 infinity 0\nf 1 2 3\n"), 3);
  expectParseError(writeBytes(dir.file("nan.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 NaN\n0 1 0\n3 0 1 2\n"),
                   11);
  expectParseError(writeBytes(dir.file("nana.stl"),
                              "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 inf 0\n"
                              "endloop\nendfacet\nendsolid\n"),
                   6);
  TriMesh m = floatTetrahedron();
  m.points[2].y = std::numeric_limits<double>::quiet_NaN();
  expectError([&] { readMesh(writeBytes(dir.file("nanb.ply"), encodePly(m))); }, ErrorCode::ParseError,
              {"nanb.ply", "vertex 2", "non-finite"});
  m.points[2].y = std::numeric_limits<double>::infinity();
  expectError([&] { readMesh(writeBytes(dir.file("infb.stl"), encodeStl(m))); }, ErrorCode::ParseError,
              {"infb.stl", "non-finite"});
}

TEST_CASE("io: vertex index out of range or negative is ParseError") {
  TempDir dir;
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  expectError([&] { readMesh(writeBytes(dir.file("r.off"), "OFF\n3 1 0\n" + v3 + "3 0 1 3\n")); },
              ErrorCode::ParseError, {"r.off:6:", "vertex index 3 out of range"});
  expectError([&] { readMesh(writeBytes(dir.file("n.off"), "OFF\n3 1 0\n" + v3 + "3 0 -1 2\n")); },
              ErrorCode::ParseError, {"n.off:6:", "negative"});
  expectError([&] { readMesh(writeBytes(dir.file("r.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n")); },
              ErrorCode::ParseError, {"r.obj:5:", "out of range"});
  expectParseError(writeBytes(dir.file("z.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), 4);
  expectParseError(writeBytes(dir.file("rel.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"), 4);
  const std::string plyHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expectParseError(writeBytes(dir.file("r.ply"), plyHead + v3 + "3 0 1 7\n"), 13);
  expectParseError(writeBytes(dir.file("n.ply"), plyHead + v3 + "3 0 -1 2\n"), 13);
  // Binary PLY with a bad index.
  TriMesh m = floatTetrahedron();
  std::string bin = encodePly(m);
  const std::size_t lastIndex = bin.size() - 4;
  std::int32_t bad = 4;
  std::memcpy(bin.data() + lastIndex, &bad, 4);
  expectError([&] { readMesh(writeBytes(dir.file("rb.ply"), bin)); }, ErrorCode::ParseError,
              {"rb.ply", "face 3", "out of range"});
  bad = -2;
  std::memcpy(bin.data() + lastIndex, &bad, 4);
  expectError([&] { readMesh(writeBytes(dir.file("nb.ply"), bin)); }, ErrorCode::ParseError, {"nb.ply", "negative"});
  // Faces before vertices: checked after the whole file is read.
  const std::string swapped =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 5\n" +
      v3;
  expectError([&] { readMesh(writeBytes(dir.file("late.ply"), swapped)); }, ErrorCode::ParseError,
              {"late.ply", "vertex 5"});
  const std::string swappedOk =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n" +
      v3;
  CHECK(readPly(swappedOk, "ok.ply").mesh.faces.size() == 1);
}

TEST_CASE("io: headers claiming billions of elements fail without allocating for them") {
  TempDir dir;
  expectParseError(writeBytes(dir.file("huge.off"), "OFF\n5000000000 4000000000 0\n0 0 0\n"), 2);
  expectParseError(writeBytes(dir.file("huge2.off"), "OFF\n3000000000 3000000000 0\n0 0 0\n1 0 0\n"), 4);
  expectParseError(writeBytes(dir.file("bigface.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n"), 6);
  expectParseError(writeBytes(dir.file("huge.ply"),
                              "ply\nformat binary_little_endian 1.0\nelement vertex 4294967294\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 4000000000\n"
                              "property list uchar int vertex_indices\nend_header\n0123456789"));
  expectParseError(writeBytes(dir.file("hugef.ply"),
                              "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 4000000000\n"
                              "property list uchar int vertex_indices\nend_header\n\x03\x00\x00\x00\x00"));
  expectParseError(writeBytes(dir.file("hugea.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 3000000000\n"
                              "property list uchar int vertex_indices\nend_header\n0 0 0\n"));
  expectParseError(writeBytes(dir.file("hugel.ply"),
                              "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 1\n"
                              "property list uint int vertex_indices\nend_header\n000000000000\xff\xff\xff\x7f"));
  std::string stl(80, ' ');
  put(stl, std::uint32_t{0xFFFFFFFF});
  stl += std::string(100, '\0');
  expectError([&] { readMesh(writeBytes(dir.file("huge.stl"), stl)); }, ErrorCode::ParseError,
              {"huge.stl", "4294967295"});
}

TEST_CASE("io: binary garbage and random corruption never crash, always Error") {
  std::mt19937_64 rng(12345);
  const TriMesh m = floatTetrahedron();
  const std::vector<std::pair<MeshFormat, std::string>> seeds = {{MeshFormat::Off, encodeOff(m)},
                                                                 {MeshFormat::Obj, encodeObj(m)},
                                                                 {MeshFormat::Ply, encodePly(m, Encoding::Binary)},
                                                                 {MeshFormat::Ply, encodePly(m, Encoding::Ascii)},
                                                                 {MeshFormat::Stl, encodeStl(m, Encoding::Binary)},
                                                                 {MeshFormat::Stl, encodeStl(m, Encoding::Ascii)}};
  int accepted = 0, rejected = 0;
  for (const auto& [format, seed] : seeds) {
    for (int iter = 0; iter < 1500; ++iter) {
      std::string data = seed;
      const int kind = iter % 4;
      if (kind == 0) {  // pure noise
        data.resize(rng() % 400);
        for (char& c : data) c = static_cast<char>(rng());
      } else if (kind == 1) {  // truncation
        data.resize(rng() % (data.size() + 1));
      } else {  // byte flips, some to digits and separators
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < flips && !data.empty(); ++k) {
          const char pool[] = "0123456789-+.e /\n#\xff";
          data[rng() % data.size()] = kind == 2 ? static_cast<char>(rng()) : pool[rng() % (sizeof pool - 1)];
        }
      }
      try {
        const ReadResult r = readMeshFromBuffer(data, format, "fuzz");
        // Whatever is accepted must be a valid mesh.
        for (const Triangle& t : r.mesh.faces) {
          for (Index v : t) REQUIRE(v < r.mesh.points.size());
        }
        REQUIRE(!r.mesh.faces.empty());
        ++accepted;
      } catch (const Error& e) {
        REQUIRE(std::string(toString(e.code())) == "parse_error");
        REQUIRE(std::string(e.what()).starts_with("fuzz"));
        ++rejected;
      }
    }
  }
  CHECK(accepted > 0);
  CHECK(rejected > 0);
}

// ------------------------------------------------------------------------------------
// Writers

TEST_CASE("io: writer failures are WriteFailed naming the file") {
  TempDir dir;
  const TriMesh m = floatTetrahedron();
  const fs::path missingDir = dir.path / "no" / "such" / "dir" / "out.off";
  expectError([&] { writeOff(missingDir, m); }, ErrorCode::WriteFailed, {"out.off"});
  expectError([&] { writeMesh(dir.path / "nope" / "x.ply", m); }, ErrorCode::WriteFailed, {"x.ply"});
  expectError([&] { writeSeg(dir.path / "nope" / "x.seg", {1, 2}); }, ErrorCode::WriteFailed, {"x.seg"});
  if (fs::exists("/dev/full")) {
    // Writes succeed into the buffer; the full disk shows at flush/close.
    expectError([&] { writeOff("/dev/full", m); }, ErrorCode::WriteFailed, {"/dev/full"});
    expectError([&] { writePly("/dev/full", m); }, ErrorCode::WriteFailed, {"/dev/full"});
  }
  TriMesh bad = m;
  bad.faces.push_back({0, 1, 9});
  expectError([&] { writeObj(dir.file("bad.obj"), bad); }, ErrorCode::InvalidArgument, {"vertex 9"});
}

TEST_CASE("io: OFF writer output is the plain OFF a human expects") {
  TriMesh m;
  m.points = {{0, 0, 0}, {1, 0.5, -2}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  CHECK(encodeOff(m) == "OFF\n3 1 0\n0 0 0\n1 0.5 -2\n0 1 0\n3 0 1 2\n");
  CHECK(encodeObj(m) == "v 0 0 0\nv 1 0.5 -2\nv 0 1 0\nf 1 2 3\n");
}

// ------------------------------------------------------------------------------------
// .seg labels

TEST_CASE("io: seg round trip and tolerated whitespace") {
  TempDir dir;
  const std::vector<std::int32_t> labels = {0, 3, 3, 12, -1, 2147483647, -2147483647 - 1, 0};
  writeSeg(dir.file("l.seg"), labels);
  CHECK(readSeg(dir.file("l.seg")) == labels);
  CHECK(readSeg("1\r\n2 \r\n  3\t\r\n", "crlf.seg") == std::vector<std::int32_t>{1, 2, 3});
  CHECK(readSeg("4\n5", "nofinal.seg") == std::vector<std::int32_t>{4, 5});
  CHECK(readSeg("4\n5\n\n\n  \n", "trailing.seg") == std::vector<std::int32_t>{4, 5});
  CHECK(readSeg("+7\n", "plus.seg") == std::vector<std::int32_t>{7});
}

TEST_CASE("io: seg errors name the file and line") {
  TempDir dir;
  auto bad = [&](const char* name, const std::string& text, int line) {
    const fs::path path = writeBytes(dir.file(name), text);
    expectError([&] { readSeg(path); }, ErrorCode::ParseError, {std::string(name) + ":" + std::to_string(line) + ":"});
  };
  bad("junk.seg", "1\n2\nabc\n3\n", 3);
  bad("float.seg", "1\n2.5\n", 2);
  bad("two.seg", "1\n2 3\n", 2);
  bad("over.seg", "1\n2\n2147483648\n", 3);
  bad("under.seg", "-2147483649\n", 1);
  bad("hole.seg", "1\n\n2\n", 2);
  bad("nul.seg", std::string("1\n\0\n", 4), 2);
  expectError([&] { readSeg(writeBytes(dir.file("blank.seg"), "\n\n")); }, ErrorCode::ParseError, {"blank.seg"});
}

TEST_CASE("io: checkSegMatches reports both counts") {
  const std::vector<std::int32_t> labels(100, 0);
  CHECK_NOTHROW(checkSegMatches(labels, 100, "x.seg"));
  const std::string msg =
      expectError([&] { checkSegMatches(labels, 120, "x.seg"); }, ErrorCode::InvalidArgument, {"x.seg"});
  CHECK(msg == "x.seg has 100 labels but the mesh has 120 faces");
}

// ------------------------------------------------------------------------------------
// Real data and speed

TEST_CASE("io: Princeton benchmark mesh and labels read and agree") {
  const fs::path off = fs::path(SEALDEC_SHARED_DIR) / "psb" / "off" / "91.off";
  const fs::path seg = fs::path(SEALDEC_SHARED_DIR) / "psb" / "seg" / "91" / "91_0.seg";
  if (!fs::exists(off) || !fs::exists(seg)) {
    MESSAGE("skipped: ../shared/psb is not present");
    return;
  }
  const ReadResult r = readMeshWithWarnings(off);
  CHECK(r.warnings.empty());
  CHECK(r.mesh.points.size() == 8640);
  CHECK(r.mesh.faces.size() == 17276);
  const std::vector<std::int32_t> labels = readSeg(seg);
  CHECK_NOTHROW(checkSegMatches(labels, r.mesh.numFaces(), seg.string()));
  // Writing and reading back every format reproduces the mesh.
  checkSameBits(r.mesh, readOff(encodeOff(r.mesh), "a.off").mesh);
  checkSameBits(r.mesh, readPly(encodePly(r.mesh), "a.ply").mesh);
}

TEST_CASE("io: a 1M-face OFF reads back exactly") {
  // A (n+1)^2-vertex grid triangulated into 2n^2 faces, n = 708: 1,002,528 faces.
  const Index n = 708;
  TriMesh m;
  m.points.reserve((n + 1) * (n + 1));
  for (Index i = 0; i <= n; ++i) {
    for (Index j = 0; j <= n; ++j) m.points.push_back({i * 0.0123456789, j * 0.0987654321, std::sin(i * 0.01) * j});
  }
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < n; ++j) {
      const Index a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  }
  // Its speed is measured by the benchmarks, not here.
  const ReadResult r = readOff(encodeOff(m), "grid.off");
  CHECK(r.mesh.faces.size() == m.faces.size());
  CHECK((r.mesh.points == m.points));
  CHECK((r.mesh.faces == m.faces));
}
