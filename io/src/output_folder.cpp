#include "sealdec/output_folder.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <system_error>

#include "sealdec/error.h"
#include "sealdec/mesh_io.h"

namespace sealdec {
namespace fs = std::filesystem;

namespace {

/// The path with symbolic links and "." / ".." resolved as far as it exists.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path, ec).lexically_normal();
  // "a/b/" and "a/b" are one folder.
  if (!p.empty() && p.filename().empty()) p = p.parent_path();
  return p;
}

/// Whether `outer` is `inner` or one of its ancestors.
bool holds(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin(), i = inner.begin();
  for (; o != outer.end(); ++o, ++i)
    if (i == inner.end() || *o != *i) return false;
  return true;
}

/// The first bytes of a file (up to `count`), or nothing when it cannot be read.
std::string head(const fs::path& file, std::size_t count) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return bytes;
}

/// A JSON file's top-level object, or null when it is not one.
nlohmann::json readJsonObject(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() ? j : nlohmann::json();
}

/// report.json as decompositionReport() writes it: these members, of these types.
bool isSealdecReport(const fs::path& file) {
  const nlohmann::json j = readJsonObject(file);
  return j.is_object() && j.contains("input") && j["input"].is_object() && j.contains("parts") &&
         j["parts"].is_array() && j.contains("cuts") && j["cuts"].is_array() && j.contains("stats");
}

/// batch.json as `sealdec batch` writes it.
bool isSealdecBatchSummary(const fs::path& file) {
  const nlohmann::json j = readJsonObject(file);
  return j.is_object() && j.contains("results") && j["results"].is_array() && j.contains("meshes") &&
         j.contains("succeeded") && j.contains("failed");
}

/// The entries of a folder, sorted by name so that messages do not depend on the
/// filesystem's order.
std::vector<fs::directory_entry> sortedEntries(const fs::path& dir) {
  std::vector<fs::directory_entry> entries;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) entries.push_back(e);
  if (ec) throw Error(ErrorCode::WriteFailed, dir.string() + ": cannot list the folder: " + ec.message());
  std::sort(entries.begin(), entries.end(),
            [](const fs::directory_entry& a, const fs::directory_entry& b) { return a.path() < b.path(); });
  return entries;
}

FolderInspection foreign(std::string what) { return {FolderState::Foreign, std::move(what)}; }

FolderInspection inspectDecompositionFolder(const std::vector<fs::directory_entry>& entries) {
  bool report = false;
  for (const fs::directory_entry& e : entries) {
    const std::string name = e.path().filename().string();
    std::error_code ec;
    if (!isDecompositionFileName(name) || !e.is_regular_file(ec) || e.is_symlink(ec)) return foreign(name);
    if (name == "report.json") {
      if (!isSealdecReport(e.path())) return foreign("report.json (not a report sealdec wrote)");
      report = true;
    }
  }
  if (!report) return foreign(entries.front().path().filename().string() + " (there is no report.json of sealdec's)");
  return {FolderState::SealdecOutput, {}};
}

FolderInspection inspectBatchFolder(const std::vector<fs::directory_entry>& entries) {
  bool summary = false;
  for (const fs::directory_entry& e : entries) {
    const std::string name = e.path().filename().string();
    std::error_code ec;
    if (name == "batch.json" && e.is_regular_file(ec) && !e.is_symlink(ec)) {
      if (!isSealdecBatchSummary(e.path())) return foreign("batch.json (not a summary sealdec wrote)");
      summary = true;
      continue;
    }
    if (!e.is_directory(ec) || e.is_symlink(ec)) return foreign(name);
    const FolderInspection inner = inspectOutputFolder(e.path(), OutputKind::Decomposition);
    if (inner.state != FolderState::SealdecOutput && inner.state != FolderState::Empty)
      return foreign(name + "/" + inner.foreignEntry);
  }
  if (!summary) return foreign(entries.front().path().filename().string() + " (there is no batch.json of sealdec's)");
  return {FolderState::SealdecOutput, {}};
}

/// Refuses the targets no flag makes safe: the root, the home folder, the working folder
/// and its ancestors (replacing them would remove everything in them), and any folder
/// that is or holds a file the command reads.
void checkNotProtected(const fs::path& given, const fs::path& target, const std::vector<fs::path>& inputs) {
  auto refuse = [&](const std::string& why) {
    throw Error(ErrorCode::WriteFailed, "refusing to write the output into " + given.string() + ": " + why +
                                            "; name a new folder for it (e.g. " +
                                            (given / "parts").lexically_normal().string() + ")");
  };
  if (target == target.root_path()) refuse("it is the filesystem's root");
  if (const char* home = std::getenv("HOME"); home && *home && holds(target, resolved(home)))
    refuse(target == resolved(home) ? "it is the home folder" : "it holds the home folder");
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec && holds(target, resolved(cwd)))
    refuse(target == resolved(cwd) ? "it is the working folder" : "it holds the working folder");
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;
    const fs::path in = resolved(input);
    if (holds(target, in))
      refuse(target == in ? "it is an input of this command"
                          : "it holds " + input.string() + ", an input of this command");
  }
}

bool isPng(const fs::path& file) { return head(file, 8) == std::string("\x89PNG\r\n\x1a\n", 8); }

bool isSealdecPage(const fs::path& file) {
  return head(file, 4096).find("<meta name=\"generator\" content=\"sealdec\">") != std::string::npos;
}

/// A label file: nothing but integers and white space (in its first 64 KiB).
bool isLabels(const fs::path& file) {
  const std::string bytes = head(file, 65536);
  return std::all_of(bytes.begin(), bytes.end(),
                     [](unsigned char c) { return std::isdigit(c) || std::isspace(c) || c == '-'; });
}

bool isMesh(const fs::path& file) {
  try {
    readMesh(file);
    return true;
  } catch (const Error&) {
    return false;
  }
}

/// A tet mesh or labelled PLY of sealdec's: its comment near the start says so.
bool isSealdecTetMesh(const fs::path& file) {
  const std::string bytes = head(file, 512);
  return bytes.find("sealdec") != std::string::npos &&
         (bytes.rfind("<?xml", 0) == 0 || bytes.rfind("$MeshFormat", 0) == 0);
}
bool isSealdecLabelsPly(const fs::path& file) {
  return head(file, 256).rfind(
             "ply\nformat binary_little_endian 1.0\ncomment written by sealdec: faces coloured by part\n", 0) == 0;
}

const char* describe(OutputFileKind kind) {
  switch (kind) {
    case OutputFileKind::Png:
      return "a PNG image";
    case OutputFileKind::Html:
      return "a page sealdec wrote";
    case OutputFileKind::Labels:
      return "a label file";
    case OutputFileKind::Mesh:
      return "a mesh file";
    case OutputFileKind::TetMesh:
      return "a tet mesh sealdec wrote";
    case OutputFileKind::LabelsPly:
      return "a labelled PLY sealdec wrote";
  }
  return "?";
}

std::string lowerExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

bool isDecompositionFileName(const std::string& name) {
  static const std::regex own(
      R"((part|hull)-[0-9]{3,}\.(obj|off|ply|stl|glb)|(parts|hulls)\.(obj|mtl|glb)|faces\.seg|report\.json|)"
      R"(surface\.obj|preview\.png)");
  return std::regex_match(name, own);
}

FolderInspection inspectOutputFolder(const fs::path& dir, OutputKind kind) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (ec || status.type() == fs::file_type::not_found) return {FolderState::Missing, {}};
  if (!fs::is_directory(fs::status(dir, ec))) return {FolderState::NotAFolder, {}};
  const std::vector<fs::directory_entry> entries = sortedEntries(dir);
  if (entries.empty()) return {FolderState::Empty, {}};
  return kind == OutputKind::Batch ? inspectBatchFolder(entries) : inspectDecompositionFolder(entries);
}

void checkOutputFolder(const fs::path& dir, OutputKind kind, const std::vector<fs::path>& inputs, bool force) {
  checkNotProtected(dir, resolved(dir), inputs);
  const FolderInspection found = inspectOutputFolder(dir, kind);
  if (found.state == FolderState::NotAFolder)
    throw Error(ErrorCode::WriteFailed, dir.string() + " exists and is not a folder; name a folder for the output");
  if (found.state == FolderState::Foreign && !force)
    throw Error(ErrorCode::WriteFailed,
                dir.string() + " is not empty and not an earlier sealdec output: it holds " + found.foreignEntry +
                    ", which sealdec did not write; choose another folder, or --force to write sealdec's files "
                    "beside the others (nothing else in it is removed)");
}

void checkOutputFile(const fs::path& file, OutputFileKind kind, const std::vector<fs::path>& inputs, bool force) {
  const std::string ext = lowerExtension(file);
  if (kind == OutputFileKind::Png && ext != ".png")
    throw Error(ErrorCode::InvalidArgument, file.string() + ": sealdec writes PNG images only; name the file .png");
  if (kind == OutputFileKind::Html && ext != ".html" && ext != ".htm")
    throw Error(ErrorCode::InvalidArgument, file.string() + ": the viewer is an HTML page; name the file .html");
  if (kind == OutputFileKind::Mesh && !meshFormatFromPath(file))
    throw Error(ErrorCode::InvalidArgument,
                file.string() + ": cannot tell the mesh format from the extension (expected .off, .obj, .ply or .stl)");
  if (kind == OutputFileKind::TetMesh && ext != ".vtu" && ext != ".msh")
    throw Error(ErrorCode::InvalidArgument,
                file.string() + ": the tet mesh is written as VTK (.vtu) or Gmsh (.msh); name the file so");
  if (kind == OutputFileKind::LabelsPly && ext != ".ply")
    throw Error(ErrorCode::InvalidArgument, file.string() + ": the labelled mesh is a PLY file; name the file .ply");
  const fs::path target = resolved(file);
  for (const fs::path& input : inputs)
    if (!input.empty() && resolved(input) == target)
      throw Error(ErrorCode::WriteFailed,
                  "refusing to write over " + file.string() + ": it is an input of this command");
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || status.type() == fs::file_type::not_found) return;
  if (fs::is_directory(status)) throw Error(ErrorCode::WriteFailed, file.string() + " is a folder; name a file");
  if (!fs::is_regular_file(status))
    throw Error(ErrorCode::WriteFailed, file.string() + " exists and is not a regular file; name another file");
  if (force || fs::file_size(file, ec) == 0) return;
  const bool same = kind == OutputFileKind::Png         ? isPng(file)
                    : kind == OutputFileKind::Html      ? isSealdecPage(file)
                    : kind == OutputFileKind::Labels    ? isLabels(file)
                    : kind == OutputFileKind::TetMesh   ? isSealdecTetMesh(file)
                    : kind == OutputFileKind::LabelsPly ? isSealdecLabelsPly(file)
                                                        : isMesh(file);
  if (!same)
    throw Error(ErrorCode::WriteFailed, "refusing to write over " + file.string() + ": it exists and is not " +
                                            describe(kind) + "; choose another name, or --force to replace it");
}

}  // namespace sealdec
