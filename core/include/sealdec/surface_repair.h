#pragma once
/// @file surface_repair.h
/// @brief Turning a mesh TetGen cannot take (open, non-manifold, self-intersecting, with bad
/// faces or edges below its tolerance) into a closed, oriented, manifold, non-self-intersecting
/// surface it can, and carrying per-face data from the input over to the rebuilt surface.
///
/// In RepairMode::Auto the local repair (sealdec/local_repair.h) is tried first: it drops only
/// the offending faces (with a ring around crossings), fills the holes from their own vertices
/// and keeps every other input face exactly. It is taken when the result passes the checks
/// below, touches at most LocalRepairOptions::maxTouchedFraction of the faces and moves the
/// volume by at most RepairOptions::maxVolumeChange; otherwise the voxel rebuild runs.
///
/// The voxel rebuild is volumetric: holes of the input are closed with fans of triangles, the
/// closed result is converted to an OpenVDB narrow-band level set (meshToLevelSet: exact
/// unsigned distances to the triangles, the sign from a flood fill of the outside, so that
/// overlapping and self-intersecting pieces give their union), and the zero level set is
/// meshed with volumeToMesh at adaptivity 0, quads split along their better diagonal and
/// faces oriented outwards. Vertices are then moved onto the nearest point of the input
/// surface where that keeps every face's orientation (this removes most of the meshing's
/// volume deficit on curved parts). The result is verified with checkTopology,
/// findSelfIntersections and TetGen's feature-size limit (two lattice vertices can fall
/// closer than it); when a lattice coincidence spoils it, the lattice is shifted and the
/// surface rebuilt, and when the volume moved by more than RepairOptions::maxVolumeChange the
/// voxel size is reduced.
///
/// What no repair should turn into a solid is refused before any: a double-sided surface
/// (most faces have a twin on the same corners facing the other way: it has zero thickness,
/// and a level set of it is empty or specks) and an open sheet (its holes would be more than
/// RepairOptions::maxHoleAreaFraction of the closed surface). A repair that moves the volume
/// beyond RepairOptions::maxVolumeChange is refused too. RepairMode::Thicken makes a solid of
/// such surfaces instead: the points within half the thickness of a face, sampled as an
/// unsigned distance on a narrow band (exact point–triangle distances from a bounding-volume
/// hierarchy) and meshed by volumeToMesh; its volume is held to the surface's area (each side
/// of a double-sided surface once) times the thickness, within a factor of 2. A closed
/// double-sided surface so becomes a hollow shell.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sealdec/checked_surface.h"
#include "sealdec/local_repair.h"
#include "sealdec/mesh.h"

namespace sealdec {

enum class RepairMode {
  Never,   ///< refuse a mesh that is not a valid closed solid (Error with the check's code)
  Auto,    ///< keep a valid closed solid as it is, rebuild anything else
  Always,  ///< rebuild every mesh
  /// keep a valid closed solid as it is (flip one that is inside out); rebuild anything else
  /// as the solid of the points within half of RepairOptions::thickness of its faces, the
  /// thin solid a viewer sees in a zero-thickness or open surface (see the file comment)
  Thicken,
};
const char* toString(RepairMode mode);  ///< "never", "auto", "always", "thicken"

/// RepairOptions::thickness when it is 0: this fraction of the bounding box's diagonal.
inline constexpr double kDefaultThicknessFraction = 0.02;

struct RepairOptions {
  /// Auto also flips a mesh whose only problem is that it is inside out (method "flipped").
  RepairMode mode = RepairMode::Auto;
  /// In Auto mode, try the local repair before the voxel rebuild (Always always rebuilds).
  /// Default true; false gives the voxel rebuild for every repair.
  bool tryLocal = true;
  /// The local repair's limits (see local_repair.h for their defaults). Its volume limit is
  /// maxVolumeChange below, applied whether or not the input intersects itself.
  LocalRepairOptions local;
  /// Edge of a voxel of the level set, in mesh units. 0 chooses it from the input:
  /// sqrt(3 · area / (facesPerInputFace · faces)), so that the rebuilt surface has about
  /// facesPerInputFace times the input's face count (volumeToMesh gives 2 triangles per
  /// voxel face crossed, and a surface crosses 1.5 · area / h² of them on average), but at
  /// most the bounding box's largest extent / minVoxelsAcross and at least extent / 2048.
  double voxelSize = 0;
  double facesPerInputFace = 1.0;
  int minVoxelsAcross = 32;
  /// The most a repair may move the volume, as a fraction of the input's (holes closed by
  /// fans). A local repair beyond it is not taken. When the rebuilt volume is beyond it, the
  /// voxel size is divided by 1.5 and the surface rebuilt, at most maxRefinements times, and
  /// when the best rebuild is still beyond it the input is refused (Error with the input's
  /// code), never passed on. For an input that intersects itself, whose signed volume counts
  /// an overlap as often as it is covered and an inverted lobe negatively, the rebuilt union
  /// may lie on either side of it: such a rebuild (and one where a fan closing a hole crosses
  /// the input) is refused only when the volume changes by more than a factor of 2. Default 0.01: the local repairs of
  /// the built-in shapes and the Princeton meshes with holes move it by at most 0.9%, their voxel rebuilds by at most
  /// 0.72%.
  double maxVolumeChange = 0.01;
  int maxRefinements = 2;
  /// The most of the closed surface's area that the closing of holes may add
  /// (SurfaceOpenness::holeAreaFraction): a surface with more hole than this is an open sheet,
  /// not a solid with holes, and is refused with ErrorCode::OpenMesh in Auto and Always modes.
  /// Default 0.3, from measurement: holes cut into the built-in shapes and the Princeton
  /// meshes (a face, 39 random faces, patches of up to 10% of the faces, a sphere's cap of a
  /// quarter of its area) make up at most 0.241 of the closed surface, open sheets (a
  /// height field, a folded strip, a sheet-metal channel, a hemisphere, an open tube, a single
  /// triangle) at least 0.400.
  double maxHoleAreaFraction = 0.3;
  /// A surface where more than this share of the faces have an oppositely oriented twin
  /// (SurfaceOpenness::twinnedFraction) is double-sided, of zero thickness, and is refused with
  /// ErrorCode::DegenerateFaces in Auto and Always modes: a level set of it is empty or
  /// specks. Default 0.5 ("most faces").
  double maxTwinnedFraction = 0.5;
  /// RepairMode::Thicken: the thickness of the shell, in mesh units; 0 chooses
  /// kDefaultThicknessFraction of the bounding box's diagonal. The voxel is thickness / 2.5
  /// (or voxelSize when given), but not below diagonal / 1024; a thickness below two voxels
  /// is refused (InvalidArgument).
  double thickness = 0;
  /// Move rebuilt vertices onto the nearest point of the input (guarded, see the file
  /// comment); false keeps volumeToMesh's positions.
  bool projectToInput = true;
};

/// What repairSurface did to its input.
enum class RepairMethod {
  None,       ///< nothing: the input passes every check
  Flipped,    ///< every face reversed (same points, same face order)
  Local,      ///< the input's faces but the offending ones, in input order, then hole fills
  Voxel,      ///< rebuilt from a level set
  Thickened,  ///< RepairMode::Thicken: rebuilt from the unsigned distance less half the thickness
};
const char* toString(RepairMethod method);  ///< "none", "flipped", "local", "voxel", "thickened"

struct RepairedSurface {
  /// Closed, manifold, outward, without degenerate or duplicate faces or self-intersections:
  /// it passes every check decompose() makes before TetGen.
  TriMesh mesh;
  bool rebuilt = false;  ///< false: mesh is the input, unchanged
  RepairMethod method = RepairMethod::None;
  /// Input faces not kept exactly in the output: all of them for "voxel" and "flipped", the
  /// dropped ones for "local", 0 for "none".
  std::size_t facesTouched = 0;
  std::size_t facesAdded = 0;      ///< "local": faces filling holes; "voxel": every output face
  std::size_t holesFilled = 0;     ///< "local": boundary loops filled
  std::size_t verticesMerged = 0;  ///< "local": LocalRepair::verticesMerged
  /// For "local", "voxel" and "thickened", per input face, the output face that stands for it: a kept face's
  /// own output index, otherwise the output face whose centroid is nearest (mapFacesToNearest).
  /// Empty for "none" and "flipped", where input face f is output face f.
  std::vector<Index> inputToSurface;
  /// For "local", "voxel" and "thickened", per output face, the input face it came from: a kept face's input
  /// index, otherwise the input face whose centroid is nearest. Empty as above.
  std::vector<Index> surfaceToInput;
  /// Why the local repair was not taken when it was tried (empty when it was, or not tried).
  std::string localFailure;
  /// (V_out − V_in) / |V_in|, V_in the signed volume of the input with its holes closed by
  /// fans (the integral of its winding number: overlapping solids count twice), so for input
  /// whose pieces overlap this is negative by about the overlap; 0 unless method is "voxel" or
  /// "local". For "thickened", V_in is the surface's area (each side of a double-sided
  /// surface once) times the thickness.
  double volumeChange = 0;
  double inputVolume = 0;  ///< V_in as above (0 for "none")
  double seconds = 0;      ///< wall time of the repair (0 for "none")
  double voxelSize = 0;    ///< of the final rebuild; 0 if not rebuilt
  double thickness = 0;    ///< "thickened": the shell's thickness
  int attempts = 0;        ///< level sets built (shifts and refinements)
  /// Why the input was rebuilt: the problems found, one line (empty when it was valid).
  std::string inputProblems;
  std::size_t inputIntersectingPairs = 0;  ///< crossing face pairs found in the input
  /// For "none": the certificate that the input passed decompose()'s check, which is the
  /// diagnosis the repair starts with; pass it on (DecomposeOptions::checked) and
  /// decompose() does not check the mesh again. Empty for a repaired surface, which
  /// decompose() checks in full.
  std::optional<CheckedSurface> checked;
  double checkSeconds = 0;  ///< wall time of the input's diagnosis (also for "none")
};

/// Checks `input` as decompose() would and, by options.mode, returns it unchanged, refuses it,
/// or repairs it, locally or by the voxel rebuild (see the file comment). No printing, no global state besides
/// OpenVDB's one-time initialisation; may use oneTBB threads (OpenVDB's conversions are parallel).
/// @throw Error(InvalidArgument) for non-finite coordinates, a face with a missing vertex or
///        bad options; Error(OpenMesh) for a mesh without faces, one that encloses no volume
///        or an open sheet (maxHoleAreaFraction); Error(DegenerateFaces) for a double-sided
///        surface (maxTwinnedFraction); with RepairMode::Never, the Error decompose() would
///        throw (OpenMesh, NonManifold, BadOrientation, DegenerateFaces, SelfIntersecting).
///        A repair that fails (no lattice gives a valid surface, or the volume moves beyond
///        maxVolumeChange) throws the input's own code (the first problem decompose() would
///        report) with a message saying it cannot be repaired; Error(Internal) only when a
///        sound input rebuilt under RepairMode::Always fails so.
RepairedSurface repairSurface(const TriMesh& input, const RepairOptions& options = {});

/// How far a surface is from bounding a solid: its holes (loops of edges used by an odd
/// number of faces), the fans of triangles around each loop's centroid that the voxel
/// rebuild closes them with, and the faces that are one side of a zero-thickness sheet.
struct SurfaceOpenness {
  std::size_t faces = 0;
  std::size_t boundaryEdges = 0;  ///< edges with an odd number of faces
  std::size_t holes = 0;          ///< loops (and open chains) of such edges
  double boundaryLength = 0;      ///< of those edges
  double surfaceArea = 0;         ///< of the input's faces
  double holeArea = 0;            ///< of the fans closing the holes
  double closedVolume = 0;        ///< |signed volume| of the input with the fans added
  /// Faces whose corners (welded by exact coordinates) are those of another face taken the
  /// other way round: both sides of a zero-thickness sheet.
  std::size_t twinnedFaces = 0;
  /// holeArea / (surfaceArea + holeArea): the share of the closed surface that would be
  /// invented; 0 for a closed surface, 1 for a bare hole.
  double holeAreaFraction() const {
    const double total = surfaceArea + holeArea;
    return total > 0 ? holeArea / total : (boundaryEdges ? 1.0 : 0.0);
  }
  double twinnedFraction() const { return faces ? static_cast<double>(twinnedFaces) / faces : 0.0; }
};

/// Measures `mesh` as above. O(n log n); no printing.
/// @throw Error(InvalidArgument) for non-finite coordinates or a face with a missing vertex.
SurfaceOpenness measureOpenness(const TriMesh& mesh);

/// For every face of `input`, the face of `rebuilt` whose centroid is nearest to its centroid
/// (ties to the lower index): a k-d tree over the rebuilt centroids, O((n + m) log m).
/// @throw Error(InvalidArgument) when `rebuilt` has no faces or a face refers to a missing
///        vertex.
std::vector<Index> mapFacesToNearest(const TriMesh& input, const TriMesh& rebuilt);

}  // namespace sealdec
