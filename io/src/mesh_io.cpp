// Format dispatch by extension and whole-file reads and writes.

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "io_detail.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

namespace fs = std::filesystem;

const char* toString(MeshFormat format) {
  switch (format) {
    case MeshFormat::Off:
      return "off";
    case MeshFormat::Obj:
      return "obj";
    case MeshFormat::Ply:
      return "ply";
    case MeshFormat::Stl:
      return "stl";
  }
  return "unknown";
}

std::optional<MeshFormat> meshFormatFromPath(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  return std::nullopt;
}

namespace {

MeshFormat formatOrThrow(const fs::path& path) {
  const std::optional<MeshFormat> format = meshFormatFromPath(path);
  if (!format) {
    throw Error(ErrorCode::InvalidArgument, "cannot tell the mesh format of " + path.string() +
                                                " from its extension (expected .off, .obj, .ply or .stl)");
  }
  return *format;
}

std::string systemReason() {
  const int e = errno;
  return e != 0 ? std::string(": ") + std::strerror(e) : std::string();
}

}  // namespace

std::string readFileBytes(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(ErrorCode::FileNotFound, "cannot open " + path.string() + ": no such file");
  if (fs::is_directory(status))
    throw Error(ErrorCode::FileNotFound, "cannot read " + path.string() + ": it is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::FileNotFound, "cannot open " + path.string() + systemReason());
  std::string bytes;
  if (fs::is_regular_file(status)) {
    // One allocation and one read: the parsers then work on memory only.
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec) {
      bytes.resize(static_cast<std::size_t>(size));
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      bytes.resize(static_cast<std::size_t>(in.gcount()));
      if (in.bad() || bytes.size() != size) {
        throw Error(ErrorCode::FileNotFound, "cannot read " + path.string() + systemReason());
      }
      return bytes;
    }
  }
  // Pipes and other files of unknown size: read in chunks.
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw Error(ErrorCode::FileNotFound, "cannot read " + path.string() + systemReason());
  return bytes;
}

void writeFileBytes(const fs::path& path, std::string_view bytes) {
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(ErrorCode::WriteFailed, "cannot create " + path.string() + systemReason());
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  // A full disk often shows only when the buffer is flushed or the file closed.
  out.flush();
  out.close();
  if (out.fail()) throw Error(ErrorCode::WriteFailed, "cannot write " + path.string() + systemReason());
}

ReadResult readMeshFromBuffer(std::string_view data, MeshFormat format, const std::string& name) {
  switch (format) {
    case MeshFormat::Off:
      return readOff(data, name);
    case MeshFormat::Obj:
      return readObj(data, name);
    case MeshFormat::Ply:
      return readPly(data, name);
    case MeshFormat::Stl:
      return readStl(data, name);
  }
  throw Error(ErrorCode::InvalidArgument, "unknown mesh format");
}

ReadResult readMeshWithWarnings(const fs::path& path, MeshFormat format) {
  const std::string bytes = readFileBytes(path);
  return readMeshFromBuffer(bytes, format, path.string());
}

ReadResult readMeshWithWarnings(const fs::path& path) { return readMeshWithWarnings(path, formatOrThrow(path)); }

TriMesh readMesh(const fs::path& path) { return readMeshWithWarnings(path).mesh; }
TriMesh readMesh(const fs::path& path, MeshFormat format) { return readMeshWithWarnings(path, format).mesh; }

std::string encodeMesh(const TriMesh& mesh, MeshFormat format, const WriteOptions& options) {
  switch (format) {
    case MeshFormat::Off:
      return encodeOff(mesh);
    case MeshFormat::Obj:
      return encodeObj(mesh);
    case MeshFormat::Ply:
      return encodePly(mesh, options.encoding);
    case MeshFormat::Stl:
      return encodeStl(mesh, options.encoding);
  }
  throw Error(ErrorCode::InvalidArgument, "unknown mesh format");
}

void writeMesh(const fs::path& path, const TriMesh& mesh, MeshFormat format, const WriteOptions& options) {
  writeFileBytes(path, encodeMesh(mesh, format, options));
}

void writeMesh(const fs::path& path, const TriMesh& mesh, const WriteOptions& options) {
  writeMesh(path, mesh, formatOrThrow(path), options);
}

}  // namespace sealdec

namespace sealdec {

std::vector<Index> labelsOfFileFaces(const ReadResult& read, const std::vector<Index>& labels) {
  if (read.polygonOfTriangle.empty()) return labels;
  if (labels.size() != read.polygonOfTriangle.size())
    throw Error(ErrorCode::InvalidArgument, "labelsOfFileFaces: one label per triangle expected");
  std::vector<Index> faceLabel(read.polygons, kInvalid);
  // A polygon's triangles are consecutive; within one, the areas of each label add up and
  // ties keep the label met first.
  std::vector<std::pair<Index, double>> areas;
  for (std::size_t begin = 0, end = 0; begin < labels.size(); begin = end) {
    const Index f = read.polygonOfTriangle[begin];
    areas.clear();
    for (end = begin; end < labels.size() && read.polygonOfTriangle[end] == f; ++end) {
      const double a = faceArea(read.mesh, static_cast<Index>(end));
      auto it = std::find_if(areas.begin(), areas.end(), [&](const auto& e) { return e.first == labels[end]; });
      if (it == areas.end())
        areas.emplace_back(labels[end], a);
      else
        it->second += a;
    }
    auto best = areas.begin();
    for (auto it = areas.begin(); it != areas.end(); ++it)
      if (it->second > best->second) best = it;
    faceLabel[f] = best->first;
  }
  return faceLabel;
}

std::vector<std::int32_t> labelsOfTriangles(const ReadResult& read, const std::vector<std::int32_t>& labels) {
  if (read.polygonOfTriangle.empty() || labels.size() != read.polygons) return labels;
  std::vector<std::int32_t> perTriangle(read.polygonOfTriangle.size());
  for (std::size_t t = 0; t < perTriangle.size(); ++t) perTriangle[t] = labels[read.polygonOfTriangle[t]];
  return perTriangle;
}

}  // namespace sealdec
