#pragma once
// Running the sealdec executable from a test: its exit status and what it printed, in a
// scratch folder of the test's own. For the test files that check the CLI's contract.
#ifdef SEALDEC_CLI

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sealdec::test {

namespace fs = std::filesystem;

inline std::string slurpFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The names in a folder, sorted.
inline std::vector<std::string> namesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Run {
  int status = -1;
  std::string out, err;
};

/// Runs the CLI with `args` (shell words), capturing stdout and stderr. `shellPrefix`
/// runs first in the same shell (e.g. a ulimit), which then execs the CLI.
inline Run sealdecCli(const std::string& args, const fs::path& scratch, const std::string& shellPrefix = "") {
  const fs::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = shellPrefix + "exec " + std::string(SEALDEC_CLI) + " " + args + " > '" + out.string() +
                              "' 2> '" + err.string() + "'";
  const int raw = std::system(command.c_str());
  Run run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = slurpFile(out);
  run.err = slurpFile(err);
  return run;
}

struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() /
          ("sealdec-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string path(const std::string& name) const {
    return std::string(1, '\'').append((dir / name).string()).append(1, '\'');
  }
};

/// Names in `dir` that start with '.' and `stem`: staging or set-aside folders of an output.
inline std::vector<std::string> hiddenSiblings(const fs::path& dir, const std::string& stem) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("." + stem, 0) == 0) names.push_back(name);
  }
  return names;
}

}  // namespace sealdec::test

#endif  // SEALDEC_CLI
