#include "run_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string_view>

#include "enum_option.h"
#include "memory_limit.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/resources.h"
#include "sealdec/seg_io.h"
#include "util/timing.h"

namespace sealdec::cli {
namespace {

/// "auto" or a positive count; 0 stands for auto (VsaOptions' convention).
std::optional<int> parseProxies(const std::string& text) {
  if (text == "auto") return 0;
  try {
    std::size_t used = 0;
    const int k = std::stoi(text, &used);
    if (used != text.size() || k < 1) return std::nullopt;
    return k;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

RepairMode repairModeOf(RepairChoice choice) {
  switch (choice) {
    case RepairChoice::Never:
      return RepairMode::Never;
    case RepairChoice::Auto:
    case RepairChoice::Voxel:
      return RepairMode::Auto;
    case RepairChoice::Always:
      return RepairMode::Always;
    case RepairChoice::Thicken:
      return RepairMode::Thicken;
  }
  return RepairMode::Auto;
}

}  // namespace

bool takeThickness(std::string& word, double& thickness) {
  constexpr std::string_view prefix = "thicken=";
  if (word.rfind(prefix, 0) != 0) return true;
  try {
    std::size_t used = 0;
    const std::string number = word.substr(prefix.size());
    const double t = std::stod(number, &used);
    if (used != number.size() || !(t > 0) || !std::isfinite(t)) return false;
    thickness = t;
    word = "thicken";
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

const char* toString(RepairChoice choice) {
  switch (choice) {
    case RepairChoice::Never:
      return "never";
    case RepairChoice::Auto:
      return "auto";
    case RepairChoice::Voxel:
      return "voxel";
    case RepairChoice::Always:
      return "always";
    case RepairChoice::Thicken:
      return "thicken";
  }
  return "auto";
}

void addMeshRunOptions(CLI::App& cmd, MeshRunArgs& args) {
  DecomposeOptions& o = args.options;
  cmd.add_option("--parts", o.parts.count,
                 "Exactly N parts where the shape allows N - 1 cuts (else as many as it allows, with a "
                 "warning); the cuts are ranked, so N + 1 parts are N with one cut in two. 0 = the default "
                 "stopping rule")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-parts", o.parts.maxCount, "At most N parts (the best-ranked cuts); 0 = no bound")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--min-part", o.parts.minPart,
                 "No cut leaves a part below this fraction of its solid's volume, in [0, 0.5)")
      ->check(CLI::Range(0.0, 0.4999999))
      ->capture_default_str();
  cmd.add_option("--convexity", args.convexity,
                 "For collision hulls: cut parts whose volume over their convex hull's is below C further, near "
                 "planes, until each reaches C, no cut pays or --max-parts stops it; 0 = off. Default: " +
                     std::to_string(kHullsConvexity).substr(0, 4) + " with --hulls, else off")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--min-score", o.parts.minScore,
                 "The default stopping rule: cut while a candidate's score reaches this")
      ->capture_default_str()
      ->group("Expert");
  cmd.add_option("--candidates", o.parts.candidates,
                 "Cut each part along this many of its most concave boundaries and keep the best-scoring cut; "
                 "1 = the most concave boundary alone")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group("Expert");
  cmd.add_option("--neck-saliency", o.parts.neckSaliency,
                 "Also cut parts at necks whose cross-section is at most 1 - S of the widest on their narrower "
                 "side, in [0, 1); 0 = cut along region boundaries only")
      ->check(CLI::Range(0.0, 0.9999999))
      ->capture_default_str()
      ->group("Expert");
  cmd.add_option("--proxies", args.proxies, "VSA proxies for the regions of a mesh without --seg: a count or 'auto'")
      ->capture_default_str()
      ->group("Expert");
  addEnumOption(cmd, "--metric", args.metric, {VsaMetric::L21, VsaMetric::L2},
                "VSA metric: l21 (normals) or l2 (distances)");
  addEnumOption(cmd, "--surface-boundary", args.surfaceBoundary, {SurfaceBoundary::Free, SurfaceBoundary::Regions},
                "Where a cut may meet the surface: free (priced by dihedral angle) or regions (the paper: "
                "along region boundaries only)");
  cmd.add_option("--lambda", o.cut.lambda, "Weight of the cut-area term (eq. 4)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--concavity", o.cut.concavity, "Concave when alpha is below this, in units of pi, in (0, 2)")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd.add_option("--tet-quality", o.tet.quality, "TetGen radius-edge bound (-q); 0 = none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--max-tet-volume", o.tet.maxVolume, "TetGen maximum tet volume (-a); 0 = none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_flag("--no-smooth", args.noSmooth, "Leave the cut surfaces as the tets make them");
  cmd.add_flag("--exact-cuts", args.exactCuts,
               "Cut every sub-mesh by the exact min cut; by default one of more than " +
                   std::to_string(CutOptions{}.exactCutTets) +
                   " tets is cut by a multilevel banded cut, near the minimum (within 0.2% on the measured large "
                   "meshes) and much faster where the exact max-flow is slow");
  // thicken=T: T goes to args.thickness before the word is checked and converted.
  auto thickness = [&args](std::string& text) {
    return takeThickness(text, args.thickness) ? std::string() : std::string("thicken=T needs a thickness T > 0");
  };
  addEnumOption(
      cmd, "--repair", args.repair,
      {RepairChoice::Never, RepairChoice::Auto, RepairChoice::Voxel, RepairChoice::Always, RepairChoice::Thicken},
      "Repair a surface TetGen cannot take (open, non-manifold, self-intersecting): never (refuse "
      "with the reason), auto (only when needed: locally around the offending faces where that "
      "suffices, else as a voxel level set), voxel (as auto, but always the voxel rebuild), always "
      "(rebuild every mesh as a voxel level set), thicken[=T] (rebuild an open or double-sided surface "
      "as a shell T thick, default 2% of the bounding box's diagonal). Open sheets and double-sided "
      "surfaces are refused unless thickened")
      ->transform(CLI::Validator(thickness, "", "thicken=T"))  // inserted first: runs before the enum's
      ->type_name("MODE");
  cmd.add_option("--max-memory", args.maxMemory,
                 "Refuse a mesh whose estimated peak memory is above this, before tetrahedralizing: bytes or "
                 "512M, 8G (binary units); 0 or 'none' = no limit; default: the machine's memory")
      ->check(CLI::Validator(
          [](std::string& text) {
            return parseMemorySize(text) ? std::string() : "must be a size like 512M or 8G, a byte count, or 'none'";
          },
          "SIZE"));
  cmd.add_flag("--force", args.force,
               "Write into an output folder that holds files sealdec did not write: sealdec's own files are "
               "replaced, every other file is left alone");
  addFolderOutputOptions(cmd, args.output);
}

MeshRunSettings resolveMeshRun(const MeshRunArgs& args) {
  MeshRunSettings s;
  s.decompose = args.options;
  s.decompose.smooth.enabled = !args.noSmooth;
  if (args.exactCuts) s.decompose.cut.exactCutTets = 0;
  s.decompose.cut.surfaceBoundary = args.surfaceBoundary;
  // CLI::Range accepts the closed interval; α's bound must lie strictly inside it.
  if (!(s.decompose.cut.concavity > 0 && s.decompose.cut.concavity < 2))
    throw Error(ErrorCode::InvalidArgument, "--concavity must lie strictly between 0 and 2");
  s.decompose.maxMemoryBytes = args.maxMemory.empty() ? machineMemoryBytes() : parseMemorySize(args.maxMemory).value();

  const std::optional<int> proxies = parseProxies(args.proxies);
  if (!proxies) throw Error(ErrorCode::InvalidArgument, "--proxies must be a positive count or 'auto'");
  s.vsa.proxies = *proxies;
  s.vsa.metric = args.metric;
  s.segmentationSource = std::string("vsa ") + toString(args.metric) + ", proxies " + args.proxies;

  RepairOptions& repair = s.decompose.repair;
  repair.mode = repairModeOf(args.repair);
  repair.thickness = args.repair == RepairChoice::Thicken ? args.thickness : 0;
  repair.tryLocal = args.repair != RepairChoice::Voxel;
  s.force = args.force;
  s.output = resolveFolderOutputs(args.output);
  s.decompose.parts.convexity = args.convexity >= 0 ? args.convexity : (args.output.hulls ? kHullsConvexity : 0);
  return s;
}

void prepareMesh(const std::filesystem::path& meshPath, const std::string& segPath, const MeshRunSettings& settings,
                 PreparedMesh& prepared) {
  RunInfo& info = prepared.info;
  info.options = settings.decompose;
  info.input = meshPath.string();
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (std::filesystem::is_directory(meshPath, ec))
    throw Error(ErrorCode::InvalidArgument,
                meshPath.string() + " is a folder: decompose takes one mesh file; `sealdec batch` takes a folder");
  prepared.read = readMeshWithWarnings(meshPath);
  const TriMesh& input = prepared.read.mesh;
  info.warnings = prepared.read.warnings;
  info.inputVertices = input.numVertices();
  info.inputVolume = signedVolume(input);
  info.inputArea = surfaceArea(input);
  // Before the repair and the segmentation, which take long on a large mesh; decompose()
  // checks again on the surface it is given.
  checkMemoryLimit(input, settings.decompose);

  if (!segPath.empty()) {
    const std::vector<std::int32_t> labels = readSeg(segPath);
    // A .seg numbers the file's faces; one that numbers the triangles is taken too.
    if (labels.size() != input.numFaces())
      checkSegMatches(labels, prepared.read.polygons ? prepared.read.polygons : input.numFaces(), segPath);
    prepared.regions = labelsOfTriangles(prepared.read, labels);
    info.segmentation = "file";
    info.segmentationSource = segPath;
  } else {
    info.segmentation = "vsa";
    info.segmentationSource = settings.segmentationSource;
  }
  info.readSeconds = secondsSince(start);
}

void recordRun(const Decomposition& d, PreparedMesh& prepared) {
  RunInfo& info = prepared.info;
  const RepairReport& r = d.repair;
  info.checkSeconds = r.checkSeconds;
  info.repair = toString(r.method);
  info.repairFacesTouched = r.facesTouched;
  info.repairVolumeChange = r.volumeChange;
  if (const std::string line = describeRepair(r); !line.empty()) info.warnings.push_back(line);
  if (d.partsShort) {
    const std::size_t made = d.parts.size();
    info.warnings.push_back(std::to_string(made) + (made == 1 ? " part" : " parts") + " of the " +
                            std::to_string(made + d.partsShort) +
                            " asked for: the shape has no further concave boundary to cut along");
  }
  if (prepared.regions.empty()) {
    info.segmentationSeconds = d.stats.seconds.segment;
    info.proxies = static_cast<int>(d.stats.vsaProxies);
  } else {
    std::vector<std::int32_t> sorted(prepared.regions);
    std::sort(sorted.begin(), sorted.end());
    info.proxies = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  }
}

void labelFileFaces(Decomposition& d, const PreparedMesh& prepared) {
  if (prepared.read.polygonOfTriangle.empty()) return;
  d.facePart = labelsOfFileFaces(prepared.read, d.facePart);
  d.stats.inputFaces = prepared.read.polygons;
}

Decomposition decomposePrepared(PreparedMesh& prepared, const MeshRunSettings& settings,
                                const DecomposeOptions& options) {
  const TriMesh& input = prepared.read.mesh;
  Decomposition d = !prepared.regions.empty() || input.faces.empty() ? decompose(input, prepared.regions, options)
                                                                     : decompose(input, settings.vsa, options);
  recordRun(d, prepared);
  labelFileFaces(d, prepared);
  return d;
}

std::vector<Index> trianglePartsOf(const Decomposition& d, const PreparedMesh& prepared) {
  const std::vector<Index>& polygon = prepared.read.polygonOfTriangle;
  if (polygon.empty()) return d.facePart;
  std::vector<Index> parts(polygon.size());
  for (std::size_t t = 0; t < polygon.size(); ++t) parts[t] = d.facePart[polygon[t]];
  return parts;
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "sealdec: warning: " << w << '\n';
}

std::vector<ConvexHull> writeMeshOutput(const std::filesystem::path& dir, const Decomposition& d,
                                        const PreparedMesh& prepared, const MeshRunSettings& settings) {
  RunInfo info = prepared.info;
  info.output = settings.output.parts;
  std::vector<ConvexHull> hulls;
  if (settings.output.hulls) {
    const auto start = std::chrono::steady_clock::now();
    hulls = computeHulls(d, settings.output.hullOptions);
    info.hullSeconds = secondsSince(start);
    info.hulls = &hulls;
    info.hullOptions = settings.output.hullOptions;
  }
  // `sealdec check` verifies the parts against the surface they were made from.
  if (d.repair.method == RepairMethod::Local || d.repair.method == RepairMethod::Voxel ||
      d.repair.method == RepairMethod::Thickened)
    info.decomposedSurface = &d.surface;
  writeDecomposition(dir, d, info, settings.force);
  return hulls;
}

}  // namespace sealdec::cli
