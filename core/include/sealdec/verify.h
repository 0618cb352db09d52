#pragma once
/// @file verify.h
/// @brief An independent check of a decomposition: takes the input mesh and the parts as
/// plain triangle meshes (as read back from files) and trusts nothing else.
///
/// Per part:
///  - topology (optional): closed, manifold, oriented, no degenerate or duplicate faces;
///  - closure: the vector area Σ (b − a) × (c − a) / 2 of a closed surface is exactly zero
///    whatever its connectivity, so |Σ| / area above 1e-9 means a hole (or a partial flip).
///    This test reads coordinates only, not vertex indices, and stays on with the
///    topology test off: it is what catches a hole smaller than a voxel, which no
///    voxelization at that size can see;
///  - exact signed volume, which must be positive (a part with all faces flipped has the
///    negated volume);
///  - voxel volume: an OpenVDB narrow-band level set (meshToLevelSet, whose inside/outside
///    comes from a flood fill from outside, not from the faces' orientation) measured by
///    levelSetVolume, against the exact volume. The level set's volume error is a surface
///    effect of order area × h (h the voxel size) times a small constant, largest on thin,
///    curved parts: at h = diag/256 it stays below 0.04 · area · h on the parts of the
///    built-in shapes' decompositions (the ant's legs) and below 0.12 · area · h on those
///    of the 17 Princeton meshes in ../shared/psb that decompose (mesh 62), and the
///    tolerance is kVoxelVolumeFactor = 0.3 times area × h. A part with all faces flipped differs by
///    twice its volume. A hole lets the sign's flood fill leak when it is wider than about
///    a voxel (a deleted face of ~10 voxels² does: the level set's volume collapses to a
///    few percent of the part's). A second voxel test does not depend on that fill: a
///    6-connected flood fill from outside over the same lattice, through the points
///    farther than h/2 from every face (exact point–triangle distances). A step of length
///    h that crosses a closed surface has an end within h/2 of it, so the fill never
///    enters a closed part; through a hole wider than about a voxel it does, and the
///    points it reaches that the level set calls inside are the leaked volume, which must
///    stay within the same tolerance. A hole narrower than a voxel is invisible to both,
///    which is why the closure test exists.
///
/// Across parts:
///  - volume sum: Σ exact part volumes against the input's exact volume, relative;
///  - overlaps: for every pair of parts whose bounding boxes (grown by two voxels)
///    overlap, the voxel intersection of their level sets (csgIntersectionCopy), measured
///    as h³ × the voxels where both level sets are negative. Parts that share a face touch
///    without overlapping and give 0 where the level sets' signs are right; a part pushed
///    into its neighbour gives about depth × contact area, a slab one voxel thick pushed
///    into the body its own volume. Tolerance: kOverlapFactor · h · min(area). Pairing by
///    bounding box keeps the check near-linear in the number of parts;
///  - missing volume: h³ × the voxels inside the input's level set and outside the union
///    of the parts', against kMissingFactor · h · input area; the reverse (part volume
///    outside the input) is reported as extra volume;
///  - faces: every input face must be a face of exactly one part, with the same
///    orientation, matched by the exact coordinates of its three corners; every other part
///    face (a cut face) must appear reversed in exactly one other part.
///
/// Exact confirmation. The voxel measures are not always right about correct parts.
/// meshToVolume signs a level set by a flood fill from outside over the voxels the surface
/// does not cross, which does not get into a slot narrower than about two voxels: where a
/// part about a voxel thick fills a slot of its neighbour, the neighbour's level set calls
/// the slot inside (the Princeton cup 22's handle: an overlap of 1.7 × its tolerance at
/// h = diag/256). And levelSetVolume integrates a step smeared over 1.5 voxels, which a
/// part that thin does not hold (a flat slab 1.5 voxels thick: 1.2 × the voxel-volume
/// tolerance). So when a voxel measure is above its tolerance, the points it counted are
/// tested again by exact point location against the meshes themselves (point_location.h:
/// exact predicates, winding numbers from ray crossings), and only those the exact test
/// agrees with count:
///  - overlap: a flagged voxel whose centre is inside both parts;
///  - missing volume: inside the input and outside every part (on no part's surface);
///    extra volume: inside a part and outside the input;
///  - leak: a reached voxel whose centre is inside the part (the fill got in through a
///    hole; outside, the level set's sign was wrong);
///  - voxel volume, which has no voxels to point at: every lattice point of the part's
///    box. A lattice line whose crossings do not cancel proves a hole, and the
///    discrepancy stands; otherwise a point counts where the winding number is neither 0
///    nor 1 (a part inside out, or overlapping itself).
/// The verdict then compares h³ × the confirmed points with the same tolerance, and the
/// report says which test decided (ExactConfirmation::ran). A measure within its
/// tolerance is a pass by the voxel test alone: the exact test only takes voxels away, so
/// it cannot see what a wrong sign hides (an empty slot of a part, which its level set
/// calls inside, is no missing volume to the voxel test; the face and volume-sum tests
/// still fail such a decomposition).

#include <cstdint>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/mesh.h"

namespace sealdec {

/// Voxel-volume tolerance of a part: this × area × voxel size.
inline constexpr double kVoxelVolumeFactor = 0.3;
/// Pairwise-overlap tolerance: this × voxel size × the smaller part's area.
inline constexpr double kOverlapFactor = 0.01;
/// Missing (and extra) volume tolerance: this × voxel size × the input's area.
inline constexpr double kMissingFactor = 0.01;
/// Closure tolerance: |vector area| / area.
inline constexpr double kClosureTolerance = 1e-9;

struct VerifyOptions {
  /// Voxel size of the level sets, in world units; 0 = the input's bounding-box
  /// diagonal / 256.
  double voxelSize = 0;
  /// Run the topology test on every part. Off, the closure and voxel tests still run.
  bool topology = true;
  /// Relative tolerance of Σ part volumes against the input volume.
  double volumeTolerance = 1e-6;
  /// Names of the parts for messages (e.g. their files); "part N" where absent.
  std::vector<std::string> partNames;
};

/// What the exact test made of the voxels one voxel test flagged (see the file comment).
struct ExactConfirmation {
  bool ran = false;                   ///< the voxel measure was above its tolerance
  std::uint64_t flaggedVoxels = 0;    ///< the voxels the voxel test counted (when ran)
  std::uint64_t confirmedVoxels = 0;  ///< of those, the ones the exact test agrees with
  double confirmedVolume = 0;         ///< h³ × confirmedVoxels
  double seconds = 0;                 ///< spent on the exact tests
  /// The test that decided the verdict.
  const char* decidedBy() const { return ran ? "exact" : "voxel"; }
};

struct PartVerdict {
  std::string name;
  Index faces = 0;
  bool topologyChecked = false;
  bool closed = false, manifold = false, oriented = false;  ///< valid when topologyChecked
  std::string topologyProblems;                             ///< TopologyReport::problems(), empty when none
  double area = 0;
  double closure = 0;         ///< |Σ vector area| / area
  double exactVolume = 0;     ///< signed, divergence theorem
  double voxelVolume = 0;     ///< levelSetVolume of the part's level set
  double voxelTolerance = 0;  ///< kVoxelVolumeFactor × area × h
  /// h³ × the voxels a flood fill from outside reaches inside the level set (see the
  /// file comment); −1 when the part's box was too large to fill (10⁸·5 voxels).
  double leakedVolume = 0;
  ExactConfirmation voxelVolumeExact;  ///< of the lattice points of the part's box
  /// Lattice lines through the part's box whose signed crossings do not cancel: each
  /// proves a hole (counted by voxelVolumeExact, when it ran).
  std::uint64_t openLines = 0;
  ExactConfirmation leakExact;  ///< of the leaked voxels
  bool topologyOk = true, closureOk = false, volumeOk = false, voxelOk = false;
  bool ok = false;
  std::vector<std::string> failures;  ///< one line each, naming the part
};

struct OverlapVerdict {
  Index a = 0, b = 0;  ///< part indices, a < b
  double volume = 0;   ///< of the voxel intersection
  double tolerance = 0;
  ExactConfirmation exact;
  bool ok = true;
};

struct FaceVerdict {
  Index inputFaces = 0;
  Index missing = 0;            ///< input faces in no part
  Index duplicated = 0;         ///< input faces in more than one part
  Index reversed = 0;           ///< input faces a part holds with the opposite orientation
  Index cutFaces = 0;           ///< part faces that are not input faces
  Index unmatchedCutFaces = 0;  ///< cut faces not matched by exactly one reversed face elsewhere
  bool ok = false;
};

struct VerifyReport {
  double voxelSize = 0;
  std::vector<PartVerdict> parts;
  bool partsOk = false;

  double inputVolume = 0, partsVolume = 0;
  double volumeSumError = 0;  ///< |Σ parts − input| / |input|
  bool volumeSumOk = false;

  std::vector<OverlapVerdict> overlaps;  ///< every pair tested (bounding boxes overlap)
  bool overlapsOk = false;

  double missingVolume = 0, extraVolume = 0, missingTolerance = 0;  ///< voxel measures
  ExactConfirmation missingExact, extraExact;
  bool missingOk = false;

  FaceVerdict faces;

  double seconds = 0;
  double exactSeconds = 0;  ///< of `seconds`, spent on exact confirmations
  /// Every failed check, one line each ("part-002.obj: voxel volume 1.2 differs from ...").
  std::vector<std::string> failures;
  bool ok() const { return failures.empty(); }
};

/// Checks that `parts` are a sealed decomposition of `input`.
/// @param input  the mesh that was decomposed (closed, as decompose() requires)
/// @param parts  the parts as read back; any meshes, broken ones included
/// Thread-safe; prints nothing; uses oneTBB through OpenVDB.
/// @throw Error(InvalidArgument) for a non-positive voxel size, or an input that is empty.
VerifyReport verifyDecomposition(const TriMesh& input, const std::vector<TriMesh>& parts,
                                 const VerifyOptions& options = {});

/// decompose()'s check of its own result, cheap next to verifyDecomposition (no voxels):
/// every part closed, manifold, oriented, without degenerate or duplicate faces, of positive
/// volume, and the parts' signed volumes adding up to `surface`'s within `tolerance`. Input
/// faces keep their coordinates and every cut face is shared, reversed, by two parts, so in
/// exact arithmetic the sum is exact; the tolerance is the rounding alone: 16 ulps of
/// Σ |a − o| |b − o| |c − o| / 6 over the faces of the surface and of every part (o each
/// mesh's centre, the origin signedVolume takes), which bounds every face's term. On the
/// built-in shapes and Princeton meshes it is 3e-12 to 6e-11 of the volume (the errors
/// found: 0 to 5e-16), below the 1e-9 users are promised.
struct PartsVerdict {
  double surfaceVolume = 0, partsVolume = 0;
  double volumeError = 0;  ///< |Σ parts − surface|
  double tolerance = 0;
  bool ok = false;
  std::string failure;  ///< the first failure, naming the part (empty when ok)
};
PartsVerdict checkParts(const TriMesh& surface, const Decomposition& d);

/// checkParts, throwing its first failure: decompose() calls it before returning, so no
/// caller is handed parts that fail it. A correct input can fail it only through a bug.
/// @throw Error(Internal) naming the failure.
void verifyParts(const TriMesh& surface, const Decomposition& d);

}  // namespace sealdec
