// Outputs for users' tools, through the library: collision hulls, the parts in every format
// and as one file, the input coloured by part, and the tet mesh for simulation.

#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/hulls.h"
#include "sealdec/labels_ply.h"
#include "sealdec/mesh_io.h"
#include "sealdec/decompose.h"
#include "sealdec/part_files.h"
#include "sealdec/scene_io.h"
#include "sealdec/shapes.h"
#include "sealdec/tet_mesh_io.h"
#include "sealdec/topology.h"
#include "tet/tet_mesh.h"
#include "test_meshes.h"

namespace fs = std::filesystem;
using namespace sealdec;

namespace {

/// The dumbbell (two spheres and a bar: three parts), decomposed along its primitives' patches.
const Decomposition& dumbbell(bool keepTetMesh = false) {
  static const Shape shape = makeShape("dumbbell");
  auto make = [&](bool keep) {
    DecomposeOptions options;
    options.keepTetMesh = keep;
    return decompose(shape.mesh, overSegment(shape, 4), options);
  };
  static const Decomposition plain = make(false), kept = make(true);
  return keepTetMesh ? kept : plain;
}
const TriMesh& dumbbellMesh() {
  static const TriMesh mesh = makeShape("dumbbell").mesh;
  return mesh;
}

/// The largest distance of any point outside any face plane of `hull`.
double farthestOutside(const TriMesh& hull, std::span<const Vec3> points) {
  double worst = -std::numeric_limits<double>::infinity();
  for (Index f = 0; f < hull.numFaces(); ++f) {
    const Vec3 n = faceNormal(hull, f);
    const double d = dot(n, hull.points[hull.faces[f][0]]);
    for (const Vec3& p : points) worst = std::max(worst, dot(n, p) - d);
  }
  return worst;
}

/// Points on a sphere: their exact hull has every one of them as a vertex.
std::vector<Vec3> spherePoints(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) points.push_back(normalized(Vec3{gauss(random), gauss(random), gauss(random)}) * 2.5);
  return points;
}

/// Tet volumes per part.
std::vector<double> partVolumes(const PartTetMesh& m, std::size_t parts) {
  std::vector<double> volume(parts, 0.0);
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& v = m.tets[t];
    volume.at(m.tetPart[t]) += tetVolume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
  }
  return volume;
}

/// A Python 3 that imports meshio (Debian's python3-meshio), or empty.
std::string pythonWithMeshio() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string command = std::string(python) + " -c 'import meshio' > /dev/null 2>&1";
    if (std::system(command.c_str()) == 0) return python;
  }
  return {};
}

struct TempDir {
  fs::path dir = fs::temp_directory_path() /
                 ("sealdec-outputs-test-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
};

}  // namespace

TEST_CASE("hulls: every part's hull contains the part and keeps within the vertex limit") {
  const Decomposition& d = dumbbell();
  REQUIRE(d.parts.size() == 3);
  for (Index limit : {Index{4}, Index{8}, Index{16}, Index{64}, Index{0}}) {
    const std::vector<ConvexHull> hulls = computeHulls(d, HullOptions{limit});
    REQUIRE(hulls.size() == d.parts.size());
    for (std::size_t p = 0; p < hulls.size(); ++p) {
      CAPTURE(limit);
      CAPTURE(p);
      const TriMesh& hull = hulls[p].mesh;
      const TriMesh& part = d.parts[p].mesh;
      if (limit != 0) CHECK(hull.numVertices() <= limit);
      CHECK(checkTopology(hull).isClosedSolid());
      const double size = boundingBox(part).diagonal();
      // Containment: no part vertex outside any hull plane; convex: nor any hull vertex.
      CHECK(farthestOutside(hull, part.points) <= 1e-9 * size);
      CHECK(farthestOutside(hull, hull.points) <= 1e-9 * size);
      CHECK(hulls[p].volume == doctest::Approx(signedVolume(hull)).epsilon(1e-12));
      CHECK(hulls[p].volume >= d.parts[p].volume);
      // The spheres' hulls have hundreds of vertices: a limit makes them inexact.
      if (limit == 0) CHECK(hulls[p].exact);
    }
  }
  // A tighter limit gives a larger hull; no limit the smallest.
  double previous = std::numeric_limits<double>::infinity();
  for (Index limit : {Index{8}, Index{16}, Index{64}, Index{0}}) {
    const double volume = computeHulls(d, HullOptions{limit})[0].volume;
    CHECK(volume <= previous * (1 + 1e-12));
    previous = volume;
  }
}

TEST_CASE("hulls: an exact hull whose flat sides are merged facets has every triangle facing outward") {
  // The cup's flat bottom and rim are facets qhull merges from many coplanar points; such a
  // facet need not be convex, and a fan over it folded back into inward triangles.
  const Shape cup = makeShape("cup");
  const Decomposition d = decompose(cup.mesh, VsaOptions{});  // its bowl's part has such a bottom
  std::vector<std::vector<Vec3>> pointSets{cup.mesh.points};
  for (const Part& part : d.parts) pointSets.push_back(part.mesh.points);
  for (std::size_t s = 0; s < pointSets.size(); ++s) {
    CAPTURE(s);
    const std::vector<Vec3>& points = pointSets[s];
    const ConvexHull hull = convexHull(points, HullOptions{0});
    CHECK(checkTopology(hull.mesh).isClosedSolid());
    const double size = boundingBox(points).diagonal();
    Index inward = 0;
    for (Index f = 0; f < hull.mesh.numFaces(); ++f) {
      const Triangle& t = hull.mesh.faces[f];
      const Vec3 a = hull.mesh.points[t[0]], b = hull.mesh.points[t[1]], c = hull.mesh.points[t[2]];
      // A sliver of collinear corners has no plane to test (see inflateToContain).
      const double longest = std::max({squaredNorm(b - a), squaredNorm(c - b), squaredNorm(a - c)});
      if (!(norm(cross(b - a, c - a)) > 1e-9 * longest)) continue;
      const Vec3 n = faceNormal(hull.mesh, f);
      double farthest = -std::numeric_limits<double>::infinity();
      for (const Vec3& p : points) farthest = std::max(farthest, dot(n, p - a));
      inward += farthest > 1e-9 * size;
    }
    CHECK(inward == 0);
  }
}

TEST_CASE("hulls: the reduced hull of points on a sphere contains them all within the limit") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const std::vector<Vec3> points = spherePoints(2000, seed);
    const ConvexHull exact = convexHull(points, HullOptions{0});
    CHECK(exact.mesh.numVertices() == 2000);
    for (Index limit : {Index{6}, Index{12}, Index{32}, Index{100}}) {
      CAPTURE(limit);
      const ConvexHull hull = convexHull(points, HullOptions{limit});
      CHECK(!hull.exact);
      CHECK(hull.mesh.numVertices() <= limit);
      CHECK(hull.mesh.numVertices() >= 4);
      CHECK(farthestOutside(hull.mesh, points) <= 1e-9 * 5);
      CHECK(hull.volume > exact.volume);
    }
    // With 100 vertices the hull is within a fifth of the exact volume (a sphere's
    // circumscribed polytopes of ~50 faces are about 8% larger).
    CHECK(convexHull(points, HullOptions{100}).volume < 1.2 * exact.volume);
  }
}

TEST_CASE("hulls: a box part has convexity 1, an L-shaped solid less") {
  const TriMesh box = test::box({0, 0, 0}, {2, 1, 0.5});
  const Decomposition d = decompose(box, std::vector<std::int32_t>(box.numFaces(), 0));
  REQUIRE(d.parts.size() == 1);
  const std::vector<ConvexHull> hulls = computeHulls(d);
  CHECK(hulls[0].exact);
  CHECK(hulls[0].mesh.numVertices() == 8);
  CHECK(convexity(d.parts[0], hulls[0]) == doctest::Approx(1).epsilon(1e-12));
  // Two boxes joined into an L: one solid, not convex; its hull adds the missing corner.
  const Shape bracket = makeShape("lbracket");
  Part whole;
  whole.mesh = bracket.mesh;
  whole.volume = signedVolume(bracket.mesh);
  const ConvexHull hull = convexHull(bracket.mesh.points, HullOptions{0});
  CHECK(convexity(whole, hull) < 0.9);
  CHECK_THROWS_AS(convexHull(box.points, HullOptions{3}), Error);
  const std::vector<Vec3> flat{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  CHECK_THROWS_AS(convexHull(flat), Error);
}

TEST_CASE("formats: every part format reads back to the same parts") {
  const Decomposition& d = dumbbell();
  const std::vector<ConvexHull> hulls = computeHulls(d);
  for (PartFormat format : {PartFormat::Obj, PartFormat::Off, PartFormat::Ply, PartFormat::Stl, PartFormat::Glb}) {
    CAPTURE(toString(format));
    const std::vector<OutputFile> files = encodePartFiles(d, hulls, PartFileOptions{format});
    REQUIRE(files.size() == 2 * d.parts.size());
    // Exact formats keep every coordinate; STL and glTF store 32-bit floats.
    const bool exact = format == PartFormat::Obj || format == PartFormat::Off || format == PartFormat::Ply;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::size_t p = i % d.parts.size();
      const bool hull = i >= d.parts.size();
      CHECK(files[i].name == (hull ? hullFileName(p, format) : partFileName(p, format)));
      const TriMesh& expected = hull ? hulls[p].mesh : d.parts[p].mesh;
      TriMesh back;
      if (format == PartFormat::Glb) {
        const std::vector<ReadNamedMesh> read = readGlb(files[i].bytes, files[i].name);
        REQUIRE(read.size() == 1);
        CHECK(read[0].name == (hull ? hullName(p) : partName(p)));
        back = read[0].mesh;
      } else {
        back = readMeshFromBuffer(files[i].bytes, meshFormatFromPath(files[i].name).value(), files[i].name).mesh;
      }
      CHECK(back.numVertices() == expected.numVertices());
      CHECK(back.numFaces() == expected.numFaces());
      if (exact) {
        CHECK(back.points == expected.points);
        CHECK(back.faces == expected.faces);
      }
      CHECK(signedVolume(back) == doctest::Approx(signedVolume(expected)).epsilon(exact ? 1e-12 : 1e-5));
    }
  }
}

TEST_CASE("formats: one file holds every part, named and coloured as in the preview") {
  const Decomposition& d = dumbbell();
  const std::vector<Rgb> colours = partColours(d);
  // Neighbouring parts differ in colour: the bar touches both spheres.
  CHECK(!(colours[0] == colours[1]));
  CHECK(!(colours[1] == colours[2]));
  const std::vector<ConvexHull> hulls = computeHulls(d);

  auto checkRead = [&](const std::vector<ReadNamedMesh>& read, bool hull, bool exact) {
    REQUIRE(read.size() == d.parts.size());
    for (std::size_t p = 0; p < read.size(); ++p) {
      const TriMesh& expected = hull ? hulls[p].mesh : d.parts[p].mesh;
      CHECK(read[p].name == (hull ? hullName(p) : partName(p)));
      CHECK(read[p].colour == colours[p]);
      CHECK(read[p].mesh.numVertices() == expected.numVertices());
      CHECK(read[p].mesh.numFaces() == expected.numFaces());
      CHECK(signedVolume(read[p].mesh) == doctest::Approx(signedVolume(expected)).epsilon(exact ? 1e-12 : 1e-5));
      if (exact) CHECK(read[p].mesh.points == expected.points);
    }
  };

  const std::vector<OutputFile> obj = encodePartFiles(d, hulls, PartFileOptions{PartFormat::Obj, true});
  REQUIRE(obj.size() == 4);
  CHECK(obj[0].name == "parts.obj");
  CHECK(obj[1].name == "parts.mtl");
  CHECK(obj[2].name == "hulls.obj");
  CHECK(obj[3].name == "hulls.mtl");
  CHECK(obj[0].bytes.find("mtllib parts.mtl\n") != std::string::npos);
  checkRead(readObjScene(obj[0].bytes, obj[1].bytes, "parts.obj"), false, true);
  checkRead(readObjScene(obj[2].bytes, obj[3].bytes, "hulls.obj"), true, true);
  // The plain mesh reader takes the file too, as one mesh of all parts.
  std::size_t faces = 0;
  for (const Part& part : d.parts) faces += part.mesh.numFaces();
  CHECK(readObj(obj[0].bytes, "parts.obj").mesh.numFaces() == faces);

  const std::vector<OutputFile> glb = encodePartFiles(d, hulls, PartFileOptions{PartFormat::Glb, true});
  REQUIRE(glb.size() == 2);
  CHECK(glb[0].name == "parts.glb");
  CHECK(glb[1].name == "hulls.glb");
  checkRead(readGlb(glb[0].bytes, "parts.glb"), false, false);
  checkRead(readGlb(glb[1].bytes, "hulls.glb"), true, false);
  // The GLB container: magic, version 2, the total length, and chunks 4-byte aligned.
  const std::string& bytes = glb[0].bytes;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  CHECK(bytes.substr(0, 4) == "glTF");
  CHECK(u32(4) == 2);
  CHECK(u32(8) == bytes.size());
  CHECK(u32(12) % 4 == 0);
  CHECK(u32(16) == 0x4E4F534A);  // JSON
  const std::string json = bytes.substr(20, u32(12));
  CHECK(json.find("\"min\"") != std::string::npos);
  CHECK(json.find("\"max\"") != std::string::npos);
  CHECK(u32(20 + u32(12) + 4) == 0x004E4942);  // BIN

  CHECK_THROWS_AS(encodePartFiles(d, hulls, PartFileOptions{PartFormat::Stl, true}), Error);
}

TEST_CASE("labels ply: the input with every face's part and colour") {
  const Decomposition& d = dumbbell();
  const TriMesh& input = dumbbellMesh();
  const std::vector<Rgb> colours = partColours(d);
  const std::string bytes = encodeLabelsPly(input, d.facePart, colours);
  const LabelsPly back = readLabelsPly(bytes, "labels.ply");
  CHECK(back.mesh.points == input.points);
  CHECK(back.mesh.faces == input.faces);
  CHECK(back.facePart == d.facePart);
  REQUIRE(back.faceColour.size() == input.faces.size());
  for (std::size_t f = 0; f < input.faces.size(); ++f) CHECK(back.faceColour[f] == colours[d.facePart[f]]);
  // The general PLY reader takes it as the input's geometry.
  const TriMesh plain = readPly(bytes, "labels.ply").mesh;
  CHECK(plain.points == input.points);
  CHECK(plain.faces == input.faces);
  std::vector<Index> short_(d.facePart.begin(), d.facePart.end() - 1);
  CHECK_THROWS_AS(encodeLabelsPly(input, short_, colours), Error);
}

TEST_CASE("tet mesh: kept only when asked for, conforming, one part per tet matching the parts") {
  CHECK(dumbbell(false).tetMesh.empty());
  const Decomposition& d = dumbbell(true);
  const PartTetMesh& m = d.tetMesh;
  REQUIRE(!m.empty());
  CHECK(m.tets.size() == d.stats.tets);
  CHECK(m.tetPart.size() == m.tets.size());
  for (const Tet& t : m.tets) CHECK(tetVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) > 0);
  const std::vector<double> volume = partVolumes(m, d.parts.size());
  double total = 0;
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    CHECK(volume[p] == doctest::Approx(d.parts[p].volume).epsilon(1e-12));
    total += volume[p];
  }
  CHECK(total == doctest::Approx(signedVolume(dumbbellMesh())).epsilon(1e-9));
  // The boundary is the input, each face with its part.
  CHECK(m.boundary == dumbbellMesh().faces);
  CHECK(m.boundaryPart == d.facePart);
  // Conforming: every tet face is shared by exactly two tets, or is a boundary face.
  std::map<std::array<Index, 3>, int> faces;
  for (const Tet& t : m.tets)
    for (const auto& k : kTetFaces) {
      std::array<Index, 3> f{t[k[0]], t[k[1]], t[k[2]]};
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  for (const Triangle& t : m.boundary) {
    std::array<Index, 3> f = t;
    std::sort(f.begin(), f.end());
    faces[f] += 10;
  }
  std::size_t bad = 0;
  for (const auto& [face, count] : faces) bad += count != 2 && count != 11;
  CHECK(bad == 0);
}

TEST_CASE("tet mesh: VTU and Gmsh files read back to the same mesh and parts") {
  const Decomposition& d = dumbbell(true);
  const PartTetMesh& m = d.tetMesh;
  for (TetMeshFormat format : {TetMeshFormat::Vtu, TetMeshFormat::Gmsh}) {
    const bool vtu = format == TetMeshFormat::Vtu;
    CAPTURE(vtu);
    const std::string bytes = vtu ? encodeVtu(m) : encodeGmsh(m);
    const PartTetMesh back = vtu ? readVtu(bytes, "t.vtu") : readGmsh(bytes, "t.msh");
    CHECK(back.points == m.points);
    // Gmsh lists the elements part by part: compare as sets.
    auto sorted = [](const PartTetMesh& x) {
      std::vector<std::pair<Tet, Index>> tets;
      for (std::size_t t = 0; t < x.tets.size(); ++t) tets.emplace_back(x.tets[t], x.tetPart[t]);
      std::vector<std::pair<Triangle, Index>> faces;
      for (std::size_t f = 0; f < x.boundary.size(); ++f) faces.emplace_back(x.boundary[f], x.boundaryPart[f]);
      std::sort(tets.begin(), tets.end());
      std::sort(faces.begin(), faces.end());
      return std::pair{tets, faces};
    };
    CHECK(sorted(back) == sorted(m));
    if (vtu) {
      CHECK(back.tets == m.tets);
      CHECK(back.boundary == m.boundary);
    }
    const std::vector<double> volume = partVolumes(back, d.parts.size());
    for (std::size_t p = 0; p < d.parts.size(); ++p)
      CHECK(volume[p] == doctest::Approx(d.parts[p].volume).epsilon(1e-12));
  }
  CHECK_THROWS_AS(readVtu("<VTKFile type=\"UnstructuredGrid\"></VTKFile>", "bad.vtu"), Error);
  CHECK_THROWS_AS(readGmsh("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", "old.msh"), Error);
}

TEST_CASE("tet mesh: meshio reads the VTU and Gmsh files with the same tets, parts and volumes") {
  const std::string python = pythonWithMeshio();
  if (python.empty()) {
    MESSAGE("skipped: no python3 with meshio (Debian's python3-meshio)");
    return;
  }
  const Decomposition& d = dumbbell(true);
  TempDir temp;
  writeTetMesh(temp.dir / "t.vtu", d.tetMesh);
  writeTetMesh(temp.dir / "t.msh", d.tetMesh);
  const fs::path script = temp.dir / "read.py", result = temp.dir / "result.txt";
  std::ofstream(script) << R"(import sys, meshio, numpy as np
for name in sys.argv[1:]:
    m = meshio.read(name)
    p = m.points
    tets, parts = [], []
    key = "part" if "part" in m.cell_data else "gmsh:physical"
    for block, data in zip(m.cells, m.cell_data[key]):
        if block.type == "tetra":
            tets.append(block.data)
            parts.append(data - (1 if key == "gmsh:physical" else 0))
    t = np.concatenate(tets); part = np.concatenate(parts)
    a, b, c, e = (p[t[:, k]] for k in range(4))
    v = np.einsum("ij,ij->i", np.cross(b - a, c - a), e - a) / 6
    print(len(t), repr(v.min()), " ".join(repr(v[part == q].sum()) for q in range(part.max() + 1)))
)";
  const std::string command = python + " '" + script.string() + "' '" + (temp.dir / "t.vtu").string() + "' '" +
                              (temp.dir / "t.msh").string() + "' > '" + result.string() + "' 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(result);
  for (int file = 0; file < 2; ++file) {
    std::size_t tets = 0;
    double smallest = 0;
    REQUIRE(static_cast<bool>(in >> tets >> smallest));
    CHECK(tets == d.tetMesh.tets.size());
    CHECK(smallest > 0);
    for (const Part& part : d.parts) {
      double volume = 0;
      REQUIRE(static_cast<bool>(in >> volume));
      CHECK(volume == doctest::Approx(part.volume).epsilon(1e-9));
    }
  }
}

TEST_CASE("tet mesh: separate solids are joined into one mesh with the whole's part numbers") {
  // An L-bracket (two parts) and a box apart from it, the box's faces put between the
  // bracket's first face and the rest: the whole numbers its parts bracket, box, bracket,
  // while each solid is decomposed alone and numbers its own parts from 0.
  const Shape bracket = makeShape("lbracket");
  const std::vector<std::int32_t> bracketLabels = overSegment(bracket, 4);
  const TriMesh box = test::box({3, 0, 0}, {4, 2, 1});
  TriMesh mesh = test::join(bracket.mesh, box);
  const Index boxFaces = box.numFaces(), bracketFaces = bracket.mesh.numFaces();
  std::vector<Triangle> faces{mesh.faces[0]};
  std::vector<std::int32_t> labels{bracketLabels[0]};
  for (Index f = 0; f < boxFaces; ++f) faces.push_back(mesh.faces[bracketFaces + f]), labels.push_back(1000);
  for (Index f = 1; f < bracketFaces; ++f) faces.push_back(mesh.faces[f]), labels.push_back(bracketLabels[f]);
  mesh.faces = faces;
  DecomposeOptions options;
  options.keepTetMesh = true;
  const Decomposition d = decompose(mesh, labels, options);
  REQUIRE(d.parts.size() == 3);
  CHECK(d.parts[1].volume == doctest::Approx(2));  // the box
  const std::vector<double> volume = partVolumes(d.tetMesh, 3);
  for (std::size_t p = 0; p < 3; ++p) CHECK(volume[p] == doctest::Approx(d.parts[p].volume).epsilon(1e-12));
  CHECK(d.tetMesh.boundaryPart == d.facePart);
  REQUIRE(d.tetMesh.boundary.size() == mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Triangle& t = d.tetMesh.boundary[f];
    // Each boundary face lies where the input's does.
    for (int k = 0; k < 3; ++k) CHECK(d.tetMesh.points[t[k]] == mesh.points[mesh.faces[f][k]]);
  }
}
