// The independent check of a decomposition (verify.h): exact per-part measures, OpenVDB
// level sets of the parts and the input (made and measured by the OpenVDB module,
// openvdb_api.h), exact point location at the voxels those flag, and exact matching of
// faces by coordinates.

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "check/solid_components.h"
#include "openvdb/openvdb_api.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/point_location.h"
#include "sealdec/topology.h"
#include "sealdec/verify.h"
#include "util/timing.h"

namespace sealdec {
namespace {

using openvdb_module::api;
using openvdb_module::GridHandle;

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

/// Narrow-band half width of the level sets, in voxels. Two is what levelSetVolume's
/// smeared Dirac delta (1.5 voxels) needs, and it spares
/// meshToVolume the iterative band expansion: half the time of OpenVDB's default three.
constexpr float kHalfWidth = 2.0f;

/// The mesh's level set on the lattice of spacing h anchored at `origin` (points are taken
/// to index space in double precision, so meshes far from the world origin keep theirs).
GridHandle shellLevelSet(const TriMesh& mesh, Vec3 origin, double voxelSize) {
  return GridHandle(api().levelSet(mesh, origin, voxelSize, kHalfWidth));
}

/// The level set of the solid a closed mesh bounds. meshToVolume tells inside from
/// outside by a flood fill from the grid's outside, which cannot reach the void of a
/// cavity: a hollow solid would come out full. So a mesh of several shells has each shell
/// voxelized on its own, facing outwards, and the shells are combined from the largest
/// enclosed volume down: a shell facing outwards is united, a cavity (facing inwards) is
/// subtracted. A shell always encloses more than the shells inside it, so each cavity is
/// cut from the solid around it before anything inside the cavity is added back.
GridHandle levelSet(const TriMesh& mesh, Vec3 origin, double voxelSize) {
  Index count = 0;
  const std::vector<Index> shellOf = faceComponents(mesh, buildEdgeTable(mesh), &count);
  if (count < 2) return shellLevelSet(mesh, origin, voxelSize);
  std::vector<std::vector<Index>> shellFaces(count);
  for (Index f = 0; f < mesh.numFaces(); ++f) shellFaces[shellOf[f]].push_back(f);
  const std::vector<double> volumes = signedVolumes(mesh, shellOf, count);
  struct Shell {
    TriMesh mesh;
    double volume;
  };
  std::vector<Shell> shells;
  for (Index c = 0; c < count; ++c) {
    TriMesh shell = extractFaces(mesh, shellFaces[c]);
    if (volumes[c] < 0)
      for (Triangle& t : shell.faces) std::swap(t[1], t[2]);
    shells.push_back({std::move(shell), volumes[c]});
  }
  std::stable_sort(shells.begin(), shells.end(),
                   [](const Shell& a, const Shell& b) { return std::abs(a.volume) > std::abs(b.volume); });
  // The largest shell facing inwards is no solid: its level set as it is, for the checks
  // that follow to fail on.
  if (!(shells.front().volume > 0)) return shellLevelSet(mesh, origin, voxelSize);
  GridHandle solid = shellLevelSet(shells.front().mesh, origin, voxelSize);
  for (std::size_t i = 1; i < shells.size(); ++i) {
    const GridHandle grid = shellLevelSet(shells[i].mesh, origin, voxelSize);
    solid = GridHandle(shells[i].volume < 0 ? api().difference(*solid, *grid) : api().unite(*solid, *grid));
  }
  return solid;
}

/// h³ × the number of voxels whose value is below `threshold` (active or not, tiles
/// counted by their voxels; the background, negative only inside nothing, is never).
double volumeBelow(const GridHandle& grid, float threshold, double voxelSize) {
  return static_cast<double>(api().voxelsBelow(*grid, threshold)) * voxelSize * voxelSize * voxelSize;
}

/// Lattice points (i0..i1, j, k) in index space, a run along x: the unit the exact
/// confirmation works in, since the points of one run share the ray of their location.
struct Run {
  int j, k, i0, i1;
  auto operator<=>(const Run&) const = default;
};

std::uint64_t pointCount(const std::vector<Run>& runs) {
  std::uint64_t n = 0;
  for (const Run& r : runs) n += static_cast<std::uint64_t>(r.i1 - r.i0 + 1);
  return n;
}

/// The voxels (and the voxels of tiles) of `grid` whose value is below `threshold`, as
/// runs ordered by row (j, k).
std::vector<Run> runsBelow(const GridHandle& grid, float threshold) {
  std::vector<Run> runs;
  api().forEachBelow(
      *grid, threshold,
      [](void* context, const int* lo, const int* hi) {
        auto& out = *static_cast<std::vector<Run>*>(context);
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int k = lo[2]; k <= hi[2]; ++k) out.push_back({j, k, lo[0], hi[0]});
      },
      &runs);
  std::sort(runs.begin(), runs.end());
  return runs;
}

/// Runs the exact test over the flagged points `runs`, one row (j, k) at a time:
/// confirmRow(y, z, xs) returns how many of the points (xs[n], y, z) it confirms.
template <class ConfirmRow>
ExactConfirmation confirm(const std::vector<Run>& runs, Vec3 origin, double h, ConfirmRow&& confirmRow) {
  const auto start = std::chrono::steady_clock::now();
  ExactConfirmation c;
  c.ran = true;
  c.flaggedVoxels = pointCount(runs);
  std::vector<double> xs;
  for (size_t r = 0; r < runs.size();) {
    const int j = runs[r].j, k = runs[r].k;
    xs.clear();
    for (; r < runs.size() && runs[r].j == j && runs[r].k == k; ++r)
      for (int i = runs[r].i0; i <= runs[r].i1; ++i) xs.push_back(origin.x + h * static_cast<double>(i));
    c.confirmedVoxels += confirmRow(origin.y + h * static_cast<double>(j), origin.z + h * static_cast<double>(k),
                                    std::span<const double>(xs));
  }
  c.confirmedVolume = static_cast<double>(c.confirmedVoxels) * h * h * h;
  c.seconds = secondsSince(start);
  return c;
}

/// Exact point locators of meshes, each made when first asked for: most checks confirm
/// nothing, and binning a mesh's faces is then time and memory for nothing.
class Locators {
 public:
  explicit Locators(const std::vector<TriMesh>& meshes) : meshes_(meshes), locators_(meshes.size()) {}
  const PointLocator& operator[](size_t i) {
    if (!locators_[i]) locators_[i] = std::make_unique<PointLocator>(meshes_[i]);
    return *locators_[i];
  }

 private:
  const std::vector<TriMesh>& meshes_;
  std::vector<std::unique_ptr<PointLocator>> locators_;
};

/// The places of the points (xs[n], y, z) against one surface; the signed crossings of
/// the whole line into `lineCrossings` when given.
std::vector<PointPlace> locateAll(const PointLocator& locator, double y, double z, std::span<const double> xs,
                                  int* lineCrossings = nullptr) {
  std::vector<PointPlace> places(xs.size());
  const int crossings = locator.locateRow(y, z, xs, places);
  if (lineCrossings) *lineCrossings = crossings;
  return places;
}

/// Lattice points (the level sets' voxel centres) reached from outside a part by a
/// 6-connected flood fill through points farther than h/2 from every face. A 6-step
/// (length h) that crosses a closed surface has an end within h/2 of it, so nothing
/// inside a closed part is reached; through a hole wider than about a voxel the fill
/// gets in. Returns the reached points that the level set holds inside (φ < 0), in
/// index space; false when the part's box holds too many lattice points to fill (the
/// test is then not run).
bool leakedPoints(const TriMesh& mesh, const Box& box, Vec3 origin, double h, const GridHandle& grid,
                  std::vector<Run>* leaked) {
  std::array<long, 3> lo{}, dim{};
  double cells = 1;
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<long>(std::floor((box.lo[k] - origin[k]) / h)) - 2;
    const long hi = static_cast<long>(std::ceil((box.hi[k] - origin[k]) / h)) + 2;
    dim[k] = hi - lo[k] + 1;
    cells *= static_cast<double>(dim[k]);
  }
  if (cells > 5e8) return false;
  const size_t nx = dim[0], ny = dim[1], nz = dim[2];
  auto at = [&](size_t i, size_t j, size_t k) { return (i * ny + j) * nz + k; };
  enum : std::uint8_t { kFree = 0, kWall = 1, kReached = 2 };
  std::vector<std::uint8_t> state(nx * ny * nz, kFree);
  const double reach = 0.5 * h * (1 + 1e-9), reach2 = reach * reach;
  for (const Triangle& t : mesh.faces) {
    const Vec3 a = mesh.points[t[0]], b = mesh.points[t[1]], c = mesh.points[t[2]];
    std::array<long, 3> from{}, to{};
    for (int k = 0; k < 3; ++k) {
      const double mn = std::min({a[k], b[k], c[k]}) - reach, mx = std::max({a[k], b[k], c[k]}) + reach;
      from[k] = std::max(0L, static_cast<long>(std::ceil((mn - origin[k]) / h)) - lo[k]);
      to[k] = std::min(dim[k] - 1, static_cast<long>(std::floor((mx - origin[k]) / h)) - lo[k]);
    }
    for (long i = from[0]; i <= to[0]; ++i) {
      for (long j = from[1]; j <= to[1]; ++j) {
        for (long k = from[2]; k <= to[2]; ++k) {
          const Vec3 p{origin.x + h * static_cast<double>(lo[0] + i), origin.y + h * static_cast<double>(lo[1] + j),
                       origin.z + h * static_cast<double>(lo[2] + k)};
          std::uint8_t& s = state[at(i, j, k)];
          if (s == kFree && squaredNorm(p - closestPointOnTriangle(p, a, b, c)) <= reach2) s = kWall;
        }
      }
    }
  }
  std::vector<size_t> stack;
  auto push = [&](size_t i, size_t j, size_t k) {
    std::uint8_t& s = state[at(i, j, k)];
    if (s == kFree) {
      s = kReached;
      stack.push_back(at(i, j, k));
    }
  };
  for (size_t i = 0; i < nx; ++i) {
    for (size_t j = 0; j < ny; ++j) {
      for (size_t k = 0; k < nz; ++k) {
        if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) push(i, j, k);
      }
    }
  }
  while (!stack.empty()) {
    const size_t n = stack.back();
    stack.pop_back();
    const size_t k = n % nz, j = (n / nz) % ny, i = n / (nz * ny);
    if (i > 0) push(i - 1, j, k);
    if (i + 1 < nx) push(i + 1, j, k);
    if (j > 0) push(i, j - 1, k);
    if (j + 1 < ny) push(i, j + 1, k);
    if (k > 0) push(i, j, k - 1);
    if (k + 1 < nz) push(i, j, k + 1);
  }
  // The level set's inside, voxels and tiles alike, against the fill.
  struct Collect {
    std::vector<Run>& leaked;
    const std::array<long, 3>& lo;
    const std::array<long, 3>& dim;
    const std::vector<std::uint8_t>& state;
    size_t ny, nz;
  } collect{*leaked, lo, dim, state, ny, nz};
  leaked->clear();
  api().forEachBelow(
      *grid, 0.0f,
      [](void* context, const int* boxLo, const int* boxHi) {
        Collect& c = *static_cast<Collect*>(context);
        long from[3], to[3];
        for (int k = 0; k < 3; ++k) {
          from[k] = std::max<long>(boxLo[k], c.lo[k]);
          to[k] = std::min<long>(boxHi[k], c.lo[k] + c.dim[k] - 1);
        }
        for (long j = from[1]; j <= to[1]; ++j)
          for (long k = from[2]; k <= to[2]; ++k)
            for (long i = from[0]; i <= to[0]; ++i) {
              if (c.state[((i - c.lo[0]) * c.ny + (j - c.lo[1])) * c.nz + (k - c.lo[2])] != kReached) continue;
              const int ii = static_cast<int>(i), jj = static_cast<int>(j), kk = static_cast<int>(k);
              if (!c.leaked.empty() && c.leaked.back().j == jj && c.leaked.back().k == kk &&
                  c.leaked.back().i1 + 1 == ii)
                ++c.leaked.back().i1;
              else
                c.leaked.push_back({jj, kk, ii, ii});
            }
      },
      &collect);
  std::sort(leaked->begin(), leaked->end());
  return true;
}

/// A face by the exact coordinates of its corners, rotated to start at the
/// lexicographically smallest; `reversed` tells whether the other two then run backwards.
struct FaceKey {
  std::array<double, 9> c;
  bool operator==(const FaceKey&) const = default;
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double v : k.c) {
      h ^= std::bit_cast<std::uint64_t>(v);
      h *= 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<size_t>(h);
  }
};

bool lexLess(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

FaceKey faceKey(const TriMesh& mesh, Index face, bool* reversed) {
  std::array<Vec3, 3> p;
  for (int k = 0; k < 3; ++k) {
    p[k] = mesh.points[mesh.faces[face][k]];
    p[k] = {p[k].x + 0.0, p[k].y + 0.0, p[k].z + 0.0};  // -0 as +0
  }
  int m = 0;
  if (lexLess(p[1], p[m])) m = 1;
  if (lexLess(p[2], p[m])) m = 2;
  const Vec3 a = p[m], b = p[(m + 1) % 3], c = p[(m + 2) % 3];
  *reversed = lexLess(c, b);
  const Vec3& lo = *reversed ? c : b;
  const Vec3& hi = *reversed ? b : c;
  return {{a.x, a.y, a.z, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z}};
}

FaceVerdict checkFaces(const TriMesh& input, const std::vector<TriMesh>& parts) {
  FaceVerdict v;
  v.inputFaces = input.numFaces();
  struct InputEntry {
    Index face;
    bool reversed;
  };
  std::unordered_map<FaceKey, InputEntry, FaceKeyHash> inputFaces;
  inputFaces.reserve(input.faces.size() * 2);
  for (Index f = 0; f < input.numFaces(); ++f) {
    bool reversed = false;
    const FaceKey key = faceKey(input, f, &reversed);
    inputFaces.emplace(key, InputEntry{f, reversed});
  }
  std::vector<Index> holders(input.faces.size(), 0);
  struct CutEntry {
    Index count = 0;
    Index part = kInvalid;
    bool reversed = false;
    bool pairOk = false;  // exactly one reversed copy in another part
  };
  std::unordered_map<FaceKey, CutEntry, FaceKeyHash> cuts;
  for (Index p = 0; p < parts.size(); ++p) {
    const TriMesh& part = parts[p];
    for (Index f = 0; f < part.numFaces(); ++f) {
      bool reversed = false;
      const FaceKey key = faceKey(part, f, &reversed);
      if (auto it = inputFaces.find(key); it != inputFaces.end()) {
        ++holders[it->second.face];
        if (reversed != it->second.reversed) ++v.reversed;
        continue;
      }
      ++v.cutFaces;
      CutEntry& e = cuts[key];
      if (e.count == 0) {
        e.part = p;
        e.reversed = reversed;
      } else if (e.count == 1) {
        e.pairOk = e.part != p && e.reversed != reversed;
      } else {
        e.pairOk = false;
      }
      ++e.count;
    }
  }
  for (Index n : holders) {
    if (n == 0) ++v.missing;
    if (n > 1) ++v.duplicated;
  }
  for (const auto& [key, e] : cuts) {
    if (!(e.count == 2 && e.pairOk)) v.unmatchedCutFaces += e.count;
  }
  v.ok = v.missing == 0 && v.duplicated == 0 && v.reversed == 0 && v.unmatchedCutFaces == 0;
  return v;
}

std::string partName(const VerifyOptions& options, size_t i) {
  if (i < options.partNames.size() && !options.partNames[i].empty()) return options.partNames[i];
  return "part " + std::to_string(i);
}

Box grown(Box b, double by) {
  if (b.empty()) return b;
  b.lo -= Vec3{by, by, by};
  b.hi += Vec3{by, by, by};
  return b;
}

bool overlaps(const Box& a, const Box& b) {
  if (a.empty() || b.empty()) return false;
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

/// A voxel is inside a level set when its value is negative. The voxel tests across parts
/// count voxels inside (or outside) level sets by this sign alone, with no erosion: the
/// exact confirmation takes out the voxels a wrong sign puts in, and without erosion a
/// slab one voxel thick pushed into its neighbour is still seen.
constexpr float kInside = 0.0f;

/// The voxel volume test of a part (verify.h), confirmed when it fails. The level set's
/// volume is no count of voxels to point at, so the exact test goes over every lattice
/// point of the part's box, a lattice line at a time. A line whose crossings do not cancel
/// proves a hole, and the discrepancy stands; otherwise a point counts where the winding
/// number is neither 0 nor 1 (a part inside out, or overlapping itself), and the verdict
/// compares their volume with the tolerance. A closed thin part, whose level set's volume
/// is off by the smeared step levelSetVolume integrates, has neither.
void checkVoxelVolume(Locators& locators, size_t part, const Box& box, Vec3 origin, double h,
                      const openvdb_module::Grid& grid, PartVerdict& v) {
  v.voxelVolume = api().volume(grid);
  v.voxelTolerance = kVoxelVolumeFactor * v.area * h;
  const double error = std::abs(v.voxelVolume - v.exactVolume);
  v.voxelOk = error <= v.voxelTolerance;
  if (v.voxelOk) return;
  std::array<int, 3> lo{}, hi{};
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<int>(std::ceil((box.lo[k] - origin[k]) / h));
    hi[k] = static_cast<int>(std::floor((box.hi[k] - origin[k]) / h));
  }
  std::vector<Run> lattice;
  for (int j = lo[1]; j <= hi[1]; ++j)
    for (int k = lo[2]; k <= hi[2]; ++k)
      if (lo[0] <= hi[0]) lattice.push_back({j, k, lo[0], hi[0]});
  v.voxelVolumeExact = confirm(lattice, origin, h, [&](double y, double z, std::span<const double> xs) {
    int lineCrossings = 0;
    const std::vector<PointPlace> places = locateAll(locators[part], y, z, xs, &lineCrossings);
    if (lineCrossings != 0) {
      ++v.openLines;
      return static_cast<std::uint64_t>(xs.size());
    }
    return static_cast<std::uint64_t>(std::count_if(places.begin(), places.end(), [](const PointPlace& p) {
      return !p.onSurface && p.winding != 0 && p.winding != 1;
    }));
  });
  v.voxelOk = v.openLines == 0 && v.voxelVolumeExact.confirmedVolume <= v.voxelTolerance;
  if (v.voxelOk) return;
  v.failures.push_back(v.name +
                       format(": voxel volume %.9g differs from exact volume %.9g by %.3g "
                              "(tolerance %.3g); ",
                              v.voxelVolume, v.exactVolume, error, v.voxelTolerance) +
                       format("exact point location finds %.0f lattice lines through a hole, and %.0f of %.0f "
                              "lattice points of the part's box on those or where the winding number is neither "
                              "0 nor 1",
                              static_cast<double>(v.openLines), static_cast<double>(v.voxelVolumeExact.confirmedVoxels),
                              static_cast<double>(v.voxelVolumeExact.flaggedVoxels)));
}

/// The leak test of a part (verify.h), confirmed when it fails.
void checkLeak(const TriMesh& mesh, Locators& locators, size_t part, const Box& box, Vec3 origin, double h,
               const GridHandle& grid, PartVerdict& v) {
  std::vector<Run> leaked;
  if (!leakedPoints(mesh, box, origin, h, grid, &leaked)) {
    v.leakedVolume = -1;
    return;
  }
  v.leakedVolume = static_cast<double>(pointCount(leaked)) * h * h * h;
  if (v.leakedVolume <= v.voxelTolerance) return;
  // A leaked voxel counts when its centre is inside the part: the fill got in through a
  // hole. Outside, the level set's sign was wrong.
  v.leakExact = confirm(leaked, origin, h, [&](double y, double z, std::span<const double> xs) {
    const std::vector<PointPlace> places = locateAll(locators[part], y, z, xs);
    return static_cast<std::uint64_t>(
        std::count_if(places.begin(), places.end(), [](const PointPlace& p) { return p.inside(); }));
  });
  if (v.leakExact.confirmedVolume > v.voxelTolerance) {
    v.voxelOk = false;
    v.failures.push_back(v.name + format(": a flood fill from outside reaches %.6g of the level set's inside, "
                                         "%.0f of %.0f voxels confirmed inside the part by exact point location "
                                         "(a hole wider than about a voxel; tolerance %.3g)",
                                         v.leakExact.confirmedVolume, static_cast<double>(v.leakExact.confirmedVoxels),
                                         static_cast<double>(v.leakExact.flaggedVoxels), v.voxelTolerance));
  }
}

/// The per-part tests (verify.h) of `mesh`, its level set made into `grid`.
PartVerdict checkPart(const TriMesh& mesh, const std::string& name, const VerifyOptions& options, Vec3 origin, double h,
                      Locators& locators, size_t part, const Box& box, GridHandle* grid) {
  PartVerdict v;
  v.name = name;
  v.faces = mesh.numFaces();
  if (mesh.faces.empty()) {
    v.failures.push_back(v.name + ": no faces");
    return v;
  }
  if (options.topology) {
    const TopologyReport t = checkTopology(mesh);
    v.topologyChecked = true;
    v.closed = t.closed();
    v.manifold = t.manifold();
    v.oriented = t.oriented();
    v.topologyProblems = t.problems();
    v.topologyOk = t.isClosedSolid();
    if (!v.topologyOk) v.failures.push_back(v.name + ": not a closed solid: " + v.topologyProblems);
  }
  Vec3 vectorArea;
  for (Index f = 0; f < mesh.numFaces(); ++f) vectorArea += faceCross(mesh, f);
  v.area = surfaceArea(mesh);
  v.closure = v.area > 0 ? norm(vectorArea) * 0.5 / v.area : 1.0;
  v.closureOk = v.closure <= kClosureTolerance;
  if (!v.closureOk) {
    v.failures.push_back(v.name + format(": not closed: vector area %.3g × its area %.6g "
                                         "(a hole or flipped faces)",
                                         v.closure, v.area));
  }
  v.exactVolume = signedVolume(mesh);
  v.volumeOk = v.exactVolume > 0;
  if (!v.volumeOk) {
    v.failures.push_back(v.name + format(": exact volume %.9g is not positive (faces flipped?)", v.exactVolume));
  }
  *grid = levelSet(mesh, origin, h);
  checkVoxelVolume(locators, part, box, origin, h, **grid, v);
  checkLeak(mesh, locators, part, box, origin, h, *grid, v);
  return v;
}

/// How many of the flagged voxels the exact test confirmed, for failure messages.
std::string confirmedText(const ExactConfirmation& c) {
  return format("%.0f of %.0f flagged voxels confirmed by exact point location", static_cast<double>(c.confirmedVoxels),
                static_cast<double>(c.flaggedVoxels));
}

/// The pairwise overlap tests, for pairs whose boxes (grown by two voxels) overlap: a sweep in x.
void checkOverlaps(const std::vector<GridHandle>& grids, const std::vector<Box>& boxes, Vec3 origin, double h,
                   Locators& locators, VerifyReport& report) {
  const size_t n = grids.size();
  std::vector<size_t> order;
  for (size_t i = 0; i < n; ++i) {
    if (grids[i]) order.push_back(i);
  }
  std::vector<Box> g(n);
  for (size_t i : order) g[i] = grown(boxes[i], 2 * h);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return g[a].lo.x < g[b].lo.x; });
  report.overlapsOk = true;
  for (size_t s = 0; s < order.size(); ++s) {
    for (size_t t = s + 1; t < order.size() && g[order[t]].lo.x <= g[order[s]].hi.x; ++t) {
      const size_t a = std::min(order[s], order[t]), b = std::max(order[s], order[t]);
      if (!overlaps(g[a], g[b])) continue;
      OverlapVerdict o;
      o.a = static_cast<Index>(a);
      o.b = static_cast<Index>(b);
      const GridHandle both(api().intersection(*grids[a], *grids[b]));
      o.volume = volumeBelow(both, kInside, h);
      o.tolerance = kOverlapFactor * h * std::min(report.parts[a].area, report.parts[b].area);
      if (o.volume > o.tolerance) {
        o.exact = confirm(runsBelow(both, kInside), origin, h, [&](double y, double z, std::span<const double> xs) {
          const std::vector<PointPlace> inA = locateAll(locators[a], y, z, xs), inB = locateAll(locators[b], y, z, xs);
          std::uint64_t count = 0;
          for (size_t i = 0; i < xs.size(); ++i) count += inA[i].inside() && inB[i].inside();
          return count;
        });
        report.exactSeconds += o.exact.seconds;
      }
      o.ok = (o.exact.ran ? o.exact.confirmedVolume : o.volume) <= o.tolerance;
      if (!o.ok) {
        report.overlapsOk = false;
        report.failures.push_back(
            "overlap: " + report.parts[a].name + " and " + report.parts[b].name +
            format(" share a volume of %.6g (tolerance %.3g): ", o.exact.confirmedVolume, o.tolerance) +
            confirmedText(o.exact));
      }
      report.overlaps.push_back(o);
    }
  }
  std::sort(report.overlaps.begin(), report.overlaps.end(),
            [](const OverlapVerdict& x, const OverlapVerdict& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); });
}

/// The missing and extra volume tests: the input's level set against the union of the parts'.
void checkMissing(const TriMesh& input, const std::vector<GridHandle>& grids, const std::vector<Box>& boxes,
                  Vec3 origin, double h, Locators& locators, VerifyReport& report) {
  const GridHandle inputGrid = levelSet(input, origin, h);
  GridHandle all;
  for (const GridHandle& grid : grids) {
    if (grid) all = GridHandle(all ? api().unite(*all, *grid) : api().copy(*grid));
  }
  report.missingTolerance = kMissingFactor * h * surfaceArea(input);
  const GridHandle missing(all ? api().difference(*inputGrid, *all) : api().copy(*inputGrid));
  const GridHandle extra(all ? api().difference(*all, *inputGrid) : nullptr);
  report.missingVolume = volumeBelow(missing, kInside, h);
  report.extraVolume = extra ? volumeBelow(extra, kInside, h) : 0;
  if (report.missingVolume <= report.missingTolerance && report.extraVolume <= report.missingTolerance) {
    report.missingOk = true;
    return;
  }
  // A flagged voxel counts when its centre is inside the input and outside every part
  // (missing), or inside a part and outside the input (extra).
  std::unique_ptr<PointLocator> inputLocator;  // made in the first row, so that its time counts
  auto confirmRow = [&](bool wantMissing, double y, double z, std::span<const double> xs) {
    if (!inputLocator) inputLocator = std::make_unique<PointLocator>(input);
    const std::vector<PointPlace> in = locateAll(*inputLocator, y, z, xs);
    std::vector<char> inSomePart(xs.size(), 0), offEveryPart(xs.size(), 1);
    for (size_t p = 0; p < grids.size(); ++p) {
      const Box& b = boxes[p];
      if (!grids[p] || y < b.lo.y || y > b.hi.y || z < b.lo.z || z > b.hi.z) continue;
      const std::vector<PointPlace> places = locateAll(locators[p], y, z, xs);
      for (size_t i = 0; i < xs.size(); ++i) {
        inSomePart[i] |= places[i].inside();
        offEveryPart[i] &= places[i].outside();
      }
    }
    std::uint64_t count = 0;
    for (size_t i = 0; i < xs.size(); ++i)
      count += wantMissing ? in[i].inside() && offEveryPart[i] : in[i].outside() && inSomePart[i];
    return count;
  };
  if (report.missingVolume > report.missingTolerance) {
    report.missingExact =
        confirm(runsBelow(missing, kInside), origin, h,
                [&](double y, double z, std::span<const double> xs) { return confirmRow(true, y, z, xs); });
    report.exactSeconds += report.missingExact.seconds;
  }
  if (report.extraVolume > report.missingTolerance) {
    report.extraExact =
        confirm(runsBelow(extra, kInside), origin, h,
                [&](double y, double z, std::span<const double> xs) { return confirmRow(false, y, z, xs); });
    report.exactSeconds += report.extraExact.seconds;
  }
  const double missingVolume = report.missingExact.ran ? report.missingExact.confirmedVolume : report.missingVolume;
  const double extraVolume = report.extraExact.ran ? report.extraExact.confirmedVolume : report.extraVolume;
  report.missingOk = missingVolume <= report.missingTolerance && extraVolume <= report.missingTolerance;
  if (missingVolume > report.missingTolerance) {
    report.failures.push_back(format("missing volume: %.6g of the input is in no part (tolerance %.3g): ",
                                     missingVolume, report.missingTolerance) +
                              confirmedText(report.missingExact));
  }
  if (extraVolume > report.missingTolerance) {
    report.failures.push_back(format("extra volume: %.6g of the parts is outside the input (tolerance %.3g): ",
                                     extraVolume, report.missingTolerance) +
                              confirmedText(report.extraExact));
  }
}

void addFaceFailures(const FaceVerdict& f, std::vector<std::string>& failures) {
  if (f.missing) failures.push_back(format("faces: %.0f of %.0f input faces are in no part", f.missing, f.inputFaces));
  if (f.duplicated) failures.push_back(format("faces: %.0f input faces are in more than one part", f.duplicated));
  if (f.reversed) failures.push_back(format("faces: %.0f input faces are held reversed", f.reversed));
  if (f.unmatchedCutFaces) {
    failures.push_back(format("faces: %.0f of %.0f cut faces are not matched by one reversed face in another part",
                              f.unmatchedCutFaces, f.cutFaces));
  }
}

}  // namespace

VerifyReport verifyDecomposition(const TriMesh& input, const std::vector<TriMesh>& parts,
                                 const VerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (input.faces.empty()) throw Error(ErrorCode::InvalidArgument, "verify: the input mesh has no faces");
  const Box inputBox = boundingBox(input);
  double h = options.voxelSize;
  if (h == 0) h = inputBox.diagonal() / 256;
  if (!(h > 0) || !std::isfinite(h)) {
    throw Error(ErrorCode::InvalidArgument, format("verify: voxel size %g is not positive", h));
  }
  VerifyReport report;
  report.voxelSize = h;
  // One lattice for every grid, anchored at the input's low corner, so that level sets
  // of touching parts sample the same points.
  const Vec3 origin = inputBox.lo;

  // Per part.
  const size_t n = parts.size();
  std::vector<GridHandle> grids(n);
  std::vector<Box> boxes(n);
  Locators locators(parts);
  report.parts.resize(n);
  for (size_t i = 0; i < n; ++i) {
    boxes[i] = boundingBox(parts[i]);
    report.parts[i] = checkPart(parts[i], partName(options, i), options, origin, h, locators, i, boxes[i], &grids[i]);
    report.exactSeconds += report.parts[i].voxelVolumeExact.seconds + report.parts[i].leakExact.seconds;
  }
  for (PartVerdict& v : report.parts) {
    v.ok = v.failures.empty();
    report.failures.insert(report.failures.end(), v.failures.begin(), v.failures.end());
  }
  report.partsOk = report.failures.empty();

  // Volume sum.
  report.inputVolume = signedVolume(input);
  for (const PartVerdict& v : report.parts) report.partsVolume += v.exactVolume;
  report.volumeSumError = std::abs(report.partsVolume - report.inputVolume) / std::abs(report.inputVolume);
  report.volumeSumOk = report.volumeSumError <= options.volumeTolerance;
  if (!report.volumeSumOk) {
    report.failures.push_back(
        format("volume sum: the parts hold %.12g, the input %.12g: relative error %.3g "
               "(tolerance %.3g)",
               report.partsVolume, report.inputVolume, report.volumeSumError, options.volumeTolerance));
  }

  checkOverlaps(grids, boxes, origin, h, locators, report);
  checkMissing(input, grids, boxes, origin, h, locators, report);
  report.faces = checkFaces(input, parts);
  addFaceFailures(report.faces, report.failures);

  report.seconds = secondsSince(start);
  return report;
}

}  // namespace sealdec
