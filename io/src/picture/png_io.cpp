#include "sealdec/png_io.h"

#include <png.h>

#include <cmath>
#include <cstring>
#include <string>

#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"

namespace sealdec {
namespace fs = std::filesystem;

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void flushNothing(png_structp) {}

[[noreturn]] void pngError(png_structp png, png_const_charp message) {
  // libpng requires the error callback not to return; unwind with longjmp, as it expects.
  *static_cast<std::string*>(png_get_error_ptr(png)) = message ? message : "libpng error";
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

}  // namespace

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0) throw Error(ErrorCode::InvalidArgument, "cannot encode an empty image");
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw Error(ErrorCode::InvalidArgument, "image buffer size does not match its width and height");
  std::string out, message;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, pngError, pngWarning);
  if (!png) throw Error(ErrorCode::Internal, "libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error(ErrorCode::Internal, "libpng: cannot create an info struct");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(
        image.rgb.data() + 3 * static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorCode::Internal, "libpng: " + message);
  }
  png_set_write_fn(png, &out, appendBytes, flushNothing);
  png_set_compression_level(png, 6);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void writePng(const fs::path& path, const Image& image) { writeFileBytes(path, encodePng(image)); }

std::vector<TriMesh> readPartMeshes(const fs::path& dir) { return readOutputParts(dir).meshes; }

RenderResult renderDecompositionFolder(const fs::path& dir, const RenderOptions& options, const TriMesh* input,
                                       OutputMeshes which) {
  const std::vector<TriMesh> parts = readPartMeshes(dir);
  std::optional<Vec3> centre;
  if (input) centre = solidCentroid(*input);
  if (which == OutputMeshes::Parts) return renderParts(parts, options, centre);
  // Hulls in their parts' colours, moved away from the parts' centre as the parts would be.
  const std::vector<TriMesh> hulls = readOutputParts(dir, OutputMeshes::Hulls).meshes;
  if (hulls.size() != parts.size())
    throw Error(ErrorCode::ParseError, dir.string() + ": " + std::to_string(hulls.size()) + " hulls for " +
                                           std::to_string(parts.size()) + " parts");
  if (!centre) {
    Vec3 weighted;
    double volume = 0;
    for (const TriMesh& part : parts) {
      const double v = std::fabs(signedVolume(part));
      weighted += solidCentroid(part) * v;
      volume += v;
    }
    if (volume > 0) centre = weighted / volume;
  }
  RenderOptions o = options;
  o.colours = partColourIndices(parts);
  o.noun = "hulls";
  return renderParts(hulls, o, centre);
}

RenderOptions previewRenderOptions() {
  RenderOptions o;
  o.width = 1200;
  o.height = 900;
  o.views = {RenderView::Iso, RenderView::Front, RenderView::Top, RenderView::Side};
  o.explode = 0.5;
  return o;
}

fs::path writeDecompositionPreview(const fs::path& dir, const Decomposition& decomposition, const TriMesh& input) {
  const fs::path out = dir / "preview.png";
  writePng(out, renderDecomposition(decomposition, input, previewRenderOptions()).image);
  return out;
}

}  // namespace sealdec
