#pragma once
/// @file hierarchy.h
/// @brief The ranking of cuts: the score that orders the candidates of all current parts,
/// and the best-first order that numbers the hierarchy's nodes (CutRecord).

#include <functional>
#include <vector>

#include "sealdec/decompose.h"

namespace sealdec {

/// The score of a candidate cut (higher is cut first), from its record: the boundary's
/// concavity, the cut's area and the sides' volumes (see docs/benchmarks.md, "Which cuts").
/// `solidVolume` is the volume of the solid the cut belongs to.
double cutScore(const CutRecord& cut, double solidVolume);

/// An upper bound of cutScore for any cut along a boundary of concavity `alpha` (in units
/// of π): the sheet term is at most 1, and the neck term is taken below 2, which it passes
/// only for a neck whose smaller side's volume^(2/3) is over 1,024 times its area (on the
/// cuts of the 95 shared meshes the two terms' product reaches 1.31). Lets a part skip the
/// min cuts of boundaries that cannot win.
double cutScoreBound(double alpha);

/// A node of a cut tree as the ranking sees it: its cut (when it was cut) and its children.
struct RankedNode {
  const CutRecord* cut = nullptr;  ///< null for a leaf
  Index children[2] = {kInvalid, kInvalid};
  /// Breaks ties of equal scores: the smallest tet index of the node's sub-mesh, which
  /// does not depend on the order in which nodes were made.
  Index tieKey = 0;
};

/// Ranks the cuts of a forest best-first: the next cut is the best-scoring cut among the
/// nodes whose parent cut is already ranked (ties to the smaller tieKey). `roots` are the
/// forest's roots in solid order. Returns the hierarchy node number of every entry of
/// `nodes` (roots 0 … S − 1, then two per cut by rank) and fills the ranked cuts (rank,
/// node, children set) and every node's parent.
std::vector<Index> rankCuts(const std::vector<RankedNode>& nodes, const std::vector<Index>& roots,
                            std::vector<CutRecord>& ranked, std::vector<Index>& nodeParent);

}  // namespace sealdec
