// The benchmark behind the README's tables: runs the whole job on Princeton Segmentation
// Benchmark meshes and prints, per mesh, faces, tets, regions, cuts, parts, seconds per
// stage, whether the parts are sealed, and the benchmark's metrics against the mesh's
// human segmentations; then the means. Markdown on stdout, JSON with --json, or a single
// summary row with --summary (for sweeps over one option at a time).
//
//   sealdec_bench [--psb DIR] [--models "91 120 ..." | --all] [--seg human|vsa] [options]
//
// A mesh TetGen cannot take (282 and 302 self-intersect) goes through the repair of
// `sealdec decompose --repair auto`: the surface is repaired (repairSurface: locally, or
// rebuilt as a level set), segmented and decomposed, and every input face takes the part of
// the output face that stands for it (itself where the local repair kept it, else the
// nearest), so it is scored on the input's own faces. Its row says "repaired".
//
// Besides a count and `auto` (the library's autoProxyCount), --proxies takes candidate
// rules tied to the mesh, measured here before any of them goes into the library:
//   log:K0:S      K = K0 + S·log2(faces / 20000)
//   small:N0      autoProxyCount with its small-mesh threshold moved from 4,000 faces to N0:
//                 50·√(faces / N0) below N0 (at least 8), as autoProxyCount above
//   curve:F[:K0[:G]]  from the VSA distortion curve: K runs up a geometric grid (K0 = 8,
//                 then ×G = 1.25: 8, 10, 12, 15, …) and stops at the first K where the
//                 distortion drop per added proxy, to the next grid point, is below F × the
//                 one-proxy distortion
//   mean:C        K = C · ∫|H| dA / √area, the total absolute mean curvature (Σ over edges
//                 of |π − dihedral angle| · length / 2) made scale-free
//   gauss:C       K = C · Σ over vertices of |angle defect| / 4π, the total absolute
//                 Gaussian curvature in units of a sphere's
// each clamped to [8, faces].

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/resources.h"
#include "sealdec/metrics.h"
#include "sealdec/seg_io.h"
#include "sealdec/segment.h"
#include "sealdec/surface_repair.h"
#include "sealdec/topology.h"
#include "util/timing.h"

namespace fs = std::filesystem;
using namespace sealdec;

namespace {

const char* kPaperModels = "91 120 131 153 189 338 360 367";
const char* kAllModels = "2 22 42 62 91 120 131 153 162 189 202 222 242 282 302 338 360 367 382";

std::vector<std::vector<std::int32_t>> humanSegmentations(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".seg") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::vector<std::int32_t>> segs;
  for (const fs::path& f : files) segs.push_back(readSeg(f));
  return segs;
}

/// Σ over manifold edges of |π − exterior dihedral angle| · length / 2 (∫|H| dA), over √area.
double meanCurvatureMeasure(const TriMesh& mesh) {
  const EdgeTable edges = buildEdgeTable(mesh);
  double total = 0;
  for (Index e = 0; e < edges.numEdges(); ++e) {
    if (edges.faceCount(e) != 2) continue;
    const Index f0 = edges.edgeFaces[edges.faceOffsets[e]], f1 = edges.edgeFaces[edges.faceOffsets[e] + 1];
    // The edge as it runs in f0.
    const Triangle& t = mesh.faces[f0];
    Index from = kInvalid, to = kInvalid;
    for (int k = 0; k < 3; ++k)
      if (edges.faceEdges[3 * f0 + k] == e) {
        from = t[k];
        to = t[(k + 1) % 3];
      }
    if (from == kInvalid) continue;
    const double psi =
        exteriorDihedralAngle(mesh.points[from], mesh.points[to], faceNormal(mesh, f0), faceNormal(mesh, f1));
    total += std::abs(std::numbers::pi - psi) * norm(mesh.points[to] - mesh.points[from]) / 2;
  }
  return total / std::sqrt(surfaceArea(mesh));
}

/// Σ over vertices of |2π − Σ corner angles| / 4π.
double gaussCurvatureMeasure(const TriMesh& mesh) {
  std::vector<double> angleSum(mesh.numVertices(), 0.0);
  std::vector<char> used(mesh.numVertices(), 0);
  for (const Triangle& t : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = mesh.points[t[k]], b = mesh.points[t[(k + 1) % 3]], c = mesh.points[t[(k + 2) % 3]];
      const Vec3 u = b - a, v = c - a;
      angleSum[t[k]] += std::atan2(norm(cross(u, v)), dot(u, v));
      used[t[k]] = 1;
    }
  double total = 0;
  for (Index v = 0; v < mesh.numVertices(); ++v)
    if (used[v]) total += std::abs(2 * std::numbers::pi - angleSum[v]);
  return total / (4 * std::numbers::pi);
}

/// A proxy-count rule: a count, "auto", or one of the candidate rules of the file comment.
struct ProxyRule {
  std::string kind = "auto";  // count, auto, log, small, curve, mean, gauss
  double a = 0, b = 0, start = 8, growth = 1.25;

  static ProxyRule parse(const std::string& text) {
    ProxyRule r;
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.empty()) throw Error(ErrorCode::InvalidArgument, "empty");
    auto number = [&](std::size_t i) {
      if (i >= parts.size()) throw Error(ErrorCode::InvalidArgument, "a parameter is missing");
      try {
        std::size_t used = 0;
        const double v = std::stod(parts[i], &used);
        if (used == parts[i].size() && std::isfinite(v)) return v;
      } catch (const std::exception&) {
      }
      throw Error(ErrorCode::InvalidArgument, "'" + parts[i] + "' is not a number");
    };
    r.kind = parts[0];
    if (r.kind == "auto") return r;
    if (r.kind == "log") {
      r.a = number(1);
      r.b = number(2);
    } else if (r.kind == "small")
      r.a = number(1);
    else if (r.kind == "curve") {
      r.a = number(1);
      if (parts.size() > 2) r.start = number(2);
      if (parts.size() > 3) r.growth = number(3);
      if (!(r.start >= 1 && r.growth > 1)) throw Error(ErrorCode::InvalidArgument, "the grid needs K0 >= 1 and G > 1");
    } else if (r.kind == "mean" || r.kind == "gauss")
      r.a = number(1);
    else {
      std::size_t used = 0;
      r.kind = "count";
      try {
        r.a = std::stoi(parts[0], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || r.a < 1)
        throw Error(ErrorCode::InvalidArgument,
                    "expected a positive count, auto, log:K0:S, small:N0, curve:F[:K0[:G]], "
                    "mean:C or gauss:C");
    }
    return r;
  }

  /// The K for `mesh`, and the measure it was derived from (0 when none).
  int proxies(const TriMesh& mesh, VsaOptions vsa, double* measure) const {
    const double n = mesh.numFaces();
    auto clampK = [&](double k) { return static_cast<int>(std::clamp(std::round(k), std::min(8.0, n), n)); };
    *measure = 0;
    if (kind == "count") return static_cast<int>(a);
    if (kind == "auto") return autoProxyCount(mesh.numFaces());
    if (kind == "log") return clampK(a + b * std::log2(n / 20000.0));
    if (kind == "small")
      return n < a ? static_cast<int>(std::min(n, std::round(std::max(8.0, 50.0 * std::sqrt(n / a)))))
                   : autoProxyCount(mesh.numFaces());
    if (kind == "mean") return clampK(a * (*measure = meanCurvatureMeasure(mesh)));
    if (kind == "gauss") return clampK(a * (*measure = gaussCurvatureMeasure(mesh)));
    // curve
    vsa.proxies = 1;
    const double e1 = segmentSurface(mesh, vsa).distortion;
    std::vector<int> grid;
    for (double k = start; k <= std::min(400.0, n); k *= growth)
      if (grid.empty() || static_cast<int>(std::round(k)) > grid.back())
        grid.push_back(static_cast<int>(std::round(k)));
    if (grid.size() < 2) return static_cast<int>(std::min(n, start));
    vsa.proxies = grid[0];
    double previous = segmentSurface(mesh, vsa).distortion;
    for (std::size_t i = 0; i + 1 < grid.size(); ++i) {
      vsa.proxies = grid[i + 1];
      const double next = segmentSurface(mesh, vsa).distortion;
      if ((previous - next) / (grid[i + 1] - grid[i]) < a * e1) {
        *measure = previous / e1;
        return grid[i];
      }
      previous = next;
    }
    *measure = previous / e1;
    return grid.back();
  }
};

struct Row {
  std::string model;
  Index faces = 0, tets = 0;
  int regions = 0, proxies = 0;
  double measure = 0;
  std::size_t cuts = 0, parts = 0;
  double repair = 0, segment = 0, tetgen = 0, after = 0, total = 0;
  bool sealed = false;
  std::string repairMethod = "none";
  Index repairedFaces = 0;
  double repairVolumeChange = 0;
  SegmentationScores scores;
  std::string error;
};

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  sealdec::tuneProcessAllocator();  // as the sealdec program does, so that the stages compare
  CLI::App app{"sealdec benchmark on Princeton Segmentation Benchmark meshes"};
  std::string psb = (fs::path(__FILE__).parent_path() / "../../../shared/psb").lexically_normal().string();
  std::string models = kPaperModels, seg = "vsa", surfaceBoundary = "free", jsonPath, proxies = "auto", label,
              repair = "auto";
  bool all = false, summary = false;
  DecomposeOptions options;
  int threads = 0;
  app.add_option("--psb", psb, "Folder with off/ and seg/")->capture_default_str();
  app.add_option("--models", models, "Model ids, space separated")->capture_default_str();
  app.add_flag("--all", all, "All 19 shared meshes");
  app.add_option("--seg", seg, "Regions: human (the first human segmentation) or vsa")
      ->check(CLI::IsMember({"human", "vsa"}))
      ->capture_default_str();
  app.add_option(
         "--proxies", proxies,
         "VSA proxies: a count, auto, or a candidate rule log:K0:S, small:N0, curve:F[:K0[:G]], mean:C, gauss:C")
      ->capture_default_str();
  app.add_option("--surface-boundary", surfaceBoundary, "free or regions")
      ->check(CLI::IsMember({"free", "regions"}))
      ->capture_default_str();
  app.add_option("--lambda", options.cut.lambda)->capture_default_str();
  app.add_option("--concavity", options.cut.concavity)->capture_default_str();
  app.add_option("--surface-edge-weight", options.cut.surfaceEdgeWeight, "μ of the free rule")->capture_default_str();
  app.add_option("--spread", options.cut.surfaceEdgeSpread, "c0 of the free rule's f(ψ)")->capture_default_str();
  app.add_option("--floor", options.cut.surfaceEdgeFloor, "ε, the floor of the free rule's f(ψ)")
      ->capture_default_str();
  app.add_option("--min-seed-area", options.cut.minSeedAreaFraction)->capture_default_str();
  app.add_option("--tet-quality", options.tet.quality)->capture_default_str();
  app.add_option("--repair", repair,
                 "never (refuse what TetGen cannot take) or auto (repair it: locally where that suffices, else as a "
                 "voxel level set)")
      ->check(CLI::IsMember({"never", "auto"}))
      ->capture_default_str();
  app.add_option("--threads", threads, "Worker threads (0 = all)")->capture_default_str();
  app.add_option("--json", jsonPath, "Also write the rows as JSON");
  app.add_flag("--summary", summary,
               "Print one markdown row instead of the table: setting | mean 1−RI | mean 1−RI over the paper's "
               "eight | GCE | LCE | parts | total s | sealed");
  app.add_option("--label", label, "The setting's name in the summary row (default: the options)");
  CLI11_PARSE(app, argc, argv);
  if (all) models = kAllModels;
  options.cut.surfaceBoundary = surfaceBoundary == "free" ? SurfaceBoundary::Free : SurfaceBoundary::Regions;
  options.threads = static_cast<unsigned>(threads);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(threads));
  ProxyRule rule;
  try {
    rule = ProxyRule::parse(proxies);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "--proxies %s: %s\n", proxies.c_str(), e.what());
    return 2;
  }
  if (label.empty()) {
    label = (seg == "human" ? std::string("human regions") : "K=" + proxies) +
            " μ=" + formatNumber(options.cut.surfaceEdgeWeight) + " c0=" + formatNumber(options.cut.surfaceEdgeSpread) +
            " ε=" + formatNumber(options.cut.surfaceEdgeFloor) + " C=" + formatNumber(options.cut.concavity) +
            " seed=" + formatNumber(options.cut.minSeedAreaFraction) + " λ=" + formatNumber(options.cut.lambda) + " " +
            surfaceBoundary;
  }

  std::vector<Row> rows;
  std::istringstream ids(models);
  for (std::string id; ids >> id;) {
    Row row;
    row.model = id;
    try {
      const TriMesh input = readMesh(fs::path(psb) / "off" / (id + ".off"));
      const auto humans = humanSegmentations(fs::path(psb) / "seg" / id);
      row.faces = input.numFaces();

      // The surface decomposed, as `sealdec decompose --repair auto` chooses it.
      auto start = std::chrono::steady_clock::now();
      RepairOptions repairOptions;
      repairOptions.mode = repair == "never" ? RepairMode::Never : RepairMode::Auto;
      const RepairedSurface repaired = repairSurface(input, repairOptions);
      const TriMesh& mesh = repaired.rebuilt ? repaired.mesh : input;
      std::vector<Index> inputToMesh;  // per input face, its face of `mesh` (empty: the same)
      row.repairMethod = toString(repaired.method);
      if (!repaired.inputToSurface.empty()) {
        inputToMesh = repaired.inputToSurface;
        row.repairedFaces = repaired.mesh.numFaces();
        row.repairVolumeChange = repaired.volumeChange;
      }
      row.repair = secondsSince(start);

      std::vector<std::int32_t> regions;
      if (seg == "human") {
        regions = humans.at(0);
        if (!inputToMesh.empty()) {
          std::vector<std::int32_t> carried(mesh.numFaces());
          for (Index g = 0; g < mesh.numFaces(); ++g) carried[g] = regions[repaired.surfaceToInput[g]];
          regions = std::move(carried);
        }
      } else {
        start = std::chrono::steady_clock::now();
        VsaOptions vsa;
        vsa.proxies = rule.proxies(mesh, vsa, &row.measure);
        const VsaResult r = segmentSurface(mesh, vsa);
        row.segment = secondsSince(start);
        row.proxies = r.proxies;
        regions = r.labels;
      }
      std::vector<std::int32_t> sorted(regions);
      std::sort(sorted.begin(), sorted.end());
      row.regions = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
      start = std::chrono::steady_clock::now();
      const Decomposition d = decompose(mesh, regions, options);
      row.total = secondsSince(start) + row.segment + row.repair;
      const StageSeconds& s = d.stats.seconds;
      row.tetgen = s.tetrahedralize;
      row.after = row.total - s.tetrahedralize - row.repair;
      row.tets = d.stats.tets;
      row.cuts = d.cuts.size();
      row.parts = d.parts.size();
      double volume = 0;
      row.sealed = true;
      for (const Part& p : d.parts) {
        row.sealed = row.sealed && checkTopology(p.mesh).isClosedSolid();
        volume += signedVolume(p.mesh);
      }
      row.sealed = row.sealed && std::abs(volume - signedVolume(mesh)) <= 1e-9 * std::abs(signedVolume(mesh));
      std::vector<std::int32_t> candidate(input.numFaces());
      for (Index f = 0; f < input.numFaces(); ++f)
        candidate[f] = static_cast<std::int32_t>(d.facePart[inputToMesh.empty() ? f : inputToMesh[f]]);
      row.scores = averageScores(input, candidate, humans);
    } catch (const std::exception& e) {
      row.error = e.what();
    }
    rows.push_back(row);
    const Row& r = rows.back();
    if (!r.error.empty())
      std::fprintf(stderr, "%s: %s\n", r.model.c_str(), r.error.c_str());
    else
      std::fprintf(stderr, "%s%s: K %d (measure %.4g), %zu parts, %.2f s, 1-RI %.3f\n", r.model.c_str(),
                   r.repairMethod == "voxel" ? " (repaired)" : "", r.proxies, r.measure, r.parts, r.total,
                   r.scores.randIndex);
  }

  double sumRi = 0, sumGce = 0, sumLce = 0, sumCd = 0, sumParts = 0, sumTime = 0, sumRi8 = 0;
  int n = 0, nCd = 0, n8 = 0, failed = 0, unsealed = 0;
  std::set<std::string> paper;
  {
    std::istringstream p(kPaperModels);
    for (std::string id; p >> id;) paper.insert(id);
  }
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      ++failed;
      continue;
    }
    ++n;
    sumRi += r.scores.randIndex;
    sumGce += r.scores.gce;
    sumLce += r.scores.lce;
    sumParts += static_cast<double>(r.parts);
    sumTime += r.total;
    if (std::isfinite(r.scores.cutDiscrepancy)) {
      sumCd += r.scores.cutDiscrepancy;
      ++nCd;
    }
    if (paper.count(r.model)) {
      sumRi8 += r.scores.randIndex;
      ++n8;
    }
    if (!r.sealed) ++unsealed;
  }

  if (summary) {
    std::string sealed = unsealed == 0 && failed == 0 ? "yes" : "NO:";
    for (const Row& r : rows)
      if (!r.error.empty())
        sealed += " " + r.model + " failed";
      else if (!r.sealed)
        sealed += " " + r.model + " not sealed";
    if (n == 0) {
      std::printf("| %s | — | — | — | — | — | — | %s |\n", label.c_str(), sealed.c_str());
    } else {
      char ri8[32] = "—";
      if (n8) std::snprintf(ri8, sizeof ri8, "%.4f", sumRi8 / n8);
      std::printf("| %s | %.4f | %s | %.4f | %.4f | %.2f | %.1f | %s |\n", label.c_str(), sumRi / n, ri8, sumGce / n,
                  sumLce / n, sumParts / n, sumTime, sealed.c_str());
    }
  } else {
    std::printf(
        "| mesh | faces | tets | regions | cuts | parts | segment s | TetGen s | after TetGen s | total s | "
        "after/TetGen | sealed | 1−RI | GCE | LCE | CD |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|:---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
      if (!r.error.empty()) {
        std::printf("| %s | %u | | | | | | | | | | refused: %s | | | | |\n", r.model.c_str(), r.faces, r.error.c_str());
        continue;
      }
      const std::string name = r.repairMethod == "voxel" ? r.model + " repaired" : r.model;
      std::printf(
          "| %s | %u | %u | %d | %zu | %zu | %.3f | %.3f | %.3f | %.3f | %.2f | %s | %.3f | %.3f | %.3f | %.3f |\n",
          name.c_str(), r.faces, r.tets, r.regions, r.cuts, r.parts, r.segment, r.tetgen, r.after, r.total,
          r.after / r.tetgen, r.sealed ? "yes" : "NO", r.scores.randIndex, r.scores.gce, r.scores.lce,
          r.scores.cutDiscrepancy);
    }
    if (n)
      std::printf("| **mean** (%d) | | | | | %.1f | | | | %.3f | | | **%.3f** | %.3f | %.3f | %.3f |\n", n,
                  sumParts / n, sumTime / n, sumRi / n, sumGce / n, sumLce / n, nCd ? sumCd / nCd : NAN);
    if (n8 == 8 && n > 8)
      std::printf("\nMean 1−RI over the paper's eight: %.3f\n", sumRi8 / n8);
    else if (n8 && n8 < n)
      std::printf("\nMean 1−RI over the paper's models (%d of the eight): %.3f\n", n8, sumRi8 / n8);
  }

  if (!jsonPath.empty()) {
    nlohmann::json j = nlohmann::json::array();
    for (const Row& r : rows)
      j.push_back({{"model", r.model},
                   {"faces", r.faces},
                   {"tets", r.tets},
                   {"regions", r.regions},
                   {"proxies", r.proxies},
                   {"proxy_measure", r.measure},
                   {"cuts", r.cuts},
                   {"parts", r.parts},
                   {"repair", r.repairMethod},
                   {"repaired_faces", r.repairedFaces},
                   {"repair_volume_change", r.repairVolumeChange},
                   {"repair_seconds", r.repair},
                   {"segment_seconds", r.segment},
                   {"tetgen_seconds", r.tetgen},
                   {"after_tetgen_seconds", r.after},
                   {"total_seconds", r.total},
                   {"sealed", r.sealed},
                   {"rand_index", r.scores.randIndex},
                   {"gce", r.scores.gce},
                   {"lce", r.scores.lce},
                   {"cut_discrepancy", std::isfinite(r.scores.cutDiscrepancy) ? nlohmann::json(r.scores.cutDiscrepancy)
                                                                              : nlohmann::json()},
                   {"error", r.error}});
    std::ofstream(jsonPath) << j.dump(2) << '\n';
  }
  return failed ? 1 : 0;
}
