// sealdec shape NAME -o OUT.off [--labels OUT.seg] [--resolution R]

#include <iostream>

#include "commands.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/output_folder.h"
#include "sealdec/seg_io.h"
#include "sealdec/shapes.h"

namespace sealdec::cli {

void addShapeCommand(CLI::App& app, int& /*status*/) {
  std::string names;
  for (const std::string& n : shapeNames()) names += (names.empty() ? "" : ", ") + n;
  auto* cmd = app.add_subcommand("shape", "Write a built-in solid with its ground-truth labels (" + names + ")");
  struct Args {
    std::string name, out, labels, regions;
    int resolution = ShapeOptions{}.resolution;
    int patches = 4;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("name", args->name, "Shape name")->required();
  cmd->add_option("-o,--output", args->out, "Output mesh (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("--labels", args->labels, "Also write the primitive of every face (.seg)");
  cmd->add_option("--regions", args->regions,
                  "Also write an over-segmentation of the labels (several patches per primitive, .seg)");
  cmd->add_option("--patches", args->patches, "Patches per primitive for --regions")->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Voxels across the shape's largest extent")->capture_default_str();
  cmd->add_flag("--force", args->force, "Replace existing files even when they are not of the kind written");
  cmd->callback([args] {
    checkOutputFile(args->out, OutputFileKind::Mesh, {}, args->force);
    if (!args->labels.empty()) checkOutputFile(args->labels, OutputFileKind::Labels, {args->out}, args->force);
    if (!args->regions.empty())
      checkOutputFile(args->regions, OutputFileKind::Labels, {args->out, args->labels}, args->force);
    ShapeOptions options;
    options.resolution = args->resolution;
    const Shape shape = makeShape(args->name, options);
    writeMesh(args->out, shape.mesh);
    if (!args->labels.empty()) writeSeg(args->labels, shape.labels);
    if (!args->regions.empty()) writeSeg(args->regions, overSegment(shape, args->patches));
    std::cout << shape.name << ": " << shape.mesh.numVertices() << " vertices, " << shape.mesh.numFaces() << " faces, "
              << shape.primitives.size() << " primitives, volume " << signedVolume(shape.mesh) << " (analytic "
              << shape.analyticVolume << ")\n";
  });
}

}  // namespace sealdec::cli
