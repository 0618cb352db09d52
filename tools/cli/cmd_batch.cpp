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
#include "json_text.h"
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

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// The meshes of a folder (its files with a mesh extension, by name) or of a list file
/// (one path a line; blank lines and lines starting with '#' skipped; relative paths are
/// relative to the list's folder).
std::vector<fs::path> batchInputs(const fs::path& source) {
  std::error_code ec;
  const fs::file_status status = fs::status(source, ec);
  if (ec || !fs::exists(status)) throw Error(ErrorCode::FileNotFound, source.string() + ": no such file or folder");
  std::vector<fs::path> meshes;
  if (fs::is_directory(status)) {
    for (const fs::directory_entry& entry : fs::directory_iterator(source, ec)) {
      std::error_code fileError;
      if (entry.is_regular_file(fileError) && meshFormatFromPath(entry.path())) meshes.push_back(entry.path());
    }
    if (ec) throw Error(ErrorCode::FileNotFound, source.string() + ": cannot list the folder: " + ec.message());
    std::sort(meshes.begin(), meshes.end());
    if (meshes.empty())
      throw Error(ErrorCode::InvalidArgument, source.string() + ": no mesh files (.off, .obj, .ply, .stl) in the folder");
    return meshes;
  }
  if (meshFormatFromPath(source))
    throw Error(ErrorCode::InvalidArgument,
                source.string() + ": is a mesh; batch takes a folder of meshes or a text file listing them");
  std::ifstream in(source);
  if (!in) throw Error(ErrorCode::FileNotFound, source.string() + ": cannot be opened");
  const fs::path base = source.parent_path();
  std::string line;
  int lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    const std::string entry = trim(line);
    if (entry.empty() || entry[0] == '#') continue;
    fs::path path(entry);
    if (path.is_relative()) path = base / path;
    if (!meshFormatFromPath(path))
      throw Error(ErrorCode::ParseError, source.string() + ":" + std::to_string(lineNumber) + ": '" + entry +
                                             "' is not a mesh file (.off, .obj, .ply, .stl)");
    meshes.push_back(path);
  }
  if (meshes.empty()) throw Error(ErrorCode::InvalidArgument, source.string() + ": lists no meshes");
  return meshes;
}

/// Every mesh's output folder is named by its stem; two meshes with one stem would
/// overwrite each other.
void checkDistinctStems(const std::vector<fs::path>& meshes) {
  std::map<std::string, const fs::path*> seen;
  for (const fs::path& mesh : meshes) {
    const auto [it, inserted] = seen.emplace(mesh.stem().string(), &mesh);
    if (!inserted)
      throw Error(ErrorCode::InvalidArgument, "'" + it->second->string() + "' and '" + mesh.string() +
                                                  "' would share the output folder '" + it->first + "'");
  }
}

void writeTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    // A full disk often shows only when the buffer is flushed or the file closed.
    out.close();
    if (out.fail()) {
      fs::remove(temporary, ec);
      throw Error(ErrorCode::WriteFailed, path.string() + ": cannot be written");
    }
  }
  fs::rename(temporary, path, ec);
  if (ec) {
    std::error_code removeError;
    fs::remove(temporary, removeError);
    throw Error(ErrorCode::WriteFailed, path.string() + ": cannot be written: " + ec.message());
  }
}

/// A mesh's file size: the estimate of its work by which the largest meshes start first,
/// so that the batch does not end waiting on one big mesh.
double fileBytes(const fs::path& mesh) {
  std::error_code ec;
  const auto bytes = fs::file_size(mesh, ec);
  return ec ? 0.0 : static_cast<double>(bytes);
}

/// What became of one mesh, with the warnings of its run (reader, repair).
struct MeshOutcome {
  BatchResult result;
  std::vector<std::string> warnings;
};

/// The meshes decomposed in this process: sealdec::decomposeBatch with reading,
/// segmenting and writing inside each mesh's task.
std::vector<MeshOutcome> runInThisProcess(const std::vector<fs::path>& meshes, const fs::path& outDir,
                                          const MeshRunSettings& settings, unsigned jobs, unsigned threads,
                                          const std::function<void()>& finishedOne) {
  // Per mesh, written only by that mesh's task: the report's account of its input. The
  // mesh itself moves into the BatchItem.
  std::vector<PreparedMesh> prepared(meshes.size());
  BatchStages stages;
  stages.cost = [&](std::size_t i) { return fileBytes(meshes[i]); };
  stages.load = [&](std::size_t i) {
    prepareMesh(meshes[i], "", settings, prepared[i]);
    // The triangles stay behind only where labelFileFaces needs them (a file of polygons).
    TriMesh& read = prepared[i].read.mesh;
    return BatchItem{prepared[i].read.polygonOfTriangle.empty() ? std::move(read) : read, {}};
  };
  stages.store = [&](std::size_t i, const BatchItem&, const Decomposition& d) {
    recordRun(d, prepared[i]);
    const fs::path out = outDir / meshes[i].stem();
    if (prepared[i].read.polygonOfTriangle.empty()) return writeMeshOutput(out, d, prepared[i], settings.force);
    Decomposition labelled = d;
    labelFileFaces(labelled, prepared[i]);
    writeMeshOutput(out, labelled, prepared[i], settings.force);
  };
  BatchOptions batch;
  batch.jobs = jobs;
  batch.threads = threads;
  batch.decompose = settings.decompose;
  batch.vsa = settings.vsa;
  std::mutex finishing;
  if (finishedOne)
    batch.finished = [&](std::size_t, const BatchResult&) {
      std::lock_guard<std::mutex> lock(finishing);
      finishedOne();
    };
  std::vector<BatchResult> results = decomposeBatch(meshes.size(), stages, batch);
  std::vector<MeshOutcome> outcomes(meshes.size());
  for (std::size_t i = 0; i < meshes.size(); ++i)
    outcomes[i] = {std::move(results[i]), std::move(prepared[i].info.warnings)};
  return outcomes;
}

/// A worker's account of its mesh, one JSON line on its standard output.
nlohmann::json toJson(const MeshOutcome& o) {
  const BatchResult& r = o.result;
  return {{"ok", r.ok},
          {"error", static_cast<int>(r.error)},
          {"message", r.message},
          {"out_of_memory", r.outOfMemory},
          {"faces", r.faces},
          {"parts", r.parts},
          {"seconds", r.seconds},
          {"warnings", o.warnings}};
}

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
      const nlohmann::json j = nlohmann::json::parse(task.answer);
      o.result.ok = j.at("ok").get<bool>();
      o.result.error = static_cast<ErrorCode>(j.at("error").get<int>());
      o.result.message = j.at("message").get<std::string>();
      o.result.outOfMemory = j.at("out_of_memory").get<bool>();
      o.result.faces = j.at("faces").get<Index>();
      o.result.parts = j.at("parts").get<std::size_t>();
      o.result.seconds = j.at("seconds").get<double>();
      o.warnings = j.at("warnings").get<std::vector<std::string>>();
      return o;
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
      program, tasks, jobs, [&](std::size_t, const TaskOutcome&) {
        if (finishedOne) finishedOne();
      },
      &stop);
  std::vector<MeshOutcome> outcomes(meshes.size());
  for (std::size_t k = 0; k < order.size(); ++k) outcomes[order[k]] = fromWorker(done[k]);
  return outcomes;
}


/// The batch's own checks before any work: OUTDIR and every mesh's folder in it must be
/// folders sealdec may write (output_folder.h). Returns whether OUTDIR is an earlier batch
/// output, which this batch then replaces as a whole.
bool checkBatchTargets(const fs::path& outDir, const fs::path& source, const std::vector<fs::path>& meshes,
                       bool force) {
  std::vector<fs::path> inputs = meshes;
  inputs.push_back(source);
  checkOutputFolder(outDir, OutputKind::Batch, inputs, force);
  for (const fs::path& mesh : meshes) checkOutputFolder(outDir / mesh.stem(), OutputKind::Decomposition, inputs, force);
  return inspectOutputFolder(outDir, OutputKind::Batch).state == FolderState::SealdecOutput;
}

/// Removes a mesh's folder that holds no output of this batch: a failed mesh's earlier
/// output, or (when an earlier batch output is replaced) a folder of a mesh no longer in
/// it. Only an empty folder or a decomposition folder of sealdec's is removed.
void removeStaleOutput(const fs::path& dir) {
  const FolderState state = inspectOutputFolder(dir, OutputKind::Decomposition).state;
  std::error_code ec;
  if (state == FolderState::SealdecOutput || state == FolderState::Empty) fs::remove_all(dir, ec);
}

/// --workers: where the meshes run.
enum class Workers { Processes, Threads };
const char* toString(Workers workers) { return workers == Workers::Processes ? "processes" : "threads"; }

/// batch.json: the run and every mesh's outcome.
nlohmann::json batchSummary(const std::string& source, const fs::path& outDir, const std::string& workers,
                            unsigned jobs, unsigned threads, const std::vector<fs::path>& meshes,
                            const std::vector<MeshOutcome>& outcomes, double wall) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t failed = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const BatchResult& r = outcomes[i].result;
    const bool cancelled = !r.ok && r.error == ErrorCode::Cancelled;
    nlohmann::json entry = {{"mesh", meshes[i].string()},
                            {"status", r.ok ? "ok" : cancelled ? "cancelled" : "failed"},
                            {"faces", r.faces},
                            {"parts", r.parts},
                            {"seconds", r.seconds}};
    if (r.ok) {
      entry["output"] = (outDir / meshes[i].stem()).string();
    } else {
      failed += !cancelled;
      entry["error"] = r.outOfMemory ? "out_of_memory" : toString(r.error);
      entry["exit_status"] = r.outOfMemory ? int(kExitOutOfMemory) : exitStatusFor(r.error);
      entry["message"] = r.message;
    }
    entry["warnings"] = outcomes[i].warnings;
    list.push_back(std::move(entry));
  }
  std::size_t succeeded = 0;
  for (const MeshOutcome& o : outcomes) succeeded += o.result.ok;
  return {{"source", source},
          {"output", outDir.string()},
          {"workers", workers},
          {"jobs", jobs},
          {"threads", threads},
          {"meshes", outcomes.size()},
          {"succeeded", succeeded},
          {"failed", failed},
          {"cancelled", outcomes.size() - succeeded - failed},
          {"seconds", wall},
          {"results", std::move(list)}};
}

/// A mesh's error message, with the mesh named once: the library's messages often start
/// with the file's path already ("a.off:12: ...").
std::string namedOnce(const fs::path& mesh, const std::string& message) {
  const std::string name = mesh.string();
  return message.starts_with(name) ? message : name + ": " + message;
}

void printBatchTable(const std::vector<fs::path>& meshes, const std::vector<MeshOutcome>& outcomes,
                     const nlohmann::json& summary, const fs::path& outDir) {
  std::size_t width = 4;
  for (const fs::path& m : meshes) width = std::max(width, m.filename().string().size());
  std::printf("%-*s %9s %6s %9s  %s\n", int(width), "mesh", "faces", "parts", "seconds", "status");
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const BatchResult& r = outcomes[i].result;
    const std::string statusText = r.ok                               ? "ok"
                                   : r.error == ErrorCode::Cancelled ? "cancelled"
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
  bool quiet = false;
  bool worker = false;  // set in a worker process (see runInWorkers)
  unsigned workerThreads = 1;
};

void createFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(ErrorCode::WriteFailed, dir.string() + ": cannot create the folder" +
                                            (ec ? ": " + ec.message() : std::string()));
}

/// A mesh without output leaves no folder, not even one from an earlier run; an earlier
/// batch output (`replacing`) keeps none of its other meshes' folders.
void removeStaleFolders(const fs::path& outDir, const std::vector<fs::path>& meshes,
                        const std::vector<MeshOutcome>& outcomes, bool replacing) {
  std::error_code ec;
  std::set<fs::path> written;
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (outcomes[i].result.ok) written.insert(meshes[i].stem());
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (!outcomes[i].result.ok) removeStaleOutput(outDir / meshes[i].stem());
  if (replacing)
    for (const fs::directory_entry& e : fs::directory_iterator(outDir, ec))
      if (e.is_directory() && !written.count(e.path().filename())) removeStaleOutput(e.path());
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
  const bool showProgress = !args.quiet && isatty(STDERR_FILENO);
  std::function<void()> finishedOne;
  if (showProgress)
    finishedOne = [&] {
      std::fprintf(stderr, "\rsealdec: %zu of %zu meshes done", ++done, meshes.size());
      std::fflush(stderr);
    };

  const auto start = std::chrono::steady_clock::now();
  const std::vector<MeshOutcome> outcomes =
      inWorkers ? runInWorkers(meshes, commandLine, jobs, std::max(1u, (threads ? threads : cores) / jobs),
                               finishedOne, cancel)
                : runInThisProcess(meshes, outDir, settings, jobs, threads, finishedOne);
  const double wall = secondsSince(start);
  if (showProgress) std::fprintf(stderr, "\n");

  removeStaleFolders(outDir, meshes, outcomes, replacing);

  const nlohmann::json summary = batchSummary(args.source, outDir, toString(args.workers), jobs, threads ? threads : cores,
                                              meshes, outcomes, wall);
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
  auto* cmd = app.add_subcommand("batch", "Decompose many meshes concurrently: one output folder per mesh, a summary "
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
  cmd->add_flag("-q,--quiet", args->quiet, "No summary table on stdout");
  // The worker's side of --workers processes; not for people.
  cmd->add_flag("--worker", args->worker)->group("");
  cmd->add_option("--worker-threads", args->workerThreads)->group("");
  cmd->callback([&status, args, commandLine] { runBatch(*args, commandLine, status); });
}

}  // namespace sealdec::cli
