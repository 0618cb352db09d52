// sealdec._core: the C++ side of the Python module. The public API, its keyword options and
// their documentation are in python/sealdec/ (which calls these); the stubs are _core.pyi.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../../tools/cli/batch_run.h"
#include "../../tools/cli/json_text.h"
#include "convert.h"
#include "errors.h"
#include "polled_call.h"
#include "run.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/mesh_io.h"
#include "sealdec/helper_programs.h"
#include "sealdec/hulls.h"
#include "sealdec/metrics.h"
#include "sealdec/output_folder.h"
#include "sealdec/resources.h"
#include "sealdec/seg_io.h"
#include "sealdec/segment.h"
#include "sealdec/shapes.h"
#include "sealdec/surface_repair.h"
#include "sealdec/verify.h"

namespace sealdec::python {
namespace {

namespace fs = std::filesystem;

/// A path as Python's os.fsdecode gives it (bytes that are not UTF-8 kept as surrogates).
py::str pathText(const fs::path& path) {
  return py::reinterpret_steal<py::str>(
      PyUnicode_DecodeFSDefaultAndSize(path.native().data(), static_cast<py::ssize_t>(path.native().size())));
}

py::object jsonLoads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

/// One part of a decomposition: views on the decomposition's arrays.
struct PartRef {
  std::shared_ptr<Result> owner;
  std::size_t index = 0;
  const Part& part() const { return owner->decomposition.parts[index]; }
};

py::dict repairDict(const RepairReport& r) {
  py::dict d;
  d["method"] = toString(r.method);
  d["input_faces"] = r.inputFaces;
  d["faces_touched"] = r.facesTouched;
  d["faces_added"] = r.facesAdded;
  d["holes_filled"] = r.holesFilled;
  d["vertices_merged"] = r.verticesMerged;
  d["volume_change"] = r.volumeChange;
  d["input_problems"] = r.inputProblems;
  d["local_failure"] = r.localFailure;
  d["seconds"] = r.seconds;
  d["check_seconds"] = r.checkSeconds;
  d["description"] = describeRepair(r);
  return d;
}

py::dict verifyDict(const VerifyReport& r) {
  py::list parts;
  for (const PartVerdict& p : r.parts) {
    py::dict d;
    d["file"] = p.name;
    d["faces"] = p.faces;
    d["area"] = p.area;
    d["closure"] = p.closure;
    d["exact_volume"] = p.exactVolume;
    d["voxel_volume"] = p.voxelVolume;
    d["voxel_tolerance"] = p.voxelTolerance;
    d["leaked_volume"] = p.leakedVolume;
    if (p.topologyChecked) {
      d["closed"] = p.closed;
      d["manifold"] = p.manifold;
      d["oriented"] = p.oriented;
      d["topology_problems"] = p.topologyProblems;
    }
    d["ok"] = p.ok;
    d["failures"] = p.failures;
    parts.append(d);
  }
  py::list overlaps;
  for (const OverlapVerdict& o : r.overlaps)
    overlaps.append(py::dict(py::arg("a") = o.a, py::arg("b") = o.b, py::arg("volume") = o.volume,
                             py::arg("tolerance") = o.tolerance, py::arg("ok") = o.ok));
  py::dict d;
  d["ok"] = r.ok();
  d["voxel_size"] = r.voxelSize;
  d["seconds"] = r.seconds;
  d["parts"] = parts;
  d["volume_sum"] = py::dict(py::arg("input") = r.inputVolume, py::arg("parts") = r.partsVolume,
                             py::arg("relative_error") = r.volumeSumError, py::arg("ok") = r.volumeSumOk);
  d["overlaps"] = py::dict(py::arg("pairs") = overlaps, py::arg("ok") = r.overlapsOk);
  d["missing_volume"] = py::dict(py::arg("volume") = r.missingVolume, py::arg("extra_volume") = r.extraVolume,
                                 py::arg("tolerance") = r.missingTolerance, py::arg("ok") = r.missingOk);
  const FaceVerdict& f = r.faces;
  d["faces"] = py::dict(py::arg("input_faces") = f.inputFaces, py::arg("missing") = f.missing,
                        py::arg("duplicated") = f.duplicated, py::arg("reversed") = f.reversed,
                        py::arg("cut_faces") = f.cutFaces, py::arg("unmatched_cut_faces") = f.unmatchedCutFaces,
                        py::arg("ok") = f.ok);
  d["failures"] = r.failures;
  return d;
}

VerifyOptions verifyOptions(double voxelSize, bool topology) {
  VerifyOptions o;
  o.voxelSize = voxelSize;
  o.topology = topology;
  return o;
}

py::dict verifyParts(const TriMesh& input, const std::vector<TriMesh>& parts, VerifyOptions options) {
  VerifyReport report;
  {
    const py::gil_scoped_release release;
    report = verifyDecomposition(input, parts, options);
  }
  return verifyDict(report);
}

/// The meshes of sealdec.check on a folder: the parts as read back, named by their files.
py::dict verifyMeshes(const py::object& vertices, const py::object& faces, const py::list& parts,
                      const std::vector<std::string>& names, double voxelSize, bool topology) {
  const TriMesh input = meshFromArrays(vertices, faces);
  std::vector<TriMesh> meshes;
  for (const py::handle part : parts) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(part);
    meshes.push_back(meshFromArrays(pair[0], pair[1]));
  }
  VerifyOptions options = verifyOptions(voxelSize, topology);
  options.partNames = names;
  return verifyParts(input, meshes, options);
}

/// sealdec.check on a Decomposition: its parts against the surface it decomposed (the input,
/// or the repaired surface when the repair changed it).
py::dict verifyResult(const Result& result, const py::object& vertices, const py::object& faces, double voxelSize,
                      bool topology) {
  const Decomposition& d = result.decomposition;
  std::vector<TriMesh> parts;
  VerifyOptions options = verifyOptions(voxelSize, topology);
  for (std::size_t p = 0; p < d.parts.size(); ++p) {
    parts.push_back(d.parts[p].mesh);
    options.partNames.push_back(partFileName(p));
  }
  if (!d.surface.faces.empty()) return verifyParts(d.surface, parts, options);
  return verifyParts(meshFromArrays(vertices, faces), parts, options);
}

/// sealdec.hulls: the parts' collision hulls (computeHulls), as copies the caller owns.
py::list hullsOf(const Result& result, const py::object& maxVertices) {
  const HullOptions options{.maxVertices = hullVertexLimit(maxVertices, "max_vertices")};
  std::vector<ConvexHull> hulls;
  {
    const py::gil_scoped_release release;
    hulls = computeHulls(result.decomposition, options);
  }
  py::list list;
  for (std::size_t p = 0; p < hulls.size(); ++p) {
    const ConvexHull& h = hulls[p];
    list.append(py::dict(py::arg("part") = p, py::arg("vertices") = pointsCopy(h.mesh.points),
                         py::arg("faces") = facesCopy(h.mesh.faces), py::arg("volume") = h.volume,
                         py::arg("exact") = h.exact,
                         py::arg("convexity") = convexity(result.decomposition.parts[p], h)));
  }
  return list;
}

py::tuple readMeshFile(const fs::path& path) {
  ReadResult read;
  {
    const py::gil_scoped_release release;
    read = readMeshWithWarnings(path);
  }
  return py::make_tuple(pointsCopy(read.mesh.points), facesCopy(read.mesh.faces), read.warnings);
}

void writeMeshFile(const fs::path& path, const py::object& vertices, const py::object& faces, bool ascii) {
  const TriMesh mesh = meshFromArrays(vertices, faces);
  WriteOptions options;
  options.encoding = ascii ? Encoding::Ascii : Encoding::Binary;
  const py::gil_scoped_release release;
  writeMesh(path, mesh, options);
}

py::dict segmentArrays(const py::object& vertices, const py::object& faces, int proxies, const std::string& metric,
                       int maxIterations) {
  const TriMesh mesh = meshFromArrays(vertices, faces);
  VsaOptions options;
  options.proxies = proxies;
  options.metric = metric == "l2" ? VsaMetric::L2 : VsaMetric::L21;
  options.maxIterations = maxIterations;
  VsaResult r;
  {
    const py::gil_scoped_release release;
    r = segmentSurface(mesh, options);
  }
  return py::dict(py::arg("labels") = labelsCopy(r.labels), py::arg("proxies") = r.proxies,
                  py::arg("distortion") = r.distortion, py::arg("iterations") = r.iterations,
                  py::arg("converged") = r.converged);
}

py::dict scoresDict(const SegmentationScores& s) {
  return py::dict(py::arg("rand_index") = s.randIndex, py::arg("gce") = s.gce, py::arg("lce") = s.lce,
                  py::arg("gce_faces") = s.gceFaces, py::arg("lce_faces") = s.lceFaces, py::arg("hamming") = s.hamming,
                  py::arg("hamming_rm") = s.hammingRm, py::arg("hamming_rf") = s.hammingRf,
                  py::arg("cut_discrepancy") = s.cutDiscrepancy);
}

py::dict evaluateArrays(const py::object& labels, const py::list& humans, const py::object& vertices,
                        const py::object& faces) {
  const TriMesh mesh = meshFromArrays(vertices, faces);
  const std::vector<std::int32_t> candidate = labelsFromArray(labels, mesh.faces.size(), "labels");
  std::vector<std::vector<std::int32_t>> references;
  for (const py::handle h : humans)
    references.push_back(labelsFromArray(py::reinterpret_borrow<py::object>(h), mesh.faces.size(), "humans[i]"));
  std::size_t defined = 0;
  SegmentationScores mean;
  {
    const py::gil_scoped_release release;
    mean = averageScores(mesh, candidate, references, &defined);
  }
  py::dict d = scoresDict(mean);
  d["humans"] = references.size();
  d["cut_discrepancy_defined"] = defined;
  return d;
}

py::dict shapeArrays(const std::string& name, int resolution) {
  ShapeOptions options;
  options.resolution = resolution;
  Shape shape;
  {
    const py::gil_scoped_release release;
    shape = makeShape(name, options);
  }
  py::list primitives;
  for (const ShapePrimitive& p : shape.primitives)
    primitives.append(py::dict(py::arg("name") = p.name, py::arg("kind") = toString(p.kind),
                               py::arg("a") = py::make_tuple(p.a.x, p.a.y, p.a.z),
                               py::arg("b") = py::make_tuple(p.b.x, p.b.y, p.b.z), py::arg("radius") = p.radius,
                               py::arg("volume") = p.volume));
  return py::dict(py::arg("name") = shape.name, py::arg("vertices") = pointsCopy(shape.mesh.points),
                  py::arg("faces") = facesCopy(shape.mesh.faces), py::arg("labels") = labelsCopy(shape.labels),
                  py::arg("primitives") = primitives, py::arg("analytic_volume") = shape.analyticVolume,
                  py::arg("voxel_size") = shape.voxelSize);
}

py::array_t<std::int32_t> overSegmentArrays(const py::object& vertices, const py::object& faces,
                                            const py::object& labels, int patches) {
  const TriMesh mesh = meshFromArrays(vertices, faces);
  const std::vector<std::int32_t> l = labelsFromArray(labels, mesh.faces.size(), "labels");
  std::vector<std::int32_t> patchLabels;
  {
    const py::gil_scoped_release release;
    patchLabels = overSegment(mesh, l, patches);
  }
  return labelsCopy(patchLabels);
}

OutputKind outputKind(const std::string& kind) {
  if (kind == "decomposition") return OutputKind::Decomposition;
  if (kind == "batch") return OutputKind::Batch;
  throw Error(ErrorCode::InvalidArgument, "kind must be 'decomposition' or 'batch'; got '" + kind + "'");
}

/// sealdec.distributed's plan: the meshes, checked as `sealdec batch` checks them, and whether
/// OUTDIR is an earlier batch output this batch replaces. OUTDIR is created.
py::tuple planBatch(const py::object& source, const fs::path& outDir, bool force) {
  std::vector<fs::path> meshes;
  fs::path sourcePath;
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    sourcePath = source.cast<fs::path>();
    meshes = cli::batchInputs(sourcePath);
  } else {
    for (const py::handle item : source) {
      const fs::path mesh = item.cast<fs::path>();
      if (!meshFormatFromPath(mesh))
        throw Error(ErrorCode::InvalidArgument, mesh.string() + ": is not a mesh file (.off, .obj, .ply, .stl)");
      meshes.push_back(mesh);
    }
    if (meshes.empty()) throw Error(ErrorCode::InvalidArgument, "the batch lists no meshes");
  }
  cli::checkDistinctStems(meshes);
  const bool replacing = cli::checkBatchTargets(outDir, sourcePath, meshes, force);
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec || !fs::is_directory(outDir))
    throw Error(ErrorCode::WriteFailed,
                outDir.string() + ": cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
  py::list names;
  for (const fs::path& m : meshes) names.append(pathText(m));
  return py::make_tuple(names, replacing);
}

/// After the run: stale folders removed, OUTDIR/batch.json written; returns its summary.
py::object finishBatch(const std::string& source, const fs::path& outDir, const std::string& workers, unsigned jobs,
                       unsigned threads, const std::vector<fs::path>& meshes, const std::vector<std::string>& answers,
                       double wall, bool replacing) {
  if (answers.size() != meshes.size()) throw Error(ErrorCode::InvalidArgument, "one outcome per mesh is needed");
  std::vector<cli::MeshOutcome> outcomes;
  for (const std::string& a : answers) outcomes.push_back(cli::outcomeFromJson(a));
  cli::removeStaleOutputs(outDir, meshes, outcomes, replacing);
  const nlohmann::json summary = cli::batchSummary(source, outDir, workers, jobs, threads, meshes, outcomes, wall);
  cli::writeTextAtomically(outDir / "batch.json", cli::jsonText(summary, 2) + "\n");
  return jsonLoads(cli::jsonText(summary));
}

void bindResult(py::module_& m) {
  py::class_<PartRef>(m, "Part", "One closed part of a decomposition; its arrays are read-only views.")
      .def_property_readonly(
          "vertices", [](const PartRef& p) { return pointsView(p.part().mesh.points, py::cast(p.owner)); },
          "(n, 3) float64: the part's vertices")
      .def_property_readonly(
          "faces", [](const PartRef& p) { return facesView(p.part().mesh.faces, py::cast(p.owner)); },
          "(m, 3) uint32: the part's triangles, counter-clockwise seen from outside")
      .def_property_readonly(
          "input_faces", [](const PartRef& p) { return indexView(p.part().inputFaces, py::cast(p.owner)); },
          "uint32: the faces of the surface decomposed that the part holds, ascending")
      .def_property_readonly("volume", [](const PartRef& p) { return p.part().volume; })
      .def_property_readonly("area", [](const PartRef& p) { return p.part().area; })
      .def_property_readonly("cut_area", [](const PartRef& p) { return p.part().cutArea; })
      .def_property_readonly("tets", [](const PartRef& p) { return p.part().tets; })
      .def_property_readonly("index", [](const PartRef& p) { return p.index; })
      .def("__repr__", [](const PartRef& p) {
        return "<sealdec.Part " + std::to_string(p.index) + ": " + std::to_string(p.part().mesh.numFaces()) +
               " faces, volume " + std::to_string(p.part().volume) + ">";
      });

  py::class_<Result, std::shared_ptr<Result>>(m, "Decomposition", "The result of sealdec.decompose.")
      .def_property_readonly("parts",
                             [](const std::shared_ptr<Result>& r) {
                               py::list parts;
                               for (std::size_t i = 0; i < r->decomposition.parts.size(); ++i)
                                 parts.append(PartRef{r, i});
                               return parts;
                             })
      .def_property_readonly(
          "face_labels",
          [](const std::shared_ptr<Result>& r) { return indexView(r->decomposition.facePart, py::cast(r)); })
      .def_property_readonly("surface",
                             [](const std::shared_ptr<Result>& r) -> py::object {
                               const TriMesh& s = r->decomposition.surface;
                               if (s.faces.empty()) return py::none();
                               return py::make_tuple(pointsView(s.points, py::cast(r)),
                                                     facesView(s.faces, py::cast(r)));
                             })
      .def_property_readonly(
          "cuts",
          [](const Result& r) {
            py::list cuts;
            for (const CutRecord& c : r.decomposition.cuts)
              cuts.append(py::dict(py::arg("region_a") = c.regionA, py::arg("region_b") = c.regionB,
                                   py::arg("alpha") = c.alpha, py::arg("cost") = c.cost, py::arg("tets") = c.tets,
                                   py::arg("depth") = c.depth, py::arg("banded") = c.banded, py::arg("rank") = c.rank,
                                   py::arg("score") = c.score, py::arg("node") = c.node,
                                   py::arg("children") = py::make_tuple(c.children[0], c.children[1]),
                                   py::arg("convexity") = c.convexity, py::arg("neck") = c.neck));
            return cuts;
          })
      .def_property_readonly("below_convexity",
                             [](const Result& r) {
                               py::tuple below(r.decomposition.belowConvexity.size());
                               for (std::size_t i = 0; i < below.size(); ++i)
                                 below[i] = r.decomposition.belowConvexity[i];
                               return below;
                             })
      .def_property_readonly("repair", [](const Result& r) { return repairDict(r.decomposition.repair); })
      .def_property_readonly(
          "report",
          [](const Result& r) { return jsonLoads(decompositionReport(r.decomposition, r.prepared.info, 0.0)); })
      .def_property_readonly("warnings", [](const Result& r) { return r.prepared.info.warnings; })
      .def_property_readonly("seconds", [](const Result& r) { return r.seconds; })
      .def(
          "write",
          [](const Result& r, const fs::path& dir, bool force, bool hulls, const py::object& hullVertices) {
            cli::MeshRunSettings settings;  // the parts as OBJ files, as `sealdec decompose` writes them
            settings.force = force;
            settings.output.hulls = hulls;  // --hulls --hull-vertices N
            settings.output.hullOptions.maxVertices = hullVertexLimit(hullVertices, "hull_vertices");
            const py::gil_scoped_release release;
            cli::writeMeshOutput(dir, r.decomposition, r.prepared, settings);
          },
          py::arg("out_dir"), py::arg("force") = false, py::arg("hulls") = false,
          py::arg("hull_vertices") = HullOptions{}.maxVertices)
      .def("_verify", &verifyResult)
      .def("_hulls", &hullsOf, py::arg("max_vertices"))
      .def("__repr__", [](const Result& r) {
        return "<sealdec.Decomposition: " + std::to_string(r.decomposition.parts.size()) + " parts, " +
               std::to_string(r.decomposition.cuts.size()) + " cuts, repair " +
               toString(r.decomposition.repair.method) + ">";
      });
}

}  // namespace
}  // namespace sealdec::python

PYBIND11_MODULE(_core, m) {
  using namespace sealdec;
  using namespace sealdec::python;
  m.doc() = "sealdec's C++ core; use the sealdec package, which documents every function.";
  registerErrorTranslation();
  bindResult(m);
  m.def("default_options", &defaultOptions);
  m.def(
      "check_options", [](const py::dict& options) { settingsFromOptions(options); }, py::arg("options"));
  m.def("decompose", &decomposeArrays, py::arg("vertices"), py::arg("faces"), py::arg("labels"), py::arg("options"),
        py::arg("progress"), py::arg("cancel"));
  m.def("decompose_file", &decomposeFile, py::arg("path"), py::arg("seg"), py::arg("options"), py::arg("progress"),
        py::arg("cancel"));
  m.def("run_batch_mesh", &runBatchMesh, py::arg("mesh"), py::arg("out_dir"), py::arg("options"), py::arg("force"),
        py::arg("threads"), py::arg("cancel"));
  m.def("plan_batch", &planBatch, py::arg("source"), py::arg("out_dir"), py::arg("force"));
  m.def("finish_batch", &finishBatch, py::arg("source"), py::arg("out_dir"), py::arg("workers"), py::arg("jobs"),
        py::arg("threads"), py::arg("meshes"), py::arg("answers"), py::arg("seconds"), py::arg("replacing"));
  m.def("read_mesh", &readMeshFile, py::arg("path"));
  m.def("write_mesh", &writeMeshFile, py::arg("path"), py::arg("vertices"), py::arg("faces"), py::arg("ascii"));
  m.def("verify_meshes", &verifyMeshes, py::arg("vertices"), py::arg("faces"), py::arg("parts"), py::arg("names"),
        py::arg("voxel_size"), py::arg("topology"));
  m.def("segment", &segmentArrays, py::arg("vertices"), py::arg("faces"), py::arg("proxies"), py::arg("metric"),
        py::arg("max_iterations"));
  m.def("evaluate", &evaluateArrays, py::arg("labels"), py::arg("humans"), py::arg("vertices"), py::arg("faces"));
  m.def("shape", &shapeArrays, py::arg("name"), py::arg("resolution"));
  m.def("shape_names", &shapeNames);
  m.def("tune_allocator", &tuneProcessAllocator);
  m.def("over_segment", &overSegmentArrays, py::arg("vertices"), py::arg("faces"), py::arg("labels"),
        py::arg("patches"));
  m.def(
      "check_output_folder",
      [](const std::filesystem::path& dir, const std::string& kind, const std::vector<std::filesystem::path>& inputs,
         bool force) { checkOutputFolder(dir, outputKind(kind), inputs, force); },
      py::arg("dir"), py::arg("kind"), py::arg("inputs"), py::arg("force"));
  m.def("helpers", [] {
    // Where the files the library runs or loads beside itself were found (loading the
    // OpenVDB module if it was not yet).
    return py::dict(py::arg("openvdb_module") = openVdbModulePath(), py::arg("tetgen_worker") = tetgenWorkerPath());
  });
  m.def(
      "read_seg", [](const std::filesystem::path& path) { return labelsCopy(readSeg(path)); }, py::arg("path"));
  m.def(
      "part_file_name", [](std::size_t part) { return partFileName(part); }, py::arg("index"));
  py::dict codes;
  for (ErrorCode c :
       {ErrorCode::InvalidArgument, ErrorCode::FileNotFound, ErrorCode::ParseError, ErrorCode::WriteFailed,
        ErrorCode::OpenMesh, ErrorCode::NonManifold, ErrorCode::BadOrientation, ErrorCode::DegenerateFaces,
        ErrorCode::SelfIntersecting, ErrorCode::TetgenFailed, ErrorCode::BoundaryMismatch, ErrorCode::Cancelled,
        ErrorCode::ResourceLimit, ErrorCode::MissingComponent, ErrorCode::Internal})
    codes[codeName(c)] = static_cast<int>(c);
  m.attr("ERROR_CODES") = codes;
  m.attr("HULL_MAX_VERTICES") = HullOptions{}.maxVertices;  // sealdec.hulls' default, which a test holds to it
  m.attr("__version__") = SEALDEC_VERSION;
}
