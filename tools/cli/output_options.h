#pragma once
// The options that say what a decomposition is written as, beyond the default folder of
// OBJ parts: the parts' format (--format), one file for all (--single-file), collision hulls
// (--hulls, --hull-vertices), shared by decompose and batch; and the single files only
// decompose writes, outside its folder: the input coloured by part (--labels-ply) and the
// tet mesh (--tets).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/hulls.h"
#include "sealdec/part_files.h"

namespace sealdec::cli {

/// The convexity --hulls asks of the parts when --convexity is not given: the knee of the
/// summed hull volume over C on meshes other than the ones reported (docs/benchmarks.md,
/// "Collision hulls").
inline constexpr double kHullsConvexity = 0.85;

/// The folder's options as the command line gives them.
struct FolderOutputArgs {
  std::string format = "obj";
  bool singleFile = false;
  bool hulls = false;
  Index hullVertices = HullOptions{}.maxVertices;
};

/// Registers --format, --single-file, --hulls and --hull-vertices. `args` must outlive the parse.
void addFolderOutputOptions(CLI::App& cmd, FolderOutputArgs& args);

struct FolderOutputSettings {
  PartFileOptions parts;
  bool hulls = false;
  HullOptions hullOptions;
};
/// @throw Error(InvalidArgument) for --single-file with a format that has no single file.
FolderOutputSettings resolveFolderOutputs(const FolderOutputArgs& args);

/// decompose's single files.
struct FileOutputArgs {
  std::string labelsPly, tets;
};
/// Registers --labels-ply and --tets.
void addFileOutputOptions(CLI::App& cmd, FileOutputArgs& args);

/// The checks before any work: each file must be one sealdec may write (checkOutputFile),
/// not inside the output folder `dir` (which is replaced as a whole), and not the other.
/// @throw Error InvalidArgument, WriteFailed.
void checkFileOutputs(const FileOutputArgs& args, const std::filesystem::path& dir,
                      const std::vector<std::filesystem::path>& inputs, bool force);

/// Writes the files asked for: `input` (the mesh as read) with `triangleParts` (one part per
/// triangle), and the decomposition's tet mesh (which it must have kept).
void writeFileOutputs(const FileOutputArgs& args, const Decomposition& decomposition, const TriMesh& input,
                      const std::vector<Index>& triangleParts);

}  // namespace sealdec::cli
