#pragma once
// What `sealdec batch` does around its meshes, apart from running them: the list of meshes,
// the checks of the output folders before any work, the run of meshes in this process (what
// --workers threads and each worker process do), a mesh's outcome as one line of JSON, the
// clean-up after the run and the summary, batch.json. The Python module's distributed batch
// (python/) runs the meshes on other machines with these same pieces.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_mesh.h"
#include "sealdec/batch.h"

namespace sealdec::cli {

/// The meshes of a folder (its files with a mesh extension, by name) or of a list file
/// (one path a line; blank lines and lines starting with '#' skipped; relative paths are
/// relative to the list's folder).
/// @throw Error FileNotFound, InvalidArgument (no meshes, a mesh given), ParseError (a line
///        that names no mesh file).
std::vector<std::filesystem::path> batchInputs(const std::filesystem::path& source);

/// Every mesh's output folder is named by its stem; two meshes with one stem would
/// overwrite each other.
/// @throw Error(InvalidArgument) naming both.
void checkDistinctStems(const std::vector<std::filesystem::path>& meshes);

/// The batch's own checks before any work: OUTDIR and every mesh's folder in it must be
/// folders sealdec may write (output_folder.h); `source` (the folder or list, may be empty)
/// and the meshes are inputs. Returns whether OUTDIR is an earlier batch output, which this
/// batch then replaces as a whole.
bool checkBatchTargets(const std::filesystem::path& outDir, const std::filesystem::path& source,
                       const std::vector<std::filesystem::path>& meshes, bool force);

/// A mesh's file size: the estimate of its work by which the largest meshes start first,
/// so that the batch does not end waiting on one big mesh.
double fileBytes(const std::filesystem::path& mesh);

/// What became of one mesh, with the warnings of its run (reader, repair).
struct MeshOutcome {
  BatchResult result;
  std::vector<std::string> warnings;
};

/// The meshes decomposed in this process: sealdec::decomposeBatch with reading,
/// segmenting and writing (to outDir/<stem>/) inside each mesh's task. `finishedOne` (may
/// be empty) is called as each mesh ends, one call at a time.
std::vector<MeshOutcome> runInThisProcess(const std::vector<std::filesystem::path>& meshes,
                                          const std::filesystem::path& outDir, const MeshRunSettings& settings,
                                          unsigned jobs, unsigned threads, const std::function<void()>& finishedOne);

/// A mesh's outcome as a worker answers it (one line of JSON), and read back.
/// outcomeFromJson throws nlohmann::json::exception for an answer that is not one.
nlohmann::json toJson(const MeshOutcome& outcome);
MeshOutcome outcomeFromJson(const std::string& answer);

/// After the run: a mesh without output leaves no folder, not even one from an earlier run;
/// an earlier batch output (`replacing`) keeps none of its other meshes' folders. Only empty
/// folders and sealdec's decomposition folders are removed.
void removeStaleOutputs(const std::filesystem::path& outDir, const std::vector<std::filesystem::path>& meshes,
                        const std::vector<MeshOutcome>& outcomes, bool replacing);

/// batch.json: the run and every mesh's outcome, in the order of `meshes`.
nlohmann::json batchSummary(const std::string& source, const std::filesystem::path& outDir, const std::string& workers,
                            unsigned jobs, unsigned threads, const std::vector<std::filesystem::path>& meshes,
                            const std::vector<MeshOutcome>& outcomes, double wall);

/// Writes a file under a temporary name beside it, then renames it into place.
/// @throw Error(WriteFailed) naming the file.
void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

/// A mesh's error message, with the mesh named once: the library's messages often start
/// with the file's path already ("a.off:12: ...").
std::string namedOnce(const std::filesystem::path& mesh, const std::string& message);

}  // namespace sealdec::cli
