#pragma once
/// @file csr.h
/// @brief Compressed sparse rows: items grouped by a dense key (the tets around a vertex,
/// the faces around a vertex, the tets of a part), built by a counting sort.

#include <cstddef>
#include <numeric>
#include <span>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// The items of key k are items[start[k] .. start[k + 1]), in the order they were listed.
struct Csr {
  std::vector<Index> start, items;
  std::span<const Index> of(Index k) const { return {items.data() + start[k], items.data() + start[k + 1]}; }
};

/// The Csr of the (key, item) pairs `list` gives: list(emit) must call emit(key, item) for
/// every pair, the same pairs in the same order each time it is called, for it is called
/// twice (counting, then filling). Keys lie in [0, keys).
template <class List>
Csr buildCsr(std::size_t keys, List&& list) {
  Csr csr;
  csr.start.assign(keys + 1, 0);
  list([&](Index key, Index) { ++csr.start[key + 1]; });
  std::partial_sum(csr.start.begin(), csr.start.end(), csr.start.begin());
  csr.items.resize(csr.start.back());
  std::vector<Index> cursor(csr.start.begin(), csr.start.end() - 1);
  list([&](Index key, Index item) { csr.items[cursor[key]++] = item; });
  return csr;
}

/// The faces around each vertex of a mesh with `vertices` vertices, ascending.
inline Csr facesAroundVertices(std::size_t vertices, std::span<const Triangle> faces) {
  return buildCsr(vertices, [&](auto emit) {
    for (Index f = 0; f < faces.size(); ++f)
      for (Index v : faces[f]) emit(v, f);
  });
}

}  // namespace sealdec
