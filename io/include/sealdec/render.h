#pragma once
/// @file render.h
/// @brief A small software rasterizer for pictures of a decomposition: every part in its
/// own colour, optionally pulled apart (an exploded view), seen from one or more fixed
/// directions tiled into one RGB image in memory. No GPU, no window, no file I/O, one
/// thread: the same parts and options give the same pixels on every run.
///
/// Conventions: z is up. Views are orthographic. "front" looks along +y (from −y),
/// "side" along −x (from +x), "top" along −z (from above) and "iso" along (−1, 1, −1)
/// (from the +x, −y, +z octant). Faces are culled when they face away from the viewer,
/// which is exact for closed, outward-oriented parts.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/mesh.h"

namespace sealdec {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 × width × height

  Rgb at(int x, int y) const {
    const std::size_t i =
        3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

enum class RenderView { Iso, Front, Top, Side };
const char* toString(RenderView view);  ///< "iso", "front", "top", "side"
/// Parses a comma-separated list such as "iso,front,top,side".
/// @throw Error(InvalidArgument) for an empty list or an unknown name.
std::vector<RenderView> parseRenderViews(std::string_view list);

enum class Shading {
  Flat,    ///< one normal per face
  Smooth,  ///< per-corner normals averaged over the faces within 40° (creases stay sharp)
};
const char* toString(Shading shading);  ///< "flat", "smooth"

struct RenderOptions {
  int width = 1200, height = 900;                  ///< of the whole image, in pixels (each in [16, 8192])
  std::vector<RenderView> views{RenderView::Iso};  ///< tiled in a near-square grid, row by row
  /// Each part is moved by (part centroid − input centroid) × explode; 0 = assembled.
  double explode = 0.5;
  Shading shading = Shading::Smooth;
  bool edges = true;   ///< thin dark lines where a part's cut faces meet its surface faces
  bool labels = true;  ///< "<view>  <n> parts" in each tile's top-left corner
  Rgb background{255, 255, 255};
  /// A palette index per mesh (renderPalette()); empty = partColourIndices of the meshes.
  /// Hulls take their parts' colours this way.
  std::vector<int> colours;
  /// What the label counts: "parts", or "hulls".
  std::string noun = "parts";
};

/// What was drawn, beside the pixels: enough for a caller (or a test) to tell the parts
/// apart without guessing from colours.
struct RenderResult {
  Image image;
  std::vector<Rgb> partColours;  ///< the base colour of each part (shading scales it)
  /// Per pixel: the part seen there, or −1 for background, edge lines and labels.
  std::vector<std::int32_t> partAt;
};

/// The fixed palette: 24 colours of distinct hue (12 saturated, then 12 paler at hues in
/// between), ordered so that consecutive entries are far apart in hue. Shading multiplies
/// a colour by a brightness, which keeps its hue, so a pixel's hue names its part.
std::span<const Rgb> renderPalette();

/// Parts are adjacent when they share a vertex position (bit for bit), as neighbouring
/// parts of a sealed decomposition do along their common cut surface. Returns, per part,
/// its neighbours in ascending order.
std::vector<std::vector<Index>> partAdjacency(std::span<const TriMesh> parts);

/// One palette index per part: a greedy colouring of the adjacency graph, parts taken in
/// order of decreasing degree (ties by index). Each part gets the colour fewest of its
/// coloured neighbours have (none, while the palette lasts), then the one fewest parts
/// have (so up to 24 parts all differ), then one at least 60° in hue from its neighbours',
/// then the first in palette order.
std::vector<int> partColourIndices(std::span<const TriMesh> parts);

/// The centroid of the solid a closed mesh encloses (of its surface when the volume is 0).
Vec3 solidCentroid(const TriMesh& mesh);

/// Renders closed parts. `explodeCentre` is the point the parts move away from (the
/// input's solid centroid); when absent, the volume-weighted centroid of the parts, which
/// is the input's when the parts fill it.
/// @throw Error(InvalidArgument) for an image size out of range, no views, a negative or
///        non-finite explode factor, or no parts.
RenderResult renderParts(std::span<const TriMesh> parts, const RenderOptions& options = {},
                         std::optional<Vec3> explodeCentre = std::nullopt);

/// renderParts over a decomposition's parts, moving them away from the input's centroid.
RenderResult renderDecomposition(const Decomposition& decomposition, const TriMesh& input,
                                 const RenderOptions& options = {});

}  // namespace sealdec
