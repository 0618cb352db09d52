"""sealdec's exceptions: one class per error of the library, with the CLI's meaning.

Every exception sealdec raises for a problem of the input or the run is a
:class:`sealdec.Error` with

* ``code``: the error's name, as the CLI's exit statuses are named (``"OpenMesh"``,
  ``"SelfIntersecting"``, ``"InvalidArgument"``, ...);
* ``exit_status``: the status ``sealdec`` exits with for it (README, "Exit statuses");
* ``message``: the library's one-line message (also ``str(error)``).

Each class also derives from the built-in exception a Python caller expects: bad input
(a bad array or option, a malformed file, a mesh that is not a closed solid) is a
:class:`ValueError`, a missing file a :class:`FileNotFoundError`, an output that cannot be
written an :class:`OSError`, the memory limit and running out of memory a
:class:`MemoryError`. Ctrl-C during a run raises :class:`KeyboardInterrupt` as usual; a
run stopped through its ``cancel`` object raises :class:`CancelledError`.
"""

from __future__ import annotations


class Error(Exception):
    """Any error sealdec reports; see the module's documentation for its attributes."""

    code: str = "Internal"
    exit_status: int = 70

    def __init__(self, message: str, code: str | None = None, exit_status: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        if code is not None:
            self.code = code
        if exit_status is not None:
            self.exit_status = exit_status

    def __reduce__(self):  # so that errors cross process boundaries (Dask, multiprocessing)
        return (type(self), (self.message, self.code, self.exit_status))


class InvalidArgumentError(Error, ValueError):
    """A bad argument: an array of the wrong shape or type, a value out of range (status 2)."""

    code, exit_status = "InvalidArgument", 2


class MissingFileError(Error, FileNotFoundError):
    """An input file that does not exist or cannot be opened (status 3)."""

    code, exit_status = "FileNotFound", 3

    def __init__(self, message: str, code: str | None = None, exit_status: int | None = None) -> None:
        Error.__init__(self, message, code, exit_status)

    def __str__(self) -> str:
        return self.message


class ParseError(Error, ValueError):
    """A malformed input file; the message names the file and the line (status 4)."""

    code, exit_status = "ParseError", 4


class WriteFailedError(Error, OSError):
    """An output that cannot be created or written, or a folder sealdec may not write (status 5)."""

    code, exit_status = "WriteFailed", 5

    def __init__(self, message: str, code: str | None = None, exit_status: int | None = None) -> None:
        Error.__init__(self, message, code, exit_status)

    def __str__(self) -> str:
        return self.message


class MeshError(Error, ValueError):
    """The input is not a closed, manifold, oriented solid TetGen can take (statuses 10-14)."""


class OpenMeshError(MeshError):
    """Boundary edges: the input does not enclose a volume (status 10)."""

    code, exit_status = "OpenMesh", 10


class NonManifoldError(MeshError):
    """An edge with more than two faces, or a pinched vertex (status 11)."""

    code, exit_status = "NonManifold", 11


class BadOrientationError(MeshError):
    """Neighbouring faces disagree on their orientation, or the mesh is inside out (status 12)."""

    code, exit_status = "BadOrientation", 12


class DegenerateFacesError(MeshError):
    """Degenerate or duplicate faces, or features below TetGen's tolerance (status 13)."""

    code, exit_status = "DegenerateFaces", 13


class SelfIntersectingError(MeshError):
    """Faces that cross each other (status 14)."""

    code, exit_status = "SelfIntersecting", 14


class TetgenError(Error, RuntimeError):
    """TetGen could not tetrahedralize the input, or its tets do not match it (statuses 15, 16)."""


class TetgenFailedError(TetgenError):
    code, exit_status = "TetgenFailed", 15


class BoundaryMismatchError(TetgenError):
    code, exit_status = "BoundaryMismatch", 16


class CancelledError(Error):
    """The run was stopped through its ``cancel`` object (status 20)."""

    code, exit_status = "Cancelled", 20


class OutOfMemoryError(Error, MemoryError):
    """The run ran out of memory (status 21)."""

    code, exit_status = "OutOfMemory", 21


class ResourceLimitError(Error, MemoryError):
    """Refused before any work: the estimated peak memory is above ``max_memory`` (status 22)."""

    code, exit_status = "ResourceLimit", 22


class MissingComponentError(Error, RuntimeError):
    """A part of sealdec's installation (its OpenVDB module) cannot be loaded (status 23)."""

    code, exit_status = "MissingComponent", 23


class InternalError(Error, RuntimeError):
    """A broken invariant: a bug in sealdec (status 70)."""

    code, exit_status = "Internal", 70


_BY_CODE = {
    cls.code: cls
    for cls in (
        InvalidArgumentError, MissingFileError, ParseError, WriteFailedError, OpenMeshError,
        NonManifoldError, BadOrientationError, DegenerateFacesError, SelfIntersectingError,
        TetgenFailedError, BoundaryMismatchError, CancelledError, OutOfMemoryError,
        ResourceLimitError, MissingComponentError, InternalError,
    )
}


def make_error(code: str, exit_status: int, message: str) -> Error:
    """The exception for a library error (called by sealdec._core)."""
    return _BY_CODE.get(code, InternalError)(message, code, exit_status)


class SealdecWarning(UserWarning):
    """What the CLI prints as ``sealdec: warning: ...``: polygons split, a surface repaired."""
