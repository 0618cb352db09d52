#pragma once
/// @file neck_cut.h
/// @brief Cuts at necks: where a part narrows between two wider portions, whether or not a
/// region boundary runs there (PartOptions::neckSaliency).
///
/// The ordinary candidates are seeded by pairs of VSA regions, so a part can only be cut
/// where a region boundary lies. On smooth limbs VSA's normal clusters often run across the
/// narrowing (a leg's side and the body's flank in one region), and no candidate exists
/// there. A neck is found from the volume itself: from each of a few extremities of the
/// part (farthest points of its tet graph), the distance through the tets sweeps level sets
/// across the part; the volume per distance step is the level set's cross-section, and a
/// neck is a local minimum of that profile well below the widest section on either side of
/// it. The cut is the min cut in a band of levels around it (as the convexity cuts' band
/// around a plane), so it settles on the narrowest, cheapest ring there, and it is scored
/// like any other cut by the concavity where it meets the surface.
///
/// A neck cut's far side (the extremity's) is a limb, and so is the smaller side of any cut
/// below kLimbFraction of the solid: no neck cut is searched in a limb's lineage, or a
/// tentacle would be cut at every constriction along it.

#include <vector>

#include "decompose_steps.h"

namespace sealdec {

/// The smaller side of a cut below this fraction of its solid's volume is a limb
/// (SubMesh::limb). Chosen by measurement (docs/benchmarks.md, "Cuts at necks").
constexpr double kLimbFraction = 0.1;

struct NeckOptions {
  double saliency = 0.3;  ///< PartOptions::neckSaliency
  int extremities = 3;    ///< farthest-point extremities whose profiles are searched
  int bins = 48;          ///< distance steps per profile
  double bandBins = 1.5;  ///< the band's half-width, in distance steps
  std::size_t count = 2;  ///< necks cut per part at most (the most salient)
};

/// A neck: the tets of a sub-mesh by their distance from an extremity; the cut lies
/// between the levels `low` and `high` (tets nearer than `low` on the source side, those
/// beyond `high` on the sink side).
struct Neck {
  std::vector<double> level;  ///< per local tet; +∞ where the extremity does not reach
  double low = 0, high = 0;
  double saliency = 0;  ///< 1 − its section over the narrower side's widest section
};

/// The necks of a claimed sub-mesh, most salient first (at most options.count, at most one
/// per extremity: its most salient one that reaches options.saliency), each leaving at
/// least `minSideVolume` on both sides. `adj` is subMeshArcs of the sub-mesh.
std::vector<Neck> findNecks(const DecompositionProblem& problem, const SubMesh& sub, const SubMeshArcs& adj,
                            const NeckOptions& options, double minSideVolume);

/// The exact min cut at a neck (its halves left to buildHalves): CutRecord::neck set,
/// regions -1, and α the concavity where the cut meets the surface (the length-weighted mean
/// exterior dihedral angle of the surface edges between its sides, in units of π, as
/// seedBoundaries measures a boundary's; 1 where it meets none). Only reads the sub-mesh,
/// whose claim by subMeshArcs must hold, so several run concurrently.
CutResult cutAtNeck(const DecompositionProblem& problem, const SubMesh& sub, const SubMeshArcs& adj, const Neck& neck);

}  // namespace sealdec
