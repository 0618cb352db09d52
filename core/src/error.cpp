#include "sealdec/error.h"

namespace sealdec {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return "invalid_argument";
    case ErrorCode::FileNotFound:
      return "file_not_found";
    case ErrorCode::ParseError:
      return "parse_error";
    case ErrorCode::WriteFailed:
      return "write_failed";
    case ErrorCode::OpenMesh:
      return "open_mesh";
    case ErrorCode::NonManifold:
      return "non_manifold";
    case ErrorCode::BadOrientation:
      return "bad_orientation";
    case ErrorCode::DegenerateFaces:
      return "degenerate_faces";
    case ErrorCode::SelfIntersecting:
      return "self_intersecting";
    case ErrorCode::TetgenFailed:
      return "tetgen_failed";
    case ErrorCode::BoundaryMismatch:
      return "boundary_mismatch";
    case ErrorCode::Cancelled:
      return "cancelled";
    case ErrorCode::ResourceLimit:
      return "resource_limit";
    case ErrorCode::MissingComponent:
      return "missing_component";
    case ErrorCode::Internal:
      return "internal";
  }
  return "unknown";
}

}  // namespace sealdec
