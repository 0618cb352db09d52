// sealdec decompose MESH [--seg REGIONS.seg] -o DIR [options]: the main job.

#include <unistd.h>

#include <cstdio>
#include <optional>

#include "commands.h"
#include "interrupt.h"
#include "progress_display.h"
#include "run_mesh.h"
#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/png_io.h"

namespace sealdec::cli {

void addDecomposeCommand(CLI::App& app, int& /*status*/) {
  auto* cmd = app.add_subcommand("decompose", "Split a closed mesh into closed parts along its concave features");
  struct Args {
    std::string mesh, seg, out;
    MeshRunArgs run;
    FileOutputArgs files;
    unsigned threads = 0;
    bool quiet = false, preview = false, progress = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("mesh", args->mesh, "Closed triangle mesh (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("-o,--output", args->out,
                  "Output folder: new, empty or an earlier output of sealdec's (replaced as a whole, atomically)")
      ->required();
  cmd->add_option("--seg", args->seg, "Surface segmentation R, one label per face (.seg); default: VSA");
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")->capture_default_str();
  addMeshRunOptions(*cmd, args->run);
  addFileOutputOptions(*cmd, args->files);
  cmd->add_flag("--preview", args->preview, "Also write DIR/preview.png, an exploded view of the parts");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary on stdout and no progress on stderr");
  cmd->add_flag("--progress", args->progress,
                "One line on stderr as each stage starts (for logs); on a terminal the progress is shown anyway");
  cmd->callback([args] {
    const MeshRunSettings settings = resolveMeshRun(args->run);
    DecomposeOptions options = settings.decompose;
    options.threads = args->threads;
    options.cancel = &cancelOnInterrupt();
    options.keepTetMesh = !args->files.tets.empty();
    // Before any work: the output folder must be one sealdec may write (output_folder.h).
    checkOutputFolder(args->out, OutputKind::Decomposition, {args->mesh, args->seg}, settings.force);
    checkFileOutputs(args->files, args->out, {args->mesh, args->seg}, settings.force);
    PreparedMesh prepared;
    prepareMesh(args->mesh, args->seg, settings, prepared);
    printWarnings(prepared.info.warnings);
    const std::size_t warned = prepared.info.warnings.size();

    // Where the run is, when a person is watching or a log asks for it.
    std::optional<ProgressDisplay> display(std::in_place, progressMode(args->progress, args->quiet));
    options.progress = display->callback();
    prepared.info.options = options;
    Decomposition d = decomposePrepared(prepared, settings, options);
    display.reset();  // ends the progress line before the warnings
    // The repair's account, which only the decomposition knows.
    printWarnings({prepared.info.warnings.begin() + static_cast<std::ptrdiff_t>(warned), prepared.info.warnings.end()});
    if (interrupted()) throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
    const std::vector<ConvexHull> hulls = writeMeshOutput(args->out, d, prepared, settings);
    writeFileOutputs(args->files, d, prepared.read.mesh, trianglePartsOf(d, prepared));
    if (args->preview) {
      const TriMesh& surface = d.surface.faces.empty() ? prepared.read.mesh : d.surface;
      const auto png = writeDecompositionPreview(args->out, d, surface);
      if (!args->quiet) std::printf("preview: %s\n", png.string().c_str());
    }
    if (args->quiet) return;
    if (!args->files.labelsPly.empty()) std::printf("labelled input: %s\n", args->files.labelsPly.c_str());
    if (!args->files.tets.empty())
      std::printf("tet mesh: %s (%zu tets)\n", args->files.tets.c_str(), d.tetMesh.tets.size());
    const RunInfo& info = prepared.info;
    const StageSeconds& s = d.stats.seconds;
    std::printf("%s: %u faces, %u regions, %u tets, %zu cuts, %zu parts -> %s\n", args->mesh.c_str(),
                d.stats.inputFaces, d.stats.regions, d.stats.tets, d.cuts.size(), d.parts.size(), args->out.c_str());
    const PartFileOptions& files = settings.output.parts;
    for (std::size_t p = 0; p < d.parts.size(); ++p) {
      const std::string name =
          files.singleFile ? partsFileName(files.format) + ":" + partName(p) : partFileName(p, files.format);
      std::printf("  %s  volume %.6g  area %.6g  cut area %.6g  faces %u", name.c_str(), d.parts[p].volume,
                  d.parts[p].area, d.parts[p].cutArea, d.parts[p].mesh.numFaces());
      if (!hulls.empty())
        std::printf("  hull: %u vertices, convexity %.3f", hulls[p].mesh.numVertices(),
                    convexity(d.parts[p], hulls[p]));
      std::printf("\n");
    }
    if (!hulls.empty()) {
      double volume = 0;
      for (const ConvexHull& h : hulls) volume += h.volume;
      std::printf("  hulls: %zu, their volume %.4g times the input's\n", hulls.size(),
                  volume / prepared.info.inputVolume);
    }
    std::printf(
        "  seconds: read %.3f, segment %.3f, check %.3f, tetrahedralize %.3f, decompose %.3f, repair %.3f, "
        "smooth %.3f, extract %.3f\n",
        info.readSeconds, info.segmentationSeconds, s.check, s.tetrahedralize, s.decompose, s.repair, s.smooth,
        s.extract);
  });
}

}  // namespace sealdec::cli
