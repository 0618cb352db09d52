// The recursion of §3.1 as a task tree: both halves of every cut recurse as tasks of one
// task_group, the two distance fields of a cut run with parallel_invoke, and the parts
// are extracted with parallel_for. Results go to slots fixed by the tree's shape, never
// by the order in which tasks finish, so outputs do not depend on scheduling. An input of
// several separate solids is decomposed solid by solid (concurrently), as if each were
// alone (see sealdec/solid_components.h).

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <numeric>

#include "check/solid_components.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/resources.h"
#include "sealdec/surface_repair.h"
#include "sealdec/verify.h"
#include "util/timing.h"

namespace sealdec {
namespace {

struct TreeNode {
  std::optional<CutRecord> cut;   ///< set for inner nodes
  SubMesh leaf;                   ///< set for leaves
  std::unique_ptr<TreeNode> children[2];
};

struct TreeContext {
  const DecompositionProblem& problem;
  const DecomposeOptions& options;
  std::atomic<Index> cuts{0};
  std::atomic<Index> pending{0};  ///< sub-meshes whose cut is being decided
};

void parallelRunBoth(const std::function<void()>& a, const std::function<void()>& b) { tbb::parallel_invoke(a, b); }

void throwIfCancelled(const DecomposeOptions& options) {
  if (options.cancel && options.cancel->load(std::memory_order_relaxed))
    throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
}

/// `sub` counts in context.pending when this is called; it stops counting once decided.
void grow(TreeContext& context, SubMesh sub, TreeNode& node) {
  throwIfCancelled(context.options);
  const std::optional<CutChoice> choice = chooseCut(context.problem, sub);
  if (!choice) {
    node.leaf = std::move(sub);
    --context.pending;
    return;
  }
  CutResult result = cutSubMesh(context.problem, sub, *choice, parallelRunBoth);
  sub = SubMesh{};  // free the parent's arrays before the halves grow
  node.cut = result.record;
  const Index made = ++context.cuts;
  const Index pending = context.pending += 1;  // this one decided, its two halves ahead
  if (context.options.progress) context.options.progress(Progress{Stage::Cut, made, made + 1, pending});
  node.children[0] = std::make_unique<TreeNode>();
  node.children[1] = std::make_unique<TreeNode>();
  tbb::task_group group;
  group.run([&] { grow(context, std::move(result.source), *node.children[0]); });
  grow(context, std::move(result.sink), *node.children[1]);
  group.wait();
}

/// Depth first, source half before sink half.
void flatten(TreeNode& node, std::vector<SubMesh>& leaves, std::vector<CutRecord>& cuts) {
  if (!node.cut) {
    leaves.push_back(std::move(node.leaf));
    return;
  }
  cuts.push_back(*node.cut);
  flatten(*node.children[0], leaves, cuts);
  flatten(*node.children[1], leaves, cuts);
}

/// The cut tree and the assembly of its leaves, on a prepared problem.
Decomposition cutAndAssemble(std::unique_ptr<DecompositionProblem> problem, const DecomposeOptions& options,
                             DecomposeStats& stats) {
  const auto start = std::chrono::steady_clock::now();
  TreeContext context{*problem, options};
  context.pending = 1;
  if (options.progress) options.progress(Progress{Stage::Cut, 0, 1, 1});
  TreeNode root;
  grow(context, rootSubMesh(*problem), root);
  std::vector<SubMesh> leaves;
  std::vector<CutRecord> cuts;
  flatten(root, leaves, cuts);
  stats.seconds.decompose = secondsSince(start);

  if (options.progress) options.progress(Progress{Stage::Assemble, context.cuts, context.cuts + 1, 0});
  const ForEach parallelForEach = [](Index n, const std::function<void(Index)>& body) {
    tbb::parallel_for(Index{0}, n, [&](Index i) { body(i); });
  };
  Decomposition result = assembleParts(*problem, leaves, options, parallelForEach, stats);
  result.cuts = std::move(cuts);
  result.stats = stats;
  return result;
}

Decomposition run(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options) {
  DecomposeStats stats;
  return cutAndAssemble(prepareProblem(mesh, regions, options, stats), options, stats);
}

/// VSA beside the check and TetGen: the segmentation needs only the surface, TetGen only
/// the solid, and TetGen runs on one thread. An error of the check is the one reported
/// (VSA may fail on input the check refuses, with a less telling message).
Decomposition runWithVsa(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options,
                         VsaResult& segmentation) {
  DecomposeStats stats;
  std::unique_ptr<DecompositionProblem> problem;
  std::exception_ptr vsaError;
  tbb::parallel_invoke(
      [&] {
        try {
          const auto start = std::chrono::steady_clock::now();
          segmentation = segmentSurface(mesh, vsa);
          stats.seconds.segment = secondsSince(start);
        } catch (...) {
          vsaError = std::current_exception();
        }
      },
      [&] { problem = prepareSolid(mesh, options, stats); });
  if (vsaError) std::rethrow_exception(vsaError);
  setRegions(*problem, segmentation.labels, stats);
  return cutAndAssemble(std::move(problem), options, stats);
}

/// The solids' tet meshes as one: points and tets concatenated, each solid's part numbers
/// and boundary faces mapped to the whole's (`partIndex` lists the whole's part numbers of
/// the solids' parts, solid after solid).
void joinTetMeshes(std::vector<Decomposition>& results, const std::vector<std::vector<Index>>& solids,
                   std::span<const Index> partIndex, Index faces, PartTetMesh& whole) {
  whole.boundary.resize(faces);
  whole.boundaryPart.resize(faces);
  std::size_t firstPart = 0;
  for (std::size_t s = 0; s < results.size(); ++s) {
    PartTetMesh& own = results[s].tetMesh;
    const Index offset = static_cast<Index>(whole.points.size());
    whole.points.insert(whole.points.end(), own.points.begin(), own.points.end());
    for (const Tet& t : own.tets) whole.tets.push_back({t[0] + offset, t[1] + offset, t[2] + offset, t[3] + offset});
    for (Index p : own.tetPart) whole.tetPart.push_back(partIndex[firstPart + p]);
    for (std::size_t f = 0; f < own.boundary.size(); ++f) {
      const Triangle& t = own.boundary[f];
      whole.boundary[solids[s][f]] = {t[0] + offset, t[1] + offset, t[2] + offset};
      whole.boundaryPart[solids[s][f]] = partIndex[firstPart + own.boundaryPart[f]];
    }
    firstPart += results[s].parts.size();
    own = PartTetMesh{};
  }
}

/// Several separate solids: each decomposed alone (concurrently), the results put
/// together as one decomposition of the whole input.
Decomposition runEach(const TriMesh& mesh, std::span<const std::int32_t> regions,
                      const std::vector<std::vector<Index>>& solids, const DecomposeOptions& options) {
  const std::size_t n = solids.size();
  std::vector<Decomposition> results(n);
  // Progress counts the cuts of all solids; every solid is a part before its first cut.
  std::atomic<Index> cuts{0};
  DecomposeOptions each = options;
  if (options.progress)
    each.progress = [&](const Progress& p) {
      // Cuts are counted over all solids; every solid is a part before its first cut.
      const Index made = p.stage == Stage::Cut && p.cutsMade > 0 ? ++cuts : cuts.load();
      options.progress(Progress{p.stage, made, made + static_cast<Index>(n), p.pending});
    };
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
    const TriMesh solid = extractFaces(mesh, solids[s]);
    std::vector<std::int32_t> labels(solids[s].size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = regions[solids[s][i]];
    results[s] = run(solid, labels, each);
  });

  // Solid faces are in input order, so each part's inputFaces stay ascending once mapped.
  Decomposition whole;
  whole.facePart.assign(mesh.numFaces(), kInvalid);
  std::vector<std::pair<Index, Part>> parts;  // (smallest input face, part)
  DecomposeStats& st = whole.stats;
  st.surfaceChecked = false;  // true below if any solid was checked
  for (std::size_t s = 0; s < n; ++s) {
    Decomposition& d = results[s];
    for (Part& part : d.parts) {
      for (Index& f : part.inputFaces) f = solids[s][f];
      const Index first = part.inputFaces.front();
      parts.emplace_back(first, std::move(part));
    }
    whole.cuts.insert(whole.cuts.end(), d.cuts.begin(), d.cuts.end());
    const DecomposeStats& t = d.stats;
    st.tetgenTets += t.tetgenTets;
    st.splitTets += t.splitTets;
    st.tets += t.tets;
    st.regions += t.regions;
    st.mergedRegions += t.mergedRegions;
    st.repairMoves += t.repairMoves;
    st.repairRounds = std::max(st.repairRounds, t.repairRounds);
    st.repairMerges += t.repairMerges;
    st.smoothIterations = std::max(st.smoothIterations, t.smoothIterations);
    st.invertedTets += t.invertedTets;
    st.surfaceChecked = st.surfaceChecked || t.surfaceChecked;
    // Seconds add up: the time each stage took over all solids.
    st.seconds.check += t.seconds.check;
    st.seconds.tetrahedralize += t.seconds.tetrahedralize;
    st.seconds.decompose += t.seconds.decompose;
    st.seconds.repair += t.seconds.repair;
    st.seconds.extract += t.seconds.extract;
    st.seconds.smooth += t.seconds.smooth;
  }
  st.inputFaces = mesh.numFaces();
  std::vector<std::size_t> order(parts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return parts[a].first < parts[b].first; });
  std::vector<Index> partIndex(parts.size());  // the whole's index of each solid's part, in solid order
  for (std::size_t i = 0; i < order.size(); ++i) {
    Part& part = parts[order[i]].second;
    partIndex[order[i]] = static_cast<Index>(i);
    for (Index f : part.inputFaces) whole.facePart[f] = static_cast<Index>(i);
    whole.parts.push_back(std::move(part));
  }
  if (options.keepTetMesh) joinTetMeshes(results, solids, partIndex, mesh.numFaces(), whole.tetMesh);
  return whole;
}

Decomposition runSolids(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options) {
  // A label count that does not match is refused by run(), with its message.
  if (regions.size() == mesh.faces.size()) {
    const std::vector<std::vector<Index>> solids = separateSolids(mesh);
    if (solids.size() > 1) return runEach(mesh, regions, solids, options);
  }
  return run(mesh, regions, options);
}

/// The surface as given, segmented by VSA beside TetGen.
Decomposition decomposeWithVsa(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options,
                               VsaResult& result) {
  // Several solids are decomposed one by one (runEach), each with its share of the
  // labels: segment the whole surface first.
  const std::vector<std::vector<Index>> solids = separateSolids(mesh);
  if (solids.size() > 1) {
    const auto start = std::chrono::steady_clock::now();
    result = segmentSurface(mesh, vsa);
    const double seconds = secondsSince(start);
    Decomposition d = runEach(mesh, result.labels, solids, options);
    d.stats.seconds.segment = seconds;
    d.stats.vsaProxies = static_cast<Index>(result.proxies);
    return d;
  }
  Decomposition d = runWithVsa(mesh, vsa, options, result);
  d.stats.vsaProxies = static_cast<Index>(result.proxies);
  return d;
}

/// The repair of options.repair before the decomposition: the input's diagnosis decides,
/// and a repaired surface is decomposed in its place. `regions` (when not null) are carried
/// over to it, and facePart is carried back to the input's faces afterwards.
Decomposition repairThenDecompose(const TriMesh& input, const std::span<const std::int32_t>* regions,
                                  const VsaOptions* vsa, const DecomposeOptions& options, VsaResult& segmentation) {
  // Every decomposition is checked against the surface it was made from before it is returned.
  auto decomposeSurface = [&](const TriMesh& surface, std::span<const std::int32_t> labels,
                              const DecomposeOptions& o) {
    Decomposition d = vsa ? decomposeWithVsa(surface, *vsa, o, segmentation) : runSolids(surface, labels, o);
    verifyParts(surface, d);
    return d;
  };
  // Nothing to repair: refused by decompose()'s own check, or vouched for by the caller.
  const bool vouched = options.checked && options.checked->matches(input);
  if (options.repair.mode == RepairMode::Never || vouched)
    return decomposeSurface(input, regions ? *regions : std::span<const std::int32_t>{}, options);
  if (regions && regions->size() != input.faces.size())
    throw Error(ErrorCode::InvalidArgument, "the segmentation has " + std::to_string(regions->size()) +
                                                " labels but the mesh has " + std::to_string(input.faces.size()) +
                                                " faces");

  if (options.progress) options.progress(Progress{.stage = Stage::Repair});
  RepairedSurface repaired = repairSurface(input, options.repair);
  throwIfCancelled(options);
  DecomposeOptions o = options;
  if (repaired.checked) o.checked = &*repaired.checked;
  std::vector<std::int32_t> carried;
  std::span<const std::int32_t> labels = regions ? *regions : std::span<const std::int32_t>{};
  if (regions && !repaired.surfaceToInput.empty()) {
    // Each surface face takes the label of the input face it came from (a kept face) or of
    // its nearest input face.
    carried.resize(repaired.mesh.numFaces());
    for (Index g = 0; g < repaired.mesh.numFaces(); ++g) carried[g] = (*regions)[repaired.surfaceToInput[g]];
    labels = carried;
  }
  Decomposition d = decomposeSurface(repaired.rebuilt ? repaired.mesh : input, labels, o);
  // The repair's diagnosis is decompose()'s check, run before deciding.
  d.stats.surfaceChecked = true;
  if (!repaired.inputToSurface.empty()) {
    std::vector<Index> facePart(repaired.inputToSurface.size());
    for (std::size_t f = 0; f < facePart.size(); ++f) facePart[f] = d.facePart[repaired.inputToSurface[f]];
    d.facePart = std::move(facePart);
    d.stats.inputFaces = input.numFaces();
  }
  RepairReport& r = d.repair;
  r.method = repaired.method;
  r.inputFaces = input.numFaces();
  r.facesTouched = repaired.facesTouched;
  r.facesAdded = repaired.facesAdded;
  r.holesFilled = repaired.holesFilled;
  r.verticesMerged = repaired.verticesMerged;
  r.volumeChange = repaired.volumeChange;
  r.thickness = repaired.thickness;
  if (repaired.rebuilt) r.surfaceVolume = signedVolume(repaired.mesh);
  r.inputProblems = std::move(repaired.inputProblems);
  r.localFailure = std::move(repaired.localFailure);
  r.seconds = repaired.seconds;
  r.checkSeconds = repaired.checkSeconds;
  if (repaired.rebuilt) d.surface = std::move(repaired.mesh);
  return d;
}

/// Runs `body` in the caller's arena, or in one of options.threads threads.
template <class Body>
Decomposition inArena(const DecomposeOptions& options, Body body) {
  if (options.threads == 0) return body();
  tbb::task_arena arena(static_cast<int>(options.threads));
  return arena.execute(body);
}

}  // namespace

Decomposition decompose(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options,
                        VsaResult* segmentation) {
  // Before the repair and TetGen, which is where a too-large run would start to grow.
  checkMemoryLimit(mesh, options);
  VsaResult own;
  VsaResult& result = segmentation ? *segmentation : own;
  return inArena(options, [&] { return repairThenDecompose(mesh, nullptr, &vsa, options, result); });
}

Decomposition decompose(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options) {
  checkMemoryLimit(mesh, options);
  VsaResult unused;
  return inArena(options, [&] { return repairThenDecompose(mesh, &regions, nullptr, options, unused); });
}

}  // namespace sealdec
