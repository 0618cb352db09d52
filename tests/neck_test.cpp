// Cuts at necks (cut/neck_cut.h): found from the volume's cross-section profiles, where a
// part narrows, whether or not a region boundary runs there.

#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cut/neck_cut.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/shapes.h"

using namespace sealdec;

namespace {

/// The necks of a built-in shape's whole solid, its regions its primitives.
struct ShapeNecks {
  Shape shape;
  std::unique_ptr<DecompositionProblem> problem;
  SubMesh root;
  std::optional<SubMeshArcs> arcs;
  std::vector<Neck> necks;

  explicit ShapeNecks(const std::string& name) : shape(makeShape(name)) {
    DecomposeStats stats;
    problem = prepareProblem(shape.mesh, shape.labels, DecomposeOptions{}, stats);
    root = rootSubMesh(*problem);
    arcs = subMeshArcs(*problem, root);
    necks = findNecks(*problem, root, *arcs, NeckOptions{}, 0.002 * root.volume);
  }

  /// Per input face, whether the cut puts it on the source side.
  std::vector<bool> faceSides(const CutResult& cut) const {
    std::vector<bool> source(shape.mesh.numFaces());
    for (Index f : root.faces) source[f] = cut.sourceSide[problem->tetLocal[problem->tets.faceTet[f]]] != 0;
    return source;
  }
};

/// Whether every face of primitive `label` lies on side `source`.
bool allOn(const Shape& shape, const std::vector<bool>& source, std::int32_t label, bool side) {
  for (Index f = 0; f < shape.mesh.numFaces(); ++f)
    if (shape.labels[f] == label && source[f] != side) return false;
  return true;
}

}  // namespace

TEST_CASE("necks: the dumbbell narrows along its bar, and the cut there parts the two balls") {
  ShapeNecks d("dumbbell");  // primitives: ball_left, ball_right, bar (radius 0.45 between unit balls)
  REQUIRE(!d.necks.empty());
  // The bar's section is about 0.45² of a ball's widest.
  CHECK(d.necks.front().saliency > 0.6);
  CHECK(d.necks.front().low < d.necks.front().high);
  const CutResult cut = cutAtNeck(*d.problem, d.root, *d.arcs, d.necks.front());
  CHECK(cut.record.neck);
  CHECK(cut.record.regionA == -1);
  CHECK(cut.record.regionB == -1);
  CHECK(cut.record.alpha > 0);
  CHECK(cut.source.volume > 0.3 * d.root.volume);
  CHECK(cut.sink.volume > 0.3 * d.root.volume);
  const std::vector<bool> source = d.faceSides(cut);
  const bool leftSide = source[std::find(d.shape.labels.begin(), d.shape.labels.end(), 0) - d.shape.labels.begin()];
  CHECK(allOn(d.shape, source, 0, leftSide));
  CHECK(allOn(d.shape, source, 1, !leftSide));
}

TEST_CASE("necks: a ball and a box have none") {
  for (const char* name : {"sphere", "box"}) {
    CAPTURE(name);
    CHECK(ShapeNecks(name).necks.empty());
  }
}

TEST_CASE("decompose: a neck is cut where no region boundary runs, and only with neckSaliency") {
  const Shape shape = makeShape("dumbbell");
  const std::vector<std::int32_t> oneRegion(shape.mesh.numFaces(), 0);  // no boundary to cut along
  DecomposeOptions options;
  options.parts.count = 2;
  const Decomposition d = decompose(shape.mesh, oneRegion, options);
  REQUIRE(d.parts.size() == 2);
  REQUIRE(d.cuts.size() == 1);
  CHECK(d.cuts[0].neck);
  CHECK(d.cuts[0].regionA == -1);
  // One ball in each part, the bar parted between them.
  for (std::int32_t ball : {0, 1}) {
    Index part = kInvalid;
    bool whole = true;
    for (Index f = 0; f < shape.mesh.numFaces(); ++f) {
      if (shape.labels[f] != ball) continue;
      if (part == kInvalid) part = d.facePart[f];
      whole = whole && d.facePart[f] == part;
    }
    CHECK(whole);
  }
  CHECK(d.facePart[std::find(shape.labels.begin(), shape.labels.end(), 0) - shape.labels.begin()] !=
        d.facePart[std::find(shape.labels.begin(), shape.labels.end(), 1) - shape.labels.begin()]);

  options.parts.neckSaliency = 0;
  const Decomposition none = decompose(shape.mesh, oneRegion, options);
  CHECK(none.parts.size() == 1);
  CHECK(none.partsShort == 1);
}
