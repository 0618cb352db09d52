#include "errors.h"

#include <new>
#include <string>

#include "../../tools/cli/commands.h"

namespace sealdec::python {

namespace py = pybind11;

const char* codeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument:
      return "InvalidArgument";
    case ErrorCode::FileNotFound:
      return "FileNotFound";
    case ErrorCode::ParseError:
      return "ParseError";
    case ErrorCode::WriteFailed:
      return "WriteFailed";
    case ErrorCode::OpenMesh:
      return "OpenMesh";
    case ErrorCode::NonManifold:
      return "NonManifold";
    case ErrorCode::BadOrientation:
      return "BadOrientation";
    case ErrorCode::DegenerateFaces:
      return "DegenerateFaces";
    case ErrorCode::SelfIntersecting:
      return "SelfIntersecting";
    case ErrorCode::TetgenFailed:
      return "TetgenFailed";
    case ErrorCode::BoundaryMismatch:
      return "BoundaryMismatch";
    case ErrorCode::Cancelled:
      return "Cancelled";
    case ErrorCode::ResourceLimit:
      return "ResourceLimit";
    case ErrorCode::MissingComponent:
      return "MissingComponent";
    case ErrorCode::Internal:
      return "Internal";
  }
  return "Internal";
}

namespace {

/// Sets the Python error to sealdec._errors.make_error(code, exit_status, message).
void raise(const char* code, int exitStatus, const std::string& message) {
  const py::object error = py::module_::import("sealdec._errors").attr("make_error")(code, exitStatus, message);
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(error.ptr())), error.ptr());
}

}  // namespace

void registerErrorTranslation() {
  py::register_exception_translator([](std::exception_ptr failure) {
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const Error& e) {
      raise(codeName(e.code()), cli::exitStatusFor(e.code()), e.what());
    } catch (const std::bad_alloc&) {
      raise("OutOfMemory", cli::kExitOutOfMemory, "out of memory");
    }
  });
}

}  // namespace sealdec::python
