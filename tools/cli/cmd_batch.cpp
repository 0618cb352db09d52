// sealdec batch LIST_OR_DIR -o OUTDIR [--jobs N]: many meshes decomposed concurrently,
// one output folder per mesh (OUTDIR/<stem>/), a summary table and OUTDIR/batch.json.
// Reading, segmenting and writing run inside each mesh's task (sealdec::decomposeBatch's
// stages), so file work overlaps with the other meshes' computation.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <system_error>

#include "commands.h"
#include "run_mesh.h"
#include "sealdec/batch.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"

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

}  // namespace

void addBatchCommand(CLI::App& app, int& status) {
  auto* cmd = app.add_subcommand("batch", "Decompose many meshes concurrently: one output folder per mesh, a summary "
                                          "table and OUTDIR/batch.json; exits 1 if any mesh failed");
  struct Args {
    std::string source, out;
    MeshRunArgs run;
    unsigned jobs = 0, threads = 0;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("list_or_dir", args->source,
                  "A folder of meshes (.off .obj .ply .stl) or a text file of mesh paths, one a line")
      ->required();
  cmd->add_option("-o,--output", args->out, "Output folder: OUTDIR/<mesh stem>/ per mesh, and OUTDIR/batch.json")
      ->required();
  cmd->add_option("--jobs", args->jobs, "Meshes decomposed at once (0 = all cores)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Worker threads shared by all meshes (0 = as many as --jobs, or all cores)")
      ->capture_default_str();
  addMeshRunOptions(*cmd, args->run);
  cmd->add_flag("-q,--quiet", args->quiet, "No summary table on stdout");
  cmd->callback([&status, args] {
    const MeshRunSettings settings = resolveMeshRun(args->run);

    const std::vector<fs::path> meshes = batchInputs(args->source);
    checkDistinctStems(meshes);
    const fs::path outDir(args->out);
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec || !fs::is_directory(outDir))
      throw Error(ErrorCode::WriteFailed, outDir.string() + ": cannot create the folder" +
                                              (ec ? ": " + ec.message() : std::string()));
    auto outputOf = [&](std::size_t i) { return outDir / meshes[i].stem(); };

    // Per mesh, written only by that mesh's task: the report's account of its input and,
    // when its surface was rebuilt, the face map. The surface itself moves into the
    // BatchItem, which store() receives.
    std::vector<PreparedMesh> prepared(meshes.size());
    BatchStages stages;
    stages.cost = [&](std::size_t i) {
      std::error_code sizeError;
      const auto bytes = fs::file_size(meshes[i], sizeError);
      return sizeError ? 0.0 : static_cast<double>(bytes);
    };
    stages.load = [&](std::size_t i) {
      prepareMesh(meshes[i], "", settings, prepared[i]);
      return BatchItem{std::move(prepared[i].surface), std::move(prepared[i].regions)};
    };
    stages.store = [&](std::size_t i, const BatchItem& item, const Decomposition& d) {
      if (prepared[i].inputToSurface.empty()) {
        writeMeshOutput(outputOf(i), d, prepared[i], item.mesh);
        return;
      }
      Decomposition labelled = d;
      labelInputFaces(labelled, prepared[i]);
      writeMeshOutput(outputOf(i), labelled, prepared[i], item.mesh);
    };

    BatchOptions batch;
    batch.jobs = args->jobs;
    batch.threads = args->threads ? args->threads : args->jobs;
    batch.decompose = settings.decompose;
    std::mutex printing;
    std::size_t done = 0;
    const bool showProgress = !args->quiet && isatty(STDERR_FILENO);
    if (showProgress)
      batch.finished = [&](std::size_t, const BatchResult&) {
        std::lock_guard<std::mutex> lock(printing);
        std::fprintf(stderr, "\rsealdec: %zu of %zu meshes done", ++done, meshes.size());
        std::fflush(stderr);
      };

    const auto start = std::chrono::steady_clock::now();
    const std::vector<BatchResult> results = decomposeBatch(meshes.size(), stages, batch);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (showProgress) std::fprintf(stderr, "\n");

    // A failed mesh leaves no output folder, not even one from an earlier run.
    std::size_t failed = 0;
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (results[i].ok) continue;
      ++failed;
      std::error_code removeError;
      fs::remove_all(outputOf(i), removeError);
    }

    nlohmann::json list = nlohmann::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      const BatchResult& r = results[i];
      nlohmann::json entry = {{"mesh", meshes[i].string()},
                              {"status", r.ok ? "ok" : "failed"},
                              {"faces", r.faces},
                              {"parts", r.parts},
                              {"seconds", r.seconds}};
      if (r.ok) {
        entry["output"] = outputOf(i).string();
      } else {
        entry["error"] = r.outOfMemory ? "out_of_memory" : toString(r.error);
        entry["exit_status"] = r.outOfMemory ? int(kExitOutOfMemory) : exitStatusFor(r.error);
        entry["message"] = r.message;
      }
      entry["warnings"] = prepared[i].info.warnings;
      list.push_back(std::move(entry));
    }
    const nlohmann::json summary = {{"source", args->source},
                                    {"output", outDir.string()},
                                    {"jobs", args->jobs},
                                    {"threads", batch.threads},
                                    {"meshes", results.size()},
                                    {"succeeded", results.size() - failed},
                                    {"failed", failed},
                                    {"seconds", wall},
                                    {"results", std::move(list)}};
    writeTextAtomically(outDir / "batch.json", summary.dump(2) + "\n");

    for (std::size_t i = 0; i < results.size(); ++i) {
      for (const std::string& w : prepared[i].info.warnings) std::cerr << "sealdec: warning: " << w << '\n';
      if (!results[i].ok) std::cerr << "sealdec: error: " << meshes[i].string() << ": " << results[i].message << '\n';
    }
    if (!args->quiet) {
      std::size_t width = 4;
      for (const fs::path& m : meshes) width = std::max(width, m.filename().string().size());
      std::printf("%-*s %9s %6s %9s  %s\n", int(width), "mesh", "faces", "parts", "seconds", "status");
      for (std::size_t i = 0; i < results.size(); ++i) {
        const BatchResult& r = results[i];
        const std::string statusText =
            r.ok ? "ok" : std::string("failed: ") + (r.outOfMemory ? "out_of_memory" : toString(r.error));
        std::printf("%-*s %9u %6zu %9.3f  %s\n", int(width), meshes[i].filename().string().c_str(), r.faces, r.parts,
                    r.seconds, statusText.c_str());
      }
      std::printf("%zu meshes, %zu ok, %zu failed, %.3f s -> %s\n", results.size(), results.size() - failed, failed,
                  wall, (outDir / "batch.json").string().c_str());
    }
    if (failed) status = kExitVerdictNegative;
  });
}

}  // namespace sealdec::cli
