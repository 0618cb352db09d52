#pragma once
/// @file error.h
/// @brief The one exception type sealdec throws: a code a program can branch on and a
/// one-line message a person can read.

#include <stdexcept>
#include <string>

namespace sealdec {

enum class ErrorCode {
  InvalidArgument,   ///< an option out of range, mismatched array sizes
  FileNotFound,      ///< an input file that does not exist or cannot be opened
  ParseError,        ///< a malformed input file (the message names file and line)
  WriteFailed,       ///< an output that cannot be created or written
  OpenMesh,          ///< boundary edges: the input does not enclose a volume
  NonManifold,       ///< an edge with more than two faces, or a pinched vertex
  BadOrientation,    ///< neighbouring faces disagree on orientation
  DegenerateFaces,   ///< zero-area or repeated-vertex faces, or duplicate faces
  SelfIntersecting,  ///< faces that cross each other
  TetgenFailed,      ///< TetGen produced no usable tet mesh
  BoundaryMismatch,  ///< the tet mesh's boundary is not the input surface
  Cancelled,         ///< the caller asked the call to stop
  ResourceLimit,     ///< the run would need more memory than the caller allows (refused before it starts)
  MissingComponent,  ///< a part of sealdec's installation (its OpenVDB module) cannot be loaded
  Internal,          ///< a broken invariant: a bug in sealdec
};

/// A short stable name for the code ("open_mesh", "self_intersecting", ...).
const char* toString(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace sealdec
