#include "worker_processes.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdint>
#include <cstring>

#include "sealdec/error.h"
#include "util/timing.h"

extern char** environ;

namespace sealdec::cli {
namespace {

constexpr std::size_t kNoTask = SIZE_MAX;

struct Worker {
  pid_t pid = -1;
  int input = -1;   ///< write end of the worker's standard input; -1 once closed
  int output = -1;  ///< read end of its standard output
  std::size_t task = kNoTask;
  std::chrono::steady_clock::time_point taskStart;
  std::string partial;  ///< the start of an answer whose newline has not come yet
};

/// Ignores SIGPIPE for its lifetime: writing a task to a worker that has just died must
/// fail with EPIPE, not kill this process.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &previous_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &previous_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction previous_ {};
};

/// Spawns a worker with pipes for its standard input and output.
bool start(const std::vector<std::string>& program, Worker& worker, std::string& failure) {
  int toWorker[2], fromWorker[2];
  // Close-on-exec on every end, so that no worker inherits another's pipes (each pipe
  // then reaches end-of-file when its own worker ends); dup2 onto fd 0 and 1 clears it
  // for the worker's own copies.
  if (pipe2(toWorker, O_CLOEXEC) != 0) {
    failure = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  if (pipe2(fromWorker, O_CLOEXEC) != 0) {
    failure = std::string("pipe: ") + std::strerror(errno);
    close(toWorker[0]);
    close(toWorker[1]);
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, toWorker[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fromWorker[1], STDOUT_FILENO);
  // An ignored signal stays ignored across exec; the worker gets SIGPIPE's default back.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  // A process group of its own: a terminal's Ctrl-C reaches the pool's owner alone, which
  // stops the workers with one SIGTERM each (see `stop`), so that a worker does not take
  // the terminal's signal and the owner's for two interrupts.
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv;
  argv.reserve(program.size() + 1);
  for (const std::string& a : program) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(toWorker[0]);
  close(fromWorker[1]);
  if (error != 0) {
    close(toWorker[1]);
    close(fromWorker[0]);
    failure = program[0] + ": " + std::strerror(error);
    return false;
  }
  worker = Worker{pid, toWorker[1], fromWorker[0], kNoTask, {}, {}};
  return true;
}

/// Writes one task line; false when the worker can no longer take it.
bool send(Worker& worker, const std::string& task) {
  const std::string line = task + '\n';
  std::size_t sent = 0;
  while (sent < line.size()) {
    const ssize_t n = write(worker.input, line.data() + sent, line.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

void closeInput(Worker& worker) {
  if (worker.input >= 0) close(worker.input);
  worker.input = -1;
}

/// Waits for an ended worker and says how it ended.
std::string reap(Worker& worker) {
  closeInput(worker);
  close(worker.output);
  int status = 0;
  while (waitpid(worker.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    const char* name = strsignal(signal);
    return "was killed by signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
  }
  return "exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace

std::vector<TaskOutcome> runInWorkerProcesses(const std::vector<std::string>& program,
                                              const std::vector<std::string>& tasks, std::size_t workers,
                                              const std::function<void(std::size_t, const TaskOutcome&)>& finished,
                                              const std::atomic<bool>* stop) {
  const IgnoreSigpipe ignoreSigpipe;
  workers = std::max<std::size_t>(workers, 1);
  std::vector<TaskOutcome> outcomes(tasks.size());
  auto end = [&](std::size_t task, const Worker* worker) {
    if (worker) outcomes[task].seconds = secondsSince(worker->taskStart);
    if (finished) finished(task, outcomes[task]);
  };
  std::vector<Worker> pool;
  std::size_t next = 0;
  // Hands the next task to an idle worker, or closes its input when none is left (it
  // then exits). A worker that cannot take it is dying; its end-of-file shows that.
  auto stopping = [&] { return stop && stop->load(std::memory_order_relaxed); };
  bool told = false;  // the workers were sent SIGTERM
  auto feed = [&](Worker& worker) {
    if (!stopping() && next < tasks.size() && send(worker, tasks[next])) {
      worker.task = next++;
      worker.taskStart = std::chrono::steady_clock::now();
    } else {
      closeInput(worker);
    }
  };

  for (;;) {
    if (stopping() && !told) {
      for (Worker& worker : pool) {
        closeInput(worker);
        kill(worker.pid, SIGTERM);
      }
      told = true;
    }
    for (Worker& worker : pool)
      if (worker.task == kNoTask && worker.input >= 0) feed(worker);
    while (!stopping() && next < tasks.size() && pool.size() < workers) {
      Worker worker;
      std::string failure;
      if (!start(program, worker, failure)) {
        // With no worker running, the task fails rather than waits for one forever.
        if (!pool.empty()) break;
        outcomes[next].workerEnd = "could not be started: " + failure;
        end(next++, nullptr);
        continue;
      }
      feed(worker);
      pool.push_back(std::move(worker));
    }
    if (pool.empty()) break;

    std::vector<pollfd> watched(pool.size());
    for (std::size_t k = 0; k < pool.size(); ++k) watched[k] = {pool[k].output, POLLIN, 0};
    // A signal interrupts the wait; the timeout covers one delivered to another thread.
    if (poll(watched.data(), watched.size(), stop ? 200 : -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(ErrorCode::Internal, std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t k = pool.size(); k-- > 0;) {
      if (!(watched[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& worker = pool[k];
      char buffer[1 << 14];
      const ssize_t got = read(worker.output, buffer, sizeof buffer);
      if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (got > 0) {
        worker.partial.append(buffer, static_cast<std::size_t>(got));
        std::size_t newline;
        while ((newline = worker.partial.find('\n')) != std::string::npos) {
          // One answer per task; a line with no task waiting for it is not an answer.
          if (worker.task != kNoTask) {
            outcomes[worker.task].answered = true;
            outcomes[worker.task].answer = worker.partial.substr(0, newline);
            const std::size_t task = worker.task;
            worker.task = kNoTask;
            end(task, &worker);
          }
          worker.partial.erase(0, newline + 1);
        }
        continue;
      }
      // End of file: the worker has ended, after its last task or in the middle of one.
      const std::string how = reap(worker);
      if (worker.task != kNoTask) {
        outcomes[worker.task].workerEnd = how;
        end(worker.task, &worker);
      }
      pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return outcomes;
}

std::FILE* takeStandardOutputForAnswers() {
  std::fflush(stdout);
  const int answers = fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (answers < 0 || dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
    throw Error(ErrorCode::Internal, std::string("cannot set up the worker's output: ") + std::strerror(errno));
  std::FILE* stream = fdopen(answers, "w");
  if (!stream) throw Error(ErrorCode::Internal, std::string("fdopen: ") + std::strerror(errno));
  return stream;
}

std::string currentExecutable() {
  char path[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) throw Error(ErrorCode::Internal, "cannot find the running executable (/proc/self/exe)");
  return std::string(path, static_cast<std::size_t>(length));
}

}  // namespace sealdec::cli
