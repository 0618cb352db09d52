// `sealdec segment`: a surface segmentation by Variational Shape Approximation
// (core/include/sealdec/segment.h), written as a Princeton .seg file.
//
//   sealdec segment MESH [--proxies K|auto] [--metric l21|l2] -o OUT.seg
//
// Prints the number of regions, the total distortion and the seconds the segmentation
// took (reading and writing excluded).

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "enum_option.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/seg_io.h"
#include "sealdec/segment.h"
#include "util/timing.h"

namespace sealdec::cli {
namespace {

namespace fs = std::filesystem;

struct SegmentArgs {
  fs::path mesh;
  fs::path output;
  std::string proxies = "auto";
  VsaMetric metric = VsaMetric::L21;
  int maxIterations = VsaOptions{}.maxIterations;
  bool force = false;
};

/// "auto" → 0, a positive integer → itself; anything else is a usage error.
int parseProxies(const std::string& text) {
  if (text == "auto") return 0;
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 1 || value > 1000000)
    throw Error(ErrorCode::InvalidArgument, "--proxies: expected a positive integer or 'auto', got '" + text + "'");
  return static_cast<int>(value);
}

void runSegment(const SegmentArgs& args) {
  VsaOptions options;
  options.proxies = parseProxies(args.proxies);
  options.metric = args.metric;
  options.maxIterations = args.maxIterations;
  checkOutputFile(args.output, OutputFileKind::Labels, {args.mesh}, args.force);
  const TriMesh mesh = readMesh(args.mesh);
  const auto start = std::chrono::steady_clock::now();
  const VsaResult result = segmentSurface(mesh, options);
  const double seconds = secondsSince(start);
  writeSeg(args.output, result.labels);
  std::cout << "regions: " << result.proxies << '\n'
            << "metric: " << toString(options.metric) << '\n'
            << "distortion: " << result.distortion << '\n'
            << "iterations: " << result.iterations << (result.converged ? " (converged)" : "") << '\n'
            << "seconds: " << seconds << '\n'
            << "wrote: " << args.output.string() << '\n';
}

}  // namespace

void addSegmentCommand(CLI::App& app, int& /*status*/) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "segment", "Segment a mesh's surface into regions (Variational Shape Approximation), as a .seg file");
  cmd->add_option("mesh", args->mesh, "Mesh to segment (OFF, OBJ, PLY, STL)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "Output .seg file (one region label per face)")->required();
  cmd->add_option("--proxies", args->proxies, "Number of regions K, or 'auto' (50 for 4k-50k faces, see segment.h)")
      ->capture_default_str();
  addEnumOption(*cmd, "--metric", args->metric, {VsaMetric::L21, VsaMetric::L2},
                "Error metric: l21 (normals) or l2 (distance to planes)");
  cmd->add_option("--max-iterations", args->maxIterations, "Cap on Lloyd iterations after the last insertion")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Replace OUT.seg even when it is not a label file");
  cmd->callback([args] { runSegment(*args); });
}

}  // namespace sealdec::cli
