// Convex hulls with qhull's reentrant API (libqhull_r), and their reduction to at most N
// vertices by greedy support planes (see sealdec/hulls.h for the method).

#include <libqhull_r/libqhull_r.h>
#include <libqhull_r/geom_r.h>
#include <libqhull_r/mem_r.h>
#include <libqhull_r/poly_r.h>
#include <libqhull_r/qset_r.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/hulls.h"

namespace sealdec {
namespace {

/// The half-space n·x ≤ d.
struct Plane {
  Vec3 n;
  double d = 0;
};

/// What qhull found: the hull's vertices (as indices of the input points) and its facets,
/// each a convex polygon with its outward plane.
struct QhullHull {
  std::vector<Index> vertices;
  std::vector<std::vector<Index>> facets;  ///< corners, counter-clockwise seen from outside
  std::vector<Plane> planes;               ///< per facet
};

/// qhull's messages go to a FILE; the library prints nothing, so they are kept in memory
/// for the error's message.
class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryStream() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  FILE* file() const { return file_; }
  /// The first line written, without its line end.
  std::string firstLine() {
    if (!file_) return {};
    std::fflush(file_);
    const std::string text(buffer_ ? buffer_ : "", size_);
    const std::size_t begin = std::min(text.find_first_not_of(" \n"), text.size());
    return text.substr(begin, text.find('\n', begin) - begin);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

/// Runs qhull (`command`: "qhull" and its options) on 3-d points and hands its result to
/// read(qh) before qhull's memory is freed.
/// @throw Error InvalidArgument for fewer than 4 points or points that span no volume,
///        Internal when qhull fails otherwise (its message is kept).
template <class Read>
void runQhullWith(std::span<const Vec3> points, const char* command, Read&& read) {
  if (points.size() < 4) throw Error(ErrorCode::InvalidArgument, "a convex hull needs at least 4 points");
  std::vector<coordT> coordinates;
  coordinates.reserve(3 * points.size());
  for (const Vec3& p : points) coordinates.insert(coordinates.end(), {p.x, p.y, p.z});
  MemoryStream messages;
  auto qh = std::make_unique<qhT>();
  qh_zero(qh.get(), messages.file());
  std::string commandLine(command);  // qhull takes a mutable string
  const int status = qh_new_qhull(qh.get(), 3, static_cast<int>(points.size()), coordinates.data(), False,
                                  commandLine.data(), nullptr, messages.file());
  if (status == 0) read(qh.get());
  qh_freeqhull(qh.get(), !qh_ALL);
  int longMemory = 0, totalMemory = 0;
  qh_memfreeshort(qh.get(), &longMemory, &totalMemory);
  if (status != 0) {
    const std::string why = messages.firstLine();
    if (status == qh_ERRsingular || status == qh_ERRprec)
      throw Error(ErrorCode::InvalidArgument, "the points span no volume, so they have no convex hull: " + why);
    throw Error(ErrorCode::Internal, "qhull failed on a convex hull: " + why);
  }
}

/// Runs qhull on 3-d points. qhull merges nearly coplanar facets (its default for 3-d),
/// so a facet may have more than three corners.
QhullHull runQhull(std::span<const Vec3> points) {
  QhullHull hull;
  runQhullWith(points, "qhull", [&](qhT* qh) {
    facetT* facet;
    vertexT* vertex;
    vertexT** vertexp;
    FORALLvertices hull.vertices.push_back(static_cast<Index>(qh_pointid(qh, vertex->point)));
    FORALLfacets {
      setT* corners = qh_facet3vertex(qh, facet);
      std::vector<Index> polygon;
      FOREACHvertex_(corners) polygon.push_back(static_cast<Index>(qh_pointid(qh, vertex->point)));
      qh_settempfree(qh, &corners);
      const Vec3 n{facet->normal[0], facet->normal[1], facet->normal[2]};
      // qh_facet3vertex's order depends on the facet's orientation flag: make it outward,
      // judged by the polygon's area vector (Newell), which near-collinear corners do not upset.
      Vec3 area{};
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
        area += cross(points[polygon[k]] - points[polygon[0]], points[polygon[k + 1]] - points[polygon[0]]);
      if (dot(area, n) < 0) std::reverse(polygon.begin(), polygon.end());
      hull.facets.push_back(std::move(polygon));
      hull.planes.push_back({n, -facet->offset});
    }
  });
  return hull;
}

/// The vertices of the intersection of the half-spaces, which must be bounded and hold
/// `centre` strictly inside: the facets of the hull of the dual points n / (d − n·c).
std::vector<Vec3> intersectHalfSpaces(std::span<const Plane> planes, Vec3 centre) {
  std::vector<Vec3> dual;
  dual.reserve(planes.size());
  for (const Plane& p : planes) dual.push_back(p.n / (p.d - dot(p.n, centre)));
  const QhullHull hull = runQhull(dual);
  std::vector<Vec3> vertices;
  vertices.reserve(hull.planes.size());
  for (const Plane& facet : hull.planes) {
    // The facet m·y = h stands for the vertex c + m / h; h > 0 as the intersection is bounded.
    if (!(facet.d > 0)) throw Error(ErrorCode::Internal, "a hull's half-space intersection is unbounded");
    vertices.push_back(centre + facet.n / facet.d);
  }
  return vertices;
}

/// The plane of normal n through the point of `points` farthest along it.
Plane supportPlane(std::span<const Vec3> points, Vec3 n) {
  double d = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) d = std::max(d, dot(n, p));
  return {n, d};
}

/// The greedy corner cutting of hulls.h: the vertices of a polytope that contains `points`,
/// has at most `maxVertices` corners, and approaches their exact hull `exact`.
std::vector<Vec3> reducedCorners(std::span<const Vec3> points, const QhullHull& exact, Vec3 centre, Index maxVertices,
                                 double tolerance) {
  std::vector<Plane> planes;
  if (maxVertices >= 8) {
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {1.0, -1.0}) {
        Vec3 n{};
        n[axis] = sign;
        planes.push_back(supportPlane(points, n));
      }
  } else {
    for (Vec3 n : {Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}})
      planes.push_back(supportPlane(points, normalized(n)));
  }
  std::vector<Vec3> corners = intersectHalfSpaces(planes, centre);
  constexpr std::size_t kTries = 8;  // corners tried before the budget is taken as spent
  // Each facet's plane, once added, leaves no corner outside it: the loop ends.
  for (std::size_t round = 0; round <= exact.planes.size(); ++round) {
    // Per corner of the polytope, the exact hull's facet it lies farthest outside.
    std::vector<std::pair<double, Index>> outside;
    for (const Vec3& v : corners) {
      double worst = tolerance;
      Index facet = kInvalid;
      for (Index f = 0; f < exact.planes.size(); ++f) {
        const double distance = dot(exact.planes[f].n, v) - exact.planes[f].d;
        if (distance > worst) worst = distance, facet = f;
      }
      if (facet != kInvalid) outside.emplace_back(worst, facet);
    }
    std::sort(outside.begin(), outside.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    // Several corners may stick out of one facet: try each facet once, at its worst.
    std::vector<Index> tried;
    std::erase_if(outside, [&](const auto& corner) {
      if (std::find(tried.begin(), tried.end(), corner.second) != tried.end()) return true;
      tried.push_back(corner.second);
      return false;
    });
    bool cut = false;
    for (std::size_t i = 0; i < outside.size() && i < kTries && !cut; ++i) {
      planes.push_back(supportPlane(points, exact.planes[outside[i].second].n));
      std::vector<Vec3> next = intersectHalfSpaces(planes, centre);
      if (next.size() <= maxVertices) {
        corners = std::move(next);
        cut = true;
      } else {
        planes.pop_back();
      }
    }
    if (!cut) break;
  }
  return corners;
}

/// Appends the triangles of one facet of normal `n`, its corners counter-clockwise about n,
/// clipped ear by ear. A merged facet (a flat side of many coplanar points) need not be
/// convex: a corner may lie inside the line of its neighbours, and a fan over it folds back
/// into inward triangles.
void triangulateFacet(std::span<const Vec3> points, std::vector<Index> polygon, Vec3 n, std::vector<Triangle>& out) {
  auto turn = [&](Index a, Index b, Index c) { return dot(cross(points[b] - points[a], points[c] - points[b]), n); };
  auto within = [&](Index p, Index a, Index b, Index c) {
    return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0;
  };
  while (polygon.size() > 3) {
    const std::size_t k = polygon.size();
    auto corner = [&](std::size_t i, int offset) { return polygon[(i + k + offset) % k]; };
    std::size_t ear = k, sharpest = 0;
    for (std::size_t i = 0; i < k && ear == k; ++i) {
      const Index a = corner(i, -1), b = corner(i, 0), c = corner(i, 1);
      if (turn(a, b, c) > turn(corner(sharpest, -1), corner(sharpest, 0), corner(sharpest, 1))) sharpest = i;
      if (!(turn(a, b, c) > 0)) continue;
      if (std::none_of(polygon.begin(), polygon.end(),
                       [&](Index p) { return p != a && p != b && p != c && within(p, a, b, c); }))
        ear = i;
    }
    // Rounding can leave no clean ear (corners all but collinear): clip the most convex one.
    if (ear == k) ear = sharpest;
    out.push_back({corner(ear, -1), corner(ear, 0), corner(ear, 1)});
    polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  out.push_back({polygon[0], polygon[1], polygon[2]});
}

/// Triangulates a qhull hull of `points` into a compact mesh of its vertices.
TriMesh hullMesh(std::span<const Vec3> points, const QhullHull& hull) {
  TriMesh mesh;
  std::vector<Index> slot(points.size(), kInvalid);
  for (Index v : hull.vertices) {
    slot[v] = mesh.numVertices();
    mesh.points.push_back(points[v]);
  }
  std::vector<Triangle> triangles;
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    triangles.clear();
    triangulateFacet(points, hull.facets[f], hull.planes[f].n, triangles);
    for (const Triangle& t : triangles) mesh.faces.push_back({slot[t[0]], slot[t[1]], slot[t[2]]});
  }
  return mesh;
}

/// Scales `mesh` about `centre` just enough that no point lies outside any face's plane:
/// a guard against the rounding of the intersections and of qhull's merged facets.
void inflateToContain(TriMesh& mesh, std::span<const Vec3> points, Vec3 centre) {
  double scale = 1;
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    // A sliver (three nearly collinear corners, as the fan of a merged facet can hold) has
    // no reliable normal: its plane could lie anywhere through its long edge and blow the
    // hull up. Its neighbours' planes bound the hull there.
    const Triangle& t = mesh.faces[f];
    const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
    const double longest = std::max({squaredNorm(b - a), squaredNorm(c - b), squaredNorm(a - c)});
    if (!(norm(cross(b - a, c - a)) > 1e-9 * longest)) continue;
    const Vec3 n = faceNormal(mesh, f);
    const double d = dot(n, mesh.points[mesh.faces[f][0]]);
    const double inside = d - dot(n, centre);
    if (!(inside > 0)) continue;
    double farthest = d;
    for (const Vec3& p : points) farthest = std::max(farthest, dot(n, p));
    scale = std::max(scale, (farthest - dot(n, centre)) / inside);
  }
  if (scale == 1) return;
  // A hair beyond the ratio, so that the scaled plane is not rounded back inside a point.
  scale *= 1 + 4 * std::numeric_limits<double>::epsilon();
  for (Vec3& p : mesh.points) p = centre + (p - centre) * scale;
}

}  // namespace

ConvexHull convexHull(std::span<const Vec3> points, const HullOptions& options) {
  if (options.maxVertices != 0 && options.maxVertices < 4)
    throw Error(ErrorCode::InvalidArgument,
                "a convex hull has at least 4 vertices: maxVertices must be 0 or at least 4");
  const QhullHull exact = runQhull(points);
  Vec3 centre{};
  for (Index v : exact.vertices) centre += points[v];
  centre = centre / static_cast<double>(exact.vertices.size());
  ConvexHull result;
  if (options.maxVertices == 0 || exact.vertices.size() <= options.maxVertices) {
    result.mesh = hullMesh(points, exact);
  } else {
    const double tolerance = 1e-9 * boundingBox(points).diagonal();
    const std::vector<Vec3> corners = reducedCorners(points, exact, centre, options.maxVertices, tolerance);
    result.mesh = hullMesh(corners, runQhull(corners));
    result.exact = false;
  }
  inflateToContain(result.mesh, points, centre);
  result.volume = signedVolume(result.mesh);
  return result;
}

double convexHullVolume(std::span<const Vec3> points) {
  double volume = 0;
  // Joggled input (QJ) instead of merged facets: no facet merging, which is most of
  // qhull's time, for a volume off by about the joggle (1e-11 of the points' extent).
  runQhullWith(points, "qhull QJ", [&](qhT* qh) {
    qh_getarea(qh, qh->facet_list);
    volume = qh->totvol;
  });
  return volume;
}

std::vector<ConvexHull> computeHulls(const Decomposition& decomposition, const HullOptions& options) {
  std::vector<ConvexHull> hulls;
  hulls.reserve(decomposition.parts.size());
  for (const Part& part : decomposition.parts) hulls.push_back(convexHull(part.mesh.points, options));
  return hulls;
}

}  // namespace sealdec
