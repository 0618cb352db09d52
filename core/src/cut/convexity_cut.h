#pragma once
/// @file convexity_cut.h
/// @brief Cuts toward convex parts, for collision hulls (PartOptions::convexity).
///
/// A min cut between two region seeds does not by itself make its sides more convex: the
/// region boundaries left inside a part mostly run along it (the strips VSA lays along a
/// limb), and the halves' hulls then overlap and sum to more than the whole's. So, as
/// convex decomposition tools do (CoACD searches axis-aligned planes), a part is cut near
/// the plane whose sides' hulls sum to the least, each connected piece of a side counted
/// with its own hull (a plane under a table top cuts off every leg stub at once). The min
/// cut in a band around that plane then finds the narrowest section there, and the cut is
/// kept only when the hulls of its actual sides sum to enough less than the part's.

#include <vector>

#include "decompose_steps.h"

namespace sealdec {

/// The convex hulls of a sub-mesh's connected components, each the hull of its input faces'
/// vertices (about the hull of the part its cut surfaces smooth to).
struct SubMeshHull {
  double volume = 0;     ///< summed over the components
  Index components = 0;  ///< connected components of tets
  /// Whether a component holds no input face (tets enclosed by the rest of the solid): it
  /// can be no part of its own.
  bool faceless = false;
  double smallestComponent = 0;  ///< the volume of the smallest component
};
/// Claims the sub-mesh.
SubMeshHull subMeshHull(const DecompositionProblem& problem, const SubMesh& sub);

/// The planes to cut `sub` along for convexity, best first, at most `count`: of the planes
/// across each of six directions (the axes and the principal axes of its surface points) at
/// five positions (sixths of its extent), and then halfway to the neighbours of the best
/// `count` of those, the ones whose sides' connected pieces have the
/// smallest summed hull volume (of a sample of their surface points), each with its band (a
/// twentieth of its extent along the normal, at least two mean input edge lengths). Only
/// planes that beat the sample's own hull are listed. The planes are ranked through
/// `forEach`. Claims the sub-mesh.
std::vector<CutPlane> convexityPlanes(const DecompositionProblem& problem, const SubMesh& sub, std::size_t count,
                                      const ForEach& forEach);

}  // namespace sealdec
