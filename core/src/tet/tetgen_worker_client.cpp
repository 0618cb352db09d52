// The calling side of TetGen's worker process (sealdec-tetgen, worker/tetgen_worker.cpp):
// the worker is spawned for each call, sent the surface and the switches over a socket
// (tetgen_protocol.h), and its reply read back; a crash ends the worker only.

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <string_view>

#include "sealdec/error.h"
#include "sealdec/helper_programs.h"
#include "tet/tetgen_protocol.h"
#include "tet/tetgen_run.h"
#include "util/helper_folders.h"

namespace sealdec {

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

namespace {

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

/// Starts the worker with the socket as its standard input and output and `errors` as its
/// standard error; posix_spawn's result (0 when it started).
int spawnWorker(const std::string& worker, int socket, int errors, pid_t& pid) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, socket, 0);
  posix_spawn_file_actions_adddup2(&actions, socket, 1);
  posix_spawn_file_actions_adddup2(&actions, errors, 2);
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
  const int spawned = ::posix_spawn(&pid, worker.c_str(), &actions, &attributes, argv, environment.pointers.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  return spawned;
}

/// The request (tetgen_protocol.h): tag, flags, switches, points, faces. False when the
/// worker stopped reading.
bool sendRequest(int fd, std::uint32_t flags, const std::string& switches, const TriMesh& surface) {
  using namespace tetgen_protocol;
  const std::uint32_t length = static_cast<std::uint32_t>(switches.size());
  const std::uint64_t points = surface.points.size(), faces = surface.faces.size();
  bool sent = writeAll(fd, kRequestTag, sizeof kRequestTag) && writeAll(fd, &flags, sizeof flags) &&
              writeAll(fd, &length, sizeof length) && writeAll(fd, switches.data(), length) &&
              writeAll(fd, &points, sizeof points) && writeAll(fd, surface.points.data(), points * sizeof(Vec3)) &&
              writeAll(fd, &faces, sizeof faces);
  sent = sent && writeAll(fd, surface.faces.data(), faces * sizeof(Triangle));
  return sent;
}

/// Reads the reply into `status` and `result`; false when it ended before it was whole.
bool readReply(int fd, std::int32_t& status, TetGenOutput& result) {
  using namespace tetgen_protocol;
  char tag[8];
  std::uint64_t outPoints = 0, tets = 0;
  if (!readAll(fd, tag, sizeof tag) || std::memcmp(tag, kReplyTag, sizeof tag) != 0 ||
      !readAll(fd, &status, sizeof status))
    return false;
  if (status != 0) return true;
  if (!readAll(fd, &outPoints, sizeof outPoints)) return false;
  result.points.resize(outPoints);
  if (!readAll(fd, result.points.data(), outPoints * sizeof(Vec3)) || !readAll(fd, &tets, sizeof tets) ||
      !readAll(fd, &result.corners, sizeof result.corners))
    return false;
  if (tets == 0 || result.corners <= 0) return true;
  result.tets.resize(tets * static_cast<std::uint64_t>(result.corners));
  result.neighbours.resize(4 * tets);
  return readAll(fd, result.tets.data(), result.tets.size() * sizeof(int)) &&
         readAll(fd, result.neighbours.data(), result.neighbours.size() * sizeof(int));
}

/// How a worker that ended without its whole reply died, with the last line it wrote.
std::string crashText(int wstatus, int errors) {
  std::string how;
  if (WIFSIGNALED(wstatus)) {
    const char* signal = sigdescr_np(WTERMSIG(wstatus));
    how = signal ? signal : "signal " + std::to_string(WTERMSIG(wstatus));
  } else {
    how = "its worker ended with exit status " + std::to_string(WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1);
  }
  const std::string said = lastLine(errors);
  return "TetGen crashed on this input (" + how + ")" + (said.empty() ? "" : ": " + said);
}

}  // namespace

TetgenWorkerRun::TetgenWorkerRun(const std::string& worker, const TriMesh& surface, const std::string& switches,
                                 std::uint32_t flags)
    : worker_(worker) {
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0) {
    failure_ = std::string("no socket: ") + std::strerror(errno);
    return;
  }
  socket_ = pair[0];
  FileDescriptor theirs(pair[1]);
  errors_ = ::memfd_create("sealdec-tetgen-stderr", MFD_CLOEXEC);
  if (errors_ < 0) {
    failure_ = std::string("no file for its messages: ") + std::strerror(errno);
    return;
  }
  if (spawnWorker(worker, theirs.fd, errors_, pid_) != 0) {
    pid_ = -1;
    return;
  }
  theirs.reset();
  // The worker reads the whole request before TetGen starts, so this returns about as
  // soon as the bytes are copied; then TetGen runs while the caller goes on.
  sent_ = sendRequest(socket_, flags, switches, surface);
  ::shutdown(socket_, SHUT_WR);
}

TetgenWorkerRun::~TetgenWorkerRun() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    reap();
  }
  if (socket_ >= 0) ::close(socket_);
  if (errors_ >= 0) ::close(errors_);
}

int TetgenWorkerRun::reap() {
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  int wstatus = 0;
  while (::waitpid(pid_, &wstatus, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return wstatus;
}

std::optional<TetGenOutput> TetgenWorkerRun::finish(const std::atomic<bool>* cancel, std::string& crash) {
  if (!failure_.empty()) throw Error(ErrorCode::TetgenFailed, "TetGen's worker: " + failure_);
  if (pid_ <= 0) throw Error(ErrorCode::Internal, "TetGen's worker was not started, or was waited for already");
  // The reply is read in full before the worker is waited for; a worker that ends early
  // just ends the reply. Every way out reaps the worker (the destructor kills it first).
  TetGenOutput result;
  std::int32_t status = 0;
  if (sent_ && cancel && !awaitReply(socket_, *cancel))
    throw Error(ErrorCode::Cancelled, "the decomposition was cancelled");
  const bool complete = sent_ && readReply(socket_, status, result);
  const int wstatus = reap();
  // A worker that ends without its whole reply died in TetGen: by a signal, or by an exit
  // of its own (a sanitizer's report of TetGen's double free, say).
  if (WIFSIGNALED(wstatus) || !complete) {
    crash = crashText(wstatus, errors_);
    return std::nullopt;
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
    throw Error(ErrorCode::TetgenFailed, "TetGen's worker: its worker " + worker_ + " failed after replying");
  if (status != 0) tetgenThrew(status);
  return result;
}

TetgenJob::TetgenJob(const TriMesh& surface, std::string switches) : surface_(surface), switches_(std::move(switches)) {
  if (!workerPath().empty()) first_ = std::make_unique<TetgenWorkerRun>(workerPath(), surface_, switches_, 0);
}

TetgenJob::~TetgenJob() = default;

bool TetgenJob::inWorker() const { return first_ && first_->started(); }

TetGenOutput TetgenJob::finish(const std::atomic<bool>* cancel) {
  // A worker that cannot be started is no reason to refuse the input: TetGen runs here
  // instead (the caller has checked the input by now).
  if (!inWorker()) {
    const bool failed = first_ && first_->failed();
    if (!failed) return tetgenInProcess(surface_, switches_);
  }
  std::string crash, again;
  if (std::optional<TetGenOutput> out = first_->finish(cancel, crash)) return *std::move(out);
  first_.reset();
  TetgenWorkerRun second(workerPath(), surface_, switches_, tetgen_protocol::kUnsortedInsertion);
  if (!second.started() && !second.failed()) return tetgenInProcess(surface_, switches_);
  std::optional<TetGenOutput> out = second.finish(cancel, again);
  if (!out) throw Error(ErrorCode::TetgenFailed, crash);
  return *std::move(out);
}

TetGenOutput tetgenInWorkers(const TriMesh& surface, const std::string& switches, const std::atomic<bool>* cancel) {
  return TetgenJob(surface, switches).finish(cancel);
}

std::string tetgenWorkerPath() { return workerPath(); }

}  // namespace sealdec
