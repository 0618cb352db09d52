#pragma once
// sealdec's errors as Python exceptions: sealdec::Error becomes the class of
// sealdec._errors that its code names (sealdec.OpenMeshError, ...), with .code, .exit_status
// and the library's one-line message; std::bad_alloc becomes sealdec.OutOfMemoryError.

#include <pybind11/pybind11.h>

#include "sealdec/error.h"

namespace sealdec::python {

/// The code's name as the Python side spells it ("OpenMesh", "InvalidArgument", ...).
const char* codeName(ErrorCode code);

/// Registers the translation of C++ exceptions raised through the module.
void registerErrorTranslation();

}  // namespace sealdec::python
