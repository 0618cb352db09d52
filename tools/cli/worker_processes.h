#pragma once
// Tasks run by a pool of worker processes. `sealdec batch` runs its meshes this way, so
// that a mesh that brings its process down (a signal, a CPU or memory limit) ends only
// that mesh. (TetGen itself runs in a process of its own per call, sealdec-tetgen, so
// the meshes' TetGen runs overlap in threads of one process too.) A worker lives for many tasks, so that starting a
// process (loading the libraries, a first arena) is paid once per worker, not per mesh.
//
// The protocol is a line each way: the pool writes one task line to a worker's standard
// input, the worker answers with one line on its standard output, and it exits at the
// end of its input. (A worker should keep its standard output for its answers alone; see
// takeStandardOutputForAnswers.)

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace sealdec::cli {

/// How a task ended.
struct TaskOutcome {
  bool answered = false;  ///< the worker answered; otherwise it ended first (see below)
  std::string answer;     ///< the worker's line, without its newline
  /// When not answered, how the worker ended: "exited with status 3", "was killed by
  /// signal 9 (Killed)", "could not be started: ...".
  std::string workerEnd;
  double seconds = 0;  ///< wall-clock seconds from handing the task out to its end
};

/// Runs every task (a line of text without a newline) in the given order on at most
/// `workers` (≥ 1) processes of `program` (an argument vector; [0] is the executable's
/// path, not searched in PATH), each task on whichever worker is free. A worker that ends
/// before answering fails its task, and a new worker takes the tasks still waiting.
/// Standard error is the caller's. `finished` (may be empty) is called in this thread as
/// each task ends. Returns the outcomes in the order of `tasks`.
/// While it runs, SIGPIPE is ignored (a worker that died must not kill the caller).
/// When `stop` (may be null) becomes true, no task is handed out any more and each running
/// worker is sent SIGTERM once (it then ends its task as cancelled, answers and exits); the
/// tasks never handed out stay unanswered, with an empty workerEnd.
std::vector<TaskOutcome> runInWorkerProcesses(const std::vector<std::string>& program,
                                              const std::vector<std::string>& tasks, std::size_t workers,
                                              const std::function<void(std::size_t, const TaskOutcome&)>& finished = {},
                                              const std::atomic<bool>* stop = nullptr);

/// For the worker's side: moves the process's standard output to a new stream for the
/// answers and points file descriptor 1 at standard error, so that anything else printed
/// (by a dependency) cannot be taken for an answer.
std::FILE* takeStandardOutputForAnswers();

/// The path of the running executable (/proc/self/exe resolved), for running itself.
std::string currentExecutable();

}  // namespace sealdec::cli
