#pragma once
/// @file disjoint_sets.h
/// @brief Union–find over dense indices, with path halving.

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

struct DisjointSets {
  std::vector<Index> parent;

  explicit DisjointSets(std::size_t n = 0) { reset(n); }
  /// n singletons, each its own root (reuses the storage).
  void reset(std::size_t n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), Index{0});
  }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  /// Joins the sets of a and b under the smaller root, so that every set's root is its
  /// smallest member: numbering sets by first appearance numbers them by that member.
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  /// Puts the set rooted at `root` under `to`, the root of another set: for a caller that
  /// decides which root survives (the larger region, the patch merged into).
  void link(Index root, Index to) { parent[root] = to; }
  /// Numbers the sets 0, 1, ... in order of their roots; with unite's smallest roots (and
  /// no link), in order of their smallest members. label[x] is x's set; returns the count.
  Index numberSets(std::vector<Index>& label) {
    const std::size_t n = parent.size();
    label.assign(n, kInvalid);
    Index count = 0;
    for (std::size_t x = 0; x < n; ++x) {
      const Index root = find(static_cast<Index>(x));
      label[x] = root == x ? count++ : label[root];
    }
    return count;
  }
};

}  // namespace sealdec
