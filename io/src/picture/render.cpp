// A z-buffer rasterizer for pictures of closed parts (see render.h). One thread, fixed
// iteration order, strict depth comparisons: the pixels depend on the input alone.

#include "sealdec/render.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>

#include "picture/font.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"

namespace sealdec {

const char* toString(RenderView view) {
  switch (view) {
    case RenderView::Iso:
      return "iso";
    case RenderView::Front:
      return "front";
    case RenderView::Top:
      return "top";
    case RenderView::Side:
      return "side";
  }
  return "iso";
}

const char* toString(Shading shading) { return shading == Shading::Flat ? "flat" : "smooth"; }

std::vector<RenderView> parseRenderViews(std::string_view list) {
  std::vector<RenderView> views;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string_view name = list.substr(start, end - start);
    if (name == "iso")
      views.push_back(RenderView::Iso);
    else if (name == "front")
      views.push_back(RenderView::Front);
    else if (name == "top")
      views.push_back(RenderView::Top);
    else if (name == "side")
      views.push_back(RenderView::Side);
    else
      throw Error(ErrorCode::InvalidArgument, "unknown view '" + std::string(name) +
                                                  "' (expected a comma-separated list of iso, front, top, side)");
    start = end + 1;
  }
  return views;
}

namespace {

Rgb hsv(double hueDegrees, double s, double v) {
  const double h = std::fmod(hueDegrees, 360.0) / 60.0;
  const double c = v * s;
  const double x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c;
      g = x;
      break;
    case 1:
      r = x;
      g = c;
      break;
    case 2:
      g = c;
      b = x;
      break;
    case 3:
      g = x;
      b = c;
      break;
    case 4:
      r = x;
      b = c;
      break;
    default:
      r = c;
      b = x;
      break;
  }
  const double m = v - c;
  auto byte = [](double t) { return static_cast<std::uint8_t>(std::lround(std::clamp(t, 0.0, 1.0) * 255)); };
  return {byte(r + m), byte(g + m), byte(b + m)};
}

std::array<Rgb, 24> makePalette() {
  // Consecutive entries far apart in hue, so that a greedy colouring, which takes the first
  // free entry, gives neighbours clearly different colours.
  constexpr std::array<double, 12> hues{0, 120, 240, 60, 180, 300, 30, 150, 270, 90, 210, 330};
  std::array<Rgb, 24> palette{};
  for (std::size_t i = 0; i < 12; ++i) palette[i] = hsv(hues[i] + 5, 0.78, 0.92);
  for (std::size_t i = 0; i < 12; ++i) palette[12 + i] = hsv(hues[i] + 20, 0.5, 0.96);
  return palette;
}

const std::array<Rgb, 24> kPalette = makePalette();

/// The bits of a position, with −0 folded into +0: equal keys mean identical points.
using PointKey = std::array<std::uint64_t, 3>;
PointKey keyOf(Vec3 p) {
  auto bits = [](double d) { return std::bit_cast<std::uint64_t>(d == 0 ? 0.0 : d); };
  return {bits(p.x), bits(p.y), bits(p.z)};
}

/// Global point ids shared by all parts: ids[part][vertex].
std::vector<std::vector<Index>> sharedPointIds(std::span<const TriMesh> parts) {
  struct Entry {
    PointKey key;
    Index part, vertex;
  };
  std::vector<Entry> entries;
  for (Index p = 0; p < parts.size(); ++p)
    for (Index v = 0; v < parts[p].numVertices(); ++v) entries.push_back({keyOf(parts[p].points[v]), p, v});
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key < b.key : (a.part != b.part ? a.part < b.part : a.vertex < b.vertex);
  });
  std::vector<std::vector<Index>> ids(parts.size());
  for (Index p = 0; p < parts.size(); ++p) ids[p].assign(parts[p].numVertices(), kInvalid);
  Index next = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i > 0 && entries[i].key != entries[i - 1].key) ++next;
    ids[entries[i].part][entries[i].vertex] = next;
  }
  return ids;
}

struct Frame {
  Vec3 right, up, toViewer;
};

Frame frameOf(RenderView view) {
  Vec3 w, up0{0, 0, 1};
  switch (view) {
    case RenderView::Iso:
      w = normalized(Vec3{1, -1, 1});
      break;
    case RenderView::Front:
      w = {0, -1, 0};
      break;
    case RenderView::Side:
      w = {1, 0, 0};
      break;
    case RenderView::Top:
      w = {0, 0, 1};
      up0 = {0, 1, 0};
      break;
  }
  const Vec3 r = normalized(cross(up0, w));
  return {r, cross(w, r), w};
}

class Canvas {
 public:
  Canvas(int width, int height, Rgb background)
      : width_(width),
        height_(height),
        depth_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
               -std::numeric_limits<double>::infinity()) {
    result.image.width = width;
    result.image.height = height;
    result.image.rgb.resize(3 * depth_.size());
    for (std::size_t i = 0; i < depth_.size(); ++i) {
      result.image.rgb[3 * i] = background.r;
      result.image.rgb[3 * i + 1] = background.g;
      result.image.rgb[3 * i + 2] = background.b;
    }
    result.partAt.assign(depth_.size(), -1);
  }

  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  double& depth(int x, int y) { return depth_[index(x, y)]; }
  void set(int x, int y, Rgb c, std::int32_t part) {
    const std::size_t i = index(x, y);
    result.image.rgb[3 * i] = c.r;
    result.image.rgb[3 * i + 1] = c.g;
    result.image.rgb[3 * i + 2] = c.b;
    result.partAt[i] = part;
  }
  int width() const { return width_; }
  int height() const { return height_; }

  void text(int x0, int y0, int scale, std::string_view s, Rgb colour) {
    for (char c : s) {
      if (const Glyph* g = glyphOf(c))
        for (int row = 0; row < 7; ++row)
          for (int col = 0; col < 5; ++col)
            if (g->rows[static_cast<std::size_t>(row)][col] == '#')
              for (int dy = 0; dy < scale; ++dy)
                for (int dx = 0; dx < scale; ++dx) {
                  const int x = x0 + col * scale + dx, y = y0 + row * scale + dy;
                  if (x >= 0 && y >= 0 && x < width_ && y < height_) set(x, y, colour, -1);
                }
      x0 += 6 * scale;
    }
  }

  RenderResult result;

 private:
  int width_, height_;
  std::vector<double> depth_;
};

/// Per-part data that does not depend on the view.
struct PartData {
  std::vector<Vec3> faceNormal;                   ///< unit
  std::vector<std::array<Vec3, 3>> cornerNormal;  ///< unit, smooth shading
  std::vector<std::array<Index, 2>> seams;        ///< vertex pairs of edges drawn as lines
  Vec3 offset;                                    ///< explode translation
};

std::vector<std::array<Vec3, 3>> smoothCornerNormals(const TriMesh& mesh, const std::vector<Vec3>& faceNormal) {
  // Faces around each vertex, then per corner the area-weighted mean of the normals of the
  // faces around its vertex that lie within 40° of the corner's face.
  std::vector<Index> start(mesh.numVertices() + 1, 0);
  for (const Triangle& t : mesh.faces)
    for (Index v : t) ++start[v + 1];
  for (std::size_t v = 0; v < mesh.numVertices(); ++v) start[v + 1] += start[v];
  std::vector<Index> around(start.back());
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < mesh.numFaces(); ++f)
    for (Index v : mesh.faces[f]) around[fill[v]++] = f;
  const double creaseCos = std::cos(40.0 * 3.14159265358979323846 / 180.0);
  std::vector<std::array<Vec3, 3>> corners(mesh.numFaces());
  for (Index f = 0; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Index v = mesh.faces[f][static_cast<std::size_t>(k)];
      Vec3 sum;
      for (Index i = start[v]; i < start[v + 1]; ++i) {
        const Index g = around[i];
        if (dot(faceNormal[g], faceNormal[f]) >= creaseCos) sum += faceCross(mesh, g);
      }
      const Vec3 n = normalized(sum);
      corners[f][static_cast<std::size_t>(k)] = squaredNorm(n) > 0 ? n : faceNormal[f];
    }
  return corners;
}

/// The edges where a part's cut faces (faces another part also has, as the same three
/// points) meet its surface faces, or meet cut faces shared with a different part.
std::vector<std::vector<std::array<Index, 2>>> seamEdges(std::span<const TriMesh> parts,
                                                         const std::vector<std::vector<Index>>& ids) {
  struct FaceEntry {
    std::array<Index, 3> key;
    Index part, face;
  };
  std::vector<FaceEntry> faces;
  for (Index p = 0; p < parts.size(); ++p)
    for (Index f = 0; f < parts[p].numFaces(); ++f) {
      std::array<Index, 3> key{};
      for (int k = 0; k < 3; ++k)
        key[static_cast<std::size_t>(k)] = ids[p][parts[p].faces[f][static_cast<std::size_t>(k)]];
      std::sort(key.begin(), key.end());
      faces.push_back({key, p, f});
    }
  std::sort(faces.begin(), faces.end(), [](const FaceEntry& a, const FaceEntry& b) {
    return a.key != b.key ? a.key < b.key : (a.part != b.part ? a.part < b.part : a.face < b.face);
  });
  // other[p][f]: the part that shares face f of part p, or kInvalid for a surface face.
  std::vector<std::vector<Index>> other(parts.size());
  for (Index p = 0; p < parts.size(); ++p) other[p].assign(parts[p].numFaces(), kInvalid);
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = i; b < j; ++b)
        if (faces[a].part != faces[b].part) other[faces[a].part][faces[a].face] = faces[b].part;
    i = j;
  }
  std::vector<std::vector<std::array<Index, 2>>> seams(parts.size());
  for (Index p = 0; p < parts.size(); ++p) {
    std::map<std::array<Index, 2>, std::array<Index, 2>> edgeFaces;  // edge → up to two faces
    const TriMesh& m = parts[p];
    for (Index f = 0; f < m.numFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        Index a = m.faces[f][static_cast<std::size_t>(k)], b = m.faces[f][static_cast<std::size_t>((k + 1) % 3)];
        if (a > b) std::swap(a, b);
        auto [it, fresh] = edgeFaces.try_emplace({a, b}, std::array<Index, 2>{f, kInvalid});
        if (!fresh) it->second[1] = f;
      }
    for (const auto& [edge, fs] : edgeFaces) {
      if (fs[1] == kInvalid) continue;
      if (other[p][fs[0]] != other[p][fs[1]]) seams[p].push_back(edge);
    }
  }
  return seams;
}

}  // namespace

std::span<const Rgb> renderPalette() { return kPalette; }

std::vector<std::vector<Index>> partAdjacency(std::span<const TriMesh> parts) {
  const std::vector<std::vector<Index>> ids = sharedPointIds(parts);
  Index points = 0;
  for (const auto& v : ids)
    for (Index id : v) points = std::max(points, id + 1);
  std::vector<std::vector<Index>> partsAt(points);
  for (Index p = 0; p < parts.size(); ++p)
    for (Index id : ids[p])
      if (partsAt[id].empty() || partsAt[id].back() != p) partsAt[id].push_back(p);
  std::vector<std::vector<Index>> adjacency(parts.size());
  for (const auto& at : partsAt)
    for (Index a : at)
      for (Index b : at)
        if (a != b) adjacency[a].push_back(b);
  for (auto& n : adjacency) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return adjacency;
}

std::vector<int> partColourIndices(std::span<const TriMesh> parts) {
  const std::vector<std::vector<Index>> adjacency = partAdjacency(parts);
  std::vector<Index> order(parts.size());
  for (Index p = 0; p < parts.size(); ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(),
                   [&](Index a, Index b) { return adjacency[a].size() > adjacency[b].size(); });
  const std::size_t n = kPalette.size();
  std::vector<double> hue(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double r = kPalette[c].r, g = kPalette[c].g, b = kPalette[c].b;
    hue[c] = std::atan2(std::sqrt(3.0) * (g - b), 2 * r - g - b) * 180 / 3.14159265358979323846;
  }
  std::vector<int> colour(parts.size(), -1);
  std::vector<int> usedAnywhere(n, 0);
  for (Index p : order) {
    std::vector<int> usedNearby(n, 0);
    for (Index q : adjacency[p])
      if (colour[q] >= 0) ++usedNearby[static_cast<std::size_t>(colour[q])];
    // Lexicographic: fewest neighbours with it, fewest parts with it, at least 60° in hue
    // from every neighbour's colour, lowest palette index (the palette's order is spread).
    std::size_t best = 0;
    bool bestFar = false;
    for (std::size_t c = 0; c < n; ++c) {
      bool far = true;
      for (Index q : adjacency[p])
        if (colour[q] >= 0 && std::fabs(std::remainder(hue[c] - hue[static_cast<std::size_t>(colour[q])], 360.0)) < 60)
          far = false;
      const bool better =
          c > 0 && (usedNearby[c] < usedNearby[best] || (usedNearby[c] == usedNearby[best] &&
                                                         (usedAnywhere[c] < usedAnywhere[best] ||
                                                          (usedAnywhere[c] == usedAnywhere[best] && far && !bestFar))));
      if (c == 0 || better) {
        best = c;
        bestFar = far;
      }
    }
    colour[p] = static_cast<int>(best);
    ++usedAnywhere[best];
  }
  return colour;
}

Vec3 solidCentroid(const TriMesh& mesh) {
  const Box box = boundingBox(mesh);
  if (box.empty()) return {};
  const Vec3 ref = (box.lo + box.hi) * 0.5;
  double volume = 0, area = 0;
  Vec3 moment, areaMoment;
  for (Index f = 0; f < mesh.numFaces(); ++f) {
    const Vec3 a = mesh.points[mesh.faces[f][0]], b = mesh.points[mesh.faces[f][1]], c = mesh.points[mesh.faces[f][2]];
    const double v = tetVolume(ref, a, b, c);
    volume += v;
    moment += (ref + a + b + c) * (v / 4);
    const double s = faceArea(mesh, f);
    area += s;
    areaMoment += (a + b + c) * (s / 3);
  }
  if (std::fabs(volume) > 1e-12 * std::pow(box.diagonal(), 3)) return moment / volume;
  return area > 0 ? areaMoment / area : ref;
}

namespace {

void checkRenderOptions(std::span<const TriMesh> parts, const RenderOptions& options) {
  const int W = options.width, H = options.height;
  if (W < 16 || H < 16 || W > 8192 || H > 8192)
    throw Error(ErrorCode::InvalidArgument, "image size must lie between 16x16 and 8192x8192");
  if (options.views.empty()) throw Error(ErrorCode::InvalidArgument, "no views to render");
  if (!(options.explode >= 0) || !std::isfinite(options.explode))
    throw Error(ErrorCode::InvalidArgument, "the explode factor must be a finite number >= 0");
  if (parts.empty()) throw Error(ErrorCode::InvalidArgument, "no parts to render");
  if (!options.colours.empty() && options.colours.size() != parts.size())
    throw Error(ErrorCode::InvalidArgument, "one colour per part, or none");
  for (int c : options.colours)
    if (c < 0 || c >= static_cast<int>(renderPalette().size()))
      throw Error(ErrorCode::InvalidArgument, "a colour outside the palette");
}

/// Normals, seams and explode offsets of every part: away from `explodeCentre` when given,
/// else from the parts' volume-weighted centroid (their plain mean when they hold no volume).
std::vector<PartData> partData(std::span<const TriMesh> parts, const RenderOptions& options,
                               std::optional<Vec3> explodeCentre) {
  const std::vector<std::vector<Index>> ids = sharedPointIds(parts);
  const std::vector<std::vector<std::array<Index, 2>>> seams =
      options.edges ? seamEdges(parts, ids) : std::vector<std::vector<std::array<Index, 2>>>(parts.size());
  std::vector<Vec3> centroid(parts.size());
  std::vector<double> volume(parts.size());
  Vec3 weighted;
  double totalVolume = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    centroid[p] = solidCentroid(parts[p]);
    volume[p] = std::fabs(signedVolume(parts[p]));
    weighted += centroid[p] * volume[p];
    totalVolume += volume[p];
  }
  Vec3 centre;
  if (explodeCentre)
    centre = *explodeCentre;
  else if (totalVolume > 0)
    centre = weighted / totalVolume;
  else {
    for (const Vec3& c : centroid) centre += c;
    centre = centre / static_cast<double>(parts.size());
  }
  std::vector<PartData> data(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const TriMesh& m = parts[p];
    data[p].faceNormal.resize(m.numFaces());
    for (Index f = 0; f < m.numFaces(); ++f) data[p].faceNormal[f] = faceNormal(m, f);
    if (options.shading == Shading::Smooth) data[p].cornerNormal = smoothCornerNormals(m, data[p].faceNormal);
    data[p].seams = seams[p];
    data[p].offset = (centroid[p] - centre) * options.explode;
  }
  return data;
}

struct ScreenPoint {
  double x, y, z;
};

/// One view in its tile of the image: pixels [tx0, tx1) × [ty0, ty1), the exploded parts'
/// projection fitted below the label with a margin.
struct Tile {
  Frame frame;
  int tx0 = 0, tx1 = 0, ty0 = 0, ty1 = 0;
  double scale = 1, cx = 0, cy = 0, mx = 0, my = 0;
  Vec3 light;  ///< towards the light, in world coordinates

  ScreenPoint project(Vec3 q) const {
    return {cx + (dot(q, frame.right) - mx) * scale, cy - (dot(q, frame.up) - my) * scale, dot(q, frame.toViewer)};
  }
  double brightness(Vec3 n) const { return 0.32 + 0.68 * std::max(0.0, dot(normalized(n), light)); }
};

Tile fitTile(std::span<const TriMesh> parts, const std::vector<PartData>& data, RenderView view, int v, int cols,
             int rows, int labelHeight, const RenderOptions& options) {
  const int W = options.width, H = options.height;
  Tile tile;
  tile.frame = frameOf(view);
  const Frame& frame = tile.frame;
  tile.tx0 = (v % cols) * W / cols;
  tile.tx1 = (v % cols + 1) * W / cols;
  tile.ty0 = (v / cols) * H / rows;
  tile.ty1 = (v / cols + 1) * H / rows;
  double lox = std::numeric_limits<double>::infinity(), hix = -lox, loy = lox, hiy = -lox;
  for (std::size_t p = 0; p < parts.size(); ++p)
    for (const Vec3& q : parts[p].points) {
      const Vec3 s = q + data[p].offset;
      const double x = dot(s, frame.right), y = dot(s, frame.up);
      lox = std::min(lox, x);
      hix = std::max(hix, x);
      loy = std::min(loy, y);
      hiy = std::max(hiy, y);
    }
  const int tx0 = tile.tx0, tx1 = tile.tx1, ty0 = tile.ty0, ty1 = tile.ty1;
  const double margin = 0.05 * std::min(tx1 - tx0, ty1 - ty0);
  const double availW = (tx1 - tx0) - 2 * margin, availH = (ty1 - ty0 - labelHeight) - 2 * margin;
  const double spanX = std::max(hix - lox, 1e-300), spanY = std::max(hiy - loy, 1e-300);
  tile.scale = std::max(std::min(availW / spanX, availH / spanY), 1e-300);
  tile.cx = 0.5 * (tx0 + tx1);
  tile.cy = ty0 + labelHeight + 0.5 * (ty1 - ty0 - labelHeight);
  tile.mx = 0.5 * (lox + hix);
  tile.my = 0.5 * (loy + hiy);
  const Vec3 lightCamera = normalized(Vec3{-0.35, 0.55, 0.76});
  tile.light = frame.right * lightCamera.x + frame.up * lightCamera.y + frame.toViewer * lightCamera.z;
  return tile;
}

/// The faces of part p facing the viewer, z-buffered and shaded.
void drawFaces(Canvas& canvas, const Tile& tile, const TriMesh& m, const PartData& data,
               const std::vector<ScreenPoint>& screen, std::size_t p, const RenderOptions& options) {
  const Rgb base = canvas.result.partColours[p];
  for (Index f = 0; f < m.numFaces(); ++f) {
    const Vec3 n = data.faceNormal[f];
    if (dot(n, tile.frame.toViewer) <= 0) continue;  // facing away
    const ScreenPoint a = screen[m.faces[f][0]], b = screen[m.faces[f][1]], c = screen[m.faces[f][2]];
    // Counter-clockwise seen from the viewer is clockwise in y-down pixels: area < 0.
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(area < 0)) continue;
    const int x0 = std::max(tile.tx0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(tile.tx1 - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(tile.ty0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(tile.ty1 - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    const double flat = tile.brightness(n);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        // Barycentric weights, all >= 0 inside (area is negative).
        const double wa = ((c.x - b.x) * (py - b.y) - (c.y - b.y) * (px - b.x)) / area;
        const double wb = ((a.x - c.x) * (py - c.y) - (a.y - c.y) * (px - c.x)) / area;
        const double wc = 1 - wa - wb;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        const double z = wa * a.z + wb * b.z + wc * c.z;
        double& depth = canvas.depth(x, y);
        if (!(z > depth)) continue;
        depth = z;
        double s = flat;
        if (options.shading == Shading::Smooth) {
          const auto& cn = data.cornerNormal[f];
          s = tile.brightness(cn[0] * wa + cn[1] * wb + cn[2] * wc);
        }
        auto shade = [s](std::uint8_t channel) {
          return static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * channel));
        };
        canvas.set(x, y, {shade(base.r), shade(base.g), shade(base.b)}, static_cast<std::int32_t>(p));
      }
  }
}

/// Seams: thin dark lines, drawn where they are not hidden by a nearer surface.
void drawSeams(Canvas& canvas, const Tile& tile, const PartData& data, const std::vector<ScreenPoint>& screen,
               int lineWidth) {
  const double bias = 2.0 / tile.scale;
  const Rgb ink{40, 40, 40};
  for (const auto& e : data.seams) {
    const ScreenPoint a = screen[e[0]], b = screen[e[1]];
    const int steps =
        std::max(1, static_cast<int>(std::ceil(2 * std::max(std::fabs(b.x - a.x), std::fabs(b.y - a.y)))));
    for (int i = 0; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y), z = a.z + t * (b.z - a.z);
      const int ix0 = static_cast<int>(std::floor(x - 0.5 * (lineWidth - 1)));
      const int iy0 = static_cast<int>(std::floor(y - 0.5 * (lineWidth - 1)));
      for (int iy = iy0; iy < iy0 + lineWidth; ++iy)
        for (int ix = ix0; ix < ix0 + lineWidth; ++ix) {
          if (ix < tile.tx0 || iy < tile.ty0 || ix >= tile.tx1 || iy >= tile.ty1) continue;
          if (z + bias < canvas.depth(ix, iy)) continue;
          canvas.set(ix, iy, ink, -1);
        }
    }
  }
}

}  // namespace

RenderResult renderParts(std::span<const TriMesh> parts, const RenderOptions& options,
                         std::optional<Vec3> explodeCentre) {
  checkRenderOptions(parts, options);
  const int W = options.width, H = options.height;
  const std::vector<int> colourIndex = options.colours.empty() ? partColourIndices(parts) : options.colours;
  const std::vector<PartData> data = partData(parts, options, explodeCentre);

  Canvas canvas(W, H, options.background);
  canvas.result.partColours.resize(parts.size());
  for (std::size_t p = 0; p < parts.size(); ++p)
    canvas.result.partColours[p] = kPalette[static_cast<std::size_t>(colourIndex[p])];

  const int views = static_cast<int>(options.views.size());
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(views))));
  const int rows = (views + cols - 1) / cols;
  const int textScale = std::max(1, std::min(W / cols, H / rows) / 200);
  const int labelHeight = options.labels ? 7 * textScale + 6 * textScale : 0;
  const int lineWidth = std::max(1, std::min(W / cols, H / rows) / 450);

  for (int v = 0; v < views; ++v) {
    const RenderView view = options.views[static_cast<std::size_t>(v)];
    const Tile tile = fitTile(parts, data, view, v, cols, rows, labelHeight, options);
    for (std::size_t p = 0; p < parts.size(); ++p) {
      const TriMesh& m = parts[p];
      std::vector<ScreenPoint> screen(m.numVertices());
      for (Index i = 0; i < m.numVertices(); ++i) screen[i] = tile.project(m.points[i] + data[p].offset);
      drawFaces(canvas, tile, m, data[p], screen, p, options);
      drawSeams(canvas, tile, data[p], screen, lineWidth);
    }
    if (options.labels) {
      char label[64];
      std::string noun = options.noun;
      if (parts.size() == 1 && noun.ends_with('s')) noun.pop_back();
      std::snprintf(label, sizeof label, "%s  %zu %s", toString(view), parts.size(), noun.c_str());
      canvas.text(tile.tx0 + 3 * textScale, tile.ty0 + 3 * textScale, textScale, label, {0, 0, 0});
    }
  }
  return std::move(canvas.result);
}

RenderResult renderDecomposition(const Decomposition& decomposition, const TriMesh& input,
                                 const RenderOptions& options) {
  std::vector<TriMesh> meshes;
  meshes.reserve(decomposition.parts.size());
  for (const Part& part : decomposition.parts) meshes.push_back(part.mesh);
  return renderParts(meshes, options, solidCentroid(input));
}

}  // namespace sealdec
