#include "sealdec/decomposition_io.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <system_error>
#include <unistd.h>

#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/seg_io.h"
#include "util/timing.h"

namespace sealdec {
namespace fs = std::filesystem;

std::string partFileName(std::size_t part) {
  char name[32];
  std::snprintf(name, sizeof name, "part-%03zu.obj", part);
  return name;
}

namespace {

/// A JSON number, or null for NaN and infinities (which JSON cannot hold).
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

/// Each part's hull (file, vertices, volume, convexity) and the whole's figures: the sum of
/// the hulls' volumes over the input's volume, which is what convex decomposition tools
/// (V-HACD, CoACD) are compared by.
void reportHulls(const Decomposition& d, const RunInfo& info, nlohmann::json& parts, nlohmann::json& report) {
  const std::vector<ConvexHull>& hulls = *info.hulls;
  const PartFileOptions& output = info.output;
  double hullVolume = 0, partsVolume = 0, least = 1;
  std::size_t leastPart = 0, exact = 0;
  for (std::size_t p = 0; p < d.parts.size() && p < hulls.size(); ++p) {
    const double c = convexity(d.parts[p], hulls[p]);
    hullVolume += hulls[p].volume;
    partsVolume += d.parts[p].volume;
    exact += hulls[p].exact;
    if (c < least) least = c, leastPart = p;
    parts[p]["hull"] = {{"file", output.singleFile ? hullsFileName(output.format) : hullFileName(p, output.format)},
                        {"name", hullName(p)},
                        {"vertices", hulls[p].mesh.numVertices()},
                        {"faces", hulls[p].mesh.numFaces()},
                        {"volume", number(hulls[p].volume)},
                        {"exact", hulls[p].exact},
                        {"convexity", number(c)}};
  }
  // The input's volume as read; the parts' when the input's is not known (a library caller).
  const double inputVolume = info.inputVolume > 0 ? info.inputVolume : partsVolume;
  report["hulls"] = {{"count", hulls.size()},
                     {"max_vertices", info.hullOptions.maxVertices},
                     {"exact", exact},
                     {"volume", number(hullVolume)},
                     {"volume_over_input", number(inputVolume > 0 ? hullVolume / inputVolume : 0)},
                     {"least_convexity", number(least)},
                     {"least_convex_part", leastPart},
                     {"seconds", info.hullSeconds}};
}

}  // namespace

std::string decompositionReport(const Decomposition& d, const RunInfo& info, double writeSeconds) {
  using nlohmann::json;
  const DecomposeOptions& o = info.options;
  json report;
  report["input"] = {{"path", info.input},
                     {"vertices", info.inputVertices},
                     {"faces", d.stats.inputFaces},
                     {"volume", number(info.inputVolume)},
                     {"area", number(info.inputArea)}};
  report["segmentation"] = {{"kind", info.segmentation},
                            {"source", info.segmentationSource},
                            {"regions", info.proxies},
                            {"connected_regions", d.stats.regions},
                            {"seconds", info.segmentationSeconds}};
  report["options"] = {{"lambda", o.cut.lambda},
                       {"concavity", o.cut.concavity},
                       {"parts", o.parts.count},
                       {"max_parts", o.parts.maxCount},
                       {"min_part", o.parts.minPart},
                       {"min_score", o.parts.minScore},
                       {"candidates", o.parts.candidates},
                       {"neck_saliency", o.parts.neckSaliency},
                       {"convexity", o.parts.convexity},
                       {"surface_boundary", toString(o.cut.surfaceBoundary)},
                       {"surface_edge_weight", o.cut.surfaceEdgeWeight},
                       {"tet_quality", o.tet.quality},
                       {"max_tet_volume", o.tet.maxVolume},
                       {"tetgen_switches", tetgenSwitches(o.tet)},
                       {"smooth", o.smooth.enabled},
                       {"threads", o.threads}};
  json parts = json::array();
  double volume = 0;
  const PartFileOptions& output = info.output;
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    const Part& part = d.parts[p];
    volume += part.volume;
    parts.push_back({{"index", p},
                     {"file", output.singleFile ? partsFileName(output.format) : partFileName(p, output.format)},
                     {"name", partName(p)},
                     {"volume", number(part.volume)},
                     {"area", number(part.area)},
                     {"cut_area", number(part.cutArea)},
                     {"faces", part.mesh.numFaces()},
                     {"input_faces", part.inputFaces.size()},
                     {"vertices", part.mesh.numVertices()},
                     {"tets", part.tets},
                     {"node", part.node}});
  }
  if (info.hulls) reportHulls(d, info, parts, report);
  if (o.parts.convexity > 0) {
    json below = json::array();
    for (Index p : d.belowConvexity) below.push_back(partName(p));
    report["convexity"] = {{"target", o.parts.convexity}, {"parts_below", below}};
  }
  report["parts"] = parts;
  report["parts_volume"] = number(volume);
  report["format"] = {{"parts", toString(output.format)}, {"single_file", output.singleFile}};
  json cuts = json::array();
  for (const CutRecord& c : d.cuts)
    cuts.push_back({{"rank", c.rank},
                    {"score", number(c.score)},
                    {"node", c.node},
                    {"children", {c.children[0], c.children[1]}},
                    {"region_a", c.regionA},
                    {"region_b", c.regionB},
                    {"alpha", c.alpha},
                    {"cost", number(c.cost)},
                    {"area", number(c.area)},
                    {"perimeter", number(c.perimeter)},
                    {"volumes", {number(c.volume[0]), number(c.volume[1])}},
                    {"tets", c.tets},
                    {"depth", c.depth},
                    {"banded", c.banded},
                    {"convexity", c.convexity},
                    {"neck", c.neck}});
  report["cuts"] = cuts;
  report["hierarchy"] = {{"solids", d.solids}, {"parts_short", d.partsShort}};
  const DecomposeStats& s = d.stats;
  report["stats"] = {{"tetgen_tets", s.tetgenTets},
                     {"split_tets", s.splitTets},
                     {"tets", s.tets},
                     {"repair_moves", s.repairMoves},
                     {"repair_rounds", s.repairRounds},
                     {"repair_merges", s.repairMerges},
                     {"smooth_iterations", s.smoothIterations},
                     {"inverted_tets", s.invertedTets}};
  const StageSeconds& t = s.seconds;
  report["seconds"] = {{"read", info.readSeconds},
                       {"segment", info.segmentationSeconds},
                       {"check", info.checkSeconds + t.check},
                       {"tetrahedralize", t.tetrahedralize},
                       {"decompose", t.decompose},
                       {"repair", t.repair},
                       {"extract", t.extract},
                       {"smooth", t.smooth},
                       {"hulls", info.hullSeconds},
                       {"write", writeSeconds}};
  report["repair"] = {{"method", info.repair},
                      {"faces_touched", info.repairFacesTouched},
                      {"volume_change", number(info.repairVolumeChange)}};
  report["warnings"] = info.warnings;
  // Paths need not be UTF-8: such bytes become U+FFFD rather than an exception.
  return report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {

/// Moves every finished file of `staging` into `target`, which holds files sealdec did not
/// write (--force): sealdec's own files from an earlier run (stale parts included) go
/// first, then each new file is renamed in. Every other entry of `target` stays.
void mergeInto(const fs::path& staging, const fs::path& target) {
  for (const fs::directory_entry& e : fs::directory_iterator(target)) {
    const std::string name = e.path().filename().string();
    if (isDecompositionFileName(name) && e.is_regular_file() && !e.is_symlink()) fs::remove(e.path());
  }
  for (const fs::directory_entry& e : fs::directory_iterator(staging))
    fs::rename(e.path(), target / e.path().filename());
  fs::remove(staging);
}

/// Swaps the finished folder in for a missing, empty or earlier output: the old one moves
/// aside first, so at every moment the target is either the old output or the complete new
/// one.
void swapInto(const fs::path& staging, const fs::path& target, const fs::path& old) {
  std::error_code ec;
  const bool replacing = fs::exists(target);
  if (replacing) fs::rename(target, old);
  fs::rename(staging, target, ec);
  if (ec) {
    if (replacing) fs::rename(old, target);
    throw Error(ErrorCode::WriteFailed, "cannot move the output to " + target.string() + ": " + ec.message());
  }
  // `old` was an empty folder or an output of sealdec's (checked just before).
  if (replacing) fs::remove_all(old, ec);
}

}  // namespace

void writeDecomposition(const fs::path& dir, const Decomposition& d, const RunInfo& info, bool force) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path target = fs::absolute(dir).lexically_normal();
  // The same rules as before the run: the folder may have changed since.
  checkOutputFolder(dir, OutputKind::Decomposition, {fs::path(info.input)}, force);
  const fs::path parent = target.parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw Error(ErrorCode::WriteFailed, "cannot create " + parent.string() + ": " + ec.message());

  // A sibling name no other run picks: the target's name, the process and a random tag.
  std::random_device entropy;
  const std::string tag = std::to_string(entropy()) + std::to_string(::getpid());
  std::string hidden(".");
  hidden += target.filename().string();
  const fs::path staging = parent / (hidden + ".tmp-" + tag);
  const fs::path old = parent / (hidden + ".old-" + tag);
  if (!fs::create_directory(staging, ec) || ec)
    throw Error(ErrorCode::WriteFailed, "cannot create " + staging.string() + (ec ? ": " + ec.message() : ""));
  try {
    writePartFiles(staging, d, info.hulls ? std::span<const ConvexHull>(*info.hulls) : std::span<const ConvexHull>(),
                   info.output);
    std::vector<std::int32_t> labels(d.facePart.begin(), d.facePart.end());
    writeSeg(staging / "faces.seg", labels);
    if (info.decomposedSurface) writeMesh(staging / "surface.obj", *info.decomposedSurface);
    const double seconds = secondsSince(start);
    writeFileBytes(staging / "report.json", decompositionReport(d, info, seconds));
    const FolderState state = inspectOutputFolder(target, OutputKind::Decomposition).state;
    if (state == FolderState::Foreign)
      mergeInto(staging, target);
    else
      swapInto(staging, target, old);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(staging, ec);
    throw Error(ErrorCode::WriteFailed, std::string("cannot write the output folder: ") + e.what());
  } catch (const Error& e) {
    fs::remove_all(staging, ec);
    // The staging folder is gone: name the file as it would have been in the output.
    std::string message = e.what();
    if (const auto at = message.find(staging.string()); at != std::string::npos)
      message.replace(at, staging.string().size(), target.string());
    throw Error(e.code(), message);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace sealdec
