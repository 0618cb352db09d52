// `sealdec eval`: scores a segmentation against human ones with the Princeton
// Segmentation Benchmark's metrics (core/include/sealdec/metrics.h).
//
//   sealdec eval CANDIDATE.seg --mesh MESH --human SEG_OR_DIR... [--json]
//   sealdec eval CANDIDATE.seg --psb PSB_DIR [--json]
//   sealdec eval --batch CANDIDATE_DIR --psb PSB_DIR [--json]
//
// With --psb, a candidate's mesh id N comes from its path (N.seg or N/faces.seg); its
// mesh is PSB_DIR/off/N.off and its humans PSB_DIR/seg/N/*.seg. --mesh and --human
// override either. A mesh's score is the mean over its human segmentations; a batch's,
// the mean over its meshes (the benchmark's convention), the cut discrepancy over the
// meshes and humans where it is defined.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_text.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/metrics.h"
#include "sealdec/seg_io.h"

namespace sealdec::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  fs::path candidate;
  fs::path mesh;
  std::vector<fs::path> humans;
  fs::path psb;
  fs::path batch;
  bool json = false;
};

/// One candidate's scores on one mesh, averaged over its human segmentations.
struct MeshResult {
  std::string id;
  fs::path candidate, mesh;
  SegmentationScores mean;
  std::size_t humans = 0;
  std::size_t cutDiscrepancyDefined = 0;
};

/// The .seg files a --human argument names: the file itself, or a folder's *.seg in
/// name order.
std::vector<fs::path> segFilesOf(const fs::path& path) {
  if (!fs::is_directory(path)) return {path};
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(path))
    if (entry.is_regular_file() && entry.path().extension() == ".seg") files.push_back(entry.path());
  if (files.empty()) throw Error(ErrorCode::FileNotFound, path.string() + ": no .seg files in this folder");
  std::sort(files.begin(), files.end());
  return files;
}

/// The benchmark's mesh id of a candidate: N for N.seg, N for N/faces.seg.
std::string meshIdOf(const fs::path& candidate) {
  if (candidate.filename() == "faces.seg") {
    const fs::path parent = candidate.parent_path().filename();
    if (!parent.empty()) return parent.string();
  }
  return candidate.stem().string();
}

/// Numeric ids in numeric order ("2" < "10"), then any others by name.
bool idLess(const std::string& a, const std::string& b) {
  auto numeric = [](const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
  };
  const bool na = numeric(a), nb = numeric(b);
  if (na != nb) return na;
  if (na && a.size() != b.size()) return a.size() < b.size();
  return a < b;
}

MeshResult evaluateOne(const std::string& id, const fs::path& candidatePath, const fs::path& meshPath,
                       const std::vector<fs::path>& humanArgs) {
  MeshResult r;
  r.id = id;
  r.candidate = candidatePath;
  r.mesh = meshPath;
  const TriMesh mesh = readMesh(meshPath);
  const std::vector<std::int32_t> candidate = readSeg(candidatePath);
  checkSegMatches(candidate, mesh.numFaces(), candidatePath.string());
  const SegmentationEvaluator evaluator(mesh);
  std::vector<SegmentationScores> scores;
  for (const fs::path& arg : humanArgs)
    for (const fs::path& file : segFilesOf(arg)) {
      const std::vector<std::int32_t> human = readSeg(file);
      checkSegMatches(human, mesh.numFaces(), file.string());
      scores.push_back(evaluator.compare(candidate, human));
    }
  r.humans = scores.size();
  r.mean = meanScores(scores, &r.cutDiscrepancyDefined);
  return r;
}

/// The candidates of a batch folder: N.seg files and N/faces.seg, by mesh id.
std::vector<std::pair<std::string, fs::path>> batchCandidates(const fs::path& dir) {
  std::vector<std::pair<std::string, fs::path>> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path p = entry.path();
    if (entry.is_regular_file() && p.extension() == ".seg")
      found.emplace_back(p.stem().string(), p);
    else if (entry.is_directory() && fs::is_regular_file(p / "faces.seg"))
      found.emplace_back(p.filename().string(), p / "faces.seg");
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return idLess(a.first, b.first); });
  for (std::size_t i = 1; i < found.size(); ++i)
    if (found[i].first == found[i - 1].first)
      throw Error(ErrorCode::InvalidArgument, "two candidates for mesh " + found[i].first + ": " +
                                                  found[i - 1].second.string() + " and " + found[i].second.string());
  if (found.empty())
    throw Error(ErrorCode::FileNotFound, dir.string() + ": no N.seg or N/faces.seg candidates in this folder");
  return found;
}

fs::path psbMesh(const fs::path& psb, const std::string& id) {
  const fs::path mesh = psb / "off" / (id + ".off");
  if (!fs::is_regular_file(mesh))
    throw Error(ErrorCode::FileNotFound, mesh.string() + ": no benchmark mesh for candidate " + id +
                                             " (name candidates N.seg or N/faces.seg, or give --mesh and --human)");
  return mesh;
}

fs::path psbHumans(const fs::path& psb, const std::string& id) {
  const fs::path dir = psb / "seg" / id;
  if (!fs::is_directory(dir))
    throw Error(ErrorCode::FileNotFound, dir.string() + ": no human segmentations for candidate " + id);
  return dir;
}

nlohmann::json number(double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); }

nlohmann::json scoresJson(const SegmentationScores& s) {
  return {{"rand_index", number(s.randIndex)},
          {"gce", number(s.gce)},
          {"lce", number(s.lce)},
          {"gce_faces", number(s.gceFaces)},
          {"lce_faces", number(s.lceFaces)},
          {"hamming", number(s.hamming)},
          {"hamming_rm", number(s.hammingRm)},
          {"hamming_rf", number(s.hammingRf)},
          {"cut_discrepancy", number(s.cutDiscrepancy)}};
}

std::string fixed(double x) {
  if (std::isnan(x)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", x);
  return buf;
}

void printSingle(const MeshResult& r) {
  std::cout << "candidate  " << r.candidate.string() << '\n'
            << "mesh       " << r.mesh.string() << '\n'
            << "humans     " << r.humans << "\n\n";
  std::printf("%-28s %8s %7s\n", "metric (mean over humans)", "mean", "count");
  auto row = [&](const char* name, double value, std::size_t count) {
    std::printf("%-28s %8s %7zu\n", name, fixed(value).c_str(), count);
  };
  const SegmentationScores& s = r.mean;
  row("1 - Rand Index", s.randIndex, r.humans);
  row("GCE", s.gce, r.humans);
  row("LCE", s.lce, r.humans);
  row("GCE, face counts", s.gceFaces, r.humans);
  row("LCE, face counts", s.lceFaces, r.humans);
  row("Hamming", s.hamming, r.humans);
  row("Hamming missing (Rm)", s.hammingRm, r.humans);
  row("Hamming false alarm (Rf)", s.hammingRf, r.humans);
  row("Cut discrepancy", s.cutDiscrepancy, r.cutDiscrepancyDefined);
}

void printBatch(const std::vector<MeshResult>& results, const SegmentationScores& mean, std::size_t cdMeshes) {
  std::printf("%-8s %6s %8s %8s %8s %8s %8s %8s %8s\n", "mesh", "humans", "1-RI", "GCE", "LCE", "Hamming", "Rm", "Rf",
              "CD");
  auto line = [](const std::string& id, const std::string& humans, const SegmentationScores& s) {
    std::printf("%-8s %6s %8s %8s %8s %8s %8s %8s %8s\n", id.c_str(), humans.c_str(), fixed(s.randIndex).c_str(),
                fixed(s.gce).c_str(), fixed(s.lce).c_str(), fixed(s.hamming).c_str(), fixed(s.hammingRm).c_str(),
                fixed(s.hammingRf).c_str(), fixed(s.cutDiscrepancy).c_str());
  };
  for (const MeshResult& r : results) line(r.id, std::to_string(r.humans), r.mean);
  line("mean", "", mean);
  std::printf("(%zu meshes; cut discrepancy over the %zu where it is defined)\n", results.size(), cdMeshes);
}

void runEval(const EvalArgs& a) {
  if (!a.batch.empty()) {
    std::vector<MeshResult> results;
    for (const auto& [id, candidate] : batchCandidates(a.batch))
      results.push_back(evaluateOne(id, candidate, psbMesh(a.psb, id), {psbHumans(a.psb, id)}));
    std::vector<SegmentationScores> perMesh;
    for (const MeshResult& r : results) perMesh.push_back(r.mean);
    std::size_t cdMeshes = 0;
    const SegmentationScores mean = meanScores(perMesh, &cdMeshes);
    if (a.json) {
      nlohmann::json meshes = nlohmann::json::array();
      for (const MeshResult& r : results) {
        nlohmann::json j = scoresJson(r.mean);
        j["id"] = r.id;
        j["candidate"] = r.candidate.string();
        j["humans"] = r.humans;
        meshes.push_back(std::move(j));
      }
      nlohmann::json m = scoresJson(mean);
      m["meshes"] = results.size();
      m["cut_discrepancy_meshes"] = cdMeshes;
      std::cout << jsonText(nlohmann::json{{"meshes", meshes}, {"mean", m}}, 2) << '\n';
    } else {
      printBatch(results, mean, cdMeshes);
    }
    return;
  }

  if (a.candidate.empty())
    throw Error(ErrorCode::InvalidArgument, "eval needs a CANDIDATE.seg, or --batch CANDIDATE_DIR with --psb");
  const std::string id = meshIdOf(a.candidate);
  if (a.psb.empty() && (a.mesh.empty() || a.humans.empty()))
    throw Error(ErrorCode::InvalidArgument, "eval needs --mesh and --human, or --psb to find them");
  const fs::path mesh = !a.mesh.empty() ? a.mesh : psbMesh(a.psb, id);
  const std::vector<fs::path> humans = !a.humans.empty() ? a.humans : std::vector<fs::path>{psbHumans(a.psb, id)};
  const MeshResult r = evaluateOne(id, a.candidate, mesh, humans);
  if (a.json) {
    nlohmann::json j = scoresJson(r.mean);
    j["humans"] = r.humans;
    j["cut_discrepancy_count"] = r.cutDiscrepancyDefined;
    j["candidate"] = r.candidate.string();
    j["mesh"] = r.mesh.string();
    std::cout << jsonText(j, 2) << '\n';
  } else {
    printSingle(r);
  }
}

}  // namespace

void addEvalCommand(CLI::App& app, int& /*status*/) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd =
      app.add_subcommand("eval",
                         "Score a segmentation against human ones with the Princeton Segmentation Benchmark's metrics "
                         "(1 - Rand Index, GCE, LCE, Hamming with missing/false-alarm rates, cut discrepancy)");
  cmd->footer(
      "Examples:\n"
      "  sealdec eval out/faces.seg --mesh 91.off --human psb/seg/91\n"
      "  sealdec eval 91.seg --psb psb            (mesh psb/off/91.off, humans psb/seg/91/*.seg)\n"
      "  sealdec eval --batch results --psb psb   (every results/N.seg or results/N/faces.seg)\n"
      "Each score is the mean over the human segmentations; a batch's mean is over its meshes.\n"
      "The cut discrepancy is undefined (n/a, null in JSON) when a segmentation has no cut.");
  auto* candidate =
      cmd->add_option("candidate", args->candidate, "Segmentation to score (.seg)")->check(CLI::ExistingFile);
  auto* mesh =
      cmd->add_option("--mesh", args->mesh, "Mesh the labels refer to (OFF, OBJ, PLY, STL)")->check(CLI::ExistingFile);
  auto* human = cmd->add_option("--human", args->humans, "Human segmentations: .seg files or folders of them")
                    ->check(CLI::ExistingPath);
  auto* psb = cmd->add_option("--psb", args->psb,
                              "Benchmark folder with off/N.off and seg/N/*.seg; finds the mesh and humans of "
                              "candidate N")
                  ->check(CLI::ExistingDirectory);
  cmd->add_option("--batch", args->batch, "Score every N.seg or N/faces.seg in this folder (needs --psb)")
      ->check(CLI::ExistingDirectory)
      ->needs(psb)
      ->excludes(candidate)
      ->excludes(mesh)
      ->excludes(human);
  cmd->add_flag("--json", args->json, "Print one JSON object instead of a table");
  cmd->callback([args] { runEval(*args); });
}

}  // namespace sealdec::cli
