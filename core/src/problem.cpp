// Preparing a decomposition: the options and the input checked, the solid tetrahedralized
// (tet/) and the input surface measured; then the regions (cut/regions.cpp).

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "cut/regions.h"
#include "decompose_steps.h"
#include "repair/repair_steps.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "tet/tet_mesh.h"
#include "util/timing.h"

namespace sealdec {

const char* toString(SurfaceBoundary rule) { return rule == SurfaceBoundary::Free ? "free" : "regions"; }

void runBothInOrder(const std::function<void()>& a, const std::function<void()>& b) {
  a();
  b();
}

void forEachInOrder(Index n, const std::function<void(Index)>& body) {
  for (Index i = 0; i < n; ++i) body(i);
}

// tetLocal entries are written only by the sub-mesh holding the tet, but a sub-mesh also
// reads the entries of neighbouring tets that another live sub-mesh may be writing:
// relaxed atomic access makes those reads well defined, and contains() is exact whatever
// value it reads.
void SubMesh::claim(const DecompositionProblem& problem) const {
  for (Index i = 0; i < tets.size(); ++i)
    std::atomic_ref<Index>(problem.tetLocal[tets[i]]).store(i, std::memory_order_relaxed);
}

namespace {

void checkOptions(const DecomposeOptions& options) {
  const CutOptions& c = options.cut;
  auto fail = [](const std::string& what) { throw Error(ErrorCode::InvalidArgument, what); };
  if (!(c.lambda >= 0)) fail("lambda must be >= 0");
  if (!(c.concavity > 0 && c.concavity < 2)) fail("concavity must lie in (0, 2) (units of pi)");
  if (!(c.surfaceEdgeWeight >= 0)) fail("the surface edge weight must be >= 0");
  if (!(c.surfaceEdgeSpread > 0 && c.surfaceEdgeSpread <= 1)) fail("the surface edge spread must lie in (0, 1]");
  if (!(c.surfaceEdgeFloor > 0 && c.surfaceEdgeFloor <= 1)) fail("the surface edge floor must lie in (0, 1]");
  if (!(c.minSeedAreaFraction >= 0 && c.minSeedAreaFraction < 1)) fail("the minimum seed area must lie in [0, 1)");
  if (!(options.tet.quality >= 0) || !(options.tet.maxVolume >= 0)) fail("tet quality and maximum volume must be >= 0");
  if (!(options.smooth.tolerance > 0) || options.smooth.maxIterations < 0) fail("smoothing tolerance must be > 0");
  if (!(options.parts.minPart >= 0 && options.parts.minPart < 0.5)) fail("the minimum part must lie in [0, 0.5)");
  if (!std::isfinite(options.parts.minScore)) fail("the minimum cut score must be finite");
  if (options.parts.candidates < 1) fail("the candidate cuts per part must be >= 1");
  if (!(options.parts.convexity >= 0 && options.parts.convexity <= 1)) fail("the convexity must lie in [0, 1]");
}

/// Whether TetGen may start before the check: the surface is something its worker can be
/// sent (faces, finite coordinates, corners that exist). The check says what else is wrong.
bool sendableToTetgen(const TriMesh& surface) {
  if (surface.faces.empty()) return false;
  for (const Vec3& p : surface.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  const Index nv = surface.numVertices();
  for (const Triangle& t : surface.faces)
    for (Index v : t)
      if (v >= nv) return false;
  return true;
}

/// checkSurface, its refusal as CheckRefused; a face's missing corner is refused too, before
/// the topology is built on it.
void checkInput(const TriMesh& surface) {
  try {
    validateIndices(surface, "the mesh");
    checkSurface(surface);
  } catch (const Error& e) {
    throw CheckRefused(e.code(), e.what());
  }
}

}  // namespace

std::unique_ptr<DecompositionProblem> prepareProblem(const TriMesh& surface, std::span<const std::int32_t> labels,
                                                     const DecomposeOptions& options, DecomposeStats& stats) {
  checkOptions(options);
  checkLabelCount(surface, labels);  // before TetGen, not only in setRegions after it
  return prepareSolid(surface, options, stats,
                      [&](DecompositionProblem& problem) { setRegions(problem, labels, stats); });
}

std::unique_ptr<DecompositionProblem> prepareSolid(const TriMesh& surface, const DecomposeOptions& options,
                                                   DecomposeStats& stats, const SurfaceWork& besideTetgen) {
  checkOptions(options);
  auto problem = std::make_unique<DecompositionProblem>();
  DecompositionProblem& p = *problem;
  p.surface = &surface;
  p.cut = options.cut;
  stats.inputFaces = surface.numFaces();
  stats.surfaceChecked = !(options.checked && options.checked->matches(surface));
  auto start = std::chrono::steady_clock::now();
  if (stats.surfaceChecked && !sendableToTetgen(surface)) checkInput(surface);  // refuses: nothing to start

  // TetGen starts first, in its worker process, and all that needs only the surface is
  // done here meanwhile: the check, the surface's measures, `besideTetgen`. A refusal of
  // the check leaves `tets` unfinished, which kills the worker at once.
  const auto tetStart = std::chrono::steady_clock::now();
  PendingTetMesh tets(surface, options.tet);
  if (stats.surfaceChecked) {
    if (options.progress) options.progress(Progress{.stage = Stage::Check});
    checkInput(surface);
  }
  stats.seconds.check = secondsSince(start);
  if (options.progress) options.progress(Progress{.stage = Stage::Tetrahedralize});
  measureSurface(p);
  if (besideTetgen) besideTetgen(p);

  p.tets = tets.finish(options.cancel);
  stats.tetgenTets = p.tets.numTets();
  stats.splitTets = splitMultiSurfaceTets(p.tets);
  sortTetsAlongMortonCurve(p.tets);
  stats.tets = p.tets.numTets();
  p.tetLocal = std::make_unique<Index[]>(p.tets.numTets());
  stats.seconds.tetrahedralize = secondsSince(tetStart);
  return problem;
}

void measureSurface(DecompositionProblem& p) {
  const TriMesh& surface = *p.surface;
  p.edges = buildEdgeTable(surface);
  p.faceNeighbours = faceNeighbours(p.edges);
  p.faceArea = faceAreas(surface);
  for (double a : p.faceArea) p.totalArea += a;

  const Index ne = p.edges.numEdges();
  p.edgeAngle.resize(ne);
  p.edgeLength.resize(ne);
  double lengthSum = 0;
  for (Index e = 0; e < ne; ++e) {
    const Index f0 = p.edges.edgeFaces[p.edges.faceOffsets[e]];
    const Index f1 = p.edges.edgeFaces[p.edges.faceOffsets[e] + 1];
    const Triangle& t = surface.faces[f0];
    int k = 0;
    while (p.edges.faceEdges[3 * std::size_t{f0} + k] != e) ++k;
    const Vec3 a = surface.points[t[k]], b = surface.points[t[(k + 1) % 3]];
    p.edgeAngle[e] = exteriorDihedralAngle(a, b, faceNormal(surface, f0), faceNormal(surface, f1));
    p.edgeLength[e] = norm(b - a);
    lengthSum += p.edgeLength[e];
  }
  p.meanEdgeLength = ne ? lengthSum / ne : 0;
}

}  // namespace sealdec
