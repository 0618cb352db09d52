// The max-flow benchmark behind the README's comparison: sealdec's Boykov–Kolmogorov
// (core/src/cut/maxflow.cpp) against Boost.Graph's boykov_kolmogorov_max_flow, on the
// decomposition's own graphs. Each input is decomposed sequentially as `sealdec
// decompose` does by default (VSA regions with an automatic proxy count, free surface
// boundary) and every cut's graph — buildCutGraph, exactly what cutSubMesh solves — is
// solved three ways: ours with the distance hints (as the pipeline does), ours without,
// and Boost's. Flow values must agree to 1e-9 relative (exit 1 otherwise). A solve's time
// is the median of --runs; building a solver's graph is not timed (ours builds its CSR
// arrays inside solve(), so that part counts against ours). Markdown on stdout.
//
//   sealdec_maxflow_bench [MESH [REGIONS.seg]]... [--psb DIR] [--runs N] [--per-cut] [--ours-only]
//   sealdec_maxflow_bench --banded [--exact-cut-tets N] [--coarsest N] [--rounds R] [--hops K] [--labels] [MESH]...
//
// --ours-only times only ours with the hints (to compare two builds of it on large inputs,
// where Boost's solve and its graph's construction take long); the other columns are 0.
// --banded compares the exact cut with the multilevel banded cut (cut/banded_cut.h) instead:
// the decomposition is replayed as the pipeline makes it with CutOptions::exactCutTets = N
// (banded cuts above N tets), and every cut of more than N tets is solved both ways (median
// of --runs each): seconds, the banded cost over the exact one, and the nodes whose side
// differs. Exit 1 when a banded cost is below the exact one (impossible for a valid cut) or
// differs from the pipeline's. --labels also runs the whole decompose() (2 threads) with
// exactCutTets = 0 and = N and counts the input faces whose final part differs.

#include <CLI/CLI.hpp>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cut/banded_cut.h"
#include "cut/maxflow.h"
#include "decompose_steps.h"
#include "sealdec/decompose.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/seg_io.h"
#include "sealdec/segment.h"

namespace fs = std::filesystem;
using namespace sealdec;

namespace {

const char* kPaperModels[] = {"91", "120", "131", "153", "189", "338", "360", "367"};

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

// Boost's graph: the cut graph's nodes, then the source and the sink; every arc and
// t-link as an edge with its reverse, as boykov_kolmogorov_max_flow requires.
using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
struct BoostVertex {
  boost::default_color_type color{};
  long distance = 0;
  Traits::edge_descriptor predecessor;
};
struct BoostEdge {
  double capacity = 0, residual = 0;
  Traits::edge_descriptor reverse;
};
using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, BoostVertex, BoostEdge>;

void addBoostEdge(BoostGraph& g, std::size_t u, std::size_t v, double forward, double backward) {
  const auto a = boost::add_edge(u, v, BoostEdge{forward, 0, {}}, g).first;
  const auto b = boost::add_edge(v, u, BoostEdge{backward, 0, {}}, g).first;
  g[a].reverse = b;
  g[b].reverse = a;
}

BoostGraph toBoost(const CutGraph& graph) {
  const std::size_t n = graph.nodes, source = n, sink = n + 1;
  BoostGraph g(n + 2);
  for (const FlowEdge& e : graph.arcs)
    if (e.u != e.v) addBoostEdge(g, e.u, e.v, e.forward, e.backward);
  // Zero t-links are left out: they carry nothing and would only lengthen the terminals'
  // edge lists.
  for (std::size_t u = 0; u < n; ++u) {
    const auto [fromSource, toSink] = graph.terminals[u];
    if (fromSource > 0) addBoostEdge(g, source, u, fromSource, 0);
    if (toSink > 0) addBoostEdge(g, u, sink, toSink, 0);
  }
  return g;
}

double solveBoost(BoostGraph& g) {
  const std::size_t n = boost::num_vertices(g);
  return boost::boykov_kolmogorov_max_flow(g, boost::get(&BoostEdge::capacity, g), boost::get(&BoostEdge::residual, g),
                                           boost::get(&BoostEdge::reverse, g), boost::get(&BoostVertex::predecessor, g),
                                           boost::get(&BoostVertex::color, g), boost::get(&BoostVertex::distance, g),
                                           boost::get(boost::vertex_index, g), n - 2, n - 1);
}

/// Ours on a copy of the graph (the copy is not timed); without hints when `hints` is false.
double solveOurs(const CutGraph& graph, bool hints, double& seconds) {
  CutGraph copy = graph;
  if (!hints) {
    copy.towardSink.clear();
    copy.towardSource.clear();
  }
  MaxFlow flow = toMaxFlow(std::move(copy));
  const auto start = Clock::now();
  const double value = flow.solve();
  seconds = secondsSince(start);
  return value;
}

struct CutTimes {
  Index nodes = 0;
  std::size_t arcs = 0;
  double hints = 0, noHints = 0, boost = 0;
};

struct Totals {
  std::size_t cuts = 0, nodes = 0, arcs = 0, maxNodes = 0;
  double hints = 0, noHints = 0, boost = 0, boostBuild = 0;
  int mismatches = 0;
  std::vector<CutTimes> perCut;
};

bool agree(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-300}); }

/// Solves one cut graph three ways, `runs` times each (interleaved, so that a change in
/// the machine's load hits all three alike), and adds the medians to `totals`.
/// `pipelineCost` is the flow value cutSubMesh reported for the same cut.
void measure(const std::string& name, std::size_t cut, const CutGraph& graph, double pipelineCost, int runs,
             bool oursOnly, Totals& totals) {
  auto start = Clock::now();
  BoostGraph boostGraph = oursOnly ? BoostGraph() : toBoost(graph);
  totals.boostBuild += secondsSince(start);
  std::vector<double> hints, noHints, boostTimes;
  double valueHints = 0, valueNoHints = 0, valueBoost = 0;
  for (int r = 0; r < runs; ++r) {
    double s = 0;
    valueHints = solveOurs(graph, true, s);
    hints.push_back(s);
    if (oursOnly) {
      valueNoHints = valueBoost = valueHints;
      noHints.push_back(0);
      boostTimes.push_back(0);
      continue;
    }
    valueNoHints = solveOurs(graph, false, s);
    noHints.push_back(s);
    start = Clock::now();
    valueBoost = solveBoost(boostGraph);
    boostTimes.push_back(secondsSince(start));
  }
  // The graph is the pipeline's own only if ours, as the pipeline runs it, gives the very
  // same value.
  if (valueHints != pipelineCost || !agree(valueHints, valueNoHints) || !agree(valueHints, valueBoost)) {
    std::fprintf(stderr,
                 "%s cut %zu (%u nodes): MISMATCH pipeline %.17g, ours %.17g, ours without hints %.17g, boost %.17g\n",
                 name.c_str(), cut, graph.nodes, pipelineCost, valueHints, valueNoHints, valueBoost);
    ++totals.mismatches;
  }
  const CutTimes c{graph.nodes, graph.arcs.size(), median(hints), median(noHints), median(boostTimes)};
  totals.perCut.push_back(c);
  ++totals.cuts;
  totals.nodes += c.nodes;
  totals.arcs += c.arcs;
  totals.maxNodes = std::max<std::size_t>(totals.maxNodes, c.nodes);
  totals.hints += c.hints;
  totals.noHints += c.noHints;
  totals.boost += c.boost;
}

void printPerCut(const std::string& name, const Totals& t) {
  std::printf("\n%s, per cut:\n\n| cut | nodes | arcs | ours, hints s | ours, no hints s | Boost s | Boost / ours |\n",
              name.c_str());
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t i = 0; i < t.perCut.size(); ++i) {
    const CutTimes& c = t.perCut[i];
    std::printf("| %zu | %u | %zu | %.5f | %.5f | %.5f | %.2f |\n", i, c.nodes, c.arcs, c.hints, c.noHints, c.boost,
                c.boost / c.hints);
  }
  std::printf("\n");
}

struct BandedTotals {
  std::size_t cuts = 0, banded = 0, nodes = 0, differingNodes = 0;
  double exact = 0, bandedSeconds = 0, worstRatio = 1, exactCost = 0, bandedCost = 0;
  int failures = 0;
  std::vector<double> ratios;
};

/// The exact and the banded cut of one graph, `runs` times each, interleaved.
void measureBanded(const std::string& name, std::size_t cut, const CutGraph& graph, const CutRecord& pipeline,
                   const BandedCutOptions& banded, const std::vector<BandedCutOptions>& variants, int runs,
                   BandedTotals& totals) {
  std::vector<double> exactTimes, bandedTimes;
  CutSolution exact, approx;
  for (int r = 0; r < runs; ++r) {
    CutGraph copy = graph;
    auto start = Clock::now();
    exact = solveExactCut(std::move(copy));
    exactTimes.push_back(secondsSince(start));
    start = Clock::now();
    approx = solveBandedCut(graph, banded);
    bandedTimes.push_back(secondsSince(start));
  }
  std::size_t differing = 0;
  for (Index u = 0; u < graph.nodes; ++u) differing += exact.sourceSide[u] != approx.sourceSide[u];
  const double ratio = approx.cost / exact.cost;
  const bool below = approx.cost < exact.cost * (1 - 1e-9);
  const bool other = pipeline.banded ? approx.cost != pipeline.cost : !agree(exact.cost, pipeline.cost);
  if (below || other) {
    std::fprintf(stderr, "%s cut %zu (%u nodes): exact %.17g, banded %.17g, pipeline %.17g (%s)\n", name.c_str(), cut,
                 graph.nodes, exact.cost, approx.cost, pipeline.cost, pipeline.banded ? "banded" : "exact");
    ++totals.failures;
  }
  std::printf("| %s | %zu | %u | %.4f | %.4f | %.6f | %zu |\n", name.c_str(), cut, graph.nodes, median(exactTimes),
              median(bandedTimes), ratio, differing);
  // --variants: the same graph by other banded options, one line each (not in the totals).
  for (const BandedCutOptions& v : variants) {
    const auto start = Clock::now();
    const CutSolution other = solveBandedCut(graph, v);
    const double s = secondsSince(start);
    std::size_t d = 0;
    for (Index u = 0; u < graph.nodes; ++u) d += exact.sourceSide[u] != other.sourceSide[u];
    std::printf(
        "| %s, coarsest %u rounds %d hops %d extra %d clusterings %d finest hops %d | %zu | %u | | %.4f | %.6f | %zu "
        "|\n",
        name.c_str(), v.coarsestNodes, v.matchingRounds, v.bandHops, v.extraBandRounds, v.clusterings, v.finestBandHops,
        cut, graph.nodes, s, other.cost / exact.cost, d);
  }
  std::fflush(stdout);
  ++totals.cuts;
  totals.banded += approx.banded;
  totals.nodes += graph.nodes;
  totals.differingNodes += differing;
  totals.exact += median(exactTimes);
  totals.bandedSeconds += median(bandedTimes);
  totals.worstRatio = std::max(totals.worstRatio, ratio);
  totals.exactCost += exact.cost;
  totals.bandedCost += approx.cost;
  totals.ratios.push_back(ratio);
}

/// Replays the decomposition of one mesh as the pipeline makes it with banded cuts above
/// `exactCutTets`, and measures both cuts of every sub-mesh above it.
BandedTotals benchBanded(const std::string& name, const TriMesh& mesh, const std::vector<std::int32_t>& regions,
                         Index exactCutTets, const BandedCutOptions& banded,
                         const std::vector<BandedCutOptions>& variants, int runs) {
  DecomposeOptions options;
  options.cut.surfaceBoundary = SurfaceBoundary::Free;
  options.cut.exactCutTets = exactCutTets;
  DecomposeStats stats;
  const std::unique_ptr<DecompositionProblem> problem = prepareProblem(mesh, regions, options, stats);
  BandedTotals totals;
  std::vector<SubMesh> pending;
  pending.push_back(rootSubMesh(*problem));
  std::size_t cut = 0;
  while (!pending.empty()) {
    SubMesh sub = std::move(pending.back());
    pending.pop_back();
    const std::optional<CutChoice> choice = chooseCut(*problem, sub);
    if (!choice) continue;
    const bool measured = sub.tets.size() > exactCutTets;
    const CutGraph graph = measured ? buildCutGraph(*problem, sub, *choice, runBothInOrder) : CutGraph{};
    CutResult result = cutSubMesh(*problem, sub, *choice, runBothInOrder);
    if (measured) measureBanded(name, cut, graph, result.record, banded, variants, runs, totals);
    ++cut;
    pending.push_back(std::move(result.sink));
    pending.push_back(std::move(result.source));
  }
  std::fprintf(stderr, "%s: %u faces, %u tets, %zu cuts, %zu measured, exact %.3f s, banded %.3f s, worst ratio %.6f\n",
               name.c_str(), mesh.numFaces(), stats.tets, cut, totals.cuts, totals.exact, totals.bandedSeconds,
               totals.worstRatio);
  return totals;
}

/// The regions `sealdec decompose` uses: the .seg file if given, else VSA with an automatic
/// proxy count.
std::vector<std::int32_t> regionsOf(const TriMesh& mesh, const std::string& seg) {
  if (!seg.empty()) return readSeg(seg);
  VsaOptions vsa;
  vsa.proxies = 0;
  return segmentSurface(mesh, vsa).labels;
}

/// Replays the decomposition of one mesh, one cut at a time, measuring every cut.
Totals benchMesh(const std::string& name, const TriMesh& mesh, const std::vector<std::int32_t>& regions, int runs,
                 bool oursOnly) {
  DecomposeOptions options;
  options.cut.surfaceBoundary = SurfaceBoundary::Free;
  DecomposeStats stats;
  const std::unique_ptr<DecompositionProblem> problem = prepareProblem(mesh, regions, options, stats);
  Totals totals;
  // Every sub-mesh's cut depends on the sub-mesh alone, so any order of the recursion
  // makes the same cuts.
  std::vector<SubMesh> pending;
  pending.push_back(rootSubMesh(*problem));
  while (!pending.empty()) {
    SubMesh sub = std::move(pending.back());
    pending.pop_back();
    const std::optional<CutChoice> choice = chooseCut(*problem, sub);
    if (!choice) continue;
    const CutGraph graph = buildCutGraph(*problem, sub, *choice, runBothInOrder);
    CutResult result = cutSubMesh(*problem, sub, *choice, runBothInOrder);
    measure(name, totals.cuts, graph, result.record.cost, runs, oursOnly, totals);
    pending.push_back(std::move(result.sink));
    pending.push_back(std::move(result.source));
  }
  std::fprintf(stderr, "%s: %u faces, %u tets, %zu cuts, ours %.3f s, boost %.3f s\n", name.c_str(), mesh.numFaces(),
               stats.tets, totals.cuts, totals.hints, totals.boost);
  return totals;
}

struct Input {
  std::string mesh, seg;
};

/// The input faces whose final part differs between the exact and the banded decomposition
/// (parts are numbered by their smallest input face in both), and the two part counts.
void compareLabels(const std::string& name, const TriMesh& mesh, const std::vector<std::int32_t>& regions,
                   Index exactCutTets, std::size_t& faces, std::size_t& differing) {
  DecomposeOptions options;
  options.threads = 2;
  options.cut.exactCutTets = 0;
  const Decomposition exact = decompose(mesh, regions, options);
  options.cut.exactCutTets = exactCutTets;
  const Decomposition banded = decompose(mesh, regions, options);
  std::size_t d = 0;
  for (std::size_t f = 0; f < exact.facePart.size(); ++f) d += exact.facePart[f] != banded.facePart[f];
  std::fprintf(stderr, "%s labels: %zu of %zu faces in another part; parts %zu exact, %zu banded\n", name.c_str(), d,
               exact.facePart.size(), exact.parts.size(), banded.parts.size());
  std::printf("| %s, final parts | | | | | | %zu of %zu faces differ (parts %zu / %zu) |\n", name.c_str(), d,
              exact.facePart.size(), exact.parts.size(), banded.parts.size());
  faces += exact.facePart.size();
  differing += d;
}

int runBanded(const std::vector<Input>& list, Index exactCutTets, const BandedCutOptions& options,
              const std::vector<BandedCutOptions>& variants, int runs, bool labels) {
  std::size_t labelFaces = 0, labelDiffering = 0;
  std::printf("| mesh | cut | nodes | exact s | banded s | banded / exact cost | nodes on the other side |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  BandedTotals all;
  int failures = 0;
  for (const Input& in : list) {
    const std::string name = fs::path(in.mesh).stem().string();
    try {
      const TriMesh mesh = readMesh(in.mesh);
      const std::vector<std::int32_t> regions = regionsOf(mesh, in.seg);
      const BandedTotals t = benchBanded(name, mesh, regions, exactCutTets, options, variants, runs);
      if (labels) compareLabels(name, mesh, regions, exactCutTets, labelFaces, labelDiffering);
      all.cuts += t.cuts;
      all.banded += t.banded;
      all.nodes += t.nodes;
      all.differingNodes += t.differingNodes;
      all.exact += t.exact;
      all.bandedSeconds += t.bandedSeconds;
      all.worstRatio = std::max(all.worstRatio, t.worstRatio);
      all.failures += t.failures;
      all.ratios.insert(all.ratios.end(), t.ratios.begin(), t.ratios.end());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", in.mesh.c_str(), e.what());
      ++failures;
    }
  }
  std::sort(all.ratios.begin(), all.ratios.end());
  auto quantile = [&](double q) {
    return all.ratios.empty() ? 1.0 : all.ratios[std::size_t(q * (all.ratios.size() - 1))];
  };
  std::size_t within = 0;
  for (double r : all.ratios) within += r <= 1.01;
  std::printf("\n%zu cuts (%zu banded), %zu nodes, %zu on the other side; exact %.3f s, banded %.3f s\n", all.cuts,
              all.banded, all.nodes, all.differingNodes, all.exact, all.bandedSeconds);
  std::printf("cost ratio: median %.6f, 90%% %.6f, 99%% %.6f, worst %.6f; within 1%%: %zu of %zu\n", quantile(0.5),
              quantile(0.9), quantile(0.99), all.worstRatio, within, all.ratios.size());
  if (labels)
    std::printf("final parts: %zu of %zu input faces (%.4f%%) in another part than the exact run's\n", labelDiffering,
                labelFaces, 100.0 * labelDiffering / std::max<std::size_t>(labelFaces, 1));
  return all.failures || failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sealdec's max-flow against Boost.Graph's boykov_kolmogorov_max_flow on the decomposition's cut graphs"};
  std::string psb = (fs::path(__FILE__).parent_path() / "../../../shared/psb").lexically_normal().string();
  std::vector<std::string> inputs;
  int runs = 5;
  bool perCut = false, oursOnly = false, banded = false;
  Index exactCutTets = CutOptions{}.exactCutTets;
  BandedCutOptions bandedOptions;
  app.add_option("inputs", inputs,
                 "Meshes, each optionally followed by its regions (.seg); default: the paper's eight from --psb");
  app.add_option("--psb", psb, "Folder with off/ (for the default inputs)")->capture_default_str();
  app.add_option("--runs", runs, "Solves per graph and solver; the median counts")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--per-cut", perCut, "Also a table of every cut, after the summary");
  app.add_flag("--ours-only", oursOnly, "Time only ours with the hints (no Boost, no run without hints)");
  app.add_flag("--banded", banded, "Compare the exact cut with the banded cut instead (see the file's comment)");
  app.add_option("--exact-cut-tets", exactCutTets, "--banded: cut exactly up to this many tets")->capture_default_str();
  app.add_option("--coarsest", bandedOptions.coarsestNodes, "--banded: BandedCutOptions::coarsestNodes")
      ->capture_default_str();
  app.add_option("--rounds", bandedOptions.matchingRounds, "--banded: BandedCutOptions::matchingRounds")
      ->capture_default_str();
  app.add_option("--hops", bandedOptions.bandHops, "--banded: BandedCutOptions::bandHops")->capture_default_str();
  app.add_option("--finest-hops", bandedOptions.finestBandHops, "--banded: BandedCutOptions::finestBandHops")
      ->capture_default_str();
  app.add_option("--extra-rounds", bandedOptions.extraBandRounds, "--banded: BandedCutOptions::extraBandRounds")
      ->capture_default_str();
  app.add_option("--clusterings", bandedOptions.clusterings, "--banded: BandedCutOptions::clusterings")
      ->capture_default_str();
  bool labels = false;
  app.add_flag("--labels", labels, "--banded: also compare the final parts of whole decompositions");
  std::vector<std::string> variantTexts;
  app.add_option("--variants", variantTexts,
                 "--banded: also solve every measured graph with these options, "
                 "COARSEST:ROUNDS:HOPS:EXTRA[:CLUSTERINGS[:FINEST_HOPS]] each");
  CLI11_PARSE(app, argc, argv);

  std::vector<Input> list;
  if (inputs.empty())
    for (const char* id : kPaperModels)
      list.push_back({(fs::path(psb) / "off" / (std::string(id) + ".off")).string(), ""});
  for (const std::string& arg : inputs) {
    if (fs::path(arg).extension() == ".seg" && !list.empty() && list.back().seg.empty())
      list.back().seg = arg;
    else
      list.push_back({arg, ""});
  }

  std::vector<BandedCutOptions> variants;
  for (const std::string& v : variantTexts) {
    BandedCutOptions o;
    if (std::sscanf(v.c_str(), "%u:%d:%d:%d:%d:%d", &o.coarsestNodes, &o.matchingRounds, &o.bandHops,
                    &o.extraBandRounds, &o.clusterings, &o.finestBandHops) < 4) {
      std::fprintf(stderr, "--variants takes COARSEST:ROUNDS:HOPS:EXTRA[:CLUSTERINGS[:FINEST_HOPS]], not %s\n",
                   v.c_str());
      return 2;
    }
    variants.push_back(o);
  }
  if (banded)
    return runBanded(list, exactCutTets, bandedCutOptions(exactCutTets, bandedOptions), variants, runs, labels);

  std::printf(
      "| mesh | cuts | nodes (sum, max) | arcs (sum) | ours, hints s | ours, no hints s | Boost s | Boost / ours | "
      "Boost / ours without hints | Boost graph build s |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  Totals all;
  std::vector<std::pair<std::string, Totals>> meshes;
  int failures = 0;
  for (const Input& in : list) {
    const std::string name = fs::path(in.mesh).stem().string();
    try {
      const TriMesh mesh = readMesh(in.mesh);
      const Totals t = benchMesh(name, mesh, regionsOf(mesh, in.seg), runs, oursOnly);
      std::printf("| %s | %zu | %zu, %zu | %zu | %.4f | %.4f | %.4f | %.2f | %.2f | %.3f |\n", name.c_str(), t.cuts,
                  t.nodes, t.maxNodes, t.arcs, t.hints, t.noHints, t.boost, t.boost / t.hints, t.boost / t.noHints,
                  t.boostBuild);
      std::fflush(stdout);
      all.cuts += t.cuts;
      all.nodes += t.nodes;
      all.arcs += t.arcs;
      all.maxNodes = std::max(all.maxNodes, t.maxNodes);
      all.hints += t.hints;
      all.noHints += t.noHints;
      all.boost += t.boost;
      all.boostBuild += t.boostBuild;
      all.mismatches += t.mismatches;
      meshes.emplace_back(name, t);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", in.mesh.c_str(), e.what());
      ++failures;
    }
  }
  if (list.size() > 1)
    std::printf("| **all** | %zu | %zu, %zu | %zu | %.4f | %.4f | %.4f | %.2f | %.2f | %.3f |\n", all.cuts, all.nodes,
                all.maxNodes, all.arcs, all.hints, all.noHints, all.boost, all.boost / all.hints,
                all.boost / all.noHints, all.boostBuild);
  if (perCut)
    for (const auto& [name, t] : meshes) printPerCut(name, t);
  if (all.mismatches) std::fprintf(stderr, "%d cuts whose flow values disagree\n", all.mismatches);
  return all.mismatches || failures ? 1 : 0;
}
