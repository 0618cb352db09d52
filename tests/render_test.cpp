// The software renderer and the PNG writer: colours, background, exploded views and
// byte-for-byte determinism, on a built-in shape's decomposition.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/png_io.h"
#include "sealdec/render.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

const Decomposition& dumbbellParts(unsigned threads = 0) {
  static const Shape shape = makeShape("dumbbell", {.resolution = 32});
  static std::map<unsigned, Decomposition> cache;
  auto it = cache.find(threads);
  if (it == cache.end()) {
    DecomposeOptions options;
    options.threads = threads;
    it = cache.emplace(threads, decompose(shape.mesh, overSegment(shape, 4), options)).first;
  }
  return it->second;
}

const TriMesh& dumbbellMesh() {
  static const Shape shape = makeShape("dumbbell", {.resolution = 32});
  return shape.mesh;
}

/// Hue in degrees and HSV saturation of a colour; saturation 0 for greys.
std::pair<double, double> hueSat(Rgb c) {
  const double r = c.r, g = c.g, b = c.b;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx <= 0 || mx == mn) return {0, 0};
  const double d = mx - mn;
  double h = mx == r ? std::fmod((g - b) / d, 6.0) : (mx == g ? (b - r) / d + 2 : (r - g) / d + 4);
  h *= 60;
  if (h < 0) h += 360;
  return {h, d / mx};
}

/// The palette entry a pixel's colour is a shade of (same hue and saturation), or -1.
int paletteIndexOf(Rgb c) {
  const auto [h, s] = hueSat(c);
  if (s < 0.2 || std::max({c.r, c.g, c.b}) < 40) return -1;
  const auto palette = renderPalette();
  int best = -1;
  double bestScore = 1e9;
  for (std::size_t i = 0; i < palette.size(); ++i) {
    const auto [ph, ps] = hueSat(palette[i]);
    double dh = std::fabs(h - ph);
    dh = std::min(dh, 360 - dh);
    const double score = dh / 15.0 + std::fabs(s - ps) / 0.28;
    if (score < bestScore) {
      bestScore = score;
      best = static_cast<int>(i);
    }
  }
  return bestScore < 0.5 ? best : -1;
}

int paletteIndexOfColour(Rgb c) {
  const auto palette = renderPalette();
  return static_cast<int>(std::find(palette.begin(), palette.end(), c) - palette.begin());
}

struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0; }
};

std::vector<PixelBox> partBoxes(const RenderResult& r, std::size_t parts) {
  std::vector<PixelBox> boxes(parts);
  for (int y = 0; y < r.image.height; ++y)
    for (int x = 0; x < r.image.width; ++x) {
      const std::int32_t p =
          r.partAt[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.image.width) + static_cast<std::size_t>(x)];
      if (p < 0) continue;
      PixelBox& b = boxes[static_cast<std::size_t>(p)];
      b.x0 = std::min(b.x0, x);
      b.y0 = std::min(b.y0, y);
      b.x1 = std::max(b.x1, x);
      b.y1 = std::max(b.y1, y);
    }
  return boxes;
}

/// Mean over pairs of parts of their boxes' overlap area over the smaller box's area:
/// independent of the picture's scale.
double meanOverlap(const std::vector<PixelBox>& boxes) {
  double sum = 0;
  int pairs = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b) {
      const PixelBox &p = boxes[a], &q = boxes[b];
      const double w = std::max(0, std::min(p.x1, q.x1) - std::max(p.x0, q.x0) + 1);
      const double h = std::max(0, std::min(p.y1, q.y1) - std::max(p.y0, q.y0) + 1);
      const double ap = double(p.x1 - p.x0 + 1) * (p.y1 - p.y0 + 1), aq = double(q.x1 - q.x0 + 1) * (q.y1 - q.y0 + 1);
      sum += w * h / std::min(ap, aq);
      ++pairs;
    }
  return pairs ? sum / pairs : 0;
}

/// Mean over pairs of the distance between box centres over the mean box diagonal.
double meanSeparation(const std::vector<PixelBox>& boxes) {
  double sum = 0;
  int pairs = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b) {
      const PixelBox &p = boxes[a], &q = boxes[b];
      const double d = std::hypot(0.5 * (p.x0 + p.x1 - q.x0 - q.x1), 0.5 * (p.y0 + p.y1 - q.y0 - q.y1));
      const double diag = 0.5 * (std::hypot(p.x1 - p.x0, p.y1 - p.y0) + std::hypot(q.x1 - q.x0, q.y1 - q.y0));
      sum += d / diag;
      ++pairs;
    }
  return pairs ? sum / pairs : 0;
}

}  // namespace

TEST_CASE("render: every part appears in its own colour and the background fills the rest") {
  const Decomposition& d = dumbbellParts();
  REQUIRE(d.parts.size() >= 2);
  RenderOptions o;
  o.width = 480;
  o.height = 360;
  o.edges = false;
  o.labels = false;
  o.views = {RenderView::Iso, RenderView::Front};
  const RenderResult r = renderDecomposition(d, dumbbellMesh(), o);
  REQUIRE(r.image.width == 480);
  REQUIRE(r.image.height == 360);
  REQUIRE(r.image.rgb.size() == 3u * 480u * 360u);
  REQUIRE(r.partColours.size() == d.parts.size());

  std::vector<int> pixelsOfColour(renderPalette().size(), 0);
  std::size_t background = 0, covered = 0;
  for (int y = 0; y < r.image.height; ++y)
    for (int x = 0; x < r.image.width; ++x) {
      const Rgb c = r.image.at(x, y);
      const std::int32_t p = r.partAt[static_cast<std::size_t>(y) * 480u + static_cast<std::size_t>(x)];
      if (p < 0) {
        // Without edges and labels, what no part covers is exactly the background.
        CHECK_MESSAGE(c == o.background, "pixel ", x, ",", y);
        ++background;
        continue;
      }
      ++covered;
      const int k = paletteIndexOf(c);
      if (k >= 0) ++pixelsOfColour[static_cast<std::size_t>(k)];
      // A part's pixel is a shade of that part's colour.
      if (k != paletteIndexOfColour(r.partColours[static_cast<std::size_t>(p)]))
        FAIL_CHECK("pixel ", x, ",", y, " of part ", p, " is not a shade of its colour");
    }
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const int k = paletteIndexOfColour(r.partColours[p]);
    REQUIRE(k < static_cast<int>(renderPalette().size()));
    CHECK_MESSAGE(pixelsOfColour[static_cast<std::size_t>(k)] > 50, "part ", p);
  }
  CHECK(background > 0);
  CHECK(covered > 0);
  // The picture's corners are empty, and the parts cover a fair share of it (the fit).
  CHECK(r.image.at(0, 0) == o.background);
  CHECK(r.image.at(479, 359) == o.background);
  CHECK(covered > 480u * 360u / 20);
}

TEST_CASE("render: neighbouring parts get different colours") {
  const Decomposition& d = dumbbellParts();
  std::vector<TriMesh> meshes;
  for (const Part& p : d.parts) meshes.push_back(p.mesh);
  const auto adjacency = partAdjacency(meshes);
  const auto colours = partColourIndices(meshes);
  std::size_t edges = 0;
  for (std::size_t a = 0; a < meshes.size(); ++a)
    for (Index b : adjacency[a]) {
      ++edges;
      CHECK(colours[a] != colours[b]);
    }
  // The parts of a sealed decomposition of one connected solid touch each other.
  CHECK(edges >= 2 * (meshes.size() - 1));

  // Two disjoint boxes are not neighbours; two boxes sharing a corner point are.
  auto cube = [](Vec3 o) {
    TriMesh m;
    for (int i = 0; i < 8; ++i) m.points.push_back(o + Vec3{double(i & 1), double((i >> 1) & 1), double(i >> 2)});
    m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
  };
  const std::vector<TriMesh> apart{cube({0, 0, 0}), cube({3, 0, 0})};
  CHECK(partAdjacency(apart)[0].empty());
  const std::vector<TriMesh> touching{cube({0, 0, 0}), cube({1, 1, 1})};
  CHECK(partAdjacency(touching)[0] == std::vector<Index>{1});
  CHECK(partColourIndices(touching)[0] != partColourIndices(touching)[1]);
}

TEST_CASE("render: raising explode spreads the parts' screen boxes apart") {
  const Decomposition& d = dumbbellParts();
  RenderOptions o;
  o.width = 400;
  o.height = 400;
  o.labels = false;
  o.views = {RenderView::Front};
  o.explode = 0;
  const auto assembled = partBoxes(renderDecomposition(d, dumbbellMesh(), o), d.parts.size());
  o.explode = 1.0;
  const auto exploded = partBoxes(renderDecomposition(d, dumbbellMesh(), o), d.parts.size());
  for (const PixelBox& b : assembled) REQUIRE(!b.empty());
  for (const PixelBox& b : exploded) REQUIRE(!b.empty());
  INFO("overlap ", meanOverlap(assembled), " -> ", meanOverlap(exploded), ", separation ", meanSeparation(assembled),
       " -> ", meanSeparation(exploded));
  CHECK(meanOverlap(exploded) < meanOverlap(assembled));
  CHECK(meanSeparation(exploded) > 1.2 * meanSeparation(assembled));
}

TEST_CASE("render: the same parts give the same PNG bytes, across runs and thread counts") {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.views = parseRenderViews("iso,front,top,side");
  const std::string once = encodePng(renderDecomposition(dumbbellParts(1), dumbbellMesh(), o).image);
  const std::string again = encodePng(renderDecomposition(dumbbellParts(1), dumbbellMesh(), o).image);
  const std::string twoThreads = encodePng(renderDecomposition(dumbbellParts(2), dumbbellMesh(), o).image);
  CHECK(once == again);
  CHECK(once == twoThreads);
  // A PNG: signature, then IHDR with the image's size; no time chunk.
  REQUIRE(once.size() > 33);
  CHECK(once.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(once.substr(12, 4) == "IHDR");
  auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(once[at])) << 24) |
           (unsigned(static_cast<unsigned char>(once[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(once[at + 2])) << 8) |
           unsigned(static_cast<unsigned char>(once[at + 3]));
  };
  CHECK(be32(16) == 320u);
  CHECK(be32(20) == 240u);
  CHECK(once.find("tIME") == std::string::npos);
  CHECK(once.substr(once.size() - 8, 4) == "IEND");

  // Different options give a different picture.
  o.explode = 0;
  CHECK(encodePng(renderDecomposition(dumbbellParts(1), dumbbellMesh(), o).image) != once);
}

TEST_CASE("render: an output folder renders as the decomposition it was written from") {
  const Decomposition& d = dumbbellParts();
  const auto dir =
      std::filesystem::temp_directory_path() / ("sealdec-render-test-" + std::to_string(std::random_device{}()));
  RunInfo info;
  writeDecomposition(dir, d, info);
  const std::vector<TriMesh> parts = readPartMeshes(dir);
  CHECK(parts.size() == d.parts.size());
  RenderOptions o = previewRenderOptions();
  o.width = 300;
  o.height = 200;
  const std::string fromMemory = encodePng(renderDecomposition(d, dumbbellMesh(), o).image);
  const std::string fromFolder = encodePng(renderDecompositionFolder(dir, o, &dumbbellMesh()).image);
  CHECK(fromMemory == fromFolder);
  const auto preview = writeDecompositionPreview(dir, d, dumbbellMesh());
  CHECK(std::filesystem::file_size(preview) > 1000);
  std::filesystem::remove_all(dir);
  CHECK_THROWS_AS(readPartMeshes(dir), Error);
}

TEST_CASE("render: an output folder's hulls render in their parts' colours") {
  const Decomposition& d = dumbbellParts();
  const auto dir =
      std::filesystem::temp_directory_path() / ("sealdec-render-hulls-" + std::to_string(std::random_device{}()));
  RenderOptions o;
  o.width = 300;
  o.height = 200;
  RunInfo info;
  writeDecomposition(dir, d, info);
  CHECK_THROWS_AS(renderDecompositionFolder(dir, o, nullptr, OutputMeshes::Hulls), Error);  // no hulls written
  const std::vector<ConvexHull> hulls = computeHulls(d);
  info.hulls = &hulls;
  writeDecomposition(dir, d, info);
  const RenderResult parts = renderDecompositionFolder(dir, o);
  const RenderResult drawn = renderDecompositionFolder(dir, o, nullptr, OutputMeshes::Hulls);
  CHECK(drawn.partColours == parts.partColours);
  // Every hull is seen, and a hull covers at least the pixels of its part's silhouette's
  // area (it contains the part).
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const auto count = [&](const RenderResult& r) { return std::count(r.partAt.begin(), r.partAt.end(), p); };
    CHECK(count(drawn) > 0);
    CHECK(count(drawn) >= count(parts) * 0.95);
  }
  CHECK(encodePng(drawn.image) != encodePng(parts.image));
  std::filesystem::remove_all(dir);
}

TEST_CASE("render: bad options are rejected") {
  const Decomposition& d = dumbbellParts();
  RenderOptions o;
  o.width = 8;
  CHECK_THROWS_AS(renderDecomposition(d, dumbbellMesh(), o), Error);
  o = {};
  o.explode = -1;
  CHECK_THROWS_AS(renderDecomposition(d, dumbbellMesh(), o), Error);
  o = {};
  o.views.clear();
  CHECK_THROWS_AS(renderDecomposition(d, dumbbellMesh(), o), Error);
  CHECK_THROWS_AS(parseRenderViews("iso,back"), Error);
  CHECK_THROWS_AS(parseRenderViews(""), Error);
  CHECK(parseRenderViews("top,iso") == std::vector<RenderView>{RenderView::Top, RenderView::Iso});
}
