#include "run.h"

#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <initializer_list>

#include "../../tools/cli/batch_run.h"
#include "../../tools/cli/json_text.h"
#include "../../tools/cli/memory_limit.h"
#include "convert.h"
#include "polled_call.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/resources.h"
#include "util/timing.h"

namespace sealdec::python {
namespace {

Error invalid(const std::string& message) { return Error(ErrorCode::InvalidArgument, message); }

std::string reprText(const py::handle& value) { return py::repr(value).cast<std::string>(); }

py::object option(const py::dict& options, const char* name) {
  if (!options.contains(name)) throw invalid(std::string("the option ") + name + " is missing");
  return options[name];
}

/// A number that is no bool and no text; NumPy scalars are taken.
double number(const py::dict& options, const char* name) {
  const py::object value = option(options, name);
  if (py::isinstance<py::bool_>(value) || py::isinstance<py::str>(value))
    throw invalid(std::string(name) + " must be a number; got " + reprText(value));
  try {
    return value.cast<double>();
  } catch (const py::cast_error&) {
    throw invalid(std::string(name) + " must be a number; got " + reprText(value));
  }
}

double nonNegative(const py::dict& options, const char* name) {
  const double x = number(options, name);
  if (!(x >= 0) || !std::isfinite(x))
    throw invalid(std::string(name) + " must be a finite number >= 0; got " + std::to_string(x));
  return x;
}

/// The enum value whose toString the option names, among `allowed`.
template <class Enum>
Enum choice(const py::object& value, const char* name, std::initializer_list<Enum> allowed) {
  std::string list;
  for (Enum a : allowed) list += (list.empty() ? "'" : ", '") + std::string(toString(a)) + "'";
  if (py::isinstance<py::str>(value)) {
    const std::string text = value.cast<std::string>();
    for (Enum a : allowed)
      if (text == toString(a)) return a;
  }
  throw invalid(std::string(name) + " must be one of " + list + "; got " + reprText(value));
}

/// A whole number of at least `least`, no bool.
long long whole(const py::object& value, const char* name, long long least) {
  long long n = 0;
  bool ok = !py::isinstance<py::bool_>(value);
  if (ok) try {
      n = value.cast<long long>();
    } catch (const py::cast_error&) {
      ok = false;
    }
  if (!ok || n < least)
    throw invalid(std::string(name) + " must be a whole number >= " + std::to_string(least) + "; got " +
                  reprText(value));
  return n;
}

/// --proxies as the CLI takes it: "auto" or a positive count.
std::string proxiesText(const py::object& value) {
  if (py::isinstance<py::str>(value) && value.cast<std::string>() == "auto") return "auto";
  if (py::isinstance<py::str>(value))
    throw invalid("proxies must be a positive whole number or 'auto'; got " + reprText(value));
  return std::to_string(whole(value, "proxies", 1));
}

/// --max-memory as the CLI takes it; None is the CLI's default (the machine's memory).
std::string memoryText(const py::object& value) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) {
    const std::string text = value.cast<std::string>();
    if (!cli::parseMemorySize(text))
      throw invalid("max_memory must be a size like '512M' or '8G', a byte count, 'none' or None; got " +
                    reprText(value));
    return text;
  }
  return std::to_string(whole(value, "max_memory", 0));
}

/// The report's account of an input given as arrays, as prepareMesh gives it for a file.
void describeArrays(cli::PreparedMesh& prepared, const cli::MeshRunSettings& settings, bool labelled) {
  RunInfo& info = prepared.info;
  const TriMesh& input = prepared.read.mesh;
  info.options = settings.decompose;
  info.inputVertices = input.numVertices();
  info.inputVolume = signedVolume(input);
  info.inputArea = surfaceArea(input);
  info.segmentation = labelled ? "array" : "vsa";
  info.segmentationSource = labelled ? "labels" : settings.segmentationSource;
}

/// The options of one run: the settings', with the threads and the polled call's flag and
/// progress; what the report says of them (the CLI's decompose does the same).
DecomposeOptions runOptions(cli::PreparedMesh& prepared, const cli::MeshRunSettings& settings, const py::dict& options,
                            PolledContext& context, bool reportProgress) {
  DecomposeOptions o = settings.decompose;
  o.threads = static_cast<unsigned>(whole(option(options, "threads"), "threads", 0));
  o.cancel = &context.cancel;
  if (reportProgress) o.progress = [&context](const Progress& p) { context.report(p); };
  prepared.info.options = o;
  return o;
}

std::shared_ptr<Result> finish(std::shared_ptr<Result> result) {
  // The report needs the account of the input, not the input itself.
  result->prepared.read.mesh = TriMesh{};
  result->prepared.regions.clear();
  result->prepared.regions.shrink_to_fit();
  return result;
}

}  // namespace

cli::MeshRunSettings settingsFromOptions(const py::dict& options) {
  cli::MeshRunArgs args;
  args.proxies = proxiesText(option(options, "proxies"));
  args.metric = choice(option(options, "metric"), "metric", {VsaMetric::L21, VsaMetric::L2});
  args.surfaceBoundary = choice(option(options, "surface_boundary"), "surface_boundary",
                                {SurfaceBoundary::Free, SurfaceBoundary::Regions});
  args.options.cut.lambda = nonNegative(options, "lambda_");
  const double concavity = number(options, "concavity");
  if (!(concavity > 0 && concavity < 2))
    throw invalid("concavity must lie strictly between 0 and 2; got " + std::to_string(concavity));
  args.options.cut.concavity = concavity;
  args.options.parts.count = static_cast<Index>(whole(option(options, "parts"), "parts", 0));
  args.options.parts.maxCount = static_cast<Index>(whole(option(options, "max_parts"), "max_parts", 0));
  const double minPart = number(options, "min_part");
  if (!(minPart >= 0 && minPart < 0.5)) throw invalid("min_part must lie in [0, 0.5); got " + std::to_string(minPart));
  args.options.parts.minPart = minPart;
  args.options.parts.candidates = static_cast<int>(whole(option(options, "candidates"), "candidates", 1));
  const double minScore = number(options, "min_score");
  if (!std::isfinite(minScore)) throw invalid("min_score must be a finite number; got " + std::to_string(minScore));
  args.options.parts.minScore = minScore;
  const double neckSaliency = number(options, "neck_saliency");
  if (!(neckSaliency >= 0 && neckSaliency < 1))
    throw invalid("neck_saliency must lie in [0, 1) (0 = off); got " + std::to_string(neckSaliency));
  args.options.parts.neckSaliency = neckSaliency;
  // 0 is off; MeshRunArgs::convexity's "not given" (negative) is the CLI's, for --hulls.
  const double convexity = number(options, "convexity");
  if (!(convexity >= 0 && convexity <= 1))
    throw invalid("convexity must lie in [0, 1] (0 = off); got " + std::to_string(convexity));
  args.convexity = convexity;
  args.options.tet.quality = nonNegative(options, "tet_quality");
  args.options.tet.maxVolume = nonNegative(options, "max_tet_volume");
  const py::object noSmooth = option(options, "no_smooth");
  if (!py::isinstance<py::bool_>(noSmooth)) throw invalid("no_smooth must be True or False; got " + reprText(noSmooth));
  args.noSmooth = noSmooth.cast<bool>();
  const py::object exactCuts = option(options, "exact_cuts");
  if (!py::isinstance<py::bool_>(exactCuts))
    throw invalid("exact_cuts must be True or False; got " + reprText(exactCuts));
  args.exactCuts = exactCuts.cast<bool>();
  // "thicken=T" as the CLI writes it: T is the shell's thickness.
  py::object repair = option(options, "repair");
  if (py::isinstance<py::str>(repair)) {
    std::string word = repair.cast<std::string>();
    if (!cli::takeThickness(word, args.thickness))
      throw invalid("repair='thicken=T' needs a thickness T > 0; got " + reprText(repair));
    repair = py::str(word);
  }
  args.repair = choice(repair, "repair",
                       {cli::RepairChoice::Never, cli::RepairChoice::Auto, cli::RepairChoice::Voxel,
                        cli::RepairChoice::Always, cli::RepairChoice::Thicken});
  args.maxMemory = memoryText(option(options, "max_memory"));
  whole(option(options, "threads"), "threads", 0);
  return cli::resolveMeshRun(args);
}

Index hullVertexLimit(const py::object& value, const char* name) {
  long long n = -1;
  if (!py::isinstance<py::bool_>(value)) try {
      n = value.cast<long long>();
    } catch (const py::cast_error&) {
    }
  if (n != 0 && (n < 4 || n > 1'000'000))
    throw invalid(std::string(name) + " must be 0 (no limit) or a whole number from 4 to 1000000; got " +
                  reprText(value));
  return static_cast<Index>(n);
}

py::dict defaultOptions() {
  const cli::MeshRunArgs args;
  const DecomposeOptions& o = args.options;
  py::dict d;
  d["proxies"] = args.proxies;
  d["metric"] = toString(args.metric);
  d["surface_boundary"] = toString(args.surfaceBoundary);
  d["lambda_"] = o.cut.lambda;
  d["concavity"] = o.cut.concavity;
  d["parts"] = o.parts.count;
  d["max_parts"] = o.parts.maxCount;
  d["min_part"] = o.parts.minPart;
  d["min_score"] = o.parts.minScore;
  d["candidates"] = o.parts.candidates;
  d["neck_saliency"] = o.parts.neckSaliency;
  d["convexity"] = o.parts.convexity;
  d["tet_quality"] = o.tet.quality;
  d["max_tet_volume"] = o.tet.maxVolume;
  d["no_smooth"] = args.noSmooth;
  d["exact_cuts"] = args.exactCuts;
  d["repair"] = cli::toString(args.repair);
  d["max_memory"] = args.maxMemory.empty() ? py::object(py::none()) : py::object(py::str(args.maxMemory));
  d["threads"] = o.threads;
  return d;
}

std::shared_ptr<Result> decomposeArrays(const py::object& vertices, const py::object& faces, const py::object& labels,
                                        const py::dict& options, const py::object& progress, const py::object& cancel) {
  const cli::MeshRunSettings settings = settingsFromOptions(options);
  auto result = std::make_shared<Result>();
  cli::PreparedMesh& prepared = result->prepared;
  const auto start = std::chrono::steady_clock::now();
  prepared.read.mesh = meshFromArrays(vertices, faces);
  if (!labels.is_none()) prepared.regions = labelsFromArray(labels, prepared.read.mesh.faces.size(), "labels");
  describeArrays(prepared, settings, !labels.is_none());
  prepared.info.readSeconds = secondsSince(start);
  result->decomposition = runPolled(
      [&](PolledContext& context) {
        const DecomposeOptions o = runOptions(prepared, settings, options, context, !progress.is_none());
        // Before any repair or segmentation, as for a file (prepareMesh).
        checkMemoryLimit(prepared.read.mesh, settings.decompose);
        const auto called = std::chrono::steady_clock::now();
        Decomposition d = cli::decomposePrepared(prepared, settings, o);
        result->seconds = secondsSince(called);
        return d;
      },
      progress, cancel);
  return finish(std::move(result));
}

std::shared_ptr<Result> decomposeFile(const std::filesystem::path& mesh, const std::string& seg,
                                      const py::dict& options, const py::object& progress, const py::object& cancel) {
  const cli::MeshRunSettings settings = settingsFromOptions(options);
  auto result = std::make_shared<Result>();
  cli::PreparedMesh& prepared = result->prepared;
  result->decomposition = runPolled(
      [&](PolledContext& context) {
        cli::prepareMesh(mesh, seg, settings, prepared);
        const DecomposeOptions o = runOptions(prepared, settings, options, context, !progress.is_none());
        const auto called = std::chrono::steady_clock::now();
        Decomposition d = cli::decomposePrepared(prepared, settings, o);
        result->seconds = secondsSince(called);
        return d;
      },
      progress, cancel);
  return finish(std::move(result));
}

std::string runBatchMesh(const std::filesystem::path& mesh, const std::filesystem::path& outDir,
                         const py::dict& options, bool force, unsigned threads, const py::object& cancel) {
  cli::MeshRunSettings settings = settingsFromOptions(options);
  settings.force = force;
  return runPolled(
      [&](PolledContext& context) {
        settings.decompose.cancel = &context.cancel;
        // What a worker process of `sealdec batch` does with each mesh (serveAsWorker).
        const std::vector<cli::MeshOutcome> outcome =
            cli::runInThisProcess({mesh}, outDir, settings, 1, std::max(threads, 1u), {});
        return cli::jsonText(cli::toJson(outcome[0]));
      },
      py::none(), cancel);
}

}  // namespace sealdec::python
