// The Princeton benchmark's metrics on hand-made meshes whose scores are worked out by
// hand below, and a plausibility check on the benchmark's own human segmentations.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/metrics.h"
#include "sealdec/seg_io.h"

namespace {

using sealdec::Index;
using sealdec::SegmentationEvaluator;
using sealdec::SegmentationScores;
using sealdec::TriMesh;
using Labels = std::vector<std::int32_t>;

constexpr double kTol = 1e-12;

// A flat strip of 6 triangles in the z = 0 plane, each sharing an edge with the next:
// bottom vertices b_k = (x_k, 0), top vertices t_k = (x_k, 1), x = 0, 1, 3, 6, numbered
// v_{2k} = b_k, v_{2k+1} = t_k; face i has corners v_i, v_{i+1}, v_{i+2}, so faces i and
// i+1 share the edge (v_{i+1}, v_{i+2}). Quad k (width 1, 2, 3) holds faces 2k, 2k+1 of
// area w_k / 2 each: areas 0.5, 0.5, 1, 1, 1.5, 1.5; total 6.
TriMesh strip() {
  TriMesh m;
  for (double x : {0.0, 1.0, 3.0, 6.0}) {
    m.points.push_back({x, 0, 0});
    m.points.push_back({x, 1, 0});
  }
  for (Index i = 0; i < 6; ++i) {
    if (i % 2 == 0)
      m.faces.push_back({i, i + 2, i + 1});  // counter-clockwise from +z
    else
      m.faces.push_back({i, i + 1, i + 2});
  }
  return m;
}

// Regular octahedron with vertices ±e_i: 0 +x, 1 −x, 2 +y, 3 −y, 4 +z, 5 −z. Every edge
// has length √2; face centroids are (±1, ±1, ±1)/3, so the average radius is 1/√3.
TriMesh octahedron() {
  TriMesh m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},   // z > 0
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};  // z < 0
  return m;
}

void checkAllZero(const SegmentationScores& s) {
  CHECK(std::abs(s.randIndex) < kTol);
  CHECK(std::abs(s.gce) < kTol);
  CHECK(std::abs(s.lce) < kTol);
  CHECK(std::abs(s.gceFaces) < kTol);
  CHECK(std::abs(s.lceFaces) < kTol);
  CHECK(std::abs(s.hamming) < kTol);
  CHECK(std::abs(s.hammingRm) < kTol);
  CHECK(std::abs(s.hammingRf) < kTol);
}

void checkSame(const SegmentationScores& a, const SegmentationScores& b) {
  CHECK(a.randIndex == doctest::Approx(b.randIndex).epsilon(kTol));
  CHECK(a.gce == doctest::Approx(b.gce).epsilon(kTol));
  CHECK(a.lce == doctest::Approx(b.lce).epsilon(kTol));
  CHECK(a.gceFaces == doctest::Approx(b.gceFaces).epsilon(kTol));
  CHECK(a.lceFaces == doctest::Approx(b.lceFaces).epsilon(kTol));
  CHECK(a.hammingRm == doctest::Approx(b.hammingRm).epsilon(kTol));
  CHECK(a.hammingRf == doctest::Approx(b.hammingRf).epsilon(kTol));
  CHECK(std::isnan(a.cutDiscrepancy) == std::isnan(b.cutDiscrepancy));
  if (!std::isnan(a.cutDiscrepancy)) CHECK(a.cutDiscrepancy == doctest::Approx(b.cutDiscrepancy).epsilon(kTol));
}

}  // namespace

TEST_CASE("metrics: rand index of a known pair") {
  // A = {0,1,2}{3,4,5}, B = {0,1}{2,3,4,5}; C(6,2) = 15 pairs. Together in A, apart in B:
  // (0,2), (1,2). Together in B, apart in A: (2,3), (2,4), (2,5). 1 − RI = 5/15.
  const TriMesh m = strip();
  const Labels a{0, 0, 0, 1, 1, 1}, b{0, 0, 1, 1, 1, 1};
  CHECK(sealdec::compareSegmentations(m, a, b).randIndex == doctest::Approx(1.0 / 3).epsilon(kTol));
  CHECK(sealdec::compareSegmentations(m, b, a).randIndex == doctest::Approx(1.0 / 3).epsilon(kTol));
  // One segment per face against B: only B's together-pairs disagree, C(2,2) + C(4,2) = 7.
  const Labels each{0, 1, 2, 3, 4, 5};
  CHECK(sealdec::compareSegmentations(m, each, b).randIndex == doctest::Approx(7.0 / 15).epsilon(kTol));
}

TEST_CASE("metrics: consistency errors on a known pair") {
  // A = {0,1,2}{3,4,5} with areas 2, 4; B = {0,1}{2,3,4,5} with areas 1, 5. Cells:
  //   A0∩B0 = faces 0,1, area 1: E12 = 1 − 1/2 = 0.5, E21 = 1 − 1/1 = 0
  //   A0∩B1 = face 2,    area 1: E12 = 1 − 1/2 = 0.5, E21 = 1 − 1/5 = 0.8
  //   A1∩B1 = faces 3-5, area 4: E12 = 1 − 4/4 = 0,   E21 = 1 − 4/5 = 0.2
  // ΣE12 = 2(0.5) + 0.5 = 1.5, ΣE21 = 0.8 + 3(0.2) = 1.4, Σmin = 0.5.
  // GCE = 1.4/6, LCE = 0.5/6. With face counts (sizes 3,3 and 2,4):
  //   f12 = 1/3, 2/3, 0; f21 = 0, 3/4, 1/4; Σf12 = 4/3, Σf21 = 3/2, Σmin = 2/3.
  const TriMesh m = strip();
  const Labels a{0, 0, 0, 1, 1, 1}, b{0, 0, 1, 1, 1, 1};
  const SegmentationScores s = sealdec::compareSegmentations(m, a, b);
  CHECK(s.gce == doctest::Approx(1.4 / 6).epsilon(kTol));
  CHECK(s.lce == doctest::Approx(0.5 / 6).epsilon(kTol));
  CHECK(s.gceFaces == doctest::Approx(2.0 / 9).epsilon(kTol));
  CHECK(s.lceFaces == doctest::Approx(1.0 / 9).epsilon(kTol));
  // Symmetric in the two arguments.
  const SegmentationScores r = sealdec::compareSegmentations(m, b, a);
  CHECK(r.gce == doctest::Approx(s.gce).epsilon(kTol));
  CHECK(r.lce == doctest::Approx(s.lce).epsilon(kTol));
}

TEST_CASE("metrics: consistency errors are zero for one segment or one segment per face") {
  const TriMesh m = strip();
  const Labels b{0, 0, 1, 1, 1, 1}, one(6, 4), each{5, 4, 3, 2, 1, 0};
  for (const Labels* trivial : {&one, &each}) {
    const SegmentationScores s = sealdec::compareSegmentations(m, *trivial, b);
    CHECK(s.gce == 0.0);
    CHECK(s.lce == 0.0);
    CHECK(s.gceFaces == 0.0);
    CHECK(s.lceFaces == 0.0);
    const SegmentationScores r = sealdec::compareSegmentations(m, b, *trivial);
    CHECK(r.gce == 0.0);
    CHECK(r.lce == 0.0);
  }
}

TEST_CASE("metrics: hamming missing and false-alarm rates are asymmetric") {
  // Candidate C = {0,1}{2,3}{4,5} (areas 1, 2, 3), reference H = {0..3}{4,5} (areas 3, 3).
  // Shared areas: C0∩H0 = 1, C1∩H0 = 2, C2∩H1 = 3; T = 6.
  // Rm: best candidate match per human segment: H0 → 2, H1 → 3; Rm = (6 − 5)/6 = 1/6.
  // Rf: best human match per candidate segment: 1 + 2 + 3 = 6; Rf = 0.
  const TriMesh m = strip();
  const Labels c{0, 0, 1, 1, 2, 2}, h{0, 0, 0, 0, 1, 1};
  const SegmentationScores s = sealdec::compareSegmentations(m, c, h);
  CHECK(s.hammingRm == doctest::Approx(1.0 / 6).epsilon(kTol));
  CHECK(std::abs(s.hammingRf) < kTol);
  CHECK(s.hamming == doctest::Approx(1.0 / 12).epsilon(kTol));
  // Roles swapped: the rates swap.
  const SegmentationScores r = sealdec::compareSegmentations(m, h, c);
  CHECK(std::abs(r.hammingRm) < kTol);
  CHECK(r.hammingRf == doctest::Approx(1.0 / 6).epsilon(kTol));
  // A one-segment candidate misses nothing: Rm = 0, Rf = (6 − max(3, 3))/6 = 1/2.
  const SegmentationScores one = sealdec::compareSegmentations(m, Labels(6, 0), h);
  CHECK(std::abs(one.hammingRm) < kTol);
  CHECK(one.hammingRf == doctest::Approx(0.5).epsilon(kTol));
}

TEST_CASE("metrics: average radius of an octahedron") {
  const SegmentationEvaluator e(octahedron());
  CHECK(e.averageRadius() == doctest::Approx(1.0 / std::sqrt(3.0)).epsilon(kTol));
}

TEST_CASE("metrics: cut discrepancy on an octahedron") {
  // Top/bottom halves cut along the equator {±x, ±y}; the x > 0 / x < 0 halves cut along
  // {±y, ±z}. ±y lie on both cuts (distance 0); ±x are one edge (√2) from the other cut,
  // and so are ±z. Pooled mean over 4 + 4 vertices: 4√2/8 = √2/2; divided by the average
  // radius 1/√3: √6/2.
  const TriMesh m = octahedron();
  const Labels topBottom{0, 0, 0, 0, 1, 1, 1, 1};
  const Labels leftRight{0, 1, 1, 0, 0, 1, 1, 0};  // faces holding +x get 0
  const SegmentationScores s = sealdec::compareSegmentations(m, topBottom, leftRight);
  CHECK(s.cutDiscrepancy == doctest::Approx(std::sqrt(6.0) / 2).epsilon(kTol));
  // Both halvings split the faces 4/4, crossing in quarters of 2 faces:
  // 1 − RI = (2·C(4,2) + 2·C(4,2) − 2·4·C(2,2)) / C(8,2) = (12 + 12 − 8)/28 = 4/7.
  CHECK(s.randIndex == doctest::Approx(4.0 / 7).epsilon(kTol));
}

TEST_CASE("metrics: cut discrepancy on a strip") {
  // A = {0,1,2}{3,4,5} is cut along edge (v3, v4) = (t1, b2); B = {0,1}{2,...,5} along
  // (v2, v3) = (b1, t1). t1 is on both cuts. b2 → B's cut: min(|b2 b1| = 2, |b2 t1| = √5) = 2.
  // b1 → A's cut: |b1 t1| = 1. Pooled: (0 + 2 + 0 + 1)/4 = 0.75 average radii.
  const TriMesh m = strip();
  const SegmentationEvaluator e(m);
  const SegmentationScores s = e.compare(Labels{0, 0, 0, 1, 1, 1}, Labels{0, 0, 1, 1, 1, 1});
  CHECK(s.cutDiscrepancy * e.averageRadius() == doctest::Approx(0.75).epsilon(kTol));
}

TEST_CASE("metrics: cut discrepancy is undefined without a cut") {
  const TriMesh m = octahedron();
  const Labels one(8, 3), topBottom{0, 0, 0, 0, 1, 1, 1, 1};
  CHECK(std::isnan(sealdec::compareSegmentations(m, one, topBottom).cutDiscrepancy));
  CHECK(std::isnan(sealdec::compareSegmentations(m, topBottom, one).cutDiscrepancy));
  CHECK(std::isnan(sealdec::compareSegmentations(m, one, one).cutDiscrepancy));
}

TEST_CASE("metrics: identical segmentations score zero") {
  const TriMesh m = strip();
  const Labels a{0, 0, 1, 1, 1, 2};
  const SegmentationScores s = sealdec::compareSegmentations(m, a, a);
  checkAllZero(s);
  CHECK(s.cutDiscrepancy == 0.0);
  const TriMesh o = octahedron();
  const Labels quarters{0, 1, 1, 0, 2, 3, 3, 2};
  const SegmentationScores q = sealdec::compareSegmentations(o, quarters, quarters);
  checkAllZero(q);
  CHECK(q.cutDiscrepancy == 0.0);
}

TEST_CASE("metrics: scores do not depend on the label values") {
  const TriMesh m = strip();
  const Labels a{0, 0, 0, 1, 1, 1}, b{0, 0, 1, 1, 1, 2};
  // Same partitions, arbitrary non-contiguous and negative labels, permuted order.
  const Labels a2{-7, -7, -7, INT32_MIN, INT32_MIN, INT32_MIN};
  const Labels b2{INT32_MAX, INT32_MAX, 12, 12, 12, -3};
  checkSame(sealdec::compareSegmentations(m, a, b), sealdec::compareSegmentations(m, a2, b2));
  const TriMesh o = octahedron();
  const Labels q{0, 1, 1, 0, 2, 3, 3, 2}, q2{40, 10, 10, 40, -1, 7, 7, -1};
  const Labels t{0, 0, 0, 0, 1, 1, 1, 1}, t2{9, 9, 9, 9, 2, 2, 2, 2};
  checkSame(sealdec::compareSegmentations(o, q, t), sealdec::compareSegmentations(o, q2, t2));
}

TEST_CASE("metrics: size mismatch is an invalid argument") {
  const TriMesh m = strip();
  const Labels ok(6, 0), shorter(5, 0);
  CHECK_THROWS_AS(sealdec::compareSegmentations(m, shorter, ok), sealdec::Error);
  try {
    sealdec::compareSegmentations(m, ok, shorter);
    FAIL("no error");
  } catch (const sealdec::Error& e) {
    CHECK((e.code() == sealdec::ErrorCode::InvalidArgument));
    CHECK(std::string(e.what()) == "reference segmentation has 5 labels but the mesh has 6 faces");
  }
  CHECK_THROWS_AS(sealdec::averageScores(m, ok, {}), sealdec::Error);
  CHECK_THROWS_AS(sealdec::averageScores(m, ok, {ok, shorter}), sealdec::Error);
  CHECK_THROWS_AS(SegmentationEvaluator(TriMesh{}), sealdec::Error);
}

TEST_CASE("metrics: average over references skips undefined cut discrepancies") {
  const TriMesh o = octahedron();
  const Labels topBottom{0, 0, 0, 0, 1, 1, 1, 1}, leftRight{0, 1, 1, 0, 0, 1, 1, 0}, one(8, 0);
  std::size_t cdCount = 99;
  const SegmentationScores s = sealdec::averageScores(o, topBottom, {leftRight, one}, &cdCount);
  CHECK(cdCount == 1);
  CHECK(s.cutDiscrepancy == doctest::Approx(std::sqrt(6.0) / 2).epsilon(kTol));
  // 1 − RI against one segment: the 28 − 2·C(4,2) = 16 pairs split by the equator
  // disagree, 16/28 = 4/7; the mean with leftRight's 4/7 is 4/7.
  CHECK(s.randIndex == doctest::Approx(4.0 / 7).epsilon(kTol));
  std::size_t none = 99;
  CHECK(std::isnan(sealdec::averageScores(o, one, {leftRight, topBottom}, &none).cutDiscrepancy));
  CHECK(none == 0);
}

namespace {

std::filesystem::path psbDir() { return std::filesystem::path(SEALDEC_SHARED_DIR) / "psb"; }

std::vector<std::vector<std::int32_t>> humanSegs(const std::string& id) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(psbDir() / "seg" / id))
    if (entry.path().extension() == ".seg") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::vector<std::int32_t>> segs;
  for (const auto& f : files) segs.push_back(sealdec::readSeg(f));
  return segs;
}

/// The benchmark's human-vs-human figure for one mesh: each human segmentation scored
/// against the others (leave one out), averaged over the humans.
SegmentationScores leaveOneOut(const SegmentationEvaluator& e, const std::vector<Labels>& humans) {
  std::vector<SegmentationScores> perHuman;
  for (std::size_t i = 0; i < humans.size(); ++i) {
    std::vector<SegmentationScores> others;
    for (std::size_t j = 0; j < humans.size(); ++j)
      if (j != i) others.push_back(e.compare(humans[i], humans[j]));
    perHuman.push_back(sealdec::meanScores(others));
  }
  return sealdec::meanScores(perHuman);
}

}  // namespace

TEST_CASE("metrics: psb humans agree with each other (needs ../shared/psb)") {
  if (!std::filesystem::exists(psbDir() / "off" / "91.off")) {
    MESSAGE("skipped: " << psbDir().string() << " is absent");
    return;
  }
  const TriMesh mesh = sealdec::readMesh(psbDir() / "off" / "91.off");
  const auto humans = humanSegs("91");
  REQUIRE(humans.size() >= 2);
  const SegmentationEvaluator e(mesh);
  const double human = leaveOneOut(e, humans).randIndex;
  MESSAGE("ant 91: human vs human 1 - RI = " << human << " over " << humans.size() << " segmentations");
  CHECK(human > 0.0);
  CHECK(human < 0.2);
  // One segment for the whole mesh disagrees on every pair a human keeps together.
  const Labels one(mesh.numFaces(), 0);
  std::vector<SegmentationScores> scores;
  for (const auto& h : humans) scores.push_back(e.compare(one, h));
  const SegmentationScores mean = sealdec::meanScores(scores);
  CHECK(mean.randIndex > 0.5);
  CHECK(std::isnan(mean.cutDiscrepancy));
  // Humans against humans: a defined, small cut discrepancy and Hamming distance.
  const SegmentationScores hh = e.compare(humans[0], humans[1]);
  CHECK(hh.cutDiscrepancy >= 0.0);
  CHECK(hh.hamming < 0.3);
}

TEST_CASE("metrics: psb human leave-one-out over every mesh (SEALDEC_LONG_TESTS, ../shared/psb)") {
  if (!std::getenv("SEALDEC_LONG_TESTS") || !std::filesystem::exists(psbDir() / "seg")) {
    MESSAGE("skipped: set SEALDEC_LONG_TESTS and provide " << psbDir().string());
    return;
  }
  std::vector<std::string> ids;
  for (const auto& entry : std::filesystem::directory_iterator(psbDir() / "seg"))
    if (entry.is_directory()) ids.push_back(entry.path().filename().string());
  std::sort(ids.begin(), ids.end(),
            [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
  std::vector<SegmentationScores> perMesh;
  for (const std::string& id : ids) {
    const SegmentationEvaluator e(sealdec::readMesh(psbDir() / "off" / (id + ".off")));
    perMesh.push_back(leaveOneOut(e, humanSegs(id)));
    const SegmentationScores& s = perMesh.back();
    MESSAGE("mesh " << id << ": 1-RI " << s.randIndex << "  GCE " << s.gce << "  LCE " << s.lce << "  Hamming "
                    << s.hamming << " (Rm " << s.hammingRm << ", Rf " << s.hammingRf << ")  CD " << s.cutDiscrepancy);
  }
  const SegmentationScores mean = sealdec::meanScores(perMesh);
  MESSAGE("mean over " << ids.size() << " meshes: 1-RI " << mean.randIndex << " (the paper: 0.103 over 380)"
                       << "  GCE " << mean.gce << " (faces: " << mean.gceFaces << ")  LCE " << mean.lce
                       << " (faces: " << mean.lceFaces << ")  Hamming " << mean.hamming << " (Rm " << mean.hammingRm
                       << ", Rf " << mean.hammingRf << ")  CD " << mean.cutDiscrepancy);
  CHECK(mean.randIndex > 0.05);
  CHECK(mean.randIndex < 0.2);
}
