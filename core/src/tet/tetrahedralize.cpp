// TetGen behind a checked door: the input is validated by the caller (TetGen crashes the
// process on input it rejects), TetGen runs in a worker process of its own where there is
// one (an input it still crashes on ends the worker, and calls need no lock) and in this
// process, serialized, where there is not (its exact predicates keep static state), and
// its output is verified to have exactly the input as its surface.

#include <tetgen.h>

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <optional>
#include <sstream>
#include <string_view>

#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "util/helper_folders.h"
#include "sealdec/helper_programs.h"
#include "tet/tet_mesh.h"
#include "tet/tetgen_input.h"
#include "tet/tetgen_protocol.h"

namespace sealdec {

double TetMesh::volume(Index t) const {
  const Tet& v = tets[t];
  return tetVolume(points[v[0]], points[v[1]], points[v[2]], points[v[3]]);
}

double TetMesh::faceArea(Index t, int k) const {
  const auto f = faceVertices(t, k);
  return 0.5 * norm(cross(points[f[1]] - points[f[0]], points[f[2]] - points[f[0]]));
}

std::string tetgenSwitches(const TetOptions& options) {
  std::ostringstream s;
  s.precision(17);
  s << "pYzQn";
  if (options.quality > 0) s << 'q' << options.quality;
  if (options.maxVolume > 0) s << 'a' << options.maxVolume;
  return s.str();
}

namespace {

/// TetGen's exactinit() sets file-static error bounds from each input's bounding box, so
/// two concurrent calls would race on them. One lock for the process.
std::mutex& tetgenMutex() {
  static std::mutex mutex;
  return mutex;
}

const char* tetgenErrorText(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the surface self-intersects";
    case 4: return "a feature is too small for TetGen's tolerance";
    case 5: return "two facets are too close to each other";
    case 10: return "input error";
    default: return "unknown error";
  }
}

using FaceKey = std::array<Index, 3>;
FaceKey sortedKey(std::array<Index, 3> f) {
  std::sort(f.begin(), f.end());
  return f;
}

/// Matches every surface face of the tet mesh to the input face on the same three
/// vertices, by sorting both lists: Tri(T) = M holds when the match is a bijection.
void mapSurfaceFaces(const TriMesh& surface, TetMesh& mesh) {
  struct Entry {
    FaceKey key;
    Index id;  // input face, or 4 * tet + k
  };
  std::vector<Entry> input(surface.faces.size());
  for (Index f = 0; f < surface.numFaces(); ++f) input[f] = {sortedKey(surface.faces[f]), f};
  std::vector<Entry> boundary;
  boundary.reserve(surface.faces.size());
  for (Index t = 0; t < mesh.numTets(); ++t)
    for (int k = 0; k < 4; ++k)
      if (mesh.neighbour(t, k) == kInvalid) boundary.push_back({sortedKey(mesh.faceVertices(t, k)), 4 * t + k});
  auto less = [](const Entry& a, const Entry& b) { return a.key < b.key || (a.key == b.key && a.id < b.id); };
  std::sort(input.begin(), input.end(), less);
  std::sort(boundary.begin(), boundary.end(), less);

  mesh.surfaceFace.assign(4 * std::size_t{mesh.numTets()}, kInvalid);
  mesh.faceTet.assign(surface.faces.size(), kInvalid);
  std::size_t unmatchedSurface = 0, unmatchedInput = 0, misoriented = 0;
  std::size_t i = 0, j = 0;
  while (i < input.size() || j < boundary.size()) {
    if (j == boundary.size() || (i < input.size() && input[i].key < boundary[j].key)) {
      ++unmatchedInput, ++i;
    } else if (i == input.size() || boundary[j].key < input[i].key) {
      ++unmatchedSurface, ++j;
    } else {
      const Index f = input[i].id, t = boundary[j].id / 4;
      const int k = static_cast<int>(boundary[j].id % 4);
      // The tet's outward face and the input face must run the same way round.
      const auto tf = mesh.faceVertices(t, k);
      const Triangle& in = surface.faces[f];
      const int r = static_cast<int>(std::find(tf.begin(), tf.end(), in[0]) - tf.begin());
      if (tf[(r + 1) % 3] != in[1]) ++misoriented;
      mesh.surfaceFace[4 * std::size_t{t} + k] = f;
      mesh.faceTet[f] = t;
      ++i, ++j;
    }
  }
  if (unmatchedSurface || unmatchedInput || misoriented) {
    std::ostringstream msg;
    msg << "the tet mesh's surface is not the input surface: " << unmatchedInput
        << " input faces missing, " << unmatchedSurface << " extra surface faces, " << misoriented
        << " faces reversed";
    throw Error(ErrorCode::BoundaryMismatch, msg.str());
  }
}

/// TetGen carves away the tets outside the outer surface only (it is given no hole
/// points): the void of a cavity, a closed surface of the input inside the solid, comes
/// back filled with tets. Every input face the tets hold inside has the solid behind it
/// and the void in front (its normal points out of the solid). So the tets in front of
/// such a face, and all tets reached from them without crossing an input face, are the
/// voids' tets: they are removed, with the Steiner points only they used.
void removeCavityTets(const TriMesh& surface, TetMesh& mesh) {
  const std::size_t nt = mesh.tets.size();
  std::size_t boundaryFaces = 0;
  for (Index n : mesh.neighbours) boundaryFaces += n == kInvalid;
  if (boundaryFaces >= surface.faces.size()) return;  // every input face is on the boundary

  std::vector<std::pair<FaceKey, Index>> input(surface.faces.size());
  for (Index f = 0; f < surface.numFaces(); ++f) input[f] = {sortedKey(surface.faces[f]), f};
  std::sort(input.begin(), input.end());
  // Interior tet faces that are input faces: a wall the flood does not cross.
  std::vector<std::uint8_t> wall(4 * nt, 0);
  std::vector<Index> stack;
  std::vector<std::uint8_t> removed(nt, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) {
      if (mesh.neighbours[4 * t + k] == kInvalid) continue;
      const auto tf = mesh.faceVertices(static_cast<Index>(t), k);
      if (tf[0] >= mesh.inputPoints || tf[1] >= mesh.inputPoints || tf[2] >= mesh.inputPoints) continue;
      const FaceKey key = sortedKey(tf);
      const auto it = std::lower_bound(input.begin(), input.end(), std::pair{key, Index{0}});
      if (it == input.end() || it->first != key) continue;
      wall[4 * t + k] = 1;
      // The tet whose outward face runs the other way round from the input face lies in
      // front of it, in the void.
      const Triangle& in = surface.faces[it->second];
      const int r = static_cast<int>(std::find(tf.begin(), tf.end(), in[0]) - tf.begin());
      if (tf[(r + 1) % 3] != in[1] && !removed[t]) removed[t] = 1, stack.push_back(static_cast<Index>(t));
    }
  while (!stack.empty()) {
    const Index t = stack.back();
    stack.pop_back();
    for (int k = 0; k < 4; ++k) {
      const Index n = mesh.neighbour(t, k);
      if (n == kInvalid || wall[4 * std::size_t{t} + k] || removed[n]) continue;
      removed[n] = 1;
      stack.push_back(n);
    }
  }

  // Renumber the tets kept, and the points they use (input points keep their indices).
  std::vector<Index> newTet(nt, kInvalid);
  Index kept = 0;
  for (std::size_t t = 0; t < nt; ++t)
    if (!removed[t]) newTet[t] = kept++;
  std::vector<Index> newPoint(mesh.points.size(), kInvalid);
  for (Index v = 0; v < mesh.inputPoints; ++v) newPoint[v] = v;
  for (std::size_t t = 0; t < nt; ++t)
    if (!removed[t])
      for (Index v : mesh.tets[t])
        if (v >= mesh.inputPoints) newPoint[v] = 0;
  Index points = mesh.inputPoints;
  for (std::size_t v = mesh.inputPoints; v < newPoint.size(); ++v)
    if (newPoint[v] != kInvalid) {
      mesh.points[points] = mesh.points[v];
      newPoint[v] = points++;
    }
  mesh.points.resize(points);
  for (std::size_t t = 0; t < nt; ++t) {
    if (removed[t]) continue;
    const Index to = newTet[t];
    for (int c = 0; c < 4; ++c) {
      mesh.tets[to][c] = newPoint[mesh.tets[t][c]];
      const Index n = mesh.neighbours[4 * t + c];
      mesh.neighbours[4 * std::size_t{to} + c] = n == kInvalid ? kInvalid : newTet[n];
    }
  }
  mesh.tets.resize(kept);
  mesh.neighbours.resize(4 * std::size_t{kept});
}

// Points and triangles go to TetGen (and to its worker) as arrays of doubles and of
// 32-bit corners.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(std::uint32_t));

/// TetGen's output as plain arrays, from whichever process ran it.
struct TetGenOutput {
  std::vector<Vec3> points;
  std::vector<int> tets;        ///< `corners` per tet
  std::vector<int> neighbours;  ///< 4 per tet, −1 for none
  int corners = 4;
  Index numTets() const { return corners > 0 ? static_cast<Index>(tets.size() / static_cast<std::size_t>(corners)) : 0; }
};

[[noreturn]] void tetgenThrew(int code) {
  throw Error(ErrorCode::TetgenFailed, std::string("TetGen failed: ") + tetgenErrorText(code));
}

/// TetGen in this process: serialized, and an input it crashes on ends the process.
TetGenOutput tetgenInProcess(const TriMesh& surface, const std::string& switches) {
  tetgenio in, out;
  detail::setTetgenInput(in, reinterpret_cast<const double*>(surface.points.data()), surface.points.size(),
                         reinterpret_cast<const std::uint32_t*>(surface.faces.data()), surface.faces.size());
  std::vector<char> switchBuffer(switches.begin(), switches.end());
  switchBuffer.push_back('\0');
  {
    std::lock_guard<std::mutex> lock(tetgenMutex());
    try {
      ::tetrahedralize(switchBuffer.data(), &in, &out);
    } catch (int code) {
      tetgenThrew(code);
    }
  }
  TetGenOutput result;
  result.corners = out.numberofcorners;
  result.points.resize(static_cast<std::size_t>(std::max(out.numberofpoints, 0)));
  for (std::size_t i = 0; i < result.points.size(); ++i)
    result.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  const std::size_t nt = static_cast<std::size_t>(std::max(out.numberoftetrahedra, 0));
  if (nt > 0 && result.corners > 0) {
    result.tets.assign(out.tetrahedronlist, out.tetrahedronlist + nt * static_cast<std::size_t>(result.corners));
    result.neighbours.assign(out.neighborlist, out.neighborlist + 4 * nt);
  }
  return result;
}

/// The worker's path, found once (empty when no helper folder holds it).
const std::string& workerPath() {
  static const std::string path = [] {
    for (const std::string& folder : detail::helperFolders()) {
      const std::string candidate = folder + "/" + tetgen_protocol::kWorkerName;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return std::string();
  }();
  return path;
}

/// Closes a file descriptor when it goes out of scope.
struct FileDescriptor {
  int fd = -1;
  FileDescriptor() = default;
  explicit FileDescriptor(int f) : fd(f) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

/// The last line the worker wrote to its standard error (an assertion, say), if any.
std::string lastLine(int fd) {
  std::string text;
  char buffer[4096];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t start = text.find_last_of('\n');
  return start == std::string::npos ? text : text.substr(start + 1);
}

/// The caller's environment with glibc's malloc told to back its heap with transparent
/// huge pages (GLIBC_TUNABLES glibc.malloc.hugetlb=1, added to any tunables already set).
/// TetGen allocates its mesh in pools that a fresh process faults in page by page: on
/// Hand 189 its run took 0.78 s in the worker without this and 0.64 s with it (medians of
/// 5), where a warm heap in the calling process gave 0.72 s.
struct WorkerEnvironment {
  std::vector<std::string> entries;
  std::vector<char*> pointers;
  WorkerEnvironment() {
    constexpr std::string_view key = "GLIBC_TUNABLES=", tunable = "glibc.malloc.hugetlb=1";
    bool found = false;
    for (char** e = environ; *e; ++e) {
      std::string entry = *e;
      if (entry.starts_with(key)) {
        found = true;
        entry += entry.size() > key.size() ? ":" : "";
        entry += tunable;
      }
      entries.push_back(std::move(entry));
    }
    if (!found) entries.push_back(std::string(key) + std::string(tunable));
    for (std::string& entry : entries) pointers.push_back(entry.data());
    pointers.push_back(nullptr);
  }
};

/// Waits until the worker's reply starts (or it ends) while `cancel` stays false, looking
/// every 50 ms; false when cancelled first.
bool awaitReply(int fd, const std::atomic<bool>& cancel) {
  pollfd reply{fd, POLLIN, 0};
  for (;;) {
    if (cancel.load(std::memory_order_relaxed)) return false;
    const int ready = ::poll(&reply, 1, 50);
    if (ready > 0 || (ready < 0 && errno != EINTR)) return true;
  }
}

/// TetGen in the worker process (sealdec-tetgen), with the request's flags
/// (tetgen_protocol.h). Nothing when the worker crashed, with `crash` saying how.
std::optional<TetGenOutput> tetgenInWorker(const std::string& worker, const TriMesh& surface,
                                           const std::string& switches, std::uint32_t flags,
                                           const std::atomic<bool>* cancel, std::string& crash) {
  using namespace tetgen_protocol;
  auto fail = [](const std::string& what) -> void { throw Error(ErrorCode::TetgenFailed, "TetGen's worker: " + what); };
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) fail(std::string("no socket: ") + std::strerror(errno));
  FileDescriptor ours(pair[0]), theirs(pair[1]);
  FileDescriptor errors(::memfd_create("sealdec-tetgen-stderr", MFD_CLOEXEC));
  if (errors.fd < 0) fail(std::string("no file for its messages: ") + std::strerror(errno));

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, theirs.fd, 0);
  posix_spawn_file_actions_adddup2(&actions, theirs.fd, 1);
  posix_spawn_file_actions_adddup2(&actions, errors.fd, 2);
  char* argv[] = {const_cast<char*>(worker.c_str()), nullptr};
  // The worker starts with no signal blocked and every signal at its default, whatever
  // the calling thread and program have set (an ignored SIGPIPE, a blocked SIGCHLD).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  // A process group of its own: a terminal's Ctrl-C goes to the caller, which decides
  // (cancel), instead of killing TetGen under it, which would read as a crash.
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  const WorkerEnvironment environment;
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, worker.c_str(), &actions, &attributes, argv, environment.pointers.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  // A worker that cannot be started (a sandbox that forbids it, no processes left) is
  // no reason to refuse the input: TetGen runs here instead.
  if (spawned != 0) return tetgenInProcess(surface, switches);
  theirs.reset();

  // The reply is read in full before the worker is waited for; a worker that ends early
  // just ends the reply.
  TetGenOutput result;
  bool complete = false;
  std::int32_t status = 0;
  int wstatus = 0;
  auto reap = [&] {
    ours.reset();
    while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
  };
  try {
    const std::uint32_t length = static_cast<std::uint32_t>(switches.size());
    const std::uint64_t points = surface.points.size(), faces = surface.faces.size();
    bool sent = writeAll(ours.fd, kRequestTag, sizeof kRequestTag) && writeAll(ours.fd, &flags, sizeof flags) &&
                writeAll(ours.fd, &length, sizeof length) &&
                writeAll(ours.fd, switches.data(), length) && writeAll(ours.fd, &points, sizeof points) &&
                writeAll(ours.fd, surface.points.data(), points * sizeof(Vec3)) &&
                writeAll(ours.fd, &faces, sizeof faces);
    sent = sent && writeAll(ours.fd, surface.faces.data(), faces * sizeof(Triangle));
    ::shutdown(ours.fd, SHUT_WR);
    if (sent && cancel && !awaitReply(ours.fd, *cancel)) {
      ::kill(pid, SIGKILL);  // reaped below, as on every way out
      throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
    }
    char tag[8];
    std::uint64_t outPoints = 0, tets = 0;
    if (sent && readAll(ours.fd, tag, sizeof tag) && std::memcmp(tag, kReplyTag, sizeof tag) == 0 &&
        readAll(ours.fd, &status, sizeof status)) {
      if (status != 0) {
        complete = true;
      } else if (readAll(ours.fd, &outPoints, sizeof outPoints)) {
        result.points.resize(outPoints);
        if (readAll(ours.fd, result.points.data(), outPoints * sizeof(Vec3)) && readAll(ours.fd, &tets, sizeof tets) &&
            readAll(ours.fd, &result.corners, sizeof result.corners)) {
          if (tets == 0 || result.corners <= 0) {
            complete = true;
          } else {
            result.tets.resize(tets * static_cast<std::uint64_t>(result.corners));
            result.neighbours.resize(4 * tets);
            complete = readAll(ours.fd, result.tets.data(), result.tets.size() * sizeof(int)) &&
                       readAll(ours.fd, result.neighbours.data(), result.neighbours.size() * sizeof(int));
          }
        }
      }
    }
  } catch (...) {
    reap();  // no worker is left behind unwaited for (an allocation of the reply failed)
    throw;
  }
  reap();
  // A worker that ends without its whole reply died in TetGen: by a signal, or by an exit
  // of its own (a sanitizer's report of TetGen's double free, say).
  if (WIFSIGNALED(wstatus) || !complete) {
    std::string how;
    if (WIFSIGNALED(wstatus)) {
      const char* signal = sigdescr_np(WTERMSIG(wstatus));
      how = signal ? signal : "signal " + std::to_string(WTERMSIG(wstatus));
    } else {
      how = "its worker ended with exit status " + std::to_string(WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1);
    }
    const std::string said = lastLine(errors.fd);
    crash = "TetGen crashed on this input (" + how + ")" + (said.empty() ? "" : ": " + said);
    return std::nullopt;
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) fail("its worker " + worker + " failed after replying");
  if (status != 0) tetgenThrew(status);
  return result;
}

/// TetGen in its worker; where it crashes, once more with the points inserted in random
/// order. The crashes seen come from TetGen's point location along its Hilbert-sorted
/// insertion on nearly degenerate point sets: the three nested boxes of the tests crash
/// sorted and mesh unsorted. Unsorted insertion walks farther per point, so it is the
/// second try only. When both crash, the first crash is what is reported.
TetGenOutput tetgenInWorkers(const TriMesh& surface, const std::string& switches, const std::atomic<bool>* cancel) {
  std::string crash, again;
  if (std::optional<TetGenOutput> out = tetgenInWorker(workerPath(), surface, switches, 0, cancel, crash))
    return *std::move(out);
  std::optional<TetGenOutput> out =
      tetgenInWorker(workerPath(), surface, switches, tetgen_protocol::kUnsortedInsertion, cancel, again);
  if (!out) throw Error(ErrorCode::TetgenFailed, crash);
  return *std::move(out);
}

}  // namespace

std::string tetgenWorkerPath() { return workerPath(); }

TetMesh tetrahedralize(const TriMesh& surface, const TetOptions& options, const std::atomic<bool>* cancel) {
  if (options.quality < 0 || options.maxVolume < 0)
    throw Error(ErrorCode::InvalidArgument, "tet quality and maximum volume must not be negative");
  const std::string switches = tetgenSwitches(options);
  TetGenOutput out =
      workerPath().empty() ? tetgenInProcess(surface, switches) : tetgenInWorkers(surface, switches, cancel);
  if (out.numTets() == 0 || out.corners != 4)
    throw Error(ErrorCode::TetgenFailed, "TetGen produced no tetrahedra (is the surface closed?)");
  if (out.points.size() < surface.points.size())
    throw Error(ErrorCode::BoundaryMismatch, "TetGen dropped input points");

  TetMesh mesh;
  mesh.inputPoints = surface.numVertices();
  mesh.points = std::move(out.points);
  for (Index i = 0; i < mesh.inputPoints; ++i)
    if (!(mesh.points[i] == surface.points[i]))
      throw Error(ErrorCode::BoundaryMismatch, "TetGen moved an input point");

  const std::size_t nt = out.numTets();
  mesh.tets.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    Tet& tet = mesh.tets[t];
    for (int c = 0; c < 4; ++c) tet[c] = static_cast<Index>(out.tets[4 * t + c]);
    if (mesh.volume(static_cast<Index>(t)) < 0) std::swap(tet[2], tet[3]);
  }
  // TetGen's neighbour list does not say which face each neighbour is across; find it as
  // the face missing the one vertex the neighbour does not share.
  mesh.neighbours.assign(4 * nt, kInvalid);
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet& tet = mesh.tets[t];
    for (int c = 0; c < 4; ++c) {
      const int n = out.neighbours[4 * t + c];
      if (n < 0) continue;
      const Tet& other = mesh.tets[static_cast<std::size_t>(n)];
      int opposite = -1, shared = 0;
      for (int k = 0; k < 4; ++k) {
        if (std::find(other.begin(), other.end(), tet[k]) != other.end()) ++shared;
        else opposite = k;
      }
      if (shared != 3 || opposite < 0)
        throw Error(ErrorCode::Internal, "TetGen's neighbour list is inconsistent");
      mesh.neighbours[4 * t + opposite] = static_cast<Index>(n);
    }
  }
  removeCavityTets(surface, mesh);
  mapSurfaceFaces(surface, mesh);
  return mesh;
}

Index splitMultiSurfaceTets(TetMesh& mesh) {
  const Index original = mesh.numTets();
  Index split = 0;
  for (Index t = 0; t < original; ++t) {
    int surfaceFaces = 0;
    for (int k = 0; k < 4; ++k) surfaceFaces += mesh.surface(t, k) != kInvalid;
    if (surfaceFaces < 2) continue;
    ++split;
    // Child k replaces vertex k by the centroid: it keeps face k of the tet (with its
    // neighbour and input face) and the orientation, and meets child j across its face j.
    const Index centre = static_cast<Index>(mesh.points.size());
    mesh.points.push_back(mesh.centroid(t));
    const Tet parent = mesh.tets[t];
    std::array<Index, 4> child{t, 0, 0, 0};
    for (int k = 1; k < 4; ++k) {
      child[k] = mesh.numTets() + k - 1;
    }
    std::array<Index, 4> parentNeighbours, parentSurface;
    for (int k = 0; k < 4; ++k) {
      parentNeighbours[k] = mesh.neighbour(t, k);
      parentSurface[k] = mesh.surface(t, k);
    }
    mesh.tets.resize(mesh.tets.size() + 3);
    mesh.neighbours.resize(mesh.neighbours.size() + 12, kInvalid);
    mesh.surfaceFace.resize(mesh.surfaceFace.size() + 12, kInvalid);
    for (int k = 0; k < 4; ++k) {
      const Index c = child[k];
      Tet tet = parent;
      tet[k] = centre;
      mesh.tets[c] = tet;
      for (int j = 0; j < 4; ++j) {
        mesh.neighbours[4 * std::size_t{c} + j] = j == k ? parentNeighbours[k] : child[j];
        mesh.surfaceFace[4 * std::size_t{c} + j] = j == k ? parentSurface[k] : kInvalid;
      }
      if (parentSurface[k] != kInvalid) mesh.faceTet[parentSurface[k]] = c;
      const Index n = parentNeighbours[k];
      if (n != kInvalid && c != t)
        for (int j = 0; j < 4; ++j)
          if (mesh.neighbours[4 * std::size_t{n} + j] == t) mesh.neighbours[4 * std::size_t{n} + j] = c;
    }
  }
  return split;
}

}  // namespace sealdec
