// The sealdec command-line tool: a thin layer over the library. Every error ends in one
// line on stderr and a distinct exit status (see commands.h and the README).

#include <csignal>
#include <iostream>
#include <new>

#include "commands.h"

namespace sealdec::cli {

int exitStatusFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return kExitUsage;
    case ErrorCode::FileNotFound: return kExitFileNotFound;
    case ErrorCode::ParseError: return kExitParseError;
    case ErrorCode::WriteFailed: return kExitWriteFailed;
    case ErrorCode::OpenMesh: return kExitOpenMesh;
    case ErrorCode::NonManifold: return kExitNonManifold;
    case ErrorCode::BadOrientation: return kExitBadOrientation;
    case ErrorCode::DegenerateFaces: return kExitDegenerateFaces;
    case ErrorCode::SelfIntersecting: return kExitSelfIntersecting;
    case ErrorCode::TetgenFailed: return kExitTetgenFailed;
    case ErrorCode::BoundaryMismatch: return kExitBoundaryMismatch;
    case ErrorCode::Cancelled: return kExitCancelled;
    case ErrorCode::ResourceLimit: return kExitResourceLimit;
    case ErrorCode::MissingComponent: return kExitMissingComponent;
    case ErrorCode::Internal: return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace sealdec::cli

int main(int argc, char** argv) {
  using namespace sealdec::cli;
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const sealdec::Error& e) {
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
