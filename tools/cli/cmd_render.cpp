// sealdec render DIR -o OUT.png [--explode F] [--views LIST] [--size WxH] [--input MESH]:
// a picture of an output folder's parts.

#include <cstdio>

#include "commands.h"
#include "enum_option.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/png_io.h"
#include "sealdec/render.h"

namespace sealdec::cli {
namespace {

/// "WxH" → width and height.
std::pair<int, int> parseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 8192 || h > 8192)
    throw Error(ErrorCode::InvalidArgument, "--size must be WxH with each side in [16, 8192], e.g. 1200x900");
  return {w, h};
}

}  // namespace

void addRenderCommand(CLI::App& app, int& /*status*/) {
  auto* cmd = app.add_subcommand("render", "Render a decomposition's parts, exploded, to a PNG image");
  struct Args {
    std::string dir, out, views = "iso", size = "1200x900", input;
    Shading shading = Shading::Smooth;
    double explode = 0.5;
    bool noEdges = false, noLabels = false, force = false, hulls = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("dir", args->dir, "Output folder of sealdec decompose (part-000.obj, ...)")->required();
  cmd->add_option("-o,--output", args->out, "PNG file to write")->required();
  cmd->add_option("--explode", args->explode, "Move each part by (its centroid - the input's) x F; 0 = assembled")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--views", args->views, "Comma-separated views, tiled: iso, front, top, side")->capture_default_str();
  cmd->add_option("--size", args->size, "Image size WxH in pixels")->capture_default_str();
  cmd->add_option("--input", args->input, "The input mesh, whose centroid the parts move away from");
  addEnumOption(*cmd, "--shading", args->shading, {Shading::Flat, Shading::Smooth}, "flat or smooth");
  cmd->add_flag("--hulls", args->hulls, "Draw the parts' collision hulls (decompose --hulls) in the parts' colours");
  cmd->add_flag("--no-edges", args->noEdges, "No lines along the cut boundaries");
  cmd->add_flag("--no-labels", args->noLabels, "No view names and part counts");
  cmd->add_flag("--force", args->force, "Replace OUT.png even when it is not a PNG image");
  cmd->callback([args] {
    checkOutputFile(args->out, OutputFileKind::Png, {args->input}, args->force);
    RenderOptions o;
    std::tie(o.width, o.height) = parseSize(args->size);
    o.views = parseRenderViews(args->views);
    o.explode = args->explode;
    o.shading = args->shading;
    o.edges = !args->noEdges;
    o.labels = !args->noLabels;
    TriMesh input;
    if (!args->input.empty()) input = readMesh(args->input);
    const RenderResult r = renderDecompositionFolder(args->dir, o, args->input.empty() ? nullptr : &input,
                                                     args->hulls ? OutputMeshes::Hulls : OutputMeshes::Parts);
    writePng(args->out, r.image);
  });
}

}  // namespace sealdec::cli
