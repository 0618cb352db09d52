#pragma once
/// @file topology.h
/// @brief Edge adjacency of triangle meshes and the checks a closed solid must pass.

#include <cstdint>
#include <string>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

/// The undirected edges of a triangle mesh and the faces around each.
/// Edges are sorted by (lo, hi) vertex pair; faceEdges[3f + k] is the edge from corner k
/// to corner k+1 of face f.
struct EdgeTable {
  std::vector<std::array<Index, 2>> vertices;  ///< (lo, hi), lo < hi
  std::vector<Index> faceOffsets;              ///< CSR: faces of edge e at [offsets[e], offsets[e+1])
  std::vector<Index> edgeFaces;                ///< face indices, ascending per edge
  std::vector<Index> faceEdges;                ///< 3 per face

  Index numEdges() const { return static_cast<Index>(vertices.size()); }
  Index faceCount(Index e) const { return faceOffsets[e + 1] - faceOffsets[e]; }
};
EdgeTable buildEdgeTable(const TriMesh& mesh);

/// For a manifold edge table: the face across edge k (corner k → k+1) of each face,
/// kInvalid on a boundary or non-manifold edge. 3 entries per face.
std::vector<Index> faceNeighbours(const EdgeTable& edges);

/// Per vertex, the fans its faces form: sets of faces connected through the two-face edges
/// that end at the vertex. 0 for a vertex no face uses, 1 for a manifold vertex, 2 or more
/// for a pinched one. `edges` is the mesh's buildEdgeTable.
std::vector<Index> vertexFanCounts(const TriMesh& mesh, const EdgeTable& edges);

/// Everything wrong with a mesh as the boundary of a solid, found in one pass.
struct TopologyReport {
  Index vertices = 0, faces = 0, edges = 0;
  Index boundaryEdges = 0;               ///< edges with one face
  Index nonManifoldEdges = 0;            ///< edges with three or more faces
  Index nonManifoldVertices = 0;         ///< vertices whose faces form more than one fan
  Index misorientedEdges = 0;            ///< two-face edges traversed the same way by both
  Index degenerateFaces = 0;             ///< repeated vertex or zero area
  Index duplicateFaces = 0;              ///< faces on the same three vertices as an earlier one
  Index unreferencedVertices = 0;        ///< vertices no face uses (harmless, reported)
  Index components = 0;                  ///< face-connected components
  std::int64_t eulerCharacteristic = 0;  ///< V − E + F over referenced vertices

  bool closed() const { return boundaryEdges == 0 && faces > 0; }
  bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
  bool oriented() const { return misorientedEdges == 0; }
  /// Closed, manifold, oriented and without degenerate or duplicate faces.
  bool isClosedSolid() const {
    return closed() && manifold() && oriented() && degenerateFaces == 0 && duplicateFaces == 0;
  }
  /// Genus of a closed orientable manifold with `components` pieces: (2c − χ) / 2;
  /// -1 when the mesh is not a closed manifold.
  int genus() const;
  /// One line listing every problem with its count; empty when there is none.
  std::string problems() const;
};
TopologyReport checkTopology(const TriMesh& mesh);

/// Face-connected components (across manifold and non-manifold edges alike), numbered
/// in order of their smallest face index.
std::vector<Index> faceComponents(const TriMesh& mesh, const EdgeTable& edges, Index* count);

}  // namespace sealdec
