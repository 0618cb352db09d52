#pragma once
/// @file convexity_cut.h
/// @brief Cuts toward convex parts, for collision hulls (PartOptions::convexity).
///
/// A min cut between two region seeds does not by itself make its sides more convex: the
/// region boundaries left inside a part mostly run along it (the strips VSA lays along a
/// limb), and the halves' hulls then overlap and sum to more than the whole's. So, as
/// convex decomposition tools do (CoACD searches axis-aligned planes), a part is cut near
/// the plane whose two sides' hulls sum to the least; the min cut in a band around that
/// plane then finds the narrowest section there, and the cut is kept only when the hulls
/// of its actual sides sum to less than the part's.

#include <array>
#include <vector>

#include "decompose_steps.h"

namespace sealdec {

/// The convex hull of a sub-mesh's tets' vertices: its volume and facet planes.
struct SubMeshHull {
  double volume = 0;
};
SubMeshHull subMeshHull(const DecompositionProblem& problem, const SubMesh& sub);

/// The planes to cut `sub` along for convexity, best first, at most `count`: of the planes
/// across each of six directions (the axes and the principal axes of its surface points) at
/// nine positions (tenths of its extent), those whose two sides' surface points have the
/// smallest summed hull volume, each with its band (a tenth of its extent along the normal,
/// at least two mean edge lengths of the input). Only planes whose sum is below
/// `hull.volume` are listed.
std::vector<CutPlane> convexityPlanes(const DecompositionProblem& problem, const SubMesh& sub,
                                      const SubMeshHull& hull, std::size_t count);

}  // namespace sealdec
