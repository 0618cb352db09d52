// The floor of a decomposition's running time and memory: TetGen alone, on the same
// input and with the same switches as `sealdec decompose` (tetgenSwitches), nothing
// before or after it. The tetgenio is built here rather than through
// sealdec::tetrahedralize so that the figure holds no conversion or verification.
//
//   sealdec_tetgen_floor MESH [--tet-quality Q] [--runs N] [--json]
//
// Prints TetGen's wall-clock seconds (median of the runs), the tets it made and the
// process's peak resident memory. Run one mesh per process: the peak is the process's.

#include <sys/resource.h>
#include <tetgen.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sealdec/error.h"
#include "sealdec/mesh_io.h"
#include "sealdec/self_intersect.h"
#include "sealdec/topology.h"
#include "tet/tet_mesh.h"
#include "tet/tetgen_input.h"
#include "util/timing.h"

using namespace sealdec;

namespace {

/// One TetGen run; returns its seconds and sets `tets`.
double runTetgen(const TriMesh& surface, const std::string& switches, long& tets) {
  tetgenio in, out;
  sealdec::detail::setTetgenInput(in, reinterpret_cast<const double*>(surface.points.data()), surface.points.size(),
                                  reinterpret_cast<const std::uint32_t*>(surface.faces.data()), surface.faces.size());
  std::vector<char> buffer(switches.begin(), switches.end());
  buffer.push_back('\0');
  const auto start = std::chrono::steady_clock::now();
  ::tetrahedralize(buffer.data(), &in, &out);
  const double seconds = secondsSince(start);
  tets = out.numberoftetrahedra;
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"TetGen alone on a mesh, with the switches sealdec decompose uses"};
  std::string path;
  TetOptions tet;
  int runs = 1;
  bool json = false;
  app.add_option("mesh", path, "Closed triangle mesh")->required();
  app.add_option("--tet-quality", tet.quality, "As for sealdec decompose")->capture_default_str();
  app.add_option("--runs", runs, "Runs; the median is reported")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_flag("--json", json, "One JSON object instead of a line");
  CLI11_PARSE(app, argc, argv);
  try {
    const TriMesh surface = readMesh(path);
    // Debian's TetGen ends the process on input it rejects: check as decompose does.
    if (!checkTopology(surface).isClosedSolid()) throw Error(ErrorCode::OpenMesh, path + ": not a closed solid");
    if (findSelfIntersections(surface).intersects())
      throw Error(ErrorCode::SelfIntersecting, path + ": self-intersects");
    const std::string switches = tetgenSwitches(tet);
    std::vector<double> seconds;
    long tets = 0;
    for (int r = 0; r < runs; ++r) seconds.push_back(runTetgen(surface, switches, tets));
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds[seconds.size() / 2];
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peakMb = static_cast<double>(usage.ru_maxrss) / 1024.0;
    if (json) {
      std::printf("%s\n", nlohmann::json{{"mesh", path},
                                         {"faces", surface.numFaces()},
                                         {"tets", tets},
                                         {"switches", switches},
                                         {"seconds", median},
                                         {"runs", runs},
                                         {"peak_mb", peakMb}}
                              .dump()
                              .c_str());
    } else {
      std::printf("%s: %u faces, %ld tets, TetGen -%s %.3f s (median of %d), peak %.0f MB\n", path.c_str(),
                  surface.numFaces(), tets, switches.c_str(), median, runs, peakMb);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "sealdec_tetgen_floor: %s\n", e.what());
    return 1;
  }
  return 0;
}
