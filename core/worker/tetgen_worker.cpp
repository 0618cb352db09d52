// sealdec-tetgen: one TetGen call in a process of its own, for tetrahedralize()
// (core/src/tet/tetgen_worker_client.cpp). Debian's TetGen ends the process on some inputs that
// pass every check made before it (an assertion in its point location on nearly
// degenerate point sets, a double free on its own error path); here that ends this
// process only, and the caller reports it. Its exact predicates keep static state set
// from each input, which calls in separate processes do not share.
//
// Reads one request from standard input and writes one reply to standard output, as
// tetgen_protocol.h describes; prints nothing else.

#include <tetgen.h>

#include <signal.h>
#include <sys/prctl.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tet/tetgen_input.h"
#include "tet/tetgen_protocol.h"

using namespace sealdec::tetgen_protocol;

namespace {

template <class T>
bool readValue(T& value) {
  return readAll(0, &value, sizeof value);
}

int serve() {
  char tag[8];
  if (!readAll(0, tag, sizeof tag) || std::memcmp(tag, kRequestTag, sizeof tag) != 0) return 2;
  std::uint32_t flags = 0, switchLength = 0;
  if (!readValue(flags) || !readValue(switchLength) || switchLength > 4096) return 2;
  std::vector<char> switches(switchLength + 1, '\0');
  if (!readAll(0, switches.data(), switchLength)) return 2;

  std::uint64_t points = 0, faces = 0;
  if (!readValue(points)) return 2;
  std::vector<double> coordinates(3 * points);
  if (!readAll(0, coordinates.data(), coordinates.size() * sizeof(double))) return 2;
  if (!readValue(faces)) return 2;
  std::vector<std::uint32_t> corners(3 * faces);
  if (!readAll(0, corners.data(), corners.size() * sizeof(std::uint32_t))) return 2;
  tetgenio in, out;
  sealdec::detail::setTetgenInput(in, coordinates.data(), points, corners.data(), faces);
  coordinates = {};
  corners = {};

  std::int32_t status = 0;
  try {
    tetgenbehavior behaviour;
    if (!behaviour.parse_commandline(switches.data())) return 2;
    if (flags & kUnsortedInsertion) behaviour.brio_hilbert = 0;
    ::tetrahedralize(&behaviour, &in, &out);
  } catch (int code) {
    status = code;
  }
  if (!writeAll(1, kReplyTag, sizeof kReplyTag) || !writeAll(1, &status, sizeof status)) return 3;
  if (status != 0) return 0;
  const std::uint64_t outPoints = static_cast<std::uint64_t>(std::max(out.numberofpoints, 0));
  const std::uint64_t tets = static_cast<std::uint64_t>(std::max(out.numberoftetrahedra, 0));
  const std::int32_t perTet = out.numberofcorners;
  bool ok = writeAll(1, &outPoints, sizeof outPoints) && writeAll(1, out.pointlist, 3 * outPoints * sizeof(REAL)) &&
            writeAll(1, &tets, sizeof tets) && writeAll(1, &perTet, sizeof perTet);
  if (ok && tets > 0) {
    ok = writeAll(1, out.tetrahedronlist, tets * static_cast<std::uint64_t>(perTet) * sizeof(int)) &&
         writeAll(1, out.neighborlist, 4 * tets * sizeof(int));
  }
  return ok ? 0 : 3;
}

}  // namespace

int main() {
  // The worker runs in a process group of its own (no terminal signal reaches it), so it
  // must not outlive a caller killed before it could end the worker itself.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  return serve();
}
