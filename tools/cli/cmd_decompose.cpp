// sealdec decompose MESH [--seg REGIONS.seg] -o DIR [options]: the main job.

#include <unistd.h>

#include <cstdio>
#include <mutex>

#include "commands.h"
#include "interrupt.h"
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
    unsigned threads = 0;
    bool quiet = false, preview = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("mesh", args->mesh, "Closed triangle mesh (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("-o,--output", args->out,
                  "Output folder: new, empty or an earlier output of sealdec's (replaced as a whole, atomically)")
      ->required();
  cmd->add_option("--seg", args->seg, "Surface segmentation R, one label per face (.seg); default: VSA");
  cmd->add_option("--threads", args->threads, "Worker threads (0 = all cores)")->capture_default_str();
  addMeshRunOptions(*cmd, args->run);
  cmd->add_flag("--preview", args->preview, "Also write DIR/preview.png, an exploded view of the parts");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary on stdout");
  cmd->callback([args] {
    const MeshRunSettings settings = resolveMeshRun(args->run);
    DecomposeOptions options = settings.decompose;
    options.threads = args->threads;
    options.cancel = &cancelOnInterrupt();
    // Before any work: the output folder must be one sealdec may write (output_folder.h).
    checkOutputFolder(args->out, OutputKind::Decomposition, {args->mesh, args->seg}, settings.force);
    PreparedMesh prepared;
    prepareMesh(args->mesh, args->seg, settings, prepared);
    printWarnings(prepared.info.warnings);
    const std::size_t warned = prepared.info.warnings.size();

    // A progress line when a person is watching.
    std::mutex printing;
    if (isatty(STDERR_FILENO))
      options.progress = [&printing](const Progress& p) {
        std::lock_guard<std::mutex> lock(printing);
        std::fprintf(stderr, "\rsealdec: %u cuts, %u parts so far", p.cutsMade, p.partsSoFar);
        std::fflush(stderr);
      };
    prepared.info.options = options;
    Decomposition d = decomposePrepared(prepared, settings, options);
    if (options.progress) std::fprintf(stderr, "\n");
    // The repair's account, which only the decomposition knows.
    printWarnings({prepared.info.warnings.begin() + static_cast<std::ptrdiff_t>(warned), prepared.info.warnings.end()});
    if (interrupted()) throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
    writeMeshOutput(args->out, d, prepared, settings.force);
    if (args->preview) {
      const TriMesh& surface = d.surface.faces.empty() ? prepared.read.mesh : d.surface;
      const auto png = writeDecompositionPreview(args->out, d, surface);
      if (!args->quiet) std::printf("preview: %s\n", png.string().c_str());
    }
    if (args->quiet) return;
    const RunInfo& info = prepared.info;
    const StageSeconds& s = d.stats.seconds;
    std::printf("%s: %u faces, %u regions, %u tets, %zu cuts, %zu parts -> %s\n", args->mesh.c_str(),
                d.stats.inputFaces, d.stats.regions, d.stats.tets, d.cuts.size(), d.parts.size(), args->out.c_str());
    for (std::size_t p = 0; p < d.parts.size(); ++p)
      std::printf("  %s  volume %.6g  area %.6g  cut area %.6g  faces %u\n", partFileName(p).c_str(),
                  d.parts[p].volume, d.parts[p].area, d.parts[p].cutArea, d.parts[p].mesh.numFaces());
    std::printf("  seconds: read %.3f, segment %.3f, check %.3f, tetrahedralize %.3f, decompose %.3f, repair %.3f, "
                "smooth %.3f, extract %.3f\n",
                info.readSeconds, info.segmentationSeconds, s.check, s.tetrahedralize, s.decompose, s.repair, s.smooth,
                s.extract);
  });
}

}  // namespace sealdec::cli
