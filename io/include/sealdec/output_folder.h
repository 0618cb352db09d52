#pragma once
/// @file output_folder.h
/// @brief Where sealdec may write: the rules that keep it from deleting, moving or
/// overwriting a file it did not write.
///
/// A folder target (decompose's DIR, batch's OUTDIR and each mesh's folder in it) is taken
/// when it does not exist, is empty, or is an earlier sealdec output: a decomposition
/// folder (a report.json sealdec wrote and only names sealdec writes there) or a batch
/// folder (a batch.json sealdec wrote, decomposition folders and sealdec's names). An
/// earlier output is replaced as a whole, stale parts included. Anything else is refused,
/// unless the caller forces it: then sealdec's own files are replaced and every other
/// entry is left alone. Whatever the flags, a target is refused when it is the filesystem
/// root, the home folder, the working folder or one of its ancestors, or when it holds a
/// file the command reads (so `-o` on the input's own folder is refused).
///
/// A single-file target (a picture, a page, a label file) is taken when it does not exist
/// or holds what the command writes (a PNG for a PNG, a sealdec page for a page, labels for
/// labels); otherwise it is refused unless forced. It is never a file the command reads.
///
/// Every refusal is Error(WriteFailed) with a message that names the offending entry and
/// says what to do.

#include <filesystem>
#include <string>
#include <vector>

namespace sealdec {

/// What kind of folder an output is.
enum class OutputKind {
  Decomposition,  ///< part-NNN.obj, faces.seg, report.json, ... (writeDecomposition)
  Batch,          ///< batch.json and one decomposition folder per mesh
};

/// What a target folder holds, seen before writing into it.
enum class FolderState {
  Missing,        ///< nothing there yet
  Empty,          ///< an empty folder
  SealdecOutput,  ///< an earlier output of the kind asked for: replaced as a whole
  Foreign,        ///< it holds something sealdec did not write (see `foreignEntry`)
  NotAFolder,     ///< a file or something else that is not a folder
};

struct FolderInspection {
  FolderState state = FolderState::Missing;
  /// For Foreign: the first entry (by name) that sealdec did not write, or the reason the
  /// folder does not read as an earlier output (e.g. "report.json was not written by sealdec").
  std::string foreignEntry;
};

/// Whether `name` is a file name sealdec writes into a decomposition folder.
bool isDecompositionFileName(const std::string& name);

/// Looks at `dir` as a target for an output of `kind`. Reads report.json / batch.json to
/// tell an earlier output from a user's folder; never changes anything.
FolderInspection inspectOutputFolder(const std::filesystem::path& dir, OutputKind kind);

/// The checks before any work on a folder target.
/// @param inputs the files the command reads (mesh, labels, list); the target may not be
///               or contain any of them, nor be their folder
/// @param force  allow a folder that holds foreign entries (they are left alone)
/// @throw Error(WriteFailed) for every refusal (see the file comment), naming the entry.
void checkOutputFolder(const std::filesystem::path& dir, OutputKind kind,
                       const std::vector<std::filesystem::path>& inputs, bool force);

/// The kinds of single files sealdec writes.
enum class OutputFileKind {
  Png,        ///< render -o, --preview
  Html,       ///< view -o: a page sealdec wrote
  Labels,     ///< .seg files: one integer a line
  Mesh,       ///< shape -o: a mesh file in a format sealdec reads
  TetMesh,    ///< decompose --tets: a .vtu or .msh tet mesh sealdec wrote
  LabelsPly,  ///< decompose --labels-ply: a .ply of faces coloured by part that sealdec wrote
};

/// The checks before any work on a single-file target: the extension must name the kind
/// (".png" for Png, ".html"/".htm" for Html, a mesh extension for Mesh, ".vtu"/".msh" for
/// TetMesh, ".ply" for LabelsPly; Labels takes any name), an existing file must hold that
/// kind unless `force` (for TetMesh and LabelsPly: be a file of that kind sealdec wrote, as
/// its comment says), and it must not be one of `inputs`.
/// @throw Error(InvalidArgument) for a wrong extension, Error(WriteFailed) for a refused
///        existing file or a target that is an input or a folder.
void checkOutputFile(const std::filesystem::path& file, OutputFileKind kind,
                     const std::vector<std::filesystem::path>& inputs, bool force);

}  // namespace sealdec
