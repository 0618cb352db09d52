// From the leaves of the cut tree to closed parts: repair (every part a solid), the
// umbrella smoothing of the cut surfaces (eq. 5), and the extraction of Tri(T_i).

#include <algorithm>
#include <chrono>
#include <numeric>

#include "parts/parts.h"
#include "sealdec/error.h"
#include "util/timing.h"

namespace sealdec {
namespace {

/// Every cut leaves both sides at PartOptions::minPart or more, but the smoothing that
/// follows moves the cut surfaces, and a thin part can end below it. Such parts merge into
/// the neighbour they share the most cut area with (the part repair's rule for small
/// parts), and the repair runs again for the merged parts.
void mergeSmallParts(const TetMesh& mesh, std::vector<Index>& tetPart, Index& numParts, double minVolume,
                     const ForEach& forEach, DecomposeStats& stats) {
  if (!(minVolume > 0) || numParts < 2) return;
  std::vector<double> volume(numParts, 0.0);
  for (Index t = 0; t < mesh.numTets(); ++t) volume[tetPart[t]] += mesh.volume(t);
  if (*std::min_element(volume.begin(), volume.end()) >= minVolume) return;
  DecomposeStats again;
  repairParts(mesh, tetPart, numParts, minVolume, forEach, again);
  stats.repairMoves += again.repairMoves;
  stats.repairMerges += again.repairMerges;
  stats.repairRounds += again.repairRounds;
}

}  // namespace

Decomposition assembleParts(DecompositionProblem& problem, std::span<const SubMesh> leaves,
                            const DecomposeOptions& options, const ForEach& forEach, DecomposeStats& stats) {
  TetMesh& mesh = problem.tets;
  const TriMesh& surface = *problem.surface;
  std::vector<Index> tetPart(mesh.numTets(), kInvalid);
  Index numParts = static_cast<Index>(leaves.size());
  for (Index part = 0; part < numParts; ++part)
    for (Index t : leaves[part].tets) tetPart[t] = part;
  for (Index p : tetPart)
    if (p == kInvalid) throw Error(ErrorCode::Internal, "a tet belongs to no leaf of the cut tree");

  auto start = std::chrono::steady_clock::now();
  double totalVolume = 0;
  for (Index t = 0; t < mesh.numTets(); ++t) totalVolume += mesh.volume(t);
  repairParts(mesh, tetPart, numParts, options.cut.minPartVolumeFraction * totalVolume, forEach, stats);
  stats.seconds.repair = secondsSince(start);

  start = std::chrono::steady_clock::now();
  if (options.smooth.enabled) stats.smoothIterations = smoothCuts(mesh, tetPart, options.smooth);
  stats.invertedTets = 0;
  for (Index t = 0; t < mesh.numTets(); ++t) stats.invertedTets += !(mesh.volume(t) > 0);
  stats.seconds.smooth = secondsSince(start);
  if (stats.invertedTets) throw Error(ErrorCode::Internal, "smoothing inverted a tet");
  mergeSmallParts(mesh, tetPart, numParts, options.parts.minPart * totalVolume, forEach, stats);

  start = std::chrono::steady_clock::now();
  const Csr partTets = buildCsr(numParts, [&](auto emit) {
    for (Index t = 0; t < mesh.numTets(); ++t) emit(tetPart[t], t);
  });
  Decomposition result;
  result.parts.resize(numParts);
  forEach(numParts, [&](Index p) { result.parts[p] = extractPart(mesh, surface, tetPart, partTets.of(p), p); });
  result.facePart.resize(surface.faces.size());
  for (Index f = 0; f < surface.numFaces(); ++f) result.facePart[f] = tetPart[mesh.faceTet[f]];
  stats.seconds.extract = secondsSince(start);
  // The problem's tet mesh is not needed after the extraction: moved, not copied.
  if (options.keepTetMesh) {
    result.tetMesh.boundary = surface.faces;
    result.tetMesh.boundaryPart = result.facePart;
    result.tetMesh.points = std::move(mesh.points);
    result.tetMesh.tets = std::move(mesh.tets);
    result.tetMesh.tetPart = std::move(tetPart);
  }
  return result;
}

}  // namespace sealdec
