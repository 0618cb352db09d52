#pragma once
/// @file decompose.h
/// @brief Sealed decomposition: `sealdec::decompose()`, its options and its results.
///
/// decompose() is implemented in the parallel module (link sealdec::parallel), which runs
/// the steps of core as a oneTBB task tree.

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sealdec/checked_surface.h"
#include "sealdec/mesh.h"
#include "sealdec/part_tet_mesh.h"
#include "sealdec/segment.h"
#include "sealdec/surface_repair.h"

namespace sealdec {

/// Where a cut may meet the input surface.
enum class SurfaceBoundary {
  /// Every input region stays whole (the paper's rule): all surface tets of a region are
  /// tied together, so cuts follow region boundaries.
  Regions,
  /// Only the two seed regions of each cut are tied; elsewhere the cut may cross the
  /// surface anywhere, priced by the dihedral angle of the edges it crosses.
  Free,
};
const char* toString(SurfaceBoundary rule);  ///< "regions", "free"

/// TetGen's quality and size switches, exposed as options.
struct TetOptions {
  /// Radius–edge ratio bound for TetGen's -q (adds interior Steiner points only, the
  /// surface is kept). 0 = no quality refinement. TetGen accepts values above ~1.1.
  /// The default (TetGen's own -q default) puts interior points on the cut surfaces, so
  /// that smoothing has vertices to move; without them every cut vertex is a surface vertex.
  double quality = 2.0;
  /// Maximum tet volume for TetGen's -a, in the input's units cubed. 0 = no bound.
  double maxVolume = 0;
};

/// The TetGen switch string for the options: always p (PLC), Y (keep every input
/// triangle), z (0-based), Q (quiet), n (neighbours).
std::string tetgenSwitches(const TetOptions& options);

struct CutOptions {
  /// λ of eq. 4: weight of the cut-area term against the distance term. Paper: 100.
  double lambda = 100;
  /// A region boundary is concave when its mean exterior dihedral angle α is below
  /// this, in units of π, and only a concave boundary is cut along. Must lie in (0, 2).
  /// Paper: 0.98, as the only stopping rule; here every concave boundary is a candidate
  /// and PartOptions::minScore decides which are cut.
  double concavity = 1.0;
  /// Free by default: on bare meshes its cuts follow the creases VSA's region boundaries
  /// only approximate (see the README's Method).
  SurfaceBoundary surfaceBoundary = SurfaceBoundary::Free;
  /// Free rule: weight μ of the surface-edge term (0 = none).
  double surfaceEdgeWeight = 4;
  /// Free rule: c0 of f(ψ) = clip((ψ − π(1 − c0)) / (π c0), ε, 1).
  double surfaceEdgeSpread = 0.1;
  /// Free rule: ε, the floor of f(ψ).
  double surfaceEdgeFloor = 0.02;
  /// A region (for the free rule: a piece of one) seeds a cut only when it holds at
  /// least this fraction of the input's surface area. Smaller ones are noise — a face or
  /// two between sawtooth edges along a crease — and would cut off slivers; input regions
  /// below it are merged into the neighbour they share the longest boundary with.
  double minSeedAreaFraction = 0.005;
  /// A part holding less than this fraction of the input's volume — a skin of surface
  /// tets a cheap cut peeled off — merges into the neighbour it shares the most area with.
  double minPartVolumeFraction = 1e-4;
  /// A sub-mesh of more tets than this is cut by the multilevel banded cut instead of the
  /// exact min cut: the cut is found on a coarsened graph and solved exactly only in a band
  /// of tets around it. It is no longer the global minimum (on the measured large meshes
  /// within 0.2% of it, see docs/method.md) but takes about linear time, where the exact
  /// max-flow grows faster on some solids (Hand 189 ×3: 92 s for its first cut of 3.9M tets,
  /// 15 s banded). Below a million tets no exact cut measured took more than 6.4 s, while
  /// the banded cut is 2–4× slower than the exact one where that is near-linear (Ant 91).
  /// 0 = always the exact min cut.
  Index exactCutTets = 1000000;
};

/// Which cuts are made. Every cut the recursion can make is a candidate; each gets a score
/// (CutRecord::score) and the cuts are ranked best-first: the next cut is the best-scoring
/// candidate of all current parts. The cuts therefore form one ranked hierarchy, and the
/// parts of N + 1 are those of N with one of them cut in two (see docs/method.md).
struct PartOptions {
  /// Exactly this many parts where the shape allows count − 1 cuts (otherwise as many as
  /// it allows: Decomposition::partsShort says how many were missing). 0 = the stopping
  /// rule (minScore) decides.
  Index count = 0;
  /// At most this many parts; 0 = no bound. Ignored when `count` is set.
  Index maxCount = 0;
  /// A cut that would leave a side below this fraction of the solid's volume is not made
  /// (the next concave boundary of the part is tried instead), and a part the smoothing
  /// leaves below it merges into its neighbour: no shards and flaps. Chosen by measurement
  /// (docs/benchmarks.md, "Which cuts").
  double minPart = 0.002;
  /// For collision hulls: parts whose convexity (volume over their convex hull's) is below
  /// this are cut further, near the planes that shrink their hulls the most, until every
  /// part reaches it, no cut saves enough, or `maxCount` stops it (docs/method.md, "Cuts
  /// for convexity"). Ignored with `count`. 0 = off; otherwise in (0, 1].
  double convexity = 0;
  /// The stopping rule without `count`: a candidate is cut only when its score reaches
  /// this. Chosen on the first 19 of the shared Princeton meshes and reported on the 76
  /// others (docs/benchmarks.md, "Which cuts").
  double minScore = 0.023;
  /// How many of a part's most concave boundaries are cut to find its candidate: the
  /// best-scoring of those cuts is the part's candidate. 1 = the most concave boundary
  /// alone, as in the paper. Each is a whole min cut, so parts of more than 1,000,000
  /// tets try one only. Chosen by measurement (docs/benchmarks.md, "Candidates per part").
  int candidates = 2;
  /// Cuts at necks: besides the cuts along its concave boundaries, a part is cut where it
  /// narrows between two wider portions, whether or not a region boundary runs there (a
  /// leg's root, a fish's tail, where VSA's regions run across the narrowing). A neck
  /// counts when its cross-section is at most 1 − neckSaliency of the widest section on
  /// its narrower side; its cut is scored like any other, by the concavity where it meets
  /// the surface. 0 = no neck cuts; otherwise in (0, 1). Parts of more than 1,000,000 tets
  /// are not searched. Chosen by measurement (docs/method.md and docs/benchmarks.md, "Cuts
  /// at necks").
  double neckSaliency = 0.3;
};

struct SmoothOptions {
  bool enabled = true;
  /// Gauss–Seidel sweeps at most.
  int maxIterations = 200;
  /// Stop when no vertex moves more than this fraction of the mean cut-edge length.
  double tolerance = 1e-3;
};

/// The stages of a decomposition, in the order they start.
enum class Stage {
  /// The input's diagnosis and its repair, where the check refused the input (or for
  /// RepairMode::Always, or an input of several solids, which are diagnosed first)
  Repair,
  Check,           ///< decompose()'s check of the surface it decomposes, while TetGen runs
  Tetrahedralize,  ///< TetGen (in its worker process), the surface's verification, the splits
  Cut,             ///< the recursive min cuts
  Assemble,        ///< part repair, smoothing and extraction
};
const char* toString(Stage stage);  ///< "repair", "check", "tetrahedralize", "cut", "assemble"

/// Reported as each stage starts and after every cut. Called from worker threads, possibly
/// concurrently; an input of several solids reports each solid's stages as they come.
struct Progress {
  Stage stage = Stage::Cut;
  Index cutsMade = 0;
  Index partsSoFar = 0;
  /// Sub-meshes whose next cut is still being decided: the work known to be left in the
  /// Cut stage (each may give one more cut, and then two more sub-meshes to decide).
  Index pending = 0;
};

struct DecomposeOptions {
  /// What to do with an input TetGen cannot take (sealdec/surface_repair.h): by default it
  /// is repaired when it needs it (RepairMode::Auto), as `sealdec decompose` does; with
  /// RepairMode::Never it is refused with the check's error. The check of an input of one
  /// solid runs while TetGen does (StageSeconds); when it refuses the input, TetGen's
  /// worker is killed at once and the repair (or the refusal) follows.
  RepairOptions repair;
  TetOptions tet;
  CutOptions cut;
  PartOptions parts;
  SmoothOptions smooth;
  /// Worker threads; 0 = the caller's arena (or oneTBB's default).
  unsigned threads = 0;
  /// Optional; must be thread-safe.
  std::function<void(const Progress&)> progress;
  /// Optional; when it becomes true the call ends with ErrorCode::Cancelled at the next cut.
  const std::atomic<bool>* cancel = nullptr;
  /// Refuse the input, before any tetrahedralization, with ErrorCode::ResourceLimit when
  /// the run's estimated peak memory (estimatePeakMemory in sealdec/resources.h) is above
  /// this many bytes. 0 = no limit. The CLI's default is the machine's memory.
  std::uint64_t maxMemoryBytes = 0;
  /// Optional: the result of checkSurface() on the mesh given to decompose(), which then
  /// does not check that mesh again (it does when the fingerprint differs). Must outlive
  /// the call.
  const CheckedSurface* checked = nullptr;
  /// Keep the final tet mesh in Decomposition::tetMesh (for --tets, sealdec/tet_mesh_io.h).
  /// Off by default: the mesh is about 50 bytes per tet beyond what the parts need.
  bool keepTetMesh = false;
};

/// One closed part of the decomposition.
struct Part {
  TriMesh mesh;                   ///< closed, outward, manifold; input faces keep their coordinates
  std::vector<Index> inputFaces;  ///< the input faces it holds, ascending
  Index tets = 0;
  double volume = 0;   ///< of its tets
  double area = 0;     ///< of its whole boundary
  double cutArea = 0;  ///< of its boundary inside the input solid
  /// The node of the cut hierarchy it is (CutRecord): the leaf holding most of its tets.
  Index node = 0;
};

/// One cut made, in rank order. The hierarchy's nodes are numbered so that the parts
/// after any number of cuts can be read off: the input's S solids are nodes 0 … S − 1, and
/// the cut of rank r (1, 2, …) splits node `node` into nodes S + 2(r − 1) (the source
/// side) and S + 2(r − 1) + 1. After k cuts, a part's node at that level is found from its
/// Part::node by following `parent` while the node is S + 2k or more.
struct CutRecord {
  std::int32_t regionA = 0, regionB = 0;  ///< input labels of the two seed regions
  double alpha = 0;                       ///< of their boundary, in units of π
  double cost = 0;                        ///< the cut's value (capacities crossed)
  double score = 0;                       ///< what ranked it (higher first)
  double area = 0;                        ///< of the cut surface
  double perimeter = 0;                   ///< length of the curves where it meets the input surface
  double volume[2] = {0, 0};              ///< of its two sides, as fractions of the solid's volume
  Index tets = 0;                         ///< of the sub-mesh cut
  Index depth = 0;                        ///< in the tree (0 = a solid's first cut)
  Index rank = 0;                         ///< 1 = the first cut made
  Index node = 0;                         ///< the node it splits
  Index children[2] = {0, 0};             ///< the nodes it makes: source side, sink side
  bool banded = false;                    ///< cut by the banded cut (CutOptions::exactCutTets), not the exact min cut
  /// Made for PartOptions::convexity near a plane, not along a region boundary (regionA and
  /// regionB are then -1, α is 1 and the score 0).
  bool convexity = false;
  /// Made at a neck (PartOptions::neckSaliency), not along a region boundary: regionA and
  /// regionB are -1, and α is the concavity where the cut meets the surface.
  bool neck = false;
};

struct StageSeconds {
  /// TetGen starts first, in its worker process, and the check, the surface's measures and
  /// (the VsaOptions form) VSA run in this process while it does: `tetrahedralize` is from
  /// TetGen's start to its tets' verification and splits, so it includes `check` and
  /// `segment`, which add to the wall-clock time only where they outlast TetGen (or where
  /// there is no worker, and TetGen runs in this process after the check).
  double check = 0, tetrahedralize = 0, decompose = 0, repair = 0, extract = 0, smooth = 0;
  /// VSA, when decompose() segmented the surface itself (the VsaOptions form).
  double segment = 0;
};

struct DecomposeStats {
  Index inputFaces = 0;
  Index tetgenTets = 0;     ///< as TetGen made them
  Index splitTets = 0;      ///< tets split 1-to-4 for holding several input faces
  Index tets = 0;           ///< after the splits
  Index regions = 0;        ///< connected input regions, after merging small ones
  Index mergedRegions = 0;  ///< regions below CutOptions::minSeedAreaFraction merged into a neighbour
  /// VSA's proxy count, when decompose() segmented the surface itself (VsaResult::proxies); 0 otherwise.
  Index vsaProxies = 0;
  Index repairMoves = 0;   ///< tets moved to make every part a solid
  Index repairRounds = 0;  ///< passes of the repair (1 when nothing was wrong); after the first, each looks only around
                           ///< the tets moved since
  Index repairMerges = 0;  ///< parts merged whole because moves did not make them solids
  Index smoothIterations = 0;
  Index invertedTets = 0;  ///< after smoothing: always 0
  /// Whether decompose() checked its input (its own check, or the repair's diagnosis, which
  /// is the same); false when DecomposeOptions::checked vouched for the mesh.
  bool surfaceChecked = true;
  StageSeconds seconds;
};

/// What the repair before the decomposition did (DecomposeOptions::repair).
struct RepairReport {
  RepairMethod method = RepairMethod::None;
  std::size_t inputFaces = 0;    ///< of the mesh given to decompose()
  std::size_t facesTouched = 0;  ///< RepairedSurface::facesTouched
  std::size_t facesAdded = 0;
  std::size_t holesFilled = 0;
  std::size_t verticesMerged = 0;
  double volumeChange = 0;    ///< relative, RepairedSurface::volumeChange
  double thickness = 0;       ///< for RepairMethod::Thickened: the shell's thickness
  double surfaceVolume = 0;   ///< of the surface decomposed, when the repair rebuilt it
  std::string inputProblems;  ///< why the input was repaired (empty when it was valid)
  std::string localFailure;   ///< why the local repair was not taken, when it was tried
  double seconds = 0;         ///< the repair, its diagnosis included
  /// The diagnosis of the input alone, where it came before the decomposition (a repair,
  /// RepairMode::Always, several solids); 0 where the input passed decompose()'s own check,
  /// made while TetGen ran (StageSeconds::check).
  double checkSeconds = 0;
};

/// The one-line account of a repair a person reads as a warning ("the surface was repaired
/// locally (...): ..."); empty when nothing was done.
std::string describeRepair(const RepairReport& repair);

struct Decomposition {
  std::vector<Part> parts;  ///< numbered by the smallest input face each holds
  /// Per face of the mesh given to decompose() (also when the repair rebuilt it: each input
  /// face then takes the part of the face standing for it, see RepairedSurface::inputToSurface).
  std::vector<Index> facePart;
  std::vector<CutRecord> cuts;
  /// Parent of every node of the cut hierarchy (CutRecord), kInvalid for the solids.
  std::vector<Index> nodeParent;
  /// Solids of the input: the hierarchy's first nodes.
  Index solids = 1;
  /// With PartOptions::count: how many parts short of it the shape fell (0 = none).
  Index partsShort = 0;
  /// With PartOptions::convexity: the parts (indices into `parts`) still below it, no cut
  /// having paid or `maxCount` having stopped them (by the exact hull of the part).
  std::vector<Index> belowConvexity;
  DecomposeStats stats;
  RepairReport repair;
  /// The surface decomposed when the repair changed the input (flipped, repaired locally or
  /// rebuilt); empty when the input was decomposed as given. Part::inputFaces index the
  /// faces of the surface decomposed.
  TriMesh surface;
  /// The final tet mesh with each tet's part, when DecomposeOptions::keepTetMesh was set;
  /// empty otherwise.
  PartTetMesh tetMesh;
};

/// The parts of `d` after only its first `cuts` cuts (a coarser level of its hierarchy):
/// per part of `d`, the coarser part holding it, numbered 0, 1, … in the order of their
/// hierarchy nodes. A coarser faces.seg is then coarserParts(d, k)[facePart[f]] per face.
/// `cuts` beyond the number made gives every part its own number.
std::vector<Index> coarserParts(const Decomposition& d, Index cuts);

/// Splits a closed solid into closed parts along the concave boundaries of a surface
/// segmentation.
/// @param mesh     closed, oriented (outward), manifold, not self-intersecting
/// @param regions  one label per face of `mesh`, any integers; faces with one label that
///                 are connected form a region
/// @return parts numbered by the smallest input face each holds; the same input and
///         options give the same result whatever the thread count.
/// Runs in the caller's task arena (honouring tbb::global_control), or in an arena of
/// `options.threads` threads when that is non-zero. Thread-safe; prints nothing.
/// @throw Error with a code saying what is wrong with the input or options,
///        ErrorCode::ResourceLimit (before any work) when the estimated peak memory is
///        above `options.maxMemoryBytes`, or ErrorCode::Cancelled when `options.cancel`
///        was set. Before returning, the result is held to verifyParts (sealdec/verify.h):
///        parts that are not closed solids or whose volumes do not add up to the input's
///        are never returned (ErrorCode::Internal, a bug).
Decomposition decompose(const TriMesh& mesh, std::span<const std::int32_t> regions,
                        const DecomposeOptions& options = {});

/// The same from the bare mesh: segments the surface with VSA (segmentSurface in
/// sealdec/segment.h) after the input's check, while TetGen runs, then cuts along the
/// VSA regions. The result equals decompose(mesh, segmentSurface(mesh, vsa).labels,
/// options). `segmentation`, when given, receives the VSA result; the VSA seconds are in
/// stats.seconds.segment.
Decomposition decompose(const TriMesh& mesh, const VsaOptions& vsa, const DecomposeOptions& options = {},
                        VsaResult* segmentation = nullptr);

}  // namespace sealdec
