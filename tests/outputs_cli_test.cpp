// The CLI's outputs for users' tools: --format, --single-file, --hulls, --labels-ply and
// --tets, and the rules on where they may be written.
#ifdef SEALDEC_CLI

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "sealdec/geometry.h"
#include "sealdec/labels_ply.h"
#include "sealdec/mesh_io.h"
#include "sealdec/scene_io.h"
#include "sealdec/seg_io.h"
#include "sealdec/tet_mesh_io.h"

namespace fs = std::filesystem;
using namespace sealdec;
using test::namesIn;
using test::Run;
using test::Scratch;
using test::sealdecCli;
using test::slurpFile;

namespace {

nlohmann::json report(const fs::path& dir) { return nlohmann::json::parse(std::ifstream(dir / "report.json")); }

/// A dumbbell and its primitives' regions in `s`: three parts.
void writeDumbbell(const Scratch& s) {
  REQUIRE(sealdecCli("shape dumbbell -o " + s.path("d.off") + " --regions " + s.path("d.seg"), s.dir).status == 0);
}

/// "decompose DUMBBELL --seg REGIONS " on the files writeDumbbell made.
std::string decompose(const Scratch& s) { return "decompose " + s.path("d.off") + " --seg " + s.path("d.seg") + " "; }

}  // namespace

TEST_CASE("cli outputs: --hulls writes a hull beside each part and reports convexity and the volume ratio") {
  Scratch s;
  writeDumbbell(s);
  Run r = sealdecCli(decompose(s) + "-o " + s.path("out") + " --hulls --hull-vertices 32 --format ply -q", s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json j = report(s.dir / "out");
  REQUIRE(j["parts"].size() == 3);
  CHECK(namesIn(s.dir / "out") == std::vector<std::string>{"faces.seg", "hull-000.ply", "hull-001.ply", "hull-002.ply",
                                                           "part-000.ply", "part-001.ply", "part-002.ply",
                                                           "report.json"});
  double hullVolume = 0;
  for (const auto& part : j["parts"]) {
    const TriMesh mesh = readMesh(s.dir / "out" / part["file"].get<std::string>());
    const TriMesh hull = readMesh(s.dir / "out" / part["hull"]["file"].get<std::string>());
    CHECK(hull.numVertices() <= 32);
    CHECK(part["hull"]["vertices"] == hull.numVertices());
    CHECK(part["hull"]["volume"].get<double>() == doctest::Approx(signedVolume(hull)).epsilon(1e-12));
    CHECK(part["hull"]["convexity"].get<double>() ==
          doctest::Approx(signedVolume(mesh) / signedVolume(hull)).epsilon(1e-9));
    CHECK(part["hull"]["convexity"].get<double>() <= 1);
    hullVolume += signedVolume(hull);
  }
  const double input = signedVolume(readMesh(s.dir / "d.off"));
  CHECK(j["hulls"]["count"] == 3);
  CHECK(j["hulls"]["max_vertices"] == 32);
  CHECK(j["hulls"]["volume_over_input"].get<double>() == doctest::Approx(hullVolume / input).epsilon(1e-9));
  CHECK(j["hulls"]["volume_over_input"].get<double>() > 1);
  // The folder is an output of sealdec's: a run in another format replaces it as a whole.
  r = sealdecCli(decompose(s) + "-o " + s.path("out") + " -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(namesIn(s.dir / "out") ==
        std::vector<std::string>{"faces.seg", "part-000.obj", "part-001.obj", "part-002.obj", "report.json"});
}

TEST_CASE("cli outputs: --hulls cuts for convexity by default, --convexity sets or turns it off") {
  Scratch s;
  REQUIRE(sealdecCli("shape lbracket -o " + s.path("l.off"), s.dir).status == 0);
  const std::string run = "decompose " + s.path("l.off") + " --min-score 1e9 -q --hulls -o ";
  Run r = sealdecCli(run + s.path("a"), s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  nlohmann::json j = report(s.dir / "a");
  CHECK(j["convexity"]["target"] == 0.85);
  CHECK(j["parts"].size() >= 2);  // the L is no part a hull fits
  for (const auto& cut : j["cuts"]) CHECK(cut["convexity"] == true);
  r = sealdecCli(run + s.path("b") + " --convexity 0", s.dir);
  REQUIRE(r.status == 0);
  j = report(s.dir / "b");
  CHECK(!j.contains("convexity"));
  CHECK(j["parts"].size() == 1);
  CHECK(sealdecCli(run + s.path("c") + " --convexity 1.5", s.dir).status == 2);
}

TEST_CASE("cli outputs: --single-file writes one OBJ with its MTL, or one GLB, and nothing per part") {
  Scratch s;
  writeDumbbell(s);
  Run r = sealdecCli(decompose(s) + "-o " + s.path("obj") + " --single-file --hulls -q", s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(namesIn(s.dir / "obj") ==
        std::vector<std::string>{"faces.seg", "hulls.mtl", "hulls.obj", "parts.mtl", "parts.obj", "report.json"});
  const nlohmann::json j = report(s.dir / "obj");
  const std::vector<ReadNamedMesh> parts =
      readObjScene(slurpFile(s.dir / "obj" / "parts.obj"), slurpFile(s.dir / "obj" / "parts.mtl"), "parts.obj");
  REQUIRE(parts.size() == 3);
  for (std::size_t p = 0; p < 3; ++p) {
    CHECK(parts[p].name == j["parts"][p]["name"].get<std::string>());
    CHECK(j["parts"][p]["file"] == "parts.obj");
    CHECK(signedVolume(parts[p].mesh) == doctest::Approx(j["parts"][p]["volume"].get<double>()).epsilon(1e-9));
  }
  CHECK(!(parts[0].colour == parts[1].colour));
  // parts.obj, parts.mtl and the hulls' files are sealdec's own: a second run replaces them.
  r = sealdecCli(decompose(s) + "-o " + s.path("obj") + " --single-file -q", s.dir);
  CHECK(r.status == 0);
  CHECK(namesIn(s.dir / "obj") == std::vector<std::string>{"faces.seg", "parts.mtl", "parts.obj", "report.json"});

  r = sealdecCli(decompose(s) + "-o " + s.path("glb") + " --single-file --format glb -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(namesIn(s.dir / "glb") == std::vector<std::string>{"faces.seg", "parts.glb", "report.json"});
  const std::vector<ReadNamedMesh> glb = readGlb(slurpFile(s.dir / "glb" / "parts.glb"), "parts.glb");
  REQUIRE(glb.size() == 3);
  for (std::size_t p = 0; p < 3; ++p) {
    CHECK(glb[p].name == parts[p].name);
    CHECK(glb[p].colour == parts[p].colour);
    CHECK(glb[p].mesh.numFaces() == parts[p].mesh.numFaces());
  }
  // STL has no single-file form: refused before any work, with the usage status.
  r = sealdecCli(decompose(s) + "-o " + s.path("stl") + " --single-file --format stl -q", s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("--single-file") != std::string::npos);
  CHECK(!fs::exists(s.dir / "stl"));
}

TEST_CASE("cli outputs: --labels-ply colours the input's faces by part, --tets writes the conforming tet mesh") {
  Scratch s;
  writeDumbbell(s);
  Run r = sealdecCli(
      decompose(s) + "-o " + s.path("out") + " --labels-ply " + s.path("l.ply") + " --tets " + s.path("t.vtu") + " -q",
      s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const TriMesh input = readMesh(s.dir / "d.off");
  const std::vector<std::int32_t> seg = readSeg(s.dir / "out" / "faces.seg");
  const LabelsPly labels = readLabelsPly(slurpFile(s.dir / "l.ply"), "l.ply");
  CHECK(labels.mesh.points == input.points);
  REQUIRE(labels.facePart.size() == seg.size());
  for (std::size_t f = 0; f < seg.size(); ++f) CHECK(labels.facePart[f] == static_cast<Index>(seg[f]));

  const nlohmann::json j = report(s.dir / "out");
  r = sealdecCli(decompose(s) + "-o " + s.path("out2") + " --tets " + s.path("t.msh") + " -q", s.dir);
  REQUIRE(r.status == 0);
  for (const char* file : {"t.vtu", "t.msh"}) {
    CAPTURE(file);
    const PartTetMesh m = readTetMesh(s.dir / file);
    CHECK(m.tets.size() == j["stats"]["tets"].get<std::size_t>());
    std::vector<double> volume(3, 0.0);
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
      const Tet& v = m.tets[t];
      const double tv = tetVolume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
      CHECK(tv > 0);
      volume.at(m.tetPart[t]) += tv;
    }
    for (std::size_t p = 0; p < 3; ++p)
      CHECK(volume[p] == doctest::Approx(j["parts"][p]["volume"].get<double>()).epsilon(1e-9));
    CHECK(m.boundary.size() == input.faces.size());
  }
}

TEST_CASE("cli outputs: --tets and --labels-ply never overwrite a file sealdec did not write, nor go in the folder") {
  Scratch s;
  writeDumbbell(s);
  std::ofstream(s.dir / "mine.vtu") << "<?xml version=\"1.0\"?>\n<VTKFile>a user's own grid</VTKFile>\n";
  std::ofstream(s.dir / "mine.ply") << "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n";
  Run r = sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("mine.vtu") + " -q", s.dir);
  CHECK(r.status == 5);
  CHECK(r.err.find("mine.vtu") != std::string::npos);
  CHECK(slurpFile(s.dir / "mine.vtu").find("a user's own grid") != std::string::npos);
  r = sealdecCli(decompose(s) + "-o " + s.path("out") + " --labels-ply " + s.path("mine.ply") + " -q", s.dir);
  CHECK(r.status == 5);
  CHECK(slurpFile(s.dir / "mine.ply").rfind("ply\nformat ascii", 0) == 0);
  // Refused before any work: no output folder was made.
  CHECK(!fs::exists(s.dir / "out"));
  // A wrong extension, and a file inside the output folder, are usage errors.
  CHECK(sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("t.vtk") + " -q", s.dir).status == 2);
  CHECK(sealdecCli(decompose(s) + "-o " + s.path("out") + " --labels-ply " + s.path("l.obj") + " -q", s.dir).status ==
        2);
  r = sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("out/t.vtu") + " -q", s.dir);
  CHECK(r.status == 2);
  CHECK(r.err.find("output folder") != std::string::npos);
  // What sealdec wrote itself it replaces; --force replaces a user's file.
  REQUIRE(sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("t.vtu") + " -q", s.dir).status == 0);
  CHECK(sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("t.vtu") + " -q", s.dir).status == 0);
  CHECK(sealdecCli(decompose(s) + "-o " + s.path("out") + " --tets " + s.path("mine.vtu") + " --force -q", s.dir)
            .status == 0);
  CHECK(readTetMesh(s.dir / "mine.vtu").tets.size() == readTetMesh(s.dir / "t.vtu").tets.size());
}

TEST_CASE("cli outputs: check, render and view read the parts in every format and from single files") {
  Scratch s;
  writeDumbbell(s);
  for (const char* options : {"--format off", "--format ply", "--format stl", "--format glb", "--single-file",
                              "--single-file --format glb"}) {
    CAPTURE(options);
    Run r = sealdecCli(decompose(s) + "-o " + s.path("out") + " -q " + options, s.dir);
    REQUIRE(r.status == 0);
    r = sealdecCli("check " + s.path("out") + " --input " + s.path("d.off"), s.dir);
    INFO(r.out);
    CHECK(r.status == 0);
    CHECK(r.out.find("PASSED") != std::string::npos);
    CHECK(sealdecCli("render " + s.path("out") + " -o " + s.path("out.png"), s.dir).status == 0);
    CHECK(sealdecCli("view " + s.path("out") + " -o " + s.path("out.html"), s.dir).status == 0);
    // The page names each part by its file, and within a single file by its name there.
    const std::string page = slurpFile(s.dir / "out.html");
    const bool single = std::string(options).find("single") != std::string::npos;
    CHECK(page.find(single ? ":part-002" : "part-002.") != std::string::npos);
  }
  // A part missing from the single file is named, and the check fails.
  REQUIRE(sealdecCli(decompose(s) + "-o " + s.path("out") + " -q --single-file", s.dir).status == 0);
  std::string obj = slurpFile(s.dir / "out" / "parts.obj");
  obj.resize(obj.find("o part-002"));
  std::ofstream(s.dir / "out" / "parts.obj", std::ios::binary) << obj;
  const Run r = sealdecCli("check " + s.path("out") + " --input " + s.path("d.off"), s.dir);
  CHECK(r.status == 1);
  CHECK(r.out.find("part-002: missing") != std::string::npos);
}

#endif  // SEALDEC_CLI
