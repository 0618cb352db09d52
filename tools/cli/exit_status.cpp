// The exit status of each error (commands.h); the README lists them. Apart from main.cpp so
// that what else reports them (batch.json, the Python module) gives the same numbers.

#include "commands.h"

namespace sealdec::cli {

int exitStatusFor(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return kExitUsage;
    case ErrorCode::FileNotFound:
      return kExitFileNotFound;
    case ErrorCode::ParseError:
      return kExitParseError;
    case ErrorCode::WriteFailed:
      return kExitWriteFailed;
    case ErrorCode::OpenMesh:
      return kExitOpenMesh;
    case ErrorCode::NonManifold:
      return kExitNonManifold;
    case ErrorCode::BadOrientation:
      return kExitBadOrientation;
    case ErrorCode::DegenerateFaces:
      return kExitDegenerateFaces;
    case ErrorCode::SelfIntersecting:
      return kExitSelfIntersecting;
    case ErrorCode::TetgenFailed:
      return kExitTetgenFailed;
    case ErrorCode::BoundaryMismatch:
      return kExitBoundaryMismatch;
    case ErrorCode::Cancelled:
      return kExitCancelled;
    case ErrorCode::ResourceLimit:
      return kExitResourceLimit;
    case ErrorCode::MissingComponent:
      return kExitMissingComponent;
    case ErrorCode::Internal:
      return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace sealdec::cli
