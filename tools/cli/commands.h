#pragma once
// The sealdec CLI's subcommands. Each add*Command registers one subcommand on the app;
// its callback does the work and sets `status` to a non-zero exit status where the
// command's verdict is negative (a mesh that is not a closed solid, a failed check).
// Errors are thrown as sealdec::Error and mapped to exit statuses in main().

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sealdec/error.h"

namespace sealdec::cli {

/// Exit statuses, listed in the README. Every failure has its own.
enum ExitStatus : int {
  kExitOk = 0,
  kExitVerdictNegative = 1,  ///< the command ran and its answer is "no" (info, check)
  kExitUsage = 2,            ///< bad command line or option value
  kExitFileNotFound = 3,
  kExitParseError = 4,
  kExitWriteFailed = 5,
  kExitOpenMesh = 10,
  kExitNonManifold = 11,
  kExitBadOrientation = 12,
  kExitDegenerateFaces = 13,
  kExitSelfIntersecting = 14,
  kExitTetgenFailed = 15,
  kExitBoundaryMismatch = 16,
  kExitCancelled = 20,
  kExitOutOfMemory = 21,
  kExitResourceLimit = 22,     ///< refused up front: the estimated memory is above --max-memory
  kExitMissingComponent = 23,  ///< a part of the installation (the OpenVDB module) cannot be loaded
  kExitInternal = 70,
};
int exitStatusFor(ErrorCode code);

void addInfoCommand(CLI::App& app, int& status);
void addShapeCommand(CLI::App& app, int& status);
void addDecomposeCommand(CLI::App& app, int& status);
void addSegmentCommand(CLI::App& app, int& status);
void addCheckCommand(CLI::App& app, int& status);
void addEvalCommand(CLI::App& app, int& status);
void addRenderCommand(CLI::App& app, int& status);
void addViewCommand(CLI::App& app, int& status);
/// `commandLine`: the process's arguments, which batch passes on to its worker processes.
void addBatchCommand(CLI::App& app, int& status, std::vector<std::string> commandLine);

}  // namespace sealdec::cli
