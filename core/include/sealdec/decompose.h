#pragma once
/// @file decompose.h
/// @brief Sealed decomposition: options, results, and the steps the task tree runs.
///
/// The call itself, `sealdec::decompose()`, lives in the parallel module
/// (sealdec/parallel_decompose.h), which runs these steps as a oneTBB task tree.

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "sealdec/mesh.h"
#include "sealdec/tet_mesh.h"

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

struct CutOptions {
  /// λ of eq. 4: weight of the cut-area term against the distance term. Paper: 100.
  double lambda = 100;
  /// A region boundary is concave when its mean exterior dihedral angle α is below
  /// this, in units of π. Paper: 0.98. Must lie in (0, 2).
  double concavity = 0.98;
  SurfaceBoundary surfaceBoundary = SurfaceBoundary::Regions;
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
};

struct SmoothOptions {
  bool enabled = true;
  /// Gauss–Seidel sweeps at most.
  int maxIterations = 200;
  /// Stop when no vertex moves more than this fraction of the mean cut-edge length.
  double tolerance = 1e-3;
};

/// Reported between cuts. Called from worker threads, possibly concurrently.
struct Progress {
  Index cutsMade = 0;
  Index partsSoFar = 0;
};

namespace detail {
struct CheckedSurfaceIssuer;
}

/// Proof that a surface passed decompose()'s input check, for a caller who checks the
/// input itself first (to decide whether to repair it) and would otherwise pay for the
/// check twice: about 1.6 s at a million faces, most of it the self-intersection test.
/// Only checkSurface() and repairSurface() (for an input it keeps as it is) make one. It
/// holds a fingerprint of the surface's points and faces (64 bits, one pass over the
/// arrays to compare), so decompose() takes it only for the surface it was made from and
/// checks any other in full.
class CheckedSurface {
 public:
  /// Whether `surface` has the points and faces of the surface that passed.
  bool matches(const TriMesh& surface) const;

 private:
  // The library's own check (checkSurface, and repairSurface's diagnosis of a valid input)
  // is the only issuer.
  friend struct detail::CheckedSurfaceIssuer;
  explicit CheckedSurface(std::uint64_t fingerprint) : fingerprint_(fingerprint) {}
  std::uint64_t fingerprint_;
};

/// decompose()'s check of its input: a closed, manifold, outward, consistently oriented
/// surface with finite coordinates, no degenerate or duplicate faces, no feature below
/// TetGen's tolerance (1e-8 of the bounding box) and no self-intersection. TetGen would
/// mesh some other inputs wrongly and crash the process on the rest.
/// @throw Error(OpenMesh | NonManifold | BadOrientation | DegenerateFaces |
///              SelfIntersecting | InvalidArgument) with the counts, for the first failure.
CheckedSurface checkSurface(const TriMesh& surface);

struct DecomposeOptions {
  TetOptions tet;
  CutOptions cut;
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
};

/// One closed part of the decomposition.
struct Part {
  TriMesh mesh;                    ///< closed, outward, manifold; input faces keep their coordinates
  std::vector<Index> inputFaces;   ///< the input faces it holds, ascending
  Index tets = 0;
  double volume = 0;               ///< of its tets
  double area = 0;                 ///< of its whole boundary
  double cutArea = 0;              ///< of its boundary inside the input solid
};

/// One cut made, in tree order.
struct CutRecord {
  std::int32_t regionA = 0, regionB = 0;  ///< input labels of the two seed regions
  double alpha = 0;                       ///< of their boundary, in units of π
  double cost = 0;                        ///< the min cut's value
  Index tets = 0;                         ///< of the sub-mesh cut
  Index depth = 0;                        ///< in the tree (0 = the first cut)
};

struct StageSeconds {
  double check = 0, tetrahedralize = 0, decompose = 0, repair = 0, extract = 0, smooth = 0;
  /// VSA, when decompose() segmented the surface itself (the VsaOptions form); it runs
  /// beside check and tetrahedralize, so it adds to the wall-clock time only where it
  /// outlasts them or there is a single thread.
  double segment = 0;
};

struct DecomposeStats {
  Index inputFaces = 0;
  Index tetgenTets = 0;      ///< as TetGen made them
  Index splitTets = 0;       ///< tets split 1-to-4 for holding several input faces
  Index tets = 0;            ///< after the splits
  Index regions = 0;         ///< connected input regions, after merging small ones
  Index mergedRegions = 0;   ///< regions below CutOptions::minSeedAreaFraction merged into a neighbour
  Index repairMoves = 0;     ///< tets moved to make every part a solid
  Index repairRounds = 0;    ///< passes of the repair (1 when nothing was wrong); after the first, each looks only around the tets moved since
  Index repairMerges = 0;    ///< parts merged whole because moves did not make them solids
  Index smoothIterations = 0;
  Index invertedTets = 0;    ///< after smoothing: always 0
  /// Whether decompose() ran its own input check; false when DecomposeOptions::checked
  /// vouched for the mesh.
  bool surfaceChecked = true;
  StageSeconds seconds;
};

struct Decomposition {
  std::vector<Part> parts;          ///< numbered by the smallest input face each holds
  std::vector<Index> facePart;      ///< per input face
  std::vector<CutRecord> cuts;
  DecomposeStats stats;
};

}  // namespace sealdec
