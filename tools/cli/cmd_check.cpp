// `sealdec check DIR --input MESH [--voxel-size H] [--json] [--no-topology]`: an
// independent check of a decomposition's output folder. It reads the part files back and
// trusts nothing else the decomposition wrote: report.json and faces.seg only tell how
// many parts there should be, so that a missing part file is named (core's
// verifyDecomposition does the checks themselves; see sealdec/verify.h).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_text.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/scene_io.h"
#include "sealdec/seg_io.h"
#include "sealdec/verify.h"

namespace sealdec::cli {
namespace {

namespace fs = std::filesystem;

struct CheckArgs {
  fs::path dir;
  fs::path input;
  double voxelSize = 0;
  bool json = false;
  bool noTopology = false;
};

/// The part number of a file named part-NNN.EXT (EXT a part format: obj, off, ply, stl,
/// glb), or -1; `format` is set to EXT's.
long partNumber(const std::string& name, PartFormat& format) {
  if (name.size() < 10 || name.rfind("part-", 0) != 0 || name[name.size() - 4] != '.') return -1;
  const std::optional<PartFormat> f = partFormatFromName(name.substr(name.size() - 3));
  if (!f) return -1;
  format = *f;
  const std::string digits = name.substr(5, name.size() - 9);
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stol(digits);
}

/// What the folder holds: the part files present, and how many parts its report and
/// label file say there are.
struct FolderContents {
  std::size_t expected = 0;  ///< parts the folder should hold
  std::string expectedFrom;  ///< where that count came from, for messages
  std::vector<std::string> failures;
  std::vector<std::string> missingFiles;
  std::vector<std::string> names;  ///< of the parts read, in part order
  std::vector<TriMesh> parts;
  std::vector<std::string> expectedNames;  ///< per part the folder should hold, what it is called
  /// The parts' files store 32-bit floats (STL, glTF): the input is compared with its
  /// coordinates rounded the same way, so that their faces still match bit for bit.
  bool floatCoordinates = false;
};

/// A part file read back: a mesh file, or a glTF binary of one mesh.
TriMesh readPartFile(const fs::path& path, PartFormat format) {
  if (format != PartFormat::Glb) return readMesh(path);
  std::vector<ReadNamedMesh> read = readGlb(readFileBytes(path), path.string());
  if (read.size() != 1) throw Error(ErrorCode::ParseError, path.string() + ": a part file holds one mesh");
  return std::move(read[0].mesh);
}

/// The parts of a folder written with --single-file (parts.obj or parts.glb), named
/// FILE:part-NNN; false when it has no such file.
bool readSingleFile(const fs::path& dir, FolderContents& c) {
  if (!fs::exists(dir / "parts.obj") && !fs::exists(dir / "parts.glb")) return false;
  c.floatCoordinates = !fs::exists(dir / "parts.obj");
  try {
    OutputParts read = readOutputParts(dir);
    c.names = std::move(read.names);
    c.parts = std::move(read.meshes);
  } catch (const Error& e) {
    c.failures.push_back(std::string("the parts' file cannot be read: ") + e.what());
  }
  c.expectedNames = c.names;
  for (std::size_t i = c.names.size(); i < c.expected; ++i) {
    c.expectedNames.push_back(partName(i));
    c.missingFiles.push_back(partName(i));
    c.failures.push_back(partName(i) + ": missing from the parts' file (" + c.expectedFrom + " counts " +
                         std::to_string(c.expected) + " parts)");
  }
  return true;
}

FolderContents readFolder(const fs::path& dir, Index inputFaces) {
  FolderContents c;
  long highest = -1;
  PartFormat format = PartFormat::Obj;
  for (const auto& entry : fs::directory_iterator(dir)) {
    highest = std::max(highest, partNumber(entry.path().filename().string(), format));
  }
  c.expected = static_cast<std::size_t>(highest + 1);
  c.expectedFrom = "the part files present";
  const fs::path reportPath = dir / "report.json";
  if (fs::exists(reportPath)) {
    std::ifstream in(reportPath);
    const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (report.is_discarded() || !report.contains("parts") || !report["parts"].is_array()) {
      c.failures.push_back("report.json: cannot be read as a decomposition report");
    } else if (report["parts"].size() >= c.expected) {
      c.expected = report["parts"].size();
      c.expectedFrom = "report.json";
    }
  }
  const fs::path segPath = dir / "faces.seg";
  if (fs::exists(segPath)) {
    try {
      const std::vector<std::int32_t> labels = readSeg(segPath);
      if (labels.size() != inputFaces) {
        c.failures.push_back("faces.seg: " + std::to_string(labels.size()) + " labels but the input has " +
                             std::to_string(inputFaces) + " faces");
      }
      const std::int32_t top = *std::max_element(labels.begin(), labels.end());
      if (top >= 0 && static_cast<std::size_t>(top) + 1 > c.expected) {
        c.expected = static_cast<std::size_t>(top) + 1;
        c.expectedFrom = "faces.seg";
      }
    } catch (const Error& e) {
      c.failures.push_back(std::string("faces.seg: ") + e.what());
    }
  }
  if (highest < 0 && readSingleFile(dir, c)) {
    if (c.expected == 0 && c.parts.empty()) c.failures.push_back(dir.string() + ": no parts");
    return c;
  }
  c.floatCoordinates = format == PartFormat::Stl || format == PartFormat::Glb;
  for (std::size_t i = 0; i < c.expected; ++i) {
    const std::string name = partFileName(i, format);
    c.expectedNames.push_back(name);
    const fs::path path = dir / name;
    if (!fs::exists(path)) {
      c.missingFiles.push_back(name);
      c.failures.push_back(name + ": missing (" + c.expectedFrom + " counts " + std::to_string(c.expected) + " parts)");
      continue;
    }
    try {
      c.parts.push_back(readPartFile(path, format));
      c.names.push_back(name);
    } catch (const Error& e) {
      c.failures.push_back(name + ": cannot be read: " + e.what());
    }
  }
  if (c.expected == 0) c.failures.push_back(dir.string() + ": no part files");
  return c;
}

const char* yesNo(bool checked, bool value) { return !checked ? "-" : (value ? "yes" : "no"); }

nlohmann::json confirmationJson(const ExactConfirmation& c) {
  nlohmann::json j = {{"decided_by", c.decidedBy()}};
  if (c.ran) {
    j["flagged_voxels"] = c.flaggedVoxels;
    j["confirmed_voxels"] = c.confirmedVoxels;
    j["confirmed_volume"] = c.confirmedVolume;
    j["seconds"] = c.seconds;
  }
  return j;
}

/// "exact" when any of the confirmations ran, else "voxel".
const char* decidedBy(std::initializer_list<const ExactConfirmation*> confirmations) {
  for (const ExactConfirmation* c : confirmations)
    if (c->ran) return "exact";
  return "voxel";
}

nlohmann::json toJson(const CheckArgs& args, const FolderContents& folder, const VerifyReport& r, bool ok,
                      const std::vector<std::string>& failures) {
  nlohmann::json parts = nlohmann::json::array();
  for (const PartVerdict& p : r.parts) {
    nlohmann::json j = {{"file", p.name},
                        {"faces", p.faces},
                        {"area", p.area},
                        {"closure", p.closure},
                        {"exact_volume", p.exactVolume},
                        {"voxel_volume", p.voxelVolume},
                        {"voxel_tolerance", p.voxelTolerance},
                        {"leaked_volume", p.leakedVolume},
                        {"voxel_volume_exact", confirmationJson(p.voxelVolumeExact)},
                        {"leak", confirmationJson(p.leakExact)},
                        {"decided_by",
                         {{"topology", "exact"},
                          {"closure", "exact"},
                          {"exact_volume", "exact"},
                          {"voxel_volume", p.voxelVolumeExact.decidedBy()},
                          {"leak", p.leakExact.decidedBy()}}},
                        {"ok", p.ok},
                        {"failures", p.failures}};
    if (p.topologyChecked) {
      j["closed"] = p.closed;
      j["manifold"] = p.manifold;
      j["oriented"] = p.oriented;
      j["topology_problems"] = p.topologyProblems;
    }
    parts.push_back(j);
  }
  // Every pair the voxel test flagged (its volume above the tolerance), with what the
  // exact test made of it; the failed ones again on their own.
  nlohmann::json flaggedPairs = nlohmann::json::array(), failedPairs = nlohmann::json::array();
  double worst = 0;
  const char* overlapsDecidedBy = "voxel";
  for (const OverlapVerdict& o : r.overlaps) {
    worst = std::max(worst, o.volume);
    if (o.exact.ran) {
      overlapsDecidedBy = "exact";
      nlohmann::json j = confirmationJson(o.exact);
      j.update({{"a", r.parts[o.a].name},
                {"b", r.parts[o.b].name},
                {"voxel_volume", o.volume},
                {"tolerance", o.tolerance},
                {"ok", o.ok}});
      flaggedPairs.push_back(j);
    }
    if (!o.ok) {
      failedPairs.push_back({{"a", r.parts[o.a].name},
                             {"b", r.parts[o.b].name},
                             {"volume", o.exact.confirmedVolume},
                             {"voxel_volume", o.volume},
                             {"tolerance", o.tolerance},
                             {"decided_by", o.exact.decidedBy()}});
    }
  }
  return {{"ok", ok},
          {"dir", args.dir.string()},
          {"input", args.input.string()},
          {"voxel_size", r.voxelSize},
          {"topology_checked", !args.noTopology},
          {"seconds", r.seconds},
          {"exact_seconds", r.exactSeconds},
          {"files",
           {{"expected_parts", folder.expected}, {"missing", folder.missingFiles}, {"ok", folder.failures.empty()}}},
          {"parts", parts},
          {"volume_sum",
           {{"input", r.inputVolume},
            {"parts", r.partsVolume},
            {"relative_error", r.volumeSumError},
            {"ok", r.volumeSumOk},
            {"decided_by", "exact"}}},
          {"overlaps",
           {{"pairs_tested", r.overlaps.size()},
            {"max_volume", worst},
            {"flagged", flaggedPairs},
            {"failed", failedPairs},
            {"ok", r.overlapsOk},
            {"decided_by", overlapsDecidedBy}}},
          {"missing_volume",
           {{"volume", r.missingVolume},
            {"extra_volume", r.extraVolume},
            {"tolerance", r.missingTolerance},
            {"missing_exact", confirmationJson(r.missingExact)},
            {"extra_exact", confirmationJson(r.extraExact)},
            {"ok", r.missingOk},
            {"decided_by", decidedBy({&r.missingExact, &r.extraExact})}}},
          {"faces",
           {{"input_faces", r.faces.inputFaces},
            {"missing", r.faces.missing},
            {"duplicated", r.faces.duplicated},
            {"reversed", r.faces.reversed},
            {"cut_faces", r.faces.cutFaces},
            {"unmatched_cut_faces", r.faces.unmatchedCutFaces},
            {"ok", r.faces.ok},
            {"decided_by", "exact"}}},
          {"failures", failures}};
}

void printTable(const CheckArgs& args, const FolderContents& folder, const VerifyReport& r, bool ok,
                const std::vector<std::string>& failures) {
  std::printf("%s (input %s, voxel size %.6g)\n", args.dir.string().c_str(), args.input.string().c_str(), r.voxelSize);
  std::printf("  %-14s %8s %6s %8s %8s %16s %16s  %s\n", "file", "faces", "closed", "manifold", "oriented",
              "exact volume", "voxel volume", "verdict");
  // One row per part the folder should hold, in part order; a file absent or unreadable
  // gets a row of its own.
  std::size_t next = 0;
  for (std::size_t i = 0; i < folder.expectedNames.size(); ++i) {
    const std::string& name = folder.expectedNames[i];
    if (next >= r.parts.size() || r.parts[next].name != name) {
      const bool missing =
          std::find(folder.missingFiles.begin(), folder.missingFiles.end(), name) != folder.missingFiles.end();
      std::printf("  %-14s %8s %6s %8s %8s %16s %16s  %s\n", name.c_str(), "-", "-", "-", "-", "-", "-",
                  missing ? "MISSING" : "UNREADABLE");
      continue;
    }
    const PartVerdict& p = r.parts[next++];
    std::printf("  %-14s %8u %6s %8s %8s %16.9g %16.9g  %s\n", p.name.c_str(), p.faces,
                yesNo(p.topologyChecked, p.closed), yesNo(p.topologyChecked, p.manifold),
                yesNo(p.topologyChecked, p.oriented), p.exactVolume, p.voxelVolume, p.ok ? "ok" : "FAILED");
  }
  // What the exact test made of what the voxel tests flagged, a line each, under the
  // verdict it decided.
  auto printConfirmation = [&](const std::string& what, const ExactConfirmation& c, double voxelMeasure,
                               double tolerance, bool ok) {
    if (!c.ran) return;
    std::printf(
        "    %s: voxel measure %.3g above tolerance %.3g; exact point location confirms %llu of %llu "
        "voxels tested (volume %.3g, %.3f s)  %s (exact)\n",
        what.c_str(), voxelMeasure, tolerance, static_cast<unsigned long long>(c.confirmedVoxels),
        static_cast<unsigned long long>(c.flaggedVoxels), c.confirmedVolume, c.seconds, ok ? "ok" : "FAILED");
  };
  for (const PartVerdict& p : r.parts) {
    printConfirmation(p.name + " voxel volume", p.voxelVolumeExact, std::abs(p.voxelVolume - p.exactVolume),
                      p.voxelTolerance, p.voxelVolumeExact.confirmedVolume <= p.voxelTolerance);
    printConfirmation(p.name + " leak", p.leakExact, p.leakedVolume, p.voxelTolerance,
                      p.leakExact.confirmedVolume <= p.voxelTolerance);
  }
  double worst = 0;
  const char* overlapsDecidedBy = "voxel";
  for (const OverlapVerdict& o : r.overlaps) {
    worst = std::max(worst, o.volume);
    if (o.exact.ran) overlapsDecidedBy = "exact";
  }
  std::printf("  volume sum      %.12g vs input %.12g, relative error %.2g  %s (exact)\n", r.partsVolume, r.inputVolume,
              r.volumeSumError, r.volumeSumOk ? "ok" : "FAILED");
  std::printf("  overlaps        %zu pairs tested, largest voxel volume %.3g  %s (%s)\n", r.overlaps.size(), worst,
              r.overlapsOk ? "ok" : "FAILED", overlapsDecidedBy);
  for (const OverlapVerdict& o : r.overlaps)
    printConfirmation(r.parts[o.a].name + " and " + r.parts[o.b].name, o.exact, o.volume, o.tolerance, o.ok);
  std::printf("  missing volume  %.3g, extra %.3g (voxel volumes, tolerance %.3g)  %s (%s)\n", r.missingVolume,
              r.extraVolume, r.missingTolerance, r.missingOk ? "ok" : "FAILED",
              decidedBy({&r.missingExact, &r.extraExact}));
  printConfirmation("missing", r.missingExact, r.missingVolume, r.missingTolerance,
                    r.missingExact.confirmedVolume <= r.missingTolerance);
  printConfirmation("extra", r.extraExact, r.extraVolume, r.missingTolerance,
                    r.extraExact.confirmedVolume <= r.missingTolerance);
  std::printf(
      "  faces           %u input faces: %u missing, %u duplicated, %u reversed; %u cut faces, %u "
      "unmatched  %s (exact)\n",
      r.faces.inputFaces, r.faces.missing, r.faces.duplicated, r.faces.reversed, r.faces.cutFaces,
      r.faces.unmatchedCutFaces, r.faces.ok ? "ok" : "FAILED");
  for (const std::string& f : failures) std::printf("  problem: %s\n", f.c_str());
  std::printf("%s: %s (%.2f s, of which exact confirmation %.2f s)\n", ok ? "PASSED" : "FAILED",
              ok ? "a sealed decomposition" : (std::to_string(failures.size()) + " problem(s)").c_str(), r.seconds,
              r.exactSeconds);
}

}  // namespace

void addCheckCommand(CLI::App& app, int& status) {
  auto* cmd = app.add_subcommand("check",
                                 "Independent check of a decomposition's output folder: every part "
                                 "closed, volumes summing to the input's, no overlaps, nothing missing "
                                 "(voxel tests, each voxel they flag confirmed by exact point location); "
                                 "exits 1 when a check fails");
  auto args = std::make_shared<CheckArgs>();
  cmd->add_option("dir", args->dir, "Output folder of sealdec decompose")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--input", args->input, "The mesh that was decomposed")->required()->check(CLI::ExistingFile);
  cmd->add_option("--voxel-size", args->voxelSize,
                  "Voxel size of the level sets (default: bounding-box "
                  "diagonal / 256)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "Print one JSON object instead of the table");
  cmd->add_flag("--no-topology", args->noTopology,
                "Skip the topology test (the closure and voxel tests "
                "still run)");
  cmd->callback([&status, args] {
    // After a voxel repair the parts are of the rebuilt surface the decomposition wrote
    // beside them; faces.seg still speaks of the input's faces.
    const TriMesh original = readMesh(args->input);
    const fs::path rebuilt = args->dir / "surface.obj";
    const bool wasRebuilt = fs::exists(rebuilt);
    TriMesh input = wasRebuilt ? readMesh(rebuilt) : original;
    if (wasRebuilt && !args->json)
      std::printf("the input was rebuilt before decomposing: checking the parts against %s\n",
                  rebuilt.string().c_str());
    FolderContents folder = readFolder(args->dir, original.numFaces());
    if (folder.floatCoordinates)
      for (Vec3& p : input.points)
        p = {double{static_cast<float>(p.x)}, double{static_cast<float>(p.y)}, double{static_cast<float>(p.z)}};
    VerifyOptions options;
    options.voxelSize = args->voxelSize;
    options.topology = !args->noTopology;
    options.partNames = folder.names;
    const VerifyReport report = verifyDecomposition(input, folder.parts, options);
    std::vector<std::string> failures = folder.failures;
    failures.insert(failures.end(), report.failures.begin(), report.failures.end());
    const bool ok = failures.empty();
    if (args->json) {
      std::cout << jsonText(toJson(*args, folder, report, ok, failures), 2) << '\n';
    } else {
      printTable(*args, folder, report, ok, failures);
    }
    if (!ok) status = kExitVerdictNegative;
  });
}

}  // namespace sealdec::cli
