// sealdec batch LIST_OR_DIR -o OUTDIR [--jobs N] [--workers processes|threads]: many
// meshes decomposed concurrently, one output folder per mesh (OUTDIR/<stem>/), a summary
// table and OUTDIR/batch.json.
//
// By default the meshes run in --jobs worker processes: this program again, on the same
// command line plus --worker, each taking one mesh after another (runInWorkers).
// A worker that dies (a signal, a resource limit) fails its own mesh only. TetGen, over
// half of a typical batch's work, runs in a process of its own per call either way
// (sealdec-tetgen), so the meshes' TetGen runs overlap in both modes. With --workers threads all
// meshes run in this process through sealdec::decomposeBatch, with reading, segmenting and
// writing inside each mesh's task; a worker process runs each of its meshes the same way.

#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <system_error>
#include <thread>

#include "commands.h"
#include "enum_option.h"
#include "interrupt.h"
#include "progress_display.h"
#include "json_text.h"
#include "batch_run.h"
#include "run_mesh.h"
#include "sealdec/batch.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "util/timing.h"
#include "worker_processes.h"

namespace sealdec::cli {
namespace {

namespace fs = std::filesystem;

/// A mesh's path as one line of text for a worker: its bytes in hexadecimal (a path may
/// hold a newline, or bytes that are not UTF-8).
std::string pathToTask(const fs::path& path) {
  static const char digits[] = "0123456789abcdef";
  std::string task;
  for (const unsigned char c : path.native()) task += {digits[c >> 4], digits[c & 15]};
  return task;
}

fs::path pathFromTask(const std::string& task) {
  auto value = [&](char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw Error(ErrorCode::InvalidArgument, "a worker's task is not a hexadecimal path: " + task);
  };
  if (task.size() % 2) throw Error(ErrorCode::InvalidArgument, "a worker's task is not a hexadecimal path: " + task);
  std::string bytes;
  for (std::size_t i = 0; i < task.size(); i += 2) bytes += static_cast<char>(value(task[i]) * 16 + value(task[i + 1]));
  return fs::path(bytes);
}

/// The outcome a worker answered, or a failure that says how the worker ended when it did
/// not answer (it died in the middle of the mesh).
MeshOutcome fromWorker(const TaskOutcome& task) {
  MeshOutcome o;
  if (task.answered) {
    try {
      return outcomeFromJson(task.answer);
    } catch (const nlohmann::json::exception& e) {
      o.result.error = ErrorCode::Internal;
      o.result.message = std::string("the worker process's answer for this mesh is unreadable: ") + e.what();
      return o;
    }
  }
  if (task.workerEnd.empty()) {  // never handed out: the batch was stopped first
    o.result.error = ErrorCode::Cancelled;
    o.result.message = "the batch was cancelled before this mesh started";
    return o;
  }
  o.result.error = ErrorCode::Internal;
  o.result.message = "the worker process for this mesh " + task.workerEnd + " before it was done";
  o.result.seconds = task.seconds;
  return o;
}

/// The meshes decomposed by `jobs` worker processes, largest file first: each worker is
/// this program run again on the same command line with --worker, which reads mesh
/// paths on its standard input and answers each with a line of JSON (the MeshOutcome).
std::vector<MeshOutcome> runInWorkers(const std::vector<fs::path>& meshes, const std::vector<std::string>& commandLine,
                                      unsigned jobs, unsigned threadsEach, const std::function<void()>& finishedOne,
                                      const std::atomic<bool>& stop) {
  std::vector<std::size_t> order(meshes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> bytes(meshes.size());
  for (std::size_t i = 0; i < meshes.size(); ++i) bytes[i] = fileBytes(meshes[i]);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bytes[a] > bytes[b]; });

  std::vector<std::string> program = commandLine;
  program.at(0) = currentExecutable();
  program.insert(program.end(), {"--worker", "--worker-threads", std::to_string(threadsEach)});
  std::vector<std::string> tasks;
  tasks.reserve(meshes.size());
  for (const std::size_t i : order) tasks.push_back(pathToTask(meshes[i]));
  const std::vector<TaskOutcome> done = runInWorkerProcesses(
      program, tasks, jobs,
      [&](std::size_t, const TaskOutcome&) {
        if (finishedOne) finishedOne();
      },
      &stop);
  std::vector<MeshOutcome> outcomes(meshes.size());
  for (std::size_t k = 0; k < order.size(); ++k) outcomes[order[k]] = fromWorker(done[k]);
  return outcomes;
}

/// --workers: where the meshes run.
enum class Workers { Processes, Threads };
const char* toString(Workers workers) { return workers == Workers::Processes ? "processes" : "threads"; }

void printBatchTable(const std::vector<fs::path>& meshes, const std::vector<MeshOutcome>& outcomes,
                     const nlohmann::json& summary, const fs::path& outDir) {
  std::size_t width = 4;
  for (const fs::path& m : meshes) width = std::max(width, m.filename().string().size());
  std::printf("%-*s %9s %6s %9s  %s\n", int(width), "mesh", "faces", "parts", "seconds", "status");
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const BatchResult& r = outcomes[i].result;
    const std::string statusText =
        r.ok ? "ok"
        : r.error == ErrorCode::Cancelled
            ? "cancelled"
            : std::string("failed: ") + (r.outOfMemory ? "out_of_memory" : toString(r.error));
    std::printf("%-*s %9u %6zu %9.3f  %s\n", int(width), meshes[i].filename().string().c_str(), r.faces, r.parts,
                r.seconds, statusText.c_str());
  }
  std::printf("%zu meshes, %zu ok, %zu failed, %zu cancelled, %.3f s -> %s\n", outcomes.size(),
              summary["succeeded"].get<std::size_t>(), summary["failed"].get<std::size_t>(),
              summary["cancelled"].get<std::size_t>(), summary["seconds"].get<double>(),
              (outDir / "batch.json").string().c_str());
}

/// A worker process of `--workers processes`: mesh paths on standard input, one answer
/// line each on its own output (see runInWorkers). It stops with its caller: a SIGTERM
/// ends the mesh at hand as cancelled, and the worker dies with the process that runs it.
void serveAsWorker(const fs::path& outDir, MeshRunSettings settings, unsigned threads) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  settings.decompose.cancel = &cancelOnInterrupt();
  std::FILE* answers = takeStandardOutputForAnswers();
  std::string task;
  while (!interrupted() && std::getline(std::cin, task)) {
    const std::vector<fs::path> one{pathFromTask(task)};
    const std::vector<MeshOutcome> outcome = runInThisProcess(one, outDir, settings, 1, std::max(threads, 1u), {});
    const std::string answer = jsonText(toJson(outcome[0]));
    if (std::fprintf(answers, "%s\n", answer.c_str()) < 0 || std::fflush(answers) != 0)
      throw Error(ErrorCode::WriteFailed, "a worker cannot answer: its output is closed");
  }
}

}  // namespace

namespace {

/// The batch command's options as the command line gives them.
struct BatchArgs {
  std::string source, out;
  Workers workers = Workers::Processes;
  MeshRunArgs run;
  unsigned jobs = 0, threads = 0;
  bool quiet = false, progress = false;
  bool worker = false;  // set in a worker process (see runInWorkers)
  unsigned workerThreads = 1;
};

void createFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(ErrorCode::WriteFailed,
                dir.string() + ": cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
}

/// Every mesh's warnings, and its error unless it was cancelled, on stderr.
void printOutcomeMessages(const std::vector<fs::path>& meshes, const std::vector<MeshOutcome>& outcomes) {
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    for (const std::string& w : outcomes[i].warnings) std::cerr << "sealdec: warning: " << w << '\n';
    const BatchResult& r = outcomes[i].result;
    if (!r.ok && r.error != ErrorCode::Cancelled)
      std::cerr << "sealdec: error: " << namedOnce(meshes[i], r.message) << '\n';
  }
}

/// The batch: the meshes decomposed in worker processes or threads, stale folders removed,
/// batch.json written, the summary printed; `status` set when a mesh failed.
void runBatch(const BatchArgs& args, const std::vector<std::string>& commandLine, int& status) {
  MeshRunSettings settings = resolveMeshRun(args.run);
  const fs::path outDir(args.out);
  if (args.worker) return serveAsWorker(outDir, settings, args.workerThreads);

  const std::vector<fs::path> meshes = batchInputs(args.source);
  checkDistinctStems(meshes);
  const bool replacing = checkBatchTargets(outDir, args.source, meshes, settings.force);
  createFolder(outDir);
  const std::atomic<bool>& cancel = cancelOnInterrupt();
  settings.decompose.cancel = &cancel;

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = std::min<std::size_t>(args.jobs ? args.jobs : cores, meshes.size());
  const unsigned threads = args.threads ? args.threads : (args.jobs ? args.jobs : 0);
  const bool inWorkers = args.workers == Workers::Processes;

  std::size_t done = 0;
  const ProgressMode progress = progressMode(args.progress, args.quiet);
  const bool showProgress = progress == ProgressMode::Live;
  const auto begun = std::chrono::steady_clock::now();
  std::function<void()> finishedOne;
  if (progress != ProgressMode::Off)
    finishedOne = [&, showProgress] {
      std::fprintf(
          stderr,
          showProgress ? "\rsealdec: %zu of %zu meshes done (%.1f s)" : "sealdec: %zu of %zu meshes done (%.1f s)\n",
          ++done, meshes.size(), secondsSince(begun));
      std::fflush(stderr);
    };

  const auto start = std::chrono::steady_clock::now();
  const std::vector<MeshOutcome> outcomes =
      inWorkers ? runInWorkers(meshes, commandLine, jobs, std::max(1u, (threads ? threads : cores) / jobs), finishedOne,
                               cancel)
                : runInThisProcess(meshes, outDir, settings, jobs, threads, finishedOne);
  const double wall = secondsSince(start);
  if (showProgress) std::fprintf(stderr, "\n");

  removeStaleOutputs(outDir, meshes, outcomes, replacing);

  const nlohmann::json summary = batchSummary(args.source, outDir, toString(args.workers), jobs,
                                              threads ? threads : cores, meshes, outcomes, wall);
  writeTextAtomically(outDir / "batch.json", jsonText(summary, 2) + "\n");

  printOutcomeMessages(meshes, outcomes);
  if (!args.quiet) printBatchTable(meshes, outcomes, summary, outDir);
  if (interrupted())
    throw Error(ErrorCode::Cancelled, std::to_string(summary["succeeded"].get<std::size_t>()) + " of " +
                                          std::to_string(meshes.size()) + " meshes finished (see " +
                                          (outDir / "batch.json").string() + ")");
  if (summary["failed"].get<std::size_t>()) status = kExitVerdictNegative;
}

}  // namespace

void addBatchCommand(CLI::App& app, int& status, std::vector<std::string> commandLine) {
  auto* cmd = app.add_subcommand("batch",
                                 "Decompose many meshes concurrently: one output folder per mesh, a summary "
                                 "table and OUTDIR/batch.json; exits 1 if any mesh failed");
  auto args = std::make_shared<BatchArgs>();
  cmd->add_option("list_or_dir", args->source,
                  "A folder of meshes (.off .obj .ply .stl) or a text file of mesh paths, one a line")
      ->required();
  cmd->add_option("-o,--output", args->out,
                  "Output folder: OUTDIR/<mesh stem>/ per mesh, and OUTDIR/batch.json; new, empty or an earlier "
                  "batch output of sealdec's (replaced as a whole)")
      ->required();
  cmd->add_option("--jobs", args->jobs, "Meshes decomposed at once (0 = all cores)")->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "Worker threads shared by all meshes (0 = as many as --jobs, or all cores); with worker "
                  "processes each has threads / jobs of them (at least 1)")
      ->capture_default_str();
  addEnumOption(*cmd, "--workers", args->workers, {Workers::Processes, Workers::Threads},
                "processes: the meshes in --jobs worker processes, so that a mesh that brings its worker "
                "down fails alone; threads: all meshes in this process");
  addMeshRunOptions(*cmd, args->run);
  cmd->add_flag("-q,--quiet", args->quiet, "No summary table on stdout and no progress on stderr");
  cmd->add_flag("--progress", args->progress,
                "One line on stderr as each mesh ends (for logs); on a terminal the count is shown anyway");
  // The worker's side of --workers processes; not for people.
  cmd->add_flag("--worker", args->worker)->group("");
  cmd->add_option("--worker-threads", args->workerThreads)->group("");
  cmd->callback([&status, args, commandLine] { runBatch(*args, commandLine, status); });
}

}  // namespace sealdec::cli
