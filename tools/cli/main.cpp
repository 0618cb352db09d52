// The sealdec command-line tool: a thin layer over the library. Every error ends in one
// line on stderr and a distinct exit status (see commands.h and the README).

#include <algorithm>
#include <csignal>
#include <iostream>
#include <new>

#include "commands.h"
#include "sealdec/resources.h"

namespace sealdec::cli {
namespace {

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The candidate a mistyped word most likely meant: the nearest by edit distance (leading
/// dashes aside), when at most half of the word's letters (at least two) differ, or one
/// the word begins.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  auto letters = [](const std::string& w) { return w.substr(std::min(w.find_first_not_of('-'), w.size())); };
  const std::string typed = letters(word);
  std::string best;
  std::size_t bestDistance = std::max<std::size_t>(2, (typed.size() + 1) / 2) + 1;
  for (const std::string& c : candidates) {
    const std::string name = letters(c);
    const std::size_t d = name.starts_with(typed) && typed.size() >= 3 ? 1 : editDistance(typed, name);
    if (d < bestDistance) {
      bestDistance = d;
      best = c;
    }
  }
  return best;
}

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  return names;
}

std::vector<std::string> optionNames(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& n : option->get_lnames()) names.push_back("--" + n);
    for (const std::string& n : option->get_snames()) names.push_back("-" + n);
  }
  return names;
}

/// An unknown command, before CLI11's own less telling "a subcommand is required".
int refuseUnknownCommand(const CLI::App& app, const std::string& word) {
  const std::vector<std::string> names = commandNames(app);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string near = suggestion(word, names);
  std::cerr << "sealdec: error: unknown command '" << word << "'"
            << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (commands: " << list << ")\n";
  return kExitUsage;
}

/// Arguments the parse left over: an unknown option gets a suggestion from its command's.
int refuseExtras(const CLI::App& app, const CLI::ExtrasError& e) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const std::string& extra : sub->remaining()) {
      if (!extra.starts_with("-")) continue;
      const std::string word = extra.substr(0, extra.find('='));
      const std::string near = suggestion(word, optionNames(*sub));
      std::cerr << "sealdec: error: " << sub->get_name() << ": unknown option " << word
                << (near.empty() ? "" : "; did you mean " + near + "?") << " (sealdec " << sub->get_name()
                << " --help lists them)\n";
      return kExitUsage;
    }
  }
  std::cerr << "sealdec: error: " << e.what() << "\n";
  return kExitUsage;
}

}  // namespace

}  // namespace sealdec::cli

int main(int argc, char** argv) {
  using namespace sealdec::cli;
  // Freed blocks kept for the next cut (resources.h): a setting of the whole process.
  sealdec::tuneProcessAllocator();
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which the writers
  // report and clean up after like a full disk, instead of SIGXFSZ killing the process
  // with a half-written staging folder left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"sealdec: split a closed triangle mesh into closed parts along its concave features"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "sealdec 0.1.0");
  int status = kExitOk;
  addInfoCommand(app, status);
  addShapeCommand(app, status);
  addSegmentCommand(app, status);
  addDecomposeCommand(app, status);
  addCheckCommand(app, status);
  addEvalCommand(app, status);
  addRenderCommand(app, status);
  addViewCommand(app, status);
  addBatchCommand(app, status, std::vector<std::string>(argv, argv + argc));
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const std::string& name : commandNames(app)) known = known || name == argv[1];
    if (!known) return refuseUnknownCommand(app, argv[1]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    return refuseExtras(app, e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const sealdec::Error& e) {
    if (e.code() == sealdec::ErrorCode::Cancelled) {
      const std::string said = e.what();
      std::cerr << "sealdec: cancelled" << (said == "the decomposition was cancelled" ? "" : ": " + said) << '\n';
      return kExitCancelled;
    }
    std::cerr << "sealdec: error: " << e.what();
    // The library does not know the option that set its limit.
    if (e.code() == sealdec::ErrorCode::ResourceLimit) std::cerr << " (see --max-memory)";
    std::cerr << '\n';
    return exitStatusFor(e.code());
  } catch (const std::bad_alloc&) {
    std::cerr << "sealdec: error: out of memory\n";
    return kExitOutOfMemory;
  } catch (const std::exception& e) {
    std::cerr << "sealdec: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return status;
}
