// What a person reads of a run: the stages' names, and the account of a repair in one line,
// the same from the CLI, the report and the library.

#include <cstdio>
#include <string>

#include "sealdec/decompose.h"

namespace sealdec {

const char* toString(Stage stage) {
  switch (stage) {
    case Stage::Repair:
      return "repair";
    case Stage::Check:
      return "check";
    case Stage::Tetrahedralize:
      return "tetrahedralize";
    case Stage::Cut:
      return "cut";
    case Stage::Assemble:
      return "assemble";
  }
  return "?";
}

std::string describeRepair(const RepairReport& r) {
  char line[768];
  switch (r.method) {
    case RepairMethod::None:
      return {};
    case RepairMethod::Flipped:
      return "the mesh was inside out (negative volume): its faces were flipped";
    case RepairMethod::Local: {
      char merged[128] = "";
      if (r.verticesMerged)
        std::snprintf(merged, sizeof merged, " (vertices merged into a neighbour within TetGen's tolerance: %zu)",
                      r.verticesMerged);
      std::snprintf(line, sizeof line,
                    "the surface was repaired locally (%s): %zu of %zu input faces dropped, %zu holes filled with "
                    "%zu faces, the other input faces kept exactly%s; volume changed by %+.3f%% (%.2f s)",
                    r.inputProblems.c_str(), r.facesTouched, r.inputFaces, r.holesFilled, r.facesAdded, merged,
                    100 * r.volumeChange, r.seconds);
      return line;
    }
    case RepairMethod::Thickened:
      std::snprintf(line, sizeof line,
                    "the surface was rebuilt as a shell %g thick (%s): all %zu input faces replaced by %zu, volume "
                    "%.6g, %.3f times its area times the thickness (%.2f s)",
                    r.thickness, r.inputProblems.c_str(), r.facesTouched, r.facesAdded, r.surfaceVolume,
                    1 + r.volumeChange, r.seconds);
      return line;
    case RepairMethod::Voxel: {
      // Under RepairMode::Always a sound input is rebuilt too: there is no problem to name.
      const std::string why = r.inputProblems.empty() ? "" : " (" + r.inputProblems + ")";
      std::snprintf(line, sizeof line,
                    "the surface was rebuilt as a voxel level set%s: all %zu input faces replaced by %zu, volume "
                    "changed by %+.3f%% (%.2f s)%s%s",
                    why.c_str(), r.facesTouched, r.facesAdded, 100 * r.volumeChange, r.seconds,
                    r.localFailure.empty() ? "" : "; not locally: ", r.localFailure.c_str());
      return line;
    }
  }
  return {};
}

}  // namespace sealdec
