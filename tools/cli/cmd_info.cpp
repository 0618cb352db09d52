// sealdec info MESH [--json]: what a mesh is and everything wrong with it as a solid.

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_text.h"
#include "sealdec/geometry.h"
#include "sealdec/mesh_io.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"

namespace sealdec::cli {

void addInfoCommand(CLI::App& app, int& status) {
  auto* cmd = app.add_subcommand("info",
                                 "Counts, size, volume, genus and every topology problem of a mesh; "
                                 "exits 0 only for a closed, oriented, manifold mesh that encloses a "
                                 "positive volume (and, with --self-intersections, has no crossing faces)");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto selfIntersections = std::make_shared<bool>(false);
  cmd->add_option("mesh", *path, "Mesh file (OFF, OBJ, PLY, STL)")->required();
  cmd->add_flag("--json", *json, "Print one JSON object instead of text");
  cmd->add_flag("--self-intersections", *selfIntersections, "Also look for faces that cross each other");
  cmd->callback([&status, path, json, selfIntersections] {
    const ReadResult read = readMeshWithWarnings(*path);
    const TriMesh& mesh = read.mesh;
    const TopologyReport r = checkTopology(mesh);
    const Box box = boundingBox(mesh);
    const double volume = signedVolume(mesh), area = surfaceArea(mesh);
    SelfIntersectionReport si;
    if (*selfIntersections) si = findSelfIntersections(mesh);
    // The signed volume says which way a closed, oriented surface faces; of any other it
    // says nothing.
    const bool insideOut = r.closed() && r.oriented() && volume < 0;
    std::string problems = r.problems();
    auto addProblem = [&problems](const std::string& problem) { problems += (problems.empty() ? "" : ", ") + problem; };
    if (insideOut) addProblem("inside out (negative volume)");
    if (si.intersects()) addProblem(std::to_string(si.numPairs) + " self-intersecting face pairs");
    const bool ok = r.isClosedSolid() && !insideOut && !si.intersects();
    if (*json) {
      nlohmann::json j = {{"path", *path},
                          {"vertices", r.vertices},
                          {"faces", r.faces},
                          {"edges", r.edges},
                          {"volume", volume},
                          {"area", area},
                          {"bbox_min", {box.lo.x, box.lo.y, box.lo.z}},
                          {"bbox_max", {box.hi.x, box.hi.y, box.hi.z}},
                          {"closed", r.closed()},
                          {"oriented", r.oriented()},
                          {"manifold", r.manifold()},
                          {"components", r.components},
                          {"genus", r.genus()},
                          {"boundary_edges", r.boundaryEdges},
                          {"non_manifold_edges", r.nonManifoldEdges},
                          {"non_manifold_vertices", r.nonManifoldVertices},
                          {"misoriented_edges", r.misorientedEdges},
                          {"degenerate_faces", r.degenerateFaces},
                          {"duplicate_faces", r.duplicateFaces},
                          {"unreferenced_vertices", r.unreferencedVertices},
                          {"inside_out", insideOut},
                          {"closed_solid", ok},
                          {"problems", problems},
                          {"warnings", read.warnings}};
      if (*selfIntersections) j["self_intersecting_pairs"] = si.numPairs;
      std::cout << jsonText(j, 2) << '\n';
    } else {
      for (const std::string& w : read.warnings) std::cerr << "sealdec: warning: " << w << '\n';
      std::printf("%s\n", path->c_str());
      std::printf("  vertices %u, faces %u, edges %u, components %u\n", r.vertices, r.faces, r.edges, r.components);
      std::printf("  bounding box (%.6g, %.6g, %.6g) – (%.6g, %.6g, %.6g)\n", box.lo.x, box.lo.y, box.lo.z, box.hi.x,
                  box.hi.y, box.hi.z);
      std::printf("  volume %.17g, area %.17g\n", volume, area);
      std::printf("  closed %s, oriented %s, manifold %s, genus %d\n", r.closed() ? "yes" : "no",
                  r.oriented() ? "yes" : "no", r.manifold() ? "yes" : "no", r.genus());
      if (*selfIntersections) std::printf("  self-intersecting face pairs %zu\n", si.numPairs);
      std::printf("  %s\n", ok ? "a closed solid" : ("problems: " + problems).c_str());
    }
    if (!ok) status = kExitVerdictNegative;
  });
}

}  // namespace sealdec::cli
