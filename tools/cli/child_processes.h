#pragma once
// Commands run as child processes, a bounded number at a time, each one's standard
// output collected and its end (exit status or signal) recorded. `sealdec batch` runs
// its meshes this way: TetGen keeps process-wide state and so runs one call at a time
// within a process, but in separate processes the meshes' TetGen runs overlap; and a
// mesh that brings its process down ends only that mesh.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace sealdec::cli {

/// How one child ended.
struct ChildOutcome {
  bool started = false;   ///< false: it could not be spawned (see `failure`)
  int exitStatus = -1;    ///< its exit status when it exited, -1 otherwise
  int signal = 0;         ///< the signal that ended it, 0 when it exited
  std::string output;     ///< everything it wrote on its standard output
  std::string failure;    ///< why it could not be spawned
  double seconds = 0;     ///< wall-clock seconds from its start to its end
};

/// A short account of a child that did not exit with status 0: "exited with status 3",
/// "was killed by signal 9 (Killed)", "could not be started: ...".
std::string describeEnd(const ChildOutcome& outcome);

/// Runs `programs[i]` (an argument vector; [0] is the executable's path, not searched in
/// PATH) for every i, at most `parallel` (≥ 1) at once, starting them in the given
/// order. Standard input and error are the caller's; standard output goes to the
/// outcome. `finished` (may be empty) is called in this thread as each child ends.
/// Returns the outcomes in the order of `programs`.
std::vector<ChildOutcome> runChildren(const std::vector<std::vector<std::string>>& programs, std::size_t parallel,
                                      const std::function<void(std::size_t, const ChildOutcome&)>& finished = {});

/// The path of the running executable (/proc/self/exe resolved), for running itself.
std::string currentExecutable();

}  // namespace sealdec::cli
