// A decomposition's parts and hulls as files, in the format asked for (sealdec/part_files.h).

#include "sealdec/part_files.h"

#include <cstdio>
#include <functional>

#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/scene_io.h"

namespace sealdec {
namespace {

std::string numbered(const char* prefix, std::size_t part, const char* extension) {
  char name[48];
  std::snprintf(name, sizeof name, "%s-%03zu%s%s", prefix, part, *extension ? "." : "", extension);
  return name;
}

/// Calls `emit` with each file in turn, so that a writer holds one file's bytes at a time.
void forEachPartFile(const Decomposition& d, std::span<const ConvexHull> hulls, const PartFileOptions& options,
                     const std::function<void(OutputFile)>& emit) {
  if (!hulls.empty() && hulls.size() != d.parts.size())
    throw Error(ErrorCode::InvalidArgument,
                std::to_string(hulls.size()) + " hulls for " + std::to_string(d.parts.size()) + " parts");
  const PartFormat format = options.format;
  if (options.singleFile && format != PartFormat::Obj && format != PartFormat::Glb)
    throw Error(ErrorCode::InvalidArgument,
                std::string("a single file holds the parts as OBJ or glb, not ") + toString(format));
  const std::vector<Rgb> colours = partColours(d);
  auto meshOf = [&](bool hull, std::size_t p) -> const TriMesh& { return hull ? hulls[p].mesh : d.parts[p].mesh; };
  for (const bool hull : {false, true}) {
    if (hull && hulls.empty()) break;
    if (options.singleFile) {
      std::vector<NamedMesh> meshes;
      for (std::size_t p = 0; p < d.parts.size(); ++p)
        meshes.push_back({hull ? hullName(p) : partName(p), &meshOf(hull, p), colours[p]});
      const std::string file = hull ? hullsFileName(format) : partsFileName(format);
      if (format == PartFormat::Glb) {
        emit({file, encodeGlb(meshes)});
      } else {
        const std::string mtl = file.substr(0, file.size() - 4) + ".mtl";
        ObjScene scene = encodeObjScene(meshes, mtl);
        emit({file, std::move(scene.obj)});
        emit({mtl, std::move(scene.mtl)});
      }
      continue;
    }
    for (std::size_t p = 0; p < d.parts.size(); ++p) {
      const std::string file = hull ? hullFileName(p, format) : partFileName(p, format);
      const TriMesh& mesh = meshOf(hull, p);
      switch (format) {
        case PartFormat::Glb: {
          const NamedMesh one{hull ? hullName(p) : partName(p), &mesh, colours[p]};
          emit({file, encodeGlb({&one, 1})});
          break;
        }
        case PartFormat::Obj:
          emit({file, encodeMesh(mesh, MeshFormat::Obj)});
          break;
        case PartFormat::Off:
          emit({file, encodeMesh(mesh, MeshFormat::Off)});
          break;
        case PartFormat::Ply:
          emit({file, encodeMesh(mesh, MeshFormat::Ply, {options.encoding})});
          break;
        case PartFormat::Stl:
          emit({file, encodeMesh(mesh, MeshFormat::Stl, {options.encoding})});
          break;
      }
    }
  }
}

}  // namespace

const char* toString(PartFormat format) {
  switch (format) {
    case PartFormat::Obj:
      return "obj";
    case PartFormat::Off:
      return "off";
    case PartFormat::Ply:
      return "ply";
    case PartFormat::Stl:
      return "stl";
    case PartFormat::Glb:
      return "glb";
  }
  return "?";
}

std::optional<PartFormat> partFormatFromName(std::string_view name) {
  for (PartFormat f : {PartFormat::Obj, PartFormat::Off, PartFormat::Ply, PartFormat::Stl, PartFormat::Glb})
    if (name == toString(f)) return f;
  return std::nullopt;
}

std::string partFileName(std::size_t part, PartFormat format) { return numbered("part", part, toString(format)); }
std::string hullFileName(std::size_t part, PartFormat format) { return numbered("hull", part, toString(format)); }
std::string partName(std::size_t part) { return numbered("part", part, ""); }
std::string hullName(std::size_t part) { return numbered("hull", part, ""); }
std::string partsFileName(PartFormat format) { return std::string("parts.") + toString(format); }
std::string hullsFileName(PartFormat format) { return std::string("hulls.") + toString(format); }

std::vector<Rgb> partColours(const Decomposition& d) {
  std::vector<TriMesh> meshes;
  meshes.reserve(d.parts.size());
  for (const Part& part : d.parts) meshes.push_back(part.mesh);
  const std::vector<int> index = partColourIndices(meshes);
  const std::span<const Rgb> palette = renderPalette();
  std::vector<Rgb> colours;
  for (int i : index) colours.push_back(palette[static_cast<std::size_t>(i)]);
  return colours;
}

std::vector<OutputFile> encodePartFiles(const Decomposition& d, std::span<const ConvexHull> hulls,
                                        const PartFileOptions& options) {
  std::vector<OutputFile> files;
  forEachPartFile(d, hulls, options, [&](OutputFile file) { files.push_back(std::move(file)); });
  return files;
}

void writePartFiles(const std::filesystem::path& dir, const Decomposition& d, std::span<const ConvexHull> hulls,
                    const PartFileOptions& options) {
  forEachPartFile(d, hulls, options, [&](OutputFile file) { writeFileBytes(dir / file.name, file.bytes); });
}

OutputParts readOutputParts(const std::filesystem::path& dir, OutputMeshes which) {
  namespace fs = std::filesystem;
  const bool hulls = which == OutputMeshes::Hulls;
  const auto fileName = [&](std::size_t p, PartFormat format) {
    return hulls ? hullFileName(p, format) : partFileName(p, format);
  };
  OutputParts out;
  std::error_code ec;
  for (PartFormat format : {PartFormat::Obj, PartFormat::Off, PartFormat::Ply, PartFormat::Stl, PartFormat::Glb}) {
    if (!fs::is_regular_file(dir / fileName(0, format), ec)) continue;
    for (std::size_t p = 0; fs::is_regular_file(dir / fileName(p, format), ec); ++p) {
      const std::string name = fileName(p, format);
      const fs::path file = dir / name;
      if (format == PartFormat::Glb) {
        std::vector<ReadNamedMesh> read = readGlb(readFileBytes(file), file.string());
        if (read.size() != 1) throw Error(ErrorCode::ParseError, file.string() + ": a part file holds one mesh");
        out.meshes.push_back(std::move(read[0].mesh));
      } else {
        out.meshes.push_back(readMesh(file));
      }
      out.names.push_back(name);
    }
    return out;
  }
  for (PartFormat format : {PartFormat::Obj, PartFormat::Glb}) {
    const std::string name = hulls ? hullsFileName(format) : partsFileName(format);
    const fs::path file = dir / name;
    if (!fs::is_regular_file(file, ec)) continue;
    const fs::path mtl = dir / (hulls ? "hulls.mtl" : "parts.mtl");
    std::vector<ReadNamedMesh> read =
        format == PartFormat::Glb
            ? readGlb(readFileBytes(file), file.string())
            : readObjScene(readFileBytes(file), fs::is_regular_file(mtl, ec) ? readFileBytes(mtl) : "", file.string());
    for (ReadNamedMesh& m : read) {
      out.names.push_back(name + ":" + m.name);
      out.meshes.push_back(std::move(m.mesh));
    }
    return out;
  }
  throw Error(ErrorCode::FileNotFound, (dir / fileName(0, PartFormat::Obj)).string() + ": no such file, nor " +
                                           (hulls ? "hulls" : "parts") + " in another format (" +
                                           (hulls ? "not written with --hulls?" : "not a sealdec output folder?") +
                                           ")");
}

}  // namespace sealdec
