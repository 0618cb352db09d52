#pragma once
/// @file decompose_steps.h
/// @brief The steps of a sealed decomposition, for the task tree that runs them
/// (parallel/). They know nothing of threads: where work may run concurrently they take
/// a RunBoth or ForEach from the caller.

#include <algorithm>
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <span>

#include "cut/maxflow.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/topology.h"
#include "tet/tet_mesh.h"

namespace sealdec {

/// Runs both callables, possibly concurrently; returns when both are done.
using RunBoth = std::function<void(const std::function<void()>&, const std::function<void()>&)>;
/// Runs body(i) for every i in [0, n), possibly concurrently.
using ForEach = std::function<void(Index n, const std::function<void(Index)>&)>;

/// Sequential fallbacks.
void runBothInOrder(const std::function<void()>& a, const std::function<void()>& b);
void forEachInOrder(Index n, const std::function<void(Index)>& body);

/// Everything about the input that the cuts read: immutable once prepared, except the
/// scratch arrays, whose entries each belong to the one live sub-mesh holding that tet.
struct DecompositionProblem {
  const TriMesh* surface = nullptr;
  TetMesh tets;
  EdgeTable edges;
  std::vector<Index> faceNeighbours;  ///< 3 per face, across edge k
  std::vector<double> edgeAngle;      ///< exterior dihedral angle ψ per edge
  std::vector<double> edgeLength;
  double meanEdgeLength = 0;
  std::vector<double> faceArea;
  double totalArea = 0;
  std::vector<Index> faceRegion;          ///< connected input region of each face
  std::vector<std::int32_t> regionLabel;  ///< input label of each region
  std::vector<double> regionArea;
  std::vector<Index> regionFaceCount;
  /// Per region: whether it lies on a cavity's surface (a shell enclosing negative volume).
  /// Such regions seed no cut: a cavity's wall is concave all over, and cutting along it
  /// would only peel thin skins off the void.
  std::vector<std::uint8_t> regionOnCavity;
  CutOptions cut;
  /// Local index of each tet in the sub-mesh that holds it (see SubMesh::contains).
  mutable std::unique_ptr<Index[]> tetLocal;
};

/// A connected piece of one input region among the surface faces of a sub-mesh.
struct RegionPiece {
  Index region = 0;
  double area = 0;
  bool whole = true;  ///< holds all of its input region
};

/// A sub-mesh: a set of tets of the shared TetMesh, with the surface faces it holds
/// grouped into region pieces.
struct SubMesh {
  std::vector<Index> tets;       ///< ascending
  std::vector<Index> faces;      ///< input faces held, ascending
  std::vector<Index> facePiece;  ///< per entry of `faces`
  std::vector<RegionPiece> pieces;
  std::vector<std::array<Index, 2>> cutRegionPairs;  ///< region pairs cut in the lineage
  /// Regions that seeded a cut not made here or in an ancestor, because their side would
  /// have been below PartOptions::minPart: they seed no further cut in this lineage (a
  /// sliver stays a sliver whichever boundary of it is cut).
  std::vector<Index> refusedRegions;
  Index depth = 0;
  double volume = 0;  ///< of its tets
  /// A limb (neck_cut.h): no neck cut is searched in it or its halves.
  bool limb = false;

  /// Whether `region` is among refusedRegions.
  bool refuses(Index region) const {
    return std::find(refusedRegions.begin(), refusedRegions.end(), region) != refusedRegions.end();
  }
  /// Makes tetLocal point into this sub-mesh; call before contains() is used.
  void claim(const DecompositionProblem& problem) const;
  /// Whether tet t belongs to this sub-mesh (valid after claim()). Inline: it is asked
  /// for every tet face of every cut.
  bool contains(const DecompositionProblem& problem, Index t) const {
    const Index i = std::atomic_ref<Index>(problem.tetLocal[t]).load(std::memory_order_relaxed);
    return i < tets.size() && tets[i] == t;
  }
};

/// The concave boundary a sub-mesh is cut along next.
struct CutChoice {
  Index pieceA = 0, pieceB = 0;  ///< seeds: pieceA → source, pieceB → sink
  double alpha = 0;              ///< in units of π
  /// seedBoundaries' edgeValue averaged over the boundary's length (0 without one).
  double value = 0;
};

/// The check's refusal of the input (checkSurface's Error) as prepareSolid throws it, so
/// that the repair before the decomposition can tell it from the errors of later steps.
struct CheckRefused : Error {
  using Error::Error;
};

/// Checks and tetrahedralizes the input and builds the regions. `labels` holds one
/// integer per input face (any values). Fills the input and tet counts of `stats`.
/// @throw CheckRefused on an input that is not a closed solid; Error where TetGen cannot
///        take it.
std::unique_ptr<DecompositionProblem> prepareProblem(const TriMesh& surface, std::span<const std::int32_t> labels,
                                                     const DecomposeOptions& options, DecomposeStats& stats);

/// Work on a problem that needs only its surface and measures (not its tets).
using SurfaceWork = std::function<void(DecompositionProblem&)>;

/// prepareProblem with the regions left to `besideTetgen`, so that the labels may be
/// computed while TetGen runs: checks the options, starts TetGen in its worker, then,
/// while it runs, checks the input (fills the check figures of `stats`), measures the
/// surface (measureSurface) and calls `besideTetgen` (e.g. the segmentation, then
/// setRegions, which builds the regions of the labels and merges the small ones); then
/// waits for the tets. A refusal of the check, or an error of `besideTetgen`, kills the
/// worker at once.
std::unique_ptr<DecompositionProblem> prepareSolid(const TriMesh& surface, const DecomposeOptions& options,
                                                   DecomposeStats& stats, const SurfaceWork& besideTetgen = {});
void setRegions(DecompositionProblem& problem, std::span<const std::int32_t> labels, DecomposeStats& stats);
/// The measures of the surface the cuts read (edges, face neighbours and areas, dihedral
/// angles, edge lengths); for a problem whose surface is set and checked.
void measureSurface(DecompositionProblem& problem);

/// The whole tet mesh as the root sub-mesh.
SubMesh rootSubMesh(const DecompositionProblem& problem);

/// Every boundary between two pieces of `sub` that may seed a cut and whose α lies below
/// `concavity` (CutOptions::concavity when 0), in order of their pieces. `edgeValue`, when
/// given, is averaged over each boundary's length into CutChoice::value.
std::vector<CutChoice> seedBoundaries(const DecompositionProblem& problem, const SubMesh& sub, double concavity = 0,
                                      const std::function<double(Index edge)>& edgeValue = {});
/// seedBoundaries most concave first: by α, ties by their pieces.
std::vector<CutChoice> concaveBoundaries(const DecompositionProblem& problem, const SubMesh& sub, double concavity = 0);
/// The concave boundary with the smallest α whose two pieces may seed a cut, if any
/// (the first of concaveBoundaries). `concavity` (in units of π) replaces
/// CutOptions::concavity when positive.
std::optional<CutChoice> chooseCut(const DecompositionProblem& problem, const SubMesh& sub, double concavity = 0);

/// The flow graph of one cut (eq. 2–4) as plain data: node u is the tet sub.tets[u] of
/// the sub-mesh cut. It is exactly what cutSubMesh solves, so it can be measured or
/// solved by other means on its own.
struct CutGraph {
  Index nodes = 0;
  /// E1 arcs (shared triangles), then the free rule's priced surface edges, then the ∞
  /// ties (E3, or the seed pieces' surface edges). The search for augmenting paths
  /// depends on this order, so it is the order MaxFlow gets them in.
  std::vector<FlowEdge> arcs;
  /// Per node, the capacities source→u and u→sink: ∞ for seed tets, eq. 3 otherwise.
  std::vector<std::array<double, 2>> terminals;
  /// MaxFlow::setHints: the distance fields of the sink seeds (d1) and of the source
  /// seeds (d0).
  std::vector<double> towardSink, towardSource;
  /// The nodes by ascending towardSink and towardSource (the order the fields' Dijkstra
  /// settled them; unreached nodes left out), which spares MaxFlow the sorting.
  std::vector<Index> sinkOrder, sourceOrder;
};
/// What the cut graphs of one sub-mesh share, whatever their seeds: its tet adjacency (CSR
/// over local indices, with the centroid distances the distance fields run on) and eq. 2's
/// E1 arcs, so that the candidate cuts of a part build them once.
struct SubMeshArcs {
  std::vector<Index> start, next;
  std::vector<double> length;
  double meanSharedArea = 1;  ///< of the triangles its tets share (eq. 4's normalizer)
  std::vector<FlowEdge> sharedFaceArcs;
  double sharedFaceSum = 0;  ///< their summed capacity, both ways
};
/// The shared arcs of a sub-mesh. Claims the sub-mesh.
SubMeshArcs subMeshArcs(const DecompositionProblem& problem, const SubMesh& sub);
/// The graph of the min cut of a sub-mesh between the two seeds of `choice`. Claims the
/// sub-mesh (SubMesh::claim). The two distance fields run through `runBoth`. `shared`, when
/// given, is subMeshArcs of this sub-mesh, whose claim must still hold: then the sub-mesh
/// is only read, so that several cuts of it may be built concurrently. Without it the
/// arcs are built here.
CutGraph buildCutGraph(const DecompositionProblem& problem, const SubMesh& sub, const CutChoice& choice,
                       const RunBoth& runBoth, const SubMeshArcs* shared = nullptr);
/// A plane through a sub-mesh, with a band on either side of it.
struct CutPlane {
  Vec3 normal;  ///< of unit length, toward the sink side
  double offset = 0;
  double band = 0;  ///< half the band's width
};
/// The graph of the least costly cut between the tets beyond either side of the band
/// around `plane` (by their centroids): E1 arcs and the free rule's priced surface edges
/// as in buildCutGraph, no distance terms, the tets beyond the band tied to their side.
/// Claims the sub-mesh.
CutGraph buildPlaneCutGraph(const DecompositionProblem& problem, const SubMesh& sub, const CutPlane& plane);
/// The graph of the least costly cut between the tets of `side` 1 (source) and 2 (sink), those
/// of side 0 free: eq. 2's E1 arcs and the free rule's priced surface edges, no distance
/// terms. With `shared` (subMeshArcs of the sub-mesh, its claim still held) the sub-mesh is
/// only read; without it, it is claimed.
CutGraph buildSideCutGraph(const DecompositionProblem& problem, const SubMesh& sub, std::span<const std::uint8_t> side,
                           const SubMeshArcs* shared = nullptr);
/// A solver for a cut graph, hints included when the graph has them; takes the graph's
/// arrays over.
MaxFlow toMaxFlow(CutGraph graph);

struct CutResult {
  /// The two halves; until buildHalves only their volumes are set.
  SubMesh source, sink;
  CutRecord record;
  /// Until buildHalves: per tet of the sub-mesh cut, 1 on the source side.
  std::vector<std::uint8_t> sourceSide;
  /// The region pair cut along (ascending), which neither half cuts again; kInvalid for
  /// cuts along no boundary.
  std::array<Index, 2> cutRegions{kInvalid, kInvalid};
  /// How many of the sub-mesh's refused regions there were when it was cut: the halves
  /// inherit those, not the ones its other candidates refuse after.
  std::size_t refusedBefore = 0;
  /// Whether `source` and `sink` hold their tets, faces and pieces (buildHalves).
  bool halvesBuilt = false;
  /// The concavity where the cut meets the surface: the length-weighted mean exterior
  /// dihedral angle of the surface edges between its sides, in units of π (as
  /// seedBoundaries measures a boundary's); 1 where it meets none.
  double perimeterAlpha = 1;
};
/// Whether cutSubMesh builds the halves' arrays at once or leaves them to buildHalves, for a
/// candidate that may never be cut.
enum class Halves { Now, Later };
/// One min cut of a sub-mesh between the two seeds of `choice`: buildCutGraph solved by
/// MaxFlow. The two distance fields run through `runBoth`.
CutResult cutSubMesh(const DecompositionProblem& problem, const SubMesh& sub, const CutChoice& choice,
                     const RunBoth& runBoth, Halves halves = Halves::Now, const SubMeshArcs* shared = nullptr);
/// The halves of a cut made with Halves::Later, from its sides; `sub` is the sub-mesh cut,
/// unchanged since. Does nothing when they are built already.
void buildHalves(const DecompositionProblem& problem, const SubMesh& sub, CutResult& result, const RunBoth& runBoth);

/// The cut of a sub-mesh near `plane` (buildPlaneCutGraph), for PartOptions::convexity. Its
/// record names no regions (-1) and has α = 1 (no boundary), so its score is 0.
CutResult cutSubMeshAlongPlane(const DecompositionProblem& problem, const SubMesh& sub, const CutPlane& plane,
                               const RunBoth& runBoth);

/// The exact min cut of a graph of `sub` (claimed), measured as cutSubMesh's are; its halves
/// left to buildHalves, its record naming no regions (-1).
CutResult cutSubMeshByGraph(const DecompositionProblem& problem, const SubMesh& sub, CutGraph graph);

/// Numbers the connected components of a claimed sub-mesh's tets (joined across shared
/// faces; with `side` given, one value per local tet, only between tets of equal value) in
/// `component`, by their smallest local tet; returns how many there are.
Index tetComponents(const DecompositionProblem& problem, const SubMesh& sub, std::span<const std::uint8_t> side,
                    std::vector<Index>& component);
/// For a sub-mesh of several connected components: the cut (of no area) between its first
/// component and the rest, recorded as cutSubMeshAlongPlane's are. Claims the sub-mesh.
std::optional<CutResult> splitOffComponent(const DecompositionProblem& problem, const SubMesh& sub,
                                           const RunBoth& runBoth);

/// From the leaves of the tree to closed parts: repairs parts that are not solids,
/// extracts their boundaries, smooths the cut surfaces. Per-part work runs through
/// `forEach`. Fills the repair, extract and smooth figures of `stats`.
Decomposition assembleParts(DecompositionProblem& problem, std::span<const SubMesh> leaves,
                            const DecomposeOptions& options, const ForEach& forEach, DecomposeStats& stats);

}  // namespace sealdec
