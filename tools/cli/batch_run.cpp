// What `sealdec batch` does around its meshes (batch_run.h).

#include "batch_run.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <system_error>

#include "commands.h"
#include "sealdec/batch.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"

namespace sealdec::cli {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// Removes a mesh's folder that holds no output of this batch: a failed mesh's earlier
/// output, or (when an earlier batch output is replaced) a folder of a mesh no longer in
/// it. Only an empty folder or a decomposition folder of sealdec's is removed.
void removeStaleOutput(const fs::path& dir) {
  const FolderState state = inspectOutputFolder(dir, OutputKind::Decomposition).state;
  std::error_code ec;
  if (state == FolderState::SealdecOutput || state == FolderState::Empty) fs::remove_all(dir, ec);
}

}  // namespace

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
      throw Error(ErrorCode::InvalidArgument,
                  source.string() + ": no mesh files (.off, .obj, .ply, .stl) in the folder");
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

double fileBytes(const fs::path& mesh) {
  std::error_code ec;
  const auto bytes = fs::file_size(mesh, ec);
  return ec ? 0.0 : static_cast<double>(bytes);
}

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
    if (prepared[i].read.polygonOfTriangle.empty()) {
      writeMeshOutput(out, d, prepared[i], settings);
      return;
    }
    Decomposition labelled = d;
    labelFileFaces(labelled, prepared[i]);
    writeMeshOutput(out, labelled, prepared[i], settings);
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

nlohmann::json toJson(const MeshOutcome& o) {
  const BatchResult& r = o.result;
  return {{"ok", r.ok},           {"error", static_cast<int>(r.error)},
          {"message", r.message}, {"out_of_memory", r.outOfMemory},
          {"faces", r.faces},     {"parts", r.parts},
          {"seconds", r.seconds}, {"warnings", o.warnings}};
}

MeshOutcome outcomeFromJson(const std::string& answer) {
  const nlohmann::json j = nlohmann::json::parse(answer);
  MeshOutcome o;
  o.result.ok = j.at("ok").get<bool>();
  o.result.error = static_cast<ErrorCode>(j.at("error").get<int>());
  o.result.message = j.at("message").get<std::string>();
  o.result.outOfMemory = j.at("out_of_memory").get<bool>();
  o.result.faces = j.at("faces").get<Index>();
  o.result.parts = j.at("parts").get<std::size_t>();
  o.result.seconds = j.at("seconds").get<double>();
  o.warnings = j.at("warnings").get<std::vector<std::string>>();
  return o;
}

bool checkBatchTargets(const fs::path& outDir, const fs::path& source, const std::vector<fs::path>& meshes,
                       bool force) {
  std::vector<fs::path> inputs = meshes;
  inputs.push_back(source);
  checkOutputFolder(outDir, OutputKind::Batch, inputs, force);
  for (const fs::path& mesh : meshes) checkOutputFolder(outDir / mesh.stem(), OutputKind::Decomposition, inputs, force);
  return inspectOutputFolder(outDir, OutputKind::Batch).state == FolderState::SealdecOutput;
}

void removeStaleOutputs(const fs::path& outDir, const std::vector<fs::path>& meshes,
                        const std::vector<MeshOutcome>& outcomes, bool replacing) {
  std::set<fs::path> written;
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (outcomes[i].result.ok) written.insert(meshes[i].stem());
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (!outcomes[i].result.ok) removeStaleOutput(outDir / meshes[i].stem());
  std::error_code ec;
  if (replacing)
    for (const fs::directory_entry& e : fs::directory_iterator(outDir, ec))
      if (e.is_directory() && !written.count(e.path().filename())) removeStaleOutput(e.path());
}

nlohmann::json batchSummary(const std::string& source, const fs::path& outDir, const std::string& workers,
                            unsigned jobs, unsigned threads, const std::vector<fs::path>& meshes,
                            const std::vector<MeshOutcome>& outcomes, double wall) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t failed = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const BatchResult& r = outcomes[i].result;
    const bool cancelled = !r.ok && r.error == ErrorCode::Cancelled;
    nlohmann::json entry = {{"mesh", meshes[i].string()},
                            {"status", r.ok        ? "ok"
                                       : cancelled ? "cancelled"
                                                   : "failed"},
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
  return {{"source", source},       {"output", outDir.string()}, {"workers", workers},
          {"jobs", jobs},           {"threads", threads},        {"meshes", outcomes.size()},
          {"succeeded", succeeded}, {"failed", failed},          {"cancelled", outcomes.size() - succeeded - failed},
          {"seconds", wall},        {"results", std::move(list)}};
}

std::string namedOnce(const fs::path& mesh, const std::string& message) {
  const std::string name = mesh.string();
  return message.starts_with(name) ? message : name + ": " + message;
}

}  // namespace sealdec::cli
