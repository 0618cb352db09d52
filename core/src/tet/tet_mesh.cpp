// The tet mesh beside TetGen: the map Tri(T) = M of its surface faces to the input faces,
// the removal of the tets TetGen leaves in a cavity's void, the 1-to-4 split of the
// tets that hold several input faces, and their renumbering along a Morton curve.

#include <algorithm>
#include <cstdint>
#include <sstream>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "tet/tet_mesh.h"
#include "util/morton.h"

namespace sealdec {

double TetMesh::volume(Index t) const {
  const Tet& v = tets[t];
  return tetVolume(points[v[0]], points[v[1]], points[v[2]], points[v[3]]);
}

double TetMesh::faceArea(Index t, int k) const {
  const auto f = faceVertices(t, k);
  return 0.5 * norm(cross(points[f[1]] - points[f[0]], points[f[2]] - points[f[0]]));
}

namespace {

using FaceKey = std::array<Index, 3>;
FaceKey sortedKey(std::array<Index, 3> f) {
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

void mapSurfaceFaces(const TriMesh& surface, TetMesh& mesh) {
  struct Entry {
    FaceKey key;
    Index id;  // input face, or 4 * tet + k
  };
  std::vector<Entry> input(surface.faces.size());
  for (Index f = 0; f < surface.numFaces(); ++f) input[f] = {sortedKey(surface.faces[f]), f};
  std::vector<Entry> boundary;
  boundary.reserve(surface.faces.size());
  for (Index t = 0; t < mesh.numTets(); ++t)
    for (int k = 0; k < 4; ++k)
      if (mesh.neighbour(t, k) == kInvalid) boundary.push_back({sortedKey(mesh.faceVertices(t, k)), 4 * t + k});
  auto less = [](const Entry& a, const Entry& b) { return a.key < b.key || (a.key == b.key && a.id < b.id); };
  std::sort(input.begin(), input.end(), less);
  std::sort(boundary.begin(), boundary.end(), less);

  mesh.surfaceFace.assign(4 * std::size_t{mesh.numTets()}, kInvalid);
  mesh.faceTet.assign(surface.faces.size(), kInvalid);
  std::size_t unmatchedSurface = 0, unmatchedInput = 0, misoriented = 0;
  std::size_t i = 0, j = 0;
  while (i < input.size() || j < boundary.size()) {
    if (j == boundary.size() || (i < input.size() && input[i].key < boundary[j].key)) {
      ++unmatchedInput;
      ++i;
    } else if (i == input.size() || boundary[j].key < input[i].key) {
      ++unmatchedSurface;
      ++j;
    } else {
      const Index f = input[i].id, t = boundary[j].id / 4;
      const int k = static_cast<int>(boundary[j].id % 4);
      // The tet's outward face and the input face must run the same way round.
      const auto tf = mesh.faceVertices(t, k);
      const Triangle& in = surface.faces[f];
      const int r = static_cast<int>(std::find(tf.begin(), tf.end(), in[0]) - tf.begin());
      if (tf[(r + 1) % 3] != in[1]) ++misoriented;
      mesh.surfaceFace[4 * std::size_t{t} + k] = f;
      mesh.faceTet[f] = t;
      ++i;
      ++j;
    }
  }
  if (unmatchedSurface || unmatchedInput || misoriented) {
    std::ostringstream msg;
    msg << "the tet mesh's surface is not the input surface: " << unmatchedInput << " input faces missing, "
        << unmatchedSurface << " extra surface faces, " << misoriented << " faces reversed";
    throw Error(ErrorCode::BoundaryMismatch, msg.str());
  }
}

void removeCavityTets(const TriMesh& surface, TetMesh& mesh) {
  const std::size_t nt = mesh.tets.size();
  std::size_t boundaryFaces = 0;
  for (Index n : mesh.neighbours) boundaryFaces += n == kInvalid;
  if (boundaryFaces >= surface.faces.size()) return;  // every input face is on the boundary

  std::vector<std::pair<FaceKey, Index>> input(surface.faces.size());
  for (Index f = 0; f < surface.numFaces(); ++f) input[f] = {sortedKey(surface.faces[f]), f};
  std::sort(input.begin(), input.end());
  // Interior tet faces that are input faces: a wall the flood does not cross.
  std::vector<std::uint8_t> wall(4 * nt, 0);
  std::vector<Index> stack;
  std::vector<std::uint8_t> removed(nt, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) {
      if (mesh.neighbours[4 * t + k] == kInvalid) continue;
      const auto tf = mesh.faceVertices(static_cast<Index>(t), k);
      if (tf[0] >= mesh.inputPoints || tf[1] >= mesh.inputPoints || tf[2] >= mesh.inputPoints) continue;
      const FaceKey key = sortedKey(tf);
      const auto it = std::lower_bound(input.begin(), input.end(), std::pair{key, Index{0}});
      if (it == input.end() || it->first != key) continue;
      wall[4 * t + k] = 1;
      // The tet whose outward face runs the other way round from the input face lies in
      // front of it, in the void.
      const Triangle& in = surface.faces[it->second];
      const int r = static_cast<int>(std::find(tf.begin(), tf.end(), in[0]) - tf.begin());
      if (tf[(r + 1) % 3] != in[1] && !removed[t]) {
        removed[t] = 1;
        stack.push_back(static_cast<Index>(t));
      }
    }
  while (!stack.empty()) {
    const Index t = stack.back();
    stack.pop_back();
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(t, k);
      if (n == kInvalid || wall[4 * std::size_t{t} + k] || removed[n]) continue;
      removed[n] = 1;
      stack.push_back(n);
    }
  }

  // Renumber the tets kept, and the points they use (input points keep their indices).
  std::vector<Index> newTet(nt, kInvalid);
  Index kept = 0;
  for (std::size_t t = 0; t < nt; ++t)
    if (!removed[t]) newTet[t] = kept++;
  std::vector<Index> newPoint(mesh.points.size(), kInvalid);
  for (Index v = 0; v < mesh.inputPoints; ++v) newPoint[v] = v;
  for (std::size_t t = 0; t < nt; ++t)
    if (!removed[t])
      for (Index v : mesh.tets[t])
        if (v >= mesh.inputPoints) newPoint[v] = 0;
  Index points = mesh.inputPoints;
  for (std::size_t v = mesh.inputPoints; v < newPoint.size(); ++v)
    if (newPoint[v] != kInvalid) {
      mesh.points[points] = mesh.points[v];
      newPoint[v] = points++;
    }
  mesh.points.resize(points);
  for (std::size_t t = 0; t < nt; ++t) {
    if (removed[t]) continue;
    const Index to = newTet[t];
    for (int c = 0; c < 4; ++c) {
      mesh.tets[to][c] = newPoint[mesh.tets[t][c]];
      const Index n = mesh.neighbours[4 * t + c];
      mesh.neighbours[4 * std::size_t{to} + c] = n == kInvalid ? kInvalid : newTet[n];
    }
  }
  mesh.tets.resize(kept);
  mesh.neighbours.resize(4 * std::size_t{kept});
}

Index splitMultiSurfaceTets(TetMesh& mesh) {
  const Index original = mesh.numTets();
  Index split = 0;
  for (Index t = 0; t < original; ++t) {
    int surfaceFaces = 0;
    for (int k = 0; k < 4; ++k) surfaceFaces += mesh.surface(t, k) != kInvalid;
    if (surfaceFaces < 2) continue;
    ++split;
    // Child k replaces vertex k by the centroid: it keeps face k of the tet (with its
    // neighbour and input face) and the orientation, and meets child j across its face j.
    const Index centre = static_cast<Index>(mesh.points.size());
    mesh.points.push_back(mesh.centroid(t));
    const Tet parent = mesh.tets[t];
    std::array<Index, 4> child{t, 0, 0, 0};
    for (int k = 1; k < 4; ++k) {
      child[k] = mesh.numTets() + k - 1;
    }
    std::array<Index, 4> parentNeighbours, parentSurface;
    for (int k = 0; k < 4; ++k) {
      parentNeighbours[k] = mesh.neighbour(t, k);
      parentSurface[k] = mesh.surface(t, k);
    }
    mesh.tets.resize(mesh.tets.size() + 3);
    mesh.neighbours.resize(mesh.neighbours.size() + 12, kInvalid);
    mesh.surfaceFace.resize(mesh.surfaceFace.size() + 12, kInvalid);
    for (int k = 0; k < 4; ++k) {
      const Index c = child[k];
      Tet tet = parent;
      tet[k] = centre;
      mesh.tets[c] = tet;
      for (int j = 0; j < 4; ++j) {
        mesh.neighbours[4 * std::size_t{c} + j] = j == k ? parentNeighbours[k] : child[j];
        mesh.surfaceFace[4 * std::size_t{c} + j] = j == k ? parentSurface[k] : kInvalid;
      }
      if (parentSurface[k] != kInvalid) mesh.faceTet[parentSurface[k]] = c;
      const Index n = parentNeighbours[k];
      if (n != kInvalid && c != t)
        for (int j = 0; j < 4; ++j)
          if (mesh.neighbours[4 * std::size_t{n} + j] == t) mesh.neighbours[4 * std::size_t{n} + j] = c;
    }
  }
  return split;
}

void sortTetsAlongMortonCurve(TetMesh& mesh) {
  const Index n = mesh.numTets();
  if (n < 2) return;
  std::vector<Vec3> centroid(n);
  for (Index t = 0; t < n; ++t) centroid[t] = mesh.centroid(t);
  Vec3 lo = centroid[0], hi = lo;
  for (const Vec3& c : centroid)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, hi[a] - lo[a]);
  const double scale = extent > 0 ? ((1 << 21) - 1) / extent : 0;
  std::vector<std::pair<std::uint64_t, Index>> keys(n);
  for (Index t = 0; t < n; ++t) {
    const Vec3 c = centroid[t];
    auto cell = [&](int a) { return static_cast<std::uint64_t>((c[a] - lo[a]) * scale); };
    keys[t] = {mortonCode(cell(0), cell(1), cell(2)), t};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> newIndex(n);
  for (Index i = 0; i < n; ++i) newIndex[keys[i].second] = i;
  std::vector<Tet> tets(n);
  std::vector<Index> neighbours(4 * std::size_t{n}), surfaceFace(4 * std::size_t{n});
  for (Index i = 0; i < n; ++i) {
    const Index t = keys[i].second;
    tets[i] = mesh.tets[t];
    for (int k = 0; k < 4; ++k) {
      const Index nb = mesh.neighbour(t, k);
      neighbours[4 * std::size_t{i} + k] = nb == kInvalid ? kInvalid : newIndex[nb];
      surfaceFace[4 * std::size_t{i} + k] = mesh.surface(t, k);
    }
  }
  for (Index& t : mesh.faceTet)
    if (t != kInvalid) t = newIndex[t];
  mesh.tets = std::move(tets);
  mesh.neighbours = std::move(neighbours);
  mesh.surfaceFace = std::move(surfaceFace);
}

}  // namespace sealdec
