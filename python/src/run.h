#pragma once
// The decomposition of one mesh as `sealdec decompose` runs it (tools/cli/run_mesh.h), from
// NumPy arrays or from a file, and one mesh of a distributed batch as a worker process of
// `sealdec batch` runs it (tools/cli/batch_run.h).

#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <string>

#include "../../tools/cli/run_mesh.h"
#include "sealdec/decompose.h"

namespace sealdec::python {

namespace py = pybind11;

/// The keyword options of sealdec.decompose (the CLI's decompose options) resolved as the
/// CLI resolves them. `options` holds every key of defaultOptions().
/// @throw Error(InvalidArgument) naming the option, as the CLI's parser would refuse it.
cli::MeshRunSettings settingsFromOptions(const py::dict& options);

/// A limit on a hull's vertices as --hull-vertices takes it: 0 (no limit) or 4..1000000, a
/// whole number (no bool). `name` stands for the argument in the message.
/// @throw Error(InvalidArgument) otherwise.
Index hullVertexLimit(const py::object& value, const char* name);

/// The options' defaults, which are the CLI's: the Python signature repeats them, and a
/// test holds it to these.
py::dict defaultOptions();

/// A finished decomposition and what its report and output folder need.
struct Result {
  Decomposition decomposition;
  /// The report's account of the input (RunInfo); its mesh is dropped once decomposed.
  cli::PreparedMesh prepared;
  double seconds = 0;  ///< wall time of the library's decompose() call, conversions excluded
};

/// sealdec.decompose: the mesh of the arrays (and labels, may be None), decomposed with the
/// GIL released; `progress` and `cancel` as in polled_call.h.
std::shared_ptr<Result> decomposeArrays(const py::object& vertices, const py::object& faces, const py::object& labels,
                                        const py::dict& options, const py::object& progress, const py::object& cancel);

/// sealdec.decompose_file: a mesh file (and a .seg, may be empty) read and decomposed as
/// `sealdec decompose MESH [--seg SEG]` does.
std::shared_ptr<Result> decomposeFile(const std::filesystem::path& mesh, const std::string& seg,
                                      const py::dict& options, const py::object& progress, const py::object& cancel);

/// One mesh of a batch, read, decomposed and written to outDir/<stem>/ as a worker process of
/// `sealdec batch` does; returns its outcome as that worker's line of JSON.
std::string runBatchMesh(const std::filesystem::path& mesh, const std::filesystem::path& outDir,
                         const py::dict& options, bool force, unsigned threads, const py::object& cancel);

}  // namespace sealdec::python
