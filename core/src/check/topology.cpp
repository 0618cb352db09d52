#include "sealdec/topology.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "sealdec/geometry.h"
#include "util/csr.h"
#include "util/disjoint_sets.h"

namespace sealdec {
namespace {}  // namespace

EdgeTable buildEdgeTable(const TriMesh& mesh) {
  const Index nv = mesh.numVertices();
  const Index nf = mesh.numFaces();
  // Bucket the 3F half-edges by their lower vertex (counting sort), then sort each small
  // bucket by the upper vertex: linear in practice, and deterministic.
  Csr buckets = buildCsr(nv, [&](auto emit) {
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const Triangle& t = mesh.faces[f];
        emit(std::min(t[k], t[(k + 1) % 3]), 3 * f + k);
      }
  });
  const std::vector<Index>& bucketStart = buckets.start;
  std::vector<Index>& halfEdges = buckets.items;  // 3f + k
  auto upper = [&](Index he) {
    const Triangle& t = mesh.faces[he / 3];
    return std::max(t[he % 3], t[(he % 3 + 1) % 3]);
  };
  EdgeTable table;
  table.faceEdges.assign(3 * static_cast<std::size_t>(nf), kInvalid);
  table.edgeFaces.reserve(halfEdges.size());
  table.faceOffsets.reserve(halfEdges.size() / 2 + 1);
  table.vertices.reserve(halfEdges.size() / 2);
  for (Index v = 0; v < nv; ++v) {
    auto first = halfEdges.begin() + bucketStart[v];
    auto last = halfEdges.begin() + bucketStart[v + 1];
    std::sort(first, last, [&](Index a, Index b) {
      const Index ua = upper(a), ub = upper(b);
      return ua != ub ? ua < ub : a < b;
    });
    for (auto it = first; it != last;) {
      const Index hi = upper(*it);
      const Index e = table.numEdges();
      table.vertices.push_back({v, hi});
      table.faceOffsets.push_back(static_cast<Index>(table.edgeFaces.size()));
      for (; it != last && upper(*it) == hi; ++it) {
        table.edgeFaces.push_back(*it / 3);
        table.faceEdges[*it] = e;
      }
    }
  }
  table.faceOffsets.push_back(static_cast<Index>(table.edgeFaces.size()));
  return table;
}

std::vector<Index> faceNeighbours(const EdgeTable& edges) {
  std::vector<Index> neighbours(edges.faceEdges.size(), kInvalid);
  for (std::size_t he = 0; he < edges.faceEdges.size(); ++he) {
    const Index e = edges.faceEdges[he];
    if (edges.faceCount(e) != 2) continue;
    const Index f = static_cast<Index>(he / 3);
    const Index a = edges.edgeFaces[edges.faceOffsets[e]];
    const Index b = edges.edgeFaces[edges.faceOffsets[e] + 1];
    neighbours[he] = a == f ? b : a;
  }
  return neighbours;
}

std::vector<Index> faceComponents(const TriMesh& mesh, const EdgeTable& edges, Index* count) {
  const Index nf = mesh.numFaces();
  DisjointSets sets(nf);
  for (Index e = 0; e < edges.numEdges(); ++e)
    for (Index i = edges.faceOffsets[e] + 1; i < edges.faceOffsets[e + 1]; ++i)
      sets.unite(edges.edgeFaces[edges.faceOffsets[e]], edges.edgeFaces[i]);
  // Components numbered by their smallest face.
  std::vector<Index> component;
  const Index n = sets.numberSets(component);
  if (count) *count = n;
  return component;
}

std::vector<Index> vertexFanCounts(const TriMesh& mesh, const EdgeTable& edges) {
  const Index nv = mesh.numVertices();
  std::vector<Index> fanCount(nv, 0);
  const Csr around = facesAroundVertices(nv, mesh.faces);
  const std::vector<Index>& vertexStart = around.start;
  const std::vector<Index>& vertexFaces = around.items;
  const std::vector<Index> neighbours = faceNeighbours(edges);
  DisjointSets fans;  // of the faces around v, by their slot there
  for (Index v = 0; v < nv; ++v) {
    const Index begin = vertexStart[v], end = vertexStart[v + 1];
    if (begin == end) continue;
    fans.reset(end - begin);
    for (Index i = begin; i < end; ++i) {
      const Index f = vertexFaces[i];
      for (int k = 0; k < 3; ++k) {
        const Triangle& t = mesh.faces[f];
        if (t[k] != v && t[(k + 1) % 3] != v) continue;  // edge k does not touch v
        const Index g = neighbours[3 * f + k];
        if (g == kInvalid) continue;
        const auto it = std::find(vertexFaces.begin() + begin, vertexFaces.begin() + end, g);
        if (it == vertexFaces.begin() + end) continue;
        const Index a = fans.find(i - begin), b = fans.find(static_cast<Index>(it - vertexFaces.begin()) - begin);
        if (a != b) fans.link(a, b);
      }
    }
    for (Index i = 0; i < end - begin; ++i) fanCount[v] += fans.find(i) == i;
  }
  return fanCount;
}

TopologyReport checkTopology(const TriMesh& mesh) {
  TopologyReport report;
  const Index nv = mesh.numVertices();
  const Index nf = mesh.numFaces();
  report.vertices = nv;
  report.faces = nf;
  const EdgeTable edges = buildEdgeTable(mesh);
  report.edges = edges.numEdges();

  for (Index e = 0; e < edges.numEdges(); ++e) {
    const Index n = edges.faceCount(e);
    if (n == 1) ++report.boundaryEdges;
    if (n >= 3) ++report.nonManifoldEdges;
    if (n != 2) continue;
    // A consistently oriented pair runs the shared edge in opposite directions.
    auto runsLowToHigh = [&](Index f) {
      const Triangle& t = mesh.faces[f];
      for (int k = 0; k < 3; ++k)
        if (edges.faceEdges[3 * f + k] == e) return t[k] == edges.vertices[e][0];
      return false;
    };
    const Index f0 = edges.edgeFaces[edges.faceOffsets[e]];
    const Index f1 = edges.edgeFaces[edges.faceOffsets[e] + 1];
    if (runsLowToHigh(f0) == runsLowToHigh(f1)) ++report.misorientedEdges;
  }

  std::vector<Triangle> sortedFaces(mesh.faces);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || squaredNorm(faceCross(mesh, f)) == 0) ++report.degenerateFaces;
    std::sort(sortedFaces[f].begin(), sortedFaces[f].end());
  }
  std::sort(sortedFaces.begin(), sortedFaces.end());
  for (Index f = 1; f < nf; ++f)
    if (sortedFaces[f] == sortedFaces[f - 1]) ++report.duplicateFaces;

  // Vertex manifoldness: the faces around a vertex must form a single fan.
  for (Index fans : vertexFanCounts(mesh, edges)) {
    if (fans == 0) ++report.unreferencedVertices;
    if (fans > 1) ++report.nonManifoldVertices;
  }

  faceComponents(mesh, edges, &report.components);
  const std::int64_t referenced = static_cast<std::int64_t>(nv) - report.unreferencedVertices;
  report.eulerCharacteristic = referenced - static_cast<std::int64_t>(report.edges) + nf;
  return report;
}

int TopologyReport::genus() const {
  if (!closed() || !manifold() || !oriented()) return -1;
  return static_cast<int>((2 * static_cast<std::int64_t>(components) - eulerCharacteristic) / 2);
}

std::string TopologyReport::problems() const {
  std::ostringstream out;
  const char* separator = "";
  auto add = [&](Index count, const char* what) {
    if (count == 0) return;
    out << separator << count << ' ' << what;
    separator = ", ";
  };
  if (faces == 0) {
    out << "no faces";
    separator = ", ";
  }
  add(boundaryEdges, "boundary edges (the surface is open)");
  add(nonManifoldEdges, "non-manifold edges (three or more faces)");
  add(nonManifoldVertices, "non-manifold vertices (pinched)");
  add(misorientedEdges, "edges with inconsistently oriented faces");
  add(degenerateFaces, "degenerate faces");
  add(duplicateFaces, "duplicate faces");
  return out.str();
}

}  // namespace sealdec
