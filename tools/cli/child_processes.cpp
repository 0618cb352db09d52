#include "child_processes.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>

#include "sealdec/error.h"

extern char** environ;

namespace sealdec::cli {
namespace {

/// A running child: its pid and the read end of its standard output's pipe.
struct Running {
  std::size_t index;
  pid_t pid;
  int fd;
  std::chrono::steady_clock::time_point start;
};

/// Spawns `program` with its standard output on a new pipe; fills `running` on success.
bool spawn(const std::vector<std::string>& program, std::size_t index, ChildOutcome& outcome, Running& running) {
  int fds[2];
  // Close-on-exec on both ends, so that no other child inherits them and each pipe
  // reaches end-of-file when its own child ends; dup2 onto fd 1 clears it for that copy.
  if (pipe2(fds, O_CLOEXEC) != 0) {
    outcome.failure = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  std::vector<char*> argv;
  argv.reserve(program.size() + 1);
  for (const std::string& a : program) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (error != 0) {
    close(fds[0]);
    outcome.failure = program[0] + ": " + std::strerror(error);
    return false;
  }
  outcome.started = true;
  running = {index, pid, fds[0], std::chrono::steady_clock::now()};
  return true;
}

void reap(const Running& child, ChildOutcome& outcome) {
  close(child.fd);
  int status = 0;
  while (waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - child.start).count();
  if (WIFEXITED(status)) outcome.exitStatus = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
}

}  // namespace

std::string describeEnd(const ChildOutcome& outcome) {
  if (!outcome.started) return "could not be started: " + outcome.failure;
  if (outcome.signal) {
    const char* name = strsignal(outcome.signal);
    return "was killed by signal " + std::to_string(outcome.signal) + (name ? std::string(" (") + name + ")" : "");
  }
  return "exited with status " + std::to_string(outcome.exitStatus);
}

std::vector<ChildOutcome> runChildren(const std::vector<std::vector<std::string>>& programs, std::size_t parallel,
                                      const std::function<void(std::size_t, const ChildOutcome&)>& finished) {
  std::vector<ChildOutcome> outcomes(programs.size());
  std::vector<Running> running;
  std::size_t next = 0;
  auto end = [&](std::size_t index) {
    if (finished) finished(index, outcomes[index]);
  };
  for (;;) {
    while (running.size() < std::max<std::size_t>(parallel, 1) && next < programs.size()) {
      const std::size_t i = next++;
      Running child{};
      if (spawn(programs[i], i, outcomes[i], child)) running.push_back(child);
      else end(i);
    }
    if (running.empty()) break;
    std::vector<pollfd> watched(running.size());
    for (std::size_t k = 0; k < running.size(); ++k) watched[k] = {running[k].fd, POLLIN, 0};
    if (poll(watched.data(), watched.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(ErrorCode::Internal, std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t k = running.size(); k-- > 0;) {
      if (!(watched[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buffer[1 << 14];
      const ssize_t got = read(running[k].fd, buffer, sizeof buffer);
      if (got > 0) {
        outcomes[running[k].index].output.append(buffer, static_cast<std::size_t>(got));
        continue;
      }
      if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      // End of file (or a broken pipe): the child has closed its output; wait for it.
      const Running child = running[k];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      reap(child, outcomes[child.index]);
      end(child.index);
    }
  }
  return outcomes;
}

std::string currentExecutable() {
  char path[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) throw Error(ErrorCode::Internal, "cannot find the running executable (/proc/self/exe)");
  return std::string(path, static_cast<std::size_t>(length));
}

}  // namespace sealdec::cli
