#include "run_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "memory_limit.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/parallel_decompose.h"
#include "sealdec/resources.h"
#include "sealdec/seg_io.h"
#include "sealdec/timing.h"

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

/// --repair's value: the mode, and the thickness of thicken=T (0 for the default).
std::optional<std::pair<RepairMode, double>> parseRepair(const std::string& text) {
  if (text == "never") return std::pair{RepairMode::Never, 0.0};
  if (text == "auto" || text == "voxel") return std::pair{RepairMode::Auto, 0.0};
  if (text == "always") return std::pair{RepairMode::Always, 0.0};
  if (text == "thicken") return std::pair{RepairMode::Thicken, 0.0};
  if (text.rfind("thicken=", 0) != 0) return std::nullopt;
  try {
    std::size_t used = 0;
    const double t = std::stod(text.substr(8), &used);
    if (used != text.size() - 8 || !(t > 0) || !std::isfinite(t)) return std::nullopt;
    return std::pair{RepairMode::Thicken, t};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

void addMeshRunOptions(CLI::App& cmd, MeshRunArgs& args) {
  DecomposeOptions& o = args.options;
  cmd.add_option("--proxies", args.proxies, "VSA proxies for the regions of a mesh without --seg: a count or 'auto'")
      ->capture_default_str();
  cmd.add_option("--metric", args.metric, "VSA metric: l21 (normals) or l2 (distances)")
      ->check(CLI::IsMember({"l21", "l2"}))
      ->capture_default_str();
  cmd.add_option("--surface-boundary", args.surfaceBoundary,
                 "Where a cut may meet the surface: free (priced by dihedral angle) or regions (the paper: "
                 "along region boundaries only)")
      ->check(CLI::IsMember({"free", "regions"}))
      ->capture_default_str();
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
  cmd.add_option("--repair", args.repair,
                 "Repair a surface TetGen cannot take (open, non-manifold, self-intersecting): never (refuse "
                 "with the reason), auto (only when needed: locally around the offending faces where that "
                 "suffices, else as a voxel level set), voxel (as auto, but always the voxel rebuild), always "
                 "(rebuild every mesh as a voxel level set), thicken[=T] (rebuild an open or double-sided surface "
                 "as a shell T thick, default 2% of the bounding box's diagonal). Open sheets and double-sided "
                 "surfaces are refused unless thickened")
      ->check(CLI::Validator(
          [](std::string& text) {
            return parseRepair(text) ? std::string() : "must be never, auto, voxel, always, thicken or thicken=T (T > 0)";
          },
          "MODE"))
      ->capture_default_str();
  cmd.add_option("--max-memory", args.maxMemory,
                 "Refuse a mesh whose estimated peak memory is above this, before tetrahedralizing: bytes or "
                 "512M, 8G (binary units); 0 or 'none' = no limit; default: the machine's memory")
      ->check(CLI::Validator(
          [](std::string& text) {
            return parseMemorySize(text) ? std::string() : "must be a size like 512M or 8G, a byte count, or 'none'";
          },
          "SIZE"));
}

MeshRunSettings resolveMeshRun(const MeshRunArgs& args) {
  MeshRunSettings s;
  s.decompose = args.options;
  s.decompose.smooth.enabled = !args.noSmooth;
  s.decompose.cut.surfaceBoundary =
      args.surfaceBoundary == "regions" ? SurfaceBoundary::Regions : SurfaceBoundary::Free;
  // CLI::Range accepts the closed interval; α's bound must lie strictly inside it.
  if (!(s.decompose.cut.concavity > 0 && s.decompose.cut.concavity < 2))
    throw Error(ErrorCode::InvalidArgument, "--concavity must lie strictly between 0 and 2");
  s.decompose.maxMemoryBytes = args.maxMemory.empty() ? machineMemoryBytes() : parseMemorySize(args.maxMemory).value();

  const std::optional<int> proxies = parseProxies(args.proxies);
  if (!proxies) throw Error(ErrorCode::InvalidArgument, "--proxies must be a positive count or 'auto'");
  s.vsa.proxies = *proxies;
  s.vsa.metric = args.metric == "l2" ? VsaMetric::L2 : VsaMetric::L21;
  s.segmentationSource = "vsa " + args.metric + ", proxies " + args.proxies;

  const auto [mode, thickness] = parseRepair(args.repair).value();
  s.repair.mode = mode;
  s.repair.thickness = thickness;
  s.repair.tryLocal = args.repair != "voxel";
  return s;
}

void prepareMesh(const std::filesystem::path& meshPath, const std::string& segPath, const MeshRunSettings& settings,
                 PreparedMesh& prepared, bool deferSegmentation) {
  RunInfo& info = prepared.info;
  info.options = settings.decompose;
  info.input = meshPath.string();
  auto start = std::chrono::steady_clock::now();
  ReadResult read = readMeshWithWarnings(meshPath);
  const TriMesh& input = read.mesh;
  info.warnings = std::move(read.warnings);
  info.inputVertices = input.numVertices();
  info.inputVolume = signedVolume(input);
  info.inputArea = surfaceArea(input);
  // Before repair and segmentation, which take long on a large mesh; decompose() checks
  // again on the surface it is given.
  checkMemoryLimit(input, settings.decompose);

  // The surface decomposed: the input itself, or a repaired one where TetGen could not
  // take the input (input faces then map to the output face that stands for them: themselves
  // where the local repair kept them, the nearest output face otherwise). The repair starts
  // with decompose()'s own check of the input; when the input passes, its certificate spares
  // decompose() the same check.
  RepairedSurface repaired = repairSurface(input, settings.repair);
  info.checkSeconds = repaired.checkSeconds;
  prepared.checked = std::move(repaired.checked);
  info.repair = toString(repaired.method);
  info.repairFacesTouched = repaired.facesTouched;
  info.repairVolumeChange = repaired.volumeChange;
  std::vector<Index> surfaceToInput;
  if (repaired.method == RepairMethod::Voxel || repaired.method == RepairMethod::Local ||
      repaired.method == RepairMethod::Thickened) {
    prepared.inputToSurface = std::move(repaired.inputToSurface);
    surfaceToInput = std::move(repaired.surfaceToInput);
    char line[768];
    if (repaired.method == RepairMethod::Local) {
      char merged[128] = "";
      if (repaired.verticesMerged)
        std::snprintf(merged, sizeof merged, " (vertices merged into a neighbour within TetGen's tolerance: %zu)",
                      repaired.verticesMerged);
      std::snprintf(line, sizeof line,
                    "the surface was repaired locally (%s): %zu of %u input faces dropped, %zu holes filled with "
                    "%zu faces, the other input faces kept exactly%s; volume changed by %+.3f%% (%.2f s)",
                    repaired.inputProblems.c_str(), repaired.facesTouched, input.numFaces(), repaired.holesFilled,
                    repaired.facesAdded, merged, 100 * repaired.volumeChange, repaired.seconds);
    } else if (repaired.method == RepairMethod::Thickened) {
      std::snprintf(line, sizeof line,
                    "the surface was rebuilt as a shell %g thick (%s): all %zu input faces replaced by %u, volume "
                    "%.6g, %.3f times its area times the thickness (%.2f s)",
                    repaired.thickness, repaired.inputProblems.c_str(), repaired.facesTouched,
                    repaired.mesh.numFaces(), signedVolume(repaired.mesh), 1 + repaired.volumeChange,
                    repaired.seconds);
    } else {
      // Under --repair always a sound input is rebuilt too: there is no problem to name.
      const std::string why = repaired.inputProblems.empty() ? "" : " (" + repaired.inputProblems + ")";
      std::snprintf(line, sizeof line,
                    "the surface was rebuilt as a voxel level set%s: all %zu input faces replaced by %u, volume "
                    "changed by %+.3f%% (%.2f s)%s%s",
                    why.c_str(), repaired.facesTouched, repaired.mesh.numFaces(),
                    100 * repaired.volumeChange, repaired.seconds,
                    repaired.localFailure.empty() ? "" : "; not locally: ", repaired.localFailure.c_str());
    }
    info.warnings.push_back(line);
  } else if (repaired.method == RepairMethod::Flipped) {
    info.warnings.push_back("the mesh was inside out (negative volume): its faces were flipped");
  }

  if (!segPath.empty()) {
    std::vector<std::int32_t> regions = readSeg(segPath);
    checkSegMatches(regions, input.numFaces(), segPath);
    if (!prepared.inputToSurface.empty()) {
      // Carry the labels over to the repaired surface: each output face takes the label of
      // the input face it came from (a kept face) or of its nearest input face.
      std::vector<std::int32_t> carried(repaired.mesh.numFaces());
      for (Index g = 0; g < repaired.mesh.numFaces(); ++g) carried[g] = regions[surfaceToInput[g]];
      regions = std::move(carried);
    }
    prepared.regions = std::move(regions);
    info.segmentation = "file";
    info.segmentationSource = segPath;
  }
  info.readSeconds = secondsSince(start) - info.checkSeconds;
  prepared.surface = repaired.rebuilt ? std::move(repaired.mesh) : std::move(read.mesh);

  if (segPath.empty() && deferSegmentation) {
    info.segmentation = "vsa";
    info.segmentationSource = settings.segmentationSource;
    return;
  }
  if (segPath.empty()) {
    start = std::chrono::steady_clock::now();
    VsaResult segmentation = segmentSurface(prepared.surface, settings.vsa);
    info.segmentationSeconds = secondsSince(start);
    prepared.regions = std::move(segmentation.labels);
    info.segmentation = "vsa";
    info.segmentationSource = settings.segmentationSource;
    info.proxies = segmentation.proxies;
  }
  if (info.proxies == 0) {
    std::vector<std::int32_t> sorted(prepared.regions);
    std::sort(sorted.begin(), sorted.end());
    info.proxies = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  }
}

Decomposition decomposePrepared(PreparedMesh& prepared, const MeshRunSettings& settings,
                                const DecomposeOptions& givenOptions) {
  DecomposeOptions options = givenOptions;
  if (prepared.checked) options.checked = &*prepared.checked;
  if (!prepared.regions.empty() || prepared.surface.faces.empty()) return decompose(prepared.surface, prepared.regions, options);
  VsaResult segmentation;
  Decomposition d = decompose(prepared.surface, settings.vsa, options, &segmentation);
  prepared.info.segmentationSeconds = d.stats.seconds.segment;
  prepared.info.proxies = segmentation.proxies;
  prepared.regions = std::move(segmentation.labels);
  return d;
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "sealdec: warning: " << w << '\n';
}

void labelInputFaces(Decomposition& d, const PreparedMesh& prepared) {
  const std::vector<Index>& map = prepared.inputToSurface;
  if (map.empty()) return;
  std::vector<Index> facePart(map.size());
  for (std::size_t f = 0; f < map.size(); ++f) facePart[f] = d.facePart[map[f]];
  d.facePart = std::move(facePart);
  d.stats.inputFaces = static_cast<Index>(map.size());
}

void writeMeshOutput(const std::filesystem::path& dir, const Decomposition& d, const PreparedMesh& prepared,
                     const TriMesh& surface) {
  RunInfo info = prepared.info;
  // `sealdec check` verifies the parts against the surface they were made from.
  if (!prepared.inputToSurface.empty()) info.decomposedSurface = &surface;
  writeDecomposition(dir, d, info);
}

}  // namespace sealdec::cli
