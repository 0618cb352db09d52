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
#include "cut/convexity_cut.h"
#include "cut/hierarchy.h"
#include "cut/neck_cut.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/hulls.h"
#include "sealdec/resources.h"
#include "sealdec/surface_repair.h"
#include "sealdec/verify.h"
#include "util/timing.h"

namespace sealdec {
namespace {

/// A node of the cut forest. A leaf holds its sub-mesh and, once decided, its best
/// candidate cut; an inner node holds the cut made and its two children.
struct TreeNode {
  std::size_t solid = 0;
  SubMesh sub;
  bool decided = false;
  std::optional<CutResult> candidate;
  std::optional<CutRecord> cut;
  Index tieKey = 0;  ///< RankedNode::tieKey
  std::unique_ptr<TreeNode> children[2];
  /// With PartOptions::convexity: the leaf's hull, and its candidate's sides' hulls.
  std::optional<SubMeshHull> hull;
  SubMeshHull sideHulls[2];
  /// Whether the node's convexity cut saved nothing (kFarFromConvex); its halves inherit
  /// it, so that their own cuts must save.
  bool lookahead = false;
};

/// Everything the cuts of one solid read.
struct SolidProblem {
  std::unique_ptr<DecompositionProblem> problem;
  DecomposeStats stats;
  double volume = 0;
};

struct ForestContext {
  std::vector<SolidProblem>& solids;
  const DecomposeOptions& options;
  /// concaveBoundaries' concavity bound: relaxed to every concave boundary when a part count is
  /// asked for, so that a shape whose boundaries are all mild still gives its parts.
  double concavity = 0;
  std::atomic<Index> cuts{0};
  std::atomic<Index> parts{0};
  std::atomic<Index> pending{0};  ///< leaves whose candidate is being decided
};

void parallelRunBoth(const std::function<void()>& a, const std::function<void()>& b) { tbb::parallel_invoke(a, b); }
void parallelForEach(Index count, const std::function<void(Index)>& body) {
  tbb::parallel_for(Index{0}, count, [&](Index i) { body(i); });
}

void throwIfCancelled(const DecomposeOptions& options) {
  if (options.cancel && options.cancel->load(std::memory_order_relaxed))
    throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
}

/// A candidate leaving a side below PartOptions::minPart is not made, and its small side's
/// seed region seeds no more cuts; the part's next concave boundary is tried instead, at
/// most this many times per part beyond PartOptions::candidates, since every try is a
/// whole min cut.
constexpr int kRefusedCuts = 5;

/// Above this many tets a part's candidate is its most concave boundary's cut alone
/// (PartOptions::candidates): the cuts of such parts dominate the run, and a second one
/// doubled the cut stage of Ant 91 at 1.1M faces (41.8 → 80.6 s).
constexpr Index kCandidatesTets = 1'000'000;

/// Below this many tets a part's candidate cuts run concurrently and share their arcs
/// (SubMeshArcs); above it they run one at a time, so that only one cut graph of a large
/// sub-mesh is held at once.
constexpr Index kConcurrentCandidateTets = 200'000;

/// Marks a leaf decided (its candidate, if any, is about to be set); returns its solid.
const SolidProblem& startDecision(ForestContext& context, TreeNode& node) {
  throwIfCancelled(context.options);
  node.decided = true;
  node.tieKey = node.sub.tets.empty() ? 0 : node.sub.tets.front();
  return context.solids[node.solid];
}

/// A cut's sides' volumes as fractions of its solid's, in its record.
void recordSideVolumes(CutResult& result, const SolidProblem& solid) {
  result.record.volume[0] = result.source.volume / solid.volume;
  result.record.volume[1] = result.sink.volume / solid.volume;
}

/// The leaf's candidate cut: of the cuts along its PartOptions::candidates most concave
/// boundaries that leave no side below PartOptions::minPart, the best-scoring one (ties to
/// the more concave boundary), or of its cuts at necks if one of those scores better. A
/// mild boundary around a narrow neck can thus win over a sharp crease across a wide
/// section, which, most concave first, would be cut alone.
void decide(ForestContext& context, TreeNode& node) {
  const SolidProblem& solid = startDecision(context, node);
  const DecompositionProblem& problem = *solid.problem;
  const PartOptions& o = context.options.parts;
  const std::vector<CutChoice> boundaries = concaveBoundaries(problem, node.sub, context.concavity);
  const int wanted = node.sub.tets.size() > kCandidatesTets ? 1 : std::max(1, o.candidates);
  // Without an exact part count a candidate below the stopping rule is never cut, so a
  // boundary whose cut cannot reach it is not worth its min cut.
  const double floor = o.count > 0 ? 0.0 : o.minScore;
  // Built once for all the candidates of a small part, which then run concurrently and
  // only read the part's claim (buildCutGraph); a large one's cuts are made one at a time,
  // each with its own arcs, so that its arrays are held once.
  std::optional<SubMeshArcs> shared;
  const bool small = node.sub.tets.size() < kConcurrentCandidateTets;
  // Necks (neck_cut.h): the part's cuts where it narrows, which may lie where no region
  // boundary does; they compete with the boundaries' cuts by the same score. A small
  // part's necks are found and cut while its boundaries are, both only reading the part;
  // a large one's after them, one at a time.
  const bool searchNecks = o.neckSaliency > 0 && !node.sub.limb && node.sub.tets.size() <= kCandidatesTets;
  std::vector<CutResult> neckCuts;
  auto cutNecks = [&] {
    const std::vector<Neck> necks =
        findNecks(problem, node.sub, *shared, NeckOptions{.saliency = o.neckSaliency}, o.minPart * solid.volume);
    neckCuts.resize(necks.size());
    auto cut = [&](std::size_t i) {
      neckCuts[i] = cutAtNeck(problem, node.sub, *shared, necks[i]);
      recordSideVolumes(neckCuts[i], solid);
    };
    if (small)
      tbb::parallel_for(std::size_t{0}, necks.size(), cut);
    else
      for (std::size_t i = 0; i < necks.size(); ++i) cut(i);
  };
  tbb::task_group beside;
  if (searchNecks && small) {
    shared = subMeshArcs(problem, node.sub);
    beside.run(cutNecks);
  }
  // Regions refused while deciding (seedBoundaries left out those refused before); they
  // join the part's list once the necks' cuts, which read the part, are done.
  std::vector<Index> refusedHere;
  auto refused = [&](const CutChoice& c) {
    const Index ra = node.sub.pieces[c.pieceA].region, rb = node.sub.pieces[c.pieceB].region;
    auto listed = [&](Index r) { return std::find(refusedHere.begin(), refusedHere.end(), r) != refusedHere.end(); };
    return node.sub.refuses(ra) || node.sub.refuses(rb) || listed(ra) || listed(rb);
  };
  try {
    int made = 0, tries = 0;
    std::size_t next = 0;
    while (made < wanted && tries < wanted + kRefusedCuts) {
      // The next boundaries not refused, as many as candidates are still wanted.
      std::vector<CutChoice> batch;
      for (; next < boundaries.size() && static_cast<int>(batch.size()) < wanted - made; ++next) {
        // Boundaries come most concave first, so once one cannot score enough, none can.
        const double needed = std::max(floor, node.candidate ? node.candidate->record.score : 0.0);
        if (cutScoreBound(boundaries[next].alpha) < needed) break;
        if (!refused(boundaries[next])) batch.push_back(boundaries[next]);
      }
      if (batch.empty()) break;
      tries += static_cast<int>(batch.size());
      if (small && !shared && batch.size() + made > 1) shared = subMeshArcs(problem, node.sub);
      std::vector<CutResult> results(batch.size());
      auto cut = [&](std::size_t i) {
        results[i] =
            cutSubMesh(problem, node.sub, batch[i], parallelRunBoth, Halves::Later, shared ? &*shared : nullptr);
        results[i].refusedBefore = node.sub.refusedRegions.size() + refusedHere.size();
        recordSideVolumes(results[i], solid);
      };
      if (shared)
        tbb::parallel_for(std::size_t{0}, batch.size(), cut);
      else
        for (std::size_t i = 0; i < batch.size(); ++i) cut(i);
      for (std::size_t i = 0; i < batch.size(); ++i) {
        CutRecord& r = results[i].record;
        if (std::min(r.volume[0], r.volume[1]) < o.minPart) {
          // The seed on the small side is the sliver's region.
          const Index seed = r.volume[0] < r.volume[1] ? batch[i].pieceA : batch[i].pieceB;
          refusedHere.push_back(node.sub.pieces[seed].region);
          continue;
        }
        ++made;
        r.score = cutScore(r, solid.volume);
        if (!node.candidate || r.score > node.candidate->record.score) node.candidate = std::move(results[i]);
      }
    }
  } catch (...) {
    beside.cancel();
    beside.wait();
    throw;
  }
  beside.wait();
  node.sub.refusedRegions.insert(node.sub.refusedRegions.end(), refusedHere.begin(), refusedHere.end());
  if (searchNecks && !small) {
    if (!shared) shared = subMeshArcs(problem, node.sub);
    cutNecks();
  }
  for (CutResult& result : neckCuts) {
    CutRecord& r = result.record;
    result.refusedBefore = node.sub.refusedRegions.size();
    if (std::min(r.volume[0], r.volume[1]) < o.minPart) continue;
    r.score = cutScore(r, solid.volume);
    if (!node.candidate || r.score > node.candidate->record.score) node.candidate = std::move(result);
  }
}

/// Makes the leaf's candidate cut: its two halves become leaves.
void accept(ForestContext& context, TreeNode& node) {
  buildHalves(*context.solids[node.solid].problem, node.sub, *node.candidate, parallelRunBoth);
  node.cut = node.candidate->record;
  // The limbs (neck_cut.h): a neck cut's far side, and a small side of any cut.
  const CutRecord& r = *node.cut;
  const int smaller = r.volume[0] < r.volume[1] ? 0 : 1;
  for (int side = 0; side < 2; ++side) {
    node.children[side] = std::make_unique<TreeNode>();
    node.children[side]->solid = node.solid;
    node.children[side]->sub = std::move(side == 0 ? node.candidate->source : node.candidate->sink);
    node.children[side]->sub.limb =
        node.sub.limb || (r.neck && side == 0) || (side == smaller && r.volume[side] < kLimbFraction);
  }
  node.candidate.reset();
  node.sub = SubMesh{};  // free the parent's arrays before the halves grow
  const Index made = ++context.cuts;
  const Index parts = ++context.parts;
  const Index pending = context.pending += 2;
  if (context.options.progress) context.options.progress(Progress{Stage::Cut, made, parts, pending});
}

/// Without a part count: every candidate that reaches PartOptions::minScore is cut, and
/// both halves grow concurrently. Which cuts are made does not depend on the order, so
/// the tree does not either; their ranking comes afterwards (rankCuts).
void growAll(ForestContext& context, TreeNode& node) {
  decide(context, node);
  --context.pending;
  if (!node.candidate || node.candidate->record.score < context.options.parts.minScore) {
    node.candidate.reset();
    return;
  }
  accept(context, node);
  tbb::task_group group;
  group.run([&] { growAll(context, *node.children[0]); });
  growAll(context, *node.children[1]);
  group.wait();
}

/// With a part count (or a bound on it): the next cut is the best candidate among all
/// current leaves of the forest. The leaves still undecided are decided concurrently
/// before each choice, so only the choice itself is sequential.
Index growBestFirst(ForestContext& context, std::vector<TreeNode*> leaves) {
  const PartOptions& o = context.options.parts;
  const bool exact = o.count > 0;
  const Index target = exact ? o.count : o.maxCount;
  while (static_cast<Index>(leaves.size()) < target) {
    std::vector<TreeNode*> undecided;
    for (TreeNode* leaf : leaves)
      if (!leaf->decided) undecided.push_back(leaf);
    tbb::parallel_for(std::size_t{0}, undecided.size(), [&](std::size_t i) {
      decide(context, *undecided[i]);
      --context.pending;
    });
    TreeNode* best = nullptr;
    for (TreeNode* leaf : leaves) {
      if (!leaf->candidate || (!exact && leaf->candidate->record.score < o.minScore)) continue;
      const double score = leaf->candidate->record.score, bestScore = best ? best->candidate->record.score : 0;
      if (!best || score > bestScore || (score == bestScore && leaf->tieKey < best->tieKey)) best = leaf;
    }
    if (!best) break;
    accept(context, *best);
    std::erase(leaves, best);
    leaves.push_back(best->children[0].get());
    leaves.push_back(best->children[1].get());
  }
  for (TreeNode* leaf : leaves) leaf->candidate.reset();
  return exact && static_cast<Index>(leaves.size()) < target ? target - static_cast<Index>(leaves.size()) : 0;
}

/// The leaves of a tree, depth first.
void collectLeaves(TreeNode& node, std::vector<TreeNode*>& leaves) {
  if (!node.cut) {
    leaves.push_back(&node);
    return;
  }
  collectLeaves(*node.children[0], leaves);
  collectLeaves(*node.children[1], leaves);
}

/// A convexity cut is tried near this many of a part's best planes (each try is a whole
/// min cut and its sides' hulls).
constexpr std::size_t kConvexityTries = 4;
/// A convexity cut is made only when its sides' hulls sum to at most this fraction of the
/// part's hull: a cut that saves less leaves the collision shape about as loose as before.
constexpr double kConvexityHullSaving = 0.97;
/// Below this convexity a part may take one cut that saves nothing, if its hulls grow by
/// at most kLookaheadHullGrowth, so that the next cuts can.
constexpr double kFarFromConvex = 0.5;
constexpr double kLookaheadHullGrowth = 1.02;

/// PartOptions::convexity for a leaf below it: of the cuts near its best planes
/// (convexityPlanes), the one whose sides' hulls sum to the least, provided it saves enough
/// and leaves no side below PartOptions::minPart. The sides' hulls are kept for the next
/// round.
void decideForConvexity(ForestContext& context, TreeNode& node) {
  const SolidProblem& solid = startDecision(context, node);
  const DecompositionProblem& problem = *solid.problem;
  // A part far from convex may need two cuts before its hulls shrink (a ring cut once is
  // two arcs whose hulls cover the same disc): one cut that saves nothing is allowed there,
  // if the cut before it saved.
  const double convexity = node.sub.volume / node.hull->volume;
  const bool lookahead = convexity < kFarFromConvex && !node.lookahead;
  double best = (lookahead ? kLookaheadHullGrowth : kConvexityHullSaving) * node.hull->volume;
  std::vector<double> tried;  // source volumes of the cuts tried: planes close together often give one cut
  bool lookaheadMade = false;
  for (const CutPlane& plane : convexityPlanes(problem, node.sub, kConvexityTries, parallelForEach)) {
    CutResult result = cutSubMeshAlongPlane(problem, node.sub, plane, parallelRunBoth);
    recordSideVolumes(result, solid);
    if (std::min(result.record.volume[0], result.record.volume[1]) < context.options.parts.minPart) continue;
    if (std::find(tried.begin(), tried.end(), result.source.volume) != tried.end()) continue;
    tried.push_back(result.source.volume);
    const SubMeshHull sides[2] = {subMeshHull(problem, result.source), subMeshHull(problem, result.sink)};
    const double sum = sides[0].volume + sides[1].volume;
    // Each connected piece of a side becomes a part (separateComponents): none may be a
    // shard below PartOptions::minPart, nor hold no input face.
    const auto fit = [&](const SubMeshHull& side) {
      return !side.faceless && side.smallestComponent >= context.options.parts.minPart * solid.volume;
    };
    if (!(sum < best) || !fit(sides[0]) || !fit(sides[1])) continue;
    best = sum;
    node.candidate = std::move(result);
    lookaheadMade = sum >= kConvexityHullSaving * node.hull->volume;
    node.sideHulls[0] = sides[0];
    node.sideHulls[1] = sides[1];
  }
  node.lookahead = lookaheadMade;
}

/// Cuts a leaf of several connected components, each holding input faces and none below
/// PartOptions::minPart, into one leaf per component (cuts of no area, splitOffComponent),
/// each with its hull; appends the leaves to `out`.
void separateComponents(ForestContext& context, TreeNode& leaf, std::vector<TreeNode*>& out) {
  const SolidProblem& solid = context.solids[leaf.solid];
  // A faceless component or a shard stays with the rest: the part repair gives its tets to
  // a neighbour (the leaves of the other cuts may hold such pieces).
  if (leaf.hull->components < 2 || leaf.hull->faceless ||
      leaf.hull->smallestComponent < context.options.parts.minPart * solid.volume) {
    out.push_back(&leaf);
    return;
  }
  startDecision(context, leaf);
  leaf.candidate = splitOffComponent(*solid.problem, leaf.sub, parallelRunBoth);
  recordSideVolumes(*leaf.candidate, solid);
  accept(context, leaf);
  --context.pending;  // the component is its own leaf: nothing to decide
  for (int side = 0; side < 2; ++side) {
    TreeNode& child = *leaf.children[side];
    child.hull = subMeshHull(*solid.problem, child.sub);
    separateComponents(context, child, out);
  }
  leaf.hull.reset();
}

/// PartOptions::convexity: leaves below it are cut further (decideForConvexity) until
/// every leaf reaches it, has no cut left that pays, or maxCount is reached. Every leaf
/// below it is decided in the same round and cut in leaf order, so the outcome does not
/// depend on the scheduling.
void growForConvexity(ForestContext& context, std::vector<TreeNode*> leaves) {
  const PartOptions& o = context.options.parts;
  tbb::parallel_for(std::size_t{0}, leaves.size(), [&](std::size_t i) {
    leaves[i]->hull = subMeshHull(*context.solids[leaves[i]->solid].problem, leaves[i]->sub);
  });
  // The leaves of the first round were decided before; those of later rounds are counted
  // in ForestContext::pending until they are.
  for (bool fresh = false; !leaves.empty(); fresh = true) {
    std::vector<TreeNode*> below;
    for (TreeNode* leaf : leaves)
      if (leaf->sub.volume < o.convexity * leaf->hull->volume)
        below.push_back(leaf);
      else if (fresh)
        --context.pending;
    tbb::parallel_for(std::size_t{0}, below.size(), [&](std::size_t i) {
      decideForConvexity(context, *below[i]);
      if (fresh) --context.pending;
    });
    std::vector<TreeNode*> next;
    for (TreeNode* leaf : below) {
      // The cut makes a part of every connected piece of its sides.
      const Index made = leaf->candidate ? leaf->sideHulls[0].components + leaf->sideHulls[1].components - 1 : 0;
      const bool room = o.maxCount == 0 || context.parts.load() + made <= o.maxCount;
      if (!leaf->candidate || !room) {
        leaf->candidate.reset();
        continue;
      }
      accept(context, *leaf);
      for (int side = 0; side < 2; ++side) {
        TreeNode& child = *leaf->children[side];
        child.hull = std::move(leaf->sideHulls[side]);
        child.lookahead = leaf->lookahead;
        separateComponents(context, child, next);
      }
      leaf->hull.reset();
    }
    leaves = std::move(next);
  }
}

/// The forest's nodes in the form rankCuts takes, depth first, source half first; the
/// leaves (in that order) with their entry in `nodes`.
Index listNodes(TreeNode& node, std::vector<RankedNode>& nodes, std::vector<TreeNode*>& leaves,
                std::vector<Index>& leafEntry) {
  const Index entry = static_cast<Index>(nodes.size());
  nodes.push_back(RankedNode{node.cut ? &*node.cut : nullptr, {kInvalid, kInvalid}, node.tieKey});
  if (!node.cut) {
    leaves.push_back(&node);
    leafEntry.push_back(entry);
    return entry;
  }
  for (int side = 0; side < 2; ++side) {
    const Index child = listNodes(*node.children[side], nodes, leaves, leafEntry);
    nodes[entry].children[side] = child;
  }
  return entry;
}

/// Each part's hierarchy node: the leaf holding most of its input faces (the repair of the
/// parts may move tets, and merges a part that is no solid into a neighbour).
void setPartNodes(Decomposition& d, std::span<const SubMesh> leaves, std::span<const Index> leafNode) {
  std::vector<std::vector<std::pair<Index, Index>>> votes(d.parts.size());  // (node, faces)
  for (std::size_t l = 0; l < leaves.size(); ++l) {
    std::vector<Index> count(d.parts.size(), 0);
    for (Index f : leaves[l].faces) ++count[d.facePart[f]];
    for (std::size_t p = 0; p < count.size(); ++p)
      if (count[p]) votes[p].push_back({leafNode[l], count[p]});
  }
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    Index best = kInvalid, most = 0;
    for (const auto& [node, faces] : votes[p])
      if (faces > most || (faces == most && node < best)) {
        best = node;
        most = faces;
      }
    d.parts[p].node = best;
  }
}

/// The cut forest over all solids and the assembly of each solid's leaves: one
/// decomposition per solid, each with its parts' hierarchy nodes; the ranked cuts and the
/// nodes' parents of the whole forest in `cuts` and `nodeParent`.
std::vector<Decomposition> cutAndAssemble(std::vector<SolidProblem>& solids, const DecomposeOptions& options,
                                          std::vector<CutRecord>& cuts, std::vector<Index>& nodeParent,
                                          Index& partsShort, double& cutSeconds) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = solids.size();
  ForestContext context{solids, options};
  const bool counted = options.parts.count > 0 || options.parts.maxCount > 0;
  context.concavity = options.parts.count > 0 ? std::max(options.cut.concavity, 1.0) : 0;
  context.parts = static_cast<Index>(n);
  context.pending = static_cast<Index>(n);
  if (options.progress) options.progress(Progress{Stage::Cut, 0, static_cast<Index>(n), static_cast<Index>(n)});
  std::vector<TreeNode> roots(n);
  for (std::size_t s = 0; s < n; ++s) {
    roots[s].solid = s;
    roots[s].sub = rootSubMesh(*solids[s].problem);
    solids[s].volume = roots[s].sub.volume;
  }
  partsShort = 0;
  if (counted) {
    std::vector<TreeNode*> leaves;
    for (TreeNode& root : roots) leaves.push_back(&root);
    partsShort = growBestFirst(context, std::move(leaves));
  } else {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) { growAll(context, roots[s]); });
  }
  if (options.parts.convexity > 0 && options.parts.count == 0) {
    std::vector<TreeNode*> leaves;
    for (TreeNode& root : roots) collectLeaves(root, leaves);
    growForConvexity(context, std::move(leaves));
  }

  std::vector<RankedNode> nodes;
  std::vector<Index> rootEntries;
  std::vector<std::vector<TreeNode*>> leafNodes(n);
  std::vector<std::vector<Index>> leafEntries(n);
  for (std::size_t s = 0; s < n; ++s) rootEntries.push_back(listNodes(roots[s], nodes, leafNodes[s], leafEntries[s]));
  const std::vector<Index> number = rankCuts(nodes, rootEntries, cuts, nodeParent);
  cutSeconds = secondsSince(start);

  if (options.progress) options.progress(Progress{Stage::Assemble, context.cuts, context.parts, 0});
  std::vector<Decomposition> results(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
    std::vector<SubMesh> leaves;
    std::vector<Index> leafNode;
    for (std::size_t l = 0; l < leafNodes[s].size(); ++l) {
      leaves.push_back(std::move(leafNodes[s][l]->sub));
      leafNode.push_back(number[leafEntries[s][l]]);
    }
    DecomposeStats& stats = solids[s].stats;
    stats.seconds.decompose = cutSeconds;
    results[s] = assembleParts(*solids[s].problem, leaves, options, parallelForEach, stats);
    setPartNodes(results[s], leaves, leafNode);
    results[s].stats = stats;
    solids[s].problem.reset();
  });
  return results;
}

/// One solid's decomposition with its hierarchy.
Decomposition cutAndAssembleOne(SolidProblem solid, const DecomposeOptions& options) {
  std::vector<SolidProblem> solids;
  solids.push_back(std::move(solid));
  std::vector<CutRecord> cuts;
  std::vector<Index> nodeParent;
  Index partsShort = 0;
  double seconds = 0;
  Decomposition d = std::move(cutAndAssemble(solids, options, cuts, nodeParent, partsShort, seconds).front());
  d.cuts = std::move(cuts);
  d.nodeParent = std::move(nodeParent);
  d.solids = 1;
  d.partsShort = partsShort;
  return d;
}

Decomposition run(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options) {
  SolidProblem solid;
  solid.problem = prepareProblem(mesh, regions, options, solid.stats);
  return cutAndAssembleOne(std::move(solid), options);
}

/// VSA while TetGen runs in its worker: the segmentation needs only the surface. It runs
/// after the check, whose error tells more about an input it refuses than VSA's would.
Decomposition runWithVsa(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options,
                         VsaResult& segmentation) {
  SolidProblem solid;
  DecomposeStats& stats = solid.stats;
  solid.problem = prepareSolid(mesh, options, stats, [&](DecompositionProblem& problem) {
    const auto start = std::chrono::steady_clock::now();
    segmentation = segmentSurface(mesh, vsa);
    stats.seconds.segment = secondsSince(start);
    setRegions(problem, segmentation.labels, stats);
  });
  return cutAndAssembleOne(std::move(solid), options);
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
  // Every solid is prepared on its own (concurrently); the cuts are then chosen over all
  // of them at once, so that a part count is one for the whole input.
  std::vector<SolidProblem> problems(n);
  std::vector<TriMesh> surfaces(n);  // each solid's problem points to its surface
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
    surfaces[s] = extractFaces(mesh, solids[s]);
    std::vector<std::int32_t> labels(solids[s].size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = regions[solids[s][i]];
    problems[s].problem = prepareProblem(surfaces[s], labels, options, problems[s].stats);
  });
  Decomposition whole;
  double cutSeconds = 0;
  std::vector<Decomposition> results =
      cutAndAssemble(problems, options, whole.cuts, whole.nodeParent, whole.partsShort, cutSeconds);
  whole.solids = static_cast<Index>(n);

  // Solid faces are in input order, so each part's inputFaces stay ascending once mapped.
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
    st.seconds.repair += t.seconds.repair;
    st.seconds.extract += t.seconds.extract;
    st.seconds.smooth += t.seconds.smooth;
  }
  st.inputFaces = mesh.numFaces();
  st.seconds.decompose = cutSeconds;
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

/// The input faces of each separate solid (separateSolids).
using Solids = std::vector<std::vector<Index>>;

Decomposition runSolids(const TriMesh& mesh, std::span<const std::int32_t> regions, const DecomposeOptions& options,
                        const Solids& solids) {
  // A label count that does not match is refused by run(), with its message.
  if (regions.size() == mesh.faces.size() && solids.size() > 1) return runEach(mesh, regions, solids, options);
  return run(mesh, regions, options);
}

/// The surface as given, segmented by VSA beside TetGen.
Decomposition decomposeWithVsa(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options,
                               VsaResult& result, const Solids& solids) {
  // Several solids are decomposed one by one (runEach), each with its share of the
  // labels: segment the whole surface first.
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
  auto decomposeSurface = [&](const TriMesh& surface, std::span<const std::int32_t> labels, const DecomposeOptions& o,
                              const Solids& solids) {
    Decomposition d =
        vsa ? decomposeWithVsa(surface, *vsa, o, segmentation, solids) : runSolids(surface, labels, o, solids);
    verifyParts(surface, d);
    if (o.parts.convexity > 0 && o.parts.count == 0)
      for (std::size_t p = 0; p < d.parts.size(); ++p)
        if (d.parts[p].volume < o.parts.convexity * convexHullVolume(d.parts[p].mesh.points))
          d.belowConvexity.push_back(static_cast<Index>(p));
    return d;
  };
  const std::span<const std::int32_t> given = regions ? *regions : std::span<const std::int32_t>{};
  // Nothing to repair: vouched for by the caller, or refused by decompose()'s own check.
  if (options.checked && options.checked->matches(input))
    return decomposeSurface(input, given, options, separateSolids(input));
  if (options.repair.mode == RepairMode::Never) {
    try {
      return decomposeSurface(input, given, options, separateSolids(input));
    } catch (const CheckRefused& refused) {
      throw Error(refused.code(), refused.what());
    }
  }
  if (regions && regions->size() != input.faces.size())
    throw Error(ErrorCode::InvalidArgument, "the segmentation has " + std::to_string(regions->size()) +
                                                " labels but the mesh has " + std::to_string(input.faces.size()) +
                                                " faces");
  std::optional<Solids> inputSolids;
  if (options.repair.mode != RepairMode::Always) {
    // A sound input of one solid is decomposed as it is, its check (the repair's
    // diagnosis, stopped at the first problem) made while TetGen runs. An input the check
    // refuses (TetGen stopped) is diagnosed in full by the repair, which decides. Several
    // solids are checked one by one in the decomposition: the repair's diagnosis of the
    // whole comes first for them, as its tolerances are the whole's.
    inputSolids = separateSolids(input);
    if (inputSolids->size() == 1) {
      try {
        Decomposition d = decomposeSurface(input, given, options, *inputSolids);
        d.repair.inputFaces = input.numFaces();
        return d;
      } catch (const CheckRefused&) {
      }
    }
  }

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
  const TriMesh& surface = repaired.rebuilt ? repaired.mesh : input;
  Decomposition d =
      decomposeSurface(surface, labels, o, inputSolids && !repaired.rebuilt ? *inputSolids : separateSolids(surface));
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
