#include "output_options.h"

#include "sealdec/error.h"
#include "sealdec/labels_ply.h"
#include "sealdec/output_folder.h"
#include "sealdec/tet_mesh_io.h"

namespace sealdec::cli {
namespace fs = std::filesystem;

void addFolderOutputOptions(CLI::App& cmd, FolderOutputArgs& args) {
  cmd.add_option("--format", args.format,
                 "File format of the parts (and hulls): obj, off, ply (binary, exact), stl (binary, 32-bit floats) "
                 "or glb (glTF binary)")
      ->check(CLI::IsMember({"obj", "off", "ply", "stl", "glb"}))
      ->capture_default_str();
  cmd.add_flag("--single-file", args.singleFile,
               "All parts in one file: parts.obj (an object per part) with parts.mtl (a colour per part), or "
               "parts.glb with --format glb; hulls likewise in hulls.obj / hulls.glb");
  cmd.add_flag("--hulls", args.hulls,
               "Also write each part's convex collision hull (hull-NNN beside part-NNN), and report each part's "
               "convexity and the hulls' volume over the input's; parts are cut further to --convexity (" +
                   std::to_string(kHullsConvexity).substr(0, 4) + " unless given)");
  cmd.add_option("--hull-vertices", args.hullVertices,
                 "At most this many vertices per hull, still containing its part (0 = the exact hull)")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              std::size_t used = 0;
              const long n = std::stol(text, &used);
              if (used == text.size() && (n == 0 || (n >= 4 && n <= 1'000'000))) return std::string();
            } catch (const std::exception&) {
            }
            return std::string("must be 0 (no limit) or a count of at least 4");
          },
          "N"))
      ->capture_default_str();
}

FolderOutputSettings resolveFolderOutputs(const FolderOutputArgs& args) {
  FolderOutputSettings s;
  s.parts.format = partFormatFromName(args.format).value();
  s.parts.singleFile = args.singleFile;
  if (s.parts.singleFile && s.parts.format != PartFormat::Obj && s.parts.format != PartFormat::Glb)
    throw Error(ErrorCode::InvalidArgument,
                "--single-file writes OBJ or glb; --format " + args.format + " has no single file");
  s.hulls = args.hulls;
  s.hullOptions.maxVertices = args.hullVertices;
  return s;
}

void addFileOutputOptions(CLI::App& cmd, FileOutputArgs& args) {
  cmd.add_option("--labels-ply", args.labelsPly,
                 "Also write the input mesh with each face coloured by its part (and a 'part' face property), as PLY");
  cmd.add_option("--tets", args.tets,
                 "Also write the final tet mesh, one part id per tet and the boundary triangles labelled: "
                 "FILE.vtu (VTK, ParaView, meshio) or FILE.msh (Gmsh 4.1, a physical group per part)");
}

namespace {

/// The path with symbolic links and "." / ".." resolved as far as it exists.
fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

bool inside(const fs::path& file, const fs::path& dir) {
  const fs::path f = resolved(file), d = resolved(dir);
  auto i = d.begin(), j = f.begin();
  for (; i != d.end(); ++i, ++j)
    if (j == f.end() || *i != *j) return false;
  return true;
}

}  // namespace

void checkFileOutputs(const FileOutputArgs& args, const fs::path& dir, const std::vector<fs::path>& inputs,
                      bool force) {
  auto check = [&](const std::string& file, const char* option, OutputFileKind kind) {
    if (file.empty()) return;
    checkOutputFile(file, kind, inputs, force);
    if (inside(file, dir))
      throw Error(ErrorCode::InvalidArgument, std::string(option) + " " + file + " lies in the output folder " +
                                                  dir.string() +
                                                  ", which is replaced as a whole; name a file outside it");
  };
  check(args.labelsPly, "--labels-ply", OutputFileKind::LabelsPly);
  check(args.tets, "--tets", OutputFileKind::TetMesh);
  if (!args.labelsPly.empty() && !args.tets.empty() && resolved(args.labelsPly) == resolved(args.tets))
    throw Error(ErrorCode::InvalidArgument, "--labels-ply and --tets name the same file");
}

void writeFileOutputs(const FileOutputArgs& args, const Decomposition& d, const TriMesh& input,
                      const std::vector<Index>& triangleParts) {
  if (!args.labelsPly.empty()) writeLabelsPly(args.labelsPly, input, triangleParts, partColours(d));
  if (!args.tets.empty()) {
    if (d.tetMesh.empty()) throw Error(ErrorCode::Internal, "the decomposition did not keep its tet mesh");
    writeTetMesh(args.tets, d.tetMesh);
  }
}

}  // namespace sealdec::cli
