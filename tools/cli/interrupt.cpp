#include "interrupt.h"

#include <signal.h>
#include <unistd.h>

#include "commands.h"

namespace sealdec::cli {
namespace {

// A signal handler can reach only what has static storage; the CLI owns this one flag,
// the library sees it through DecomposeOptions::cancel.
std::atomic<bool> interruptRequested{false};

void onInterrupt(int) {
  if (interruptRequested.exchange(true)) {
    static const char line[] = "\nsealdec: cancelled\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line, sizeof line - 1);
    ::_exit(kExitCancelled);
  }
}

}  // namespace

const std::atomic<bool>& cancelOnInterrupt() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  return interruptRequested;
}

bool interrupted() { return interruptRequested.load(); }

}  // namespace sealdec::cli
