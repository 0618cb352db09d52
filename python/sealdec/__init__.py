"""sealdec: split a closed triangle mesh into closed ("sealed") parts along its concave features.

The Python face of the sealdec library, with the behaviour of the ``sealdec`` command:

>>> import sealdec
>>> box = sealdec.shape("dumbbell")                    # a built-in solid, as NumPy arrays
>>> d = sealdec.decompose(box.vertices, box.faces)     # the CLI's defaults, repair included
>>> [round(p.volume, 3) for p in d.parts]              # doctest: +SKIP
>>> d.write("dumbbell-parts")                          # the folder `sealdec decompose -o` writes

Functions: :func:`decompose` (arrays), :func:`decompose_file` (a mesh file, as
``sealdec decompose``), :func:`read_mesh`, :func:`write_mesh`, :func:`check` (the
independent OpenVDB check, as ``sealdec check``), :func:`segment` (VSA, as
``sealdec segment``), :func:`evaluate` (the Princeton benchmark's metrics, as
``sealdec eval``), :func:`hulls` (convex collision hulls of the parts, as
``sealdec decompose --hulls``), :func:`shape` (the built-in solids with their ground truth) and
:func:`check_output_folder` (the rules on where sealdec may write). Many meshes on many
machines: :mod:`sealdec.distributed` (Dask).

Long calls release the GIL, so Python threads decompose meshes in parallel; Ctrl-C stops
a run (KeyboardInterrupt). Errors are :class:`sealdec.Error` subclasses (see
:mod:`sealdec._errors`).
"""

from __future__ import annotations

import json
import os
import re
import warnings
from pathlib import Path
from typing import Any, Callable, Iterable, NamedTuple, Optional, Protocol, Sequence, Union

import numpy as np

from . import _core
from ._errors import (
    BadOrientationError,
    BoundaryMismatchError,
    CancelledError,
    DegenerateFacesError,
    Error,
    InternalError,
    InvalidArgumentError,
    MeshError,
    MissingComponentError,
    MissingFileError,
    NonManifoldError,
    OpenMeshError,
    OutOfMemoryError,
    ParseError,
    ResourceLimitError,
    SealdecWarning,
    SelfIntersectingError,
    TetgenError,
    TetgenFailedError,
    WriteFailedError,
)

__version__: str = _core.__version__

Decomposition = _core.Decomposition
Part = _core.Part

ArrayLike = Any
PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "decompose", "decompose_file", "read_mesh", "write_mesh", "check", "segment", "evaluate",
    "shape", "shape_names", "check_output_folder", "default_options", "hulls", "tune_allocator",
    "Decomposition", "Part", "Hull", "Mesh", "Shape", "Segmentation", "Stage", "Error",
    "InvalidArgumentError", "MissingFileError", "ParseError", "WriteFailedError", "MeshError",
    "OpenMeshError", "NonManifoldError", "BadOrientationError", "DegenerateFacesError",
    "SelfIntersectingError", "TetgenError", "TetgenFailedError", "BoundaryMismatchError",
    "CancelledError", "OutOfMemoryError", "ResourceLimitError", "MissingComponentError",
    "InternalError", "SealdecWarning",
]


class CancelFlag(Protocol):
    """Anything with ``is_set()``: threading.Event, multiprocessing.Event, distributed.Event."""

    def is_set(self) -> bool: ...


class Stage(str):
    """The ``stage`` argument of a progress callback: a string that also carries the counts.

    It equals ``"start"`` (before any work), ``"cut"`` (the library made a cut) or
    ``"done"`` (finished). ``cuts`` is the number of cuts made so far and ``parts`` the
    number of parts so far (all solids of the input count as parts before their first cut).
    The library does not know how many cuts a mesh will take, so the fraction given with a
    "cut" is None; it is 0.0 with "start" and 1.0 with "done".
    """

    cuts: int
    parts: int

    def __new__(cls, name: str, cuts: int = 0, parts: int = 0) -> "Stage":
        stage = super().__new__(cls, name)
        stage.cuts = cuts
        stage.parts = parts
        return stage

    def __repr__(self) -> str:
        return f"Stage({str(self)!r}, cuts={self.cuts}, parts={self.parts})"


ProgressCallback = Callable[[Stage, Optional[float]], Any]


class Mesh(NamedTuple):
    """A triangle mesh: (n, 3) float64 vertices and (m, 3) uint32 faces."""

    vertices: np.ndarray
    faces: np.ndarray


class Segmentation(NamedTuple):
    """The result of :func:`segment`."""

    labels: np.ndarray  #: int32, one region per face, 0..proxies-1
    proxies: int  #: regions made
    distortion: float  #: total VSA error against the final proxies
    iterations: int  #: Lloyd iterations after the last insertion
    converged: bool  #: the labels stopped changing before max_iterations


class Hull(NamedTuple):
    """The convex collision hull of one part (:func:`hulls`)."""

    part: int  #: the index of its part in ``Decomposition.parts``
    vertices: np.ndarray  #: (n, 3) float64, n <= max_vertices (unless that is 0)
    faces: np.ndarray  #: (m, 3) uint32, closed and convex, counter-clockwise seen from outside
    volume: float  #: of the hull
    exact: bool  #: the exact convex hull of the part's vertices (False: reduced to max_vertices, so larger)
    convexity: float  #: the part's volume over this hull's, in (0, 1]


class Shape(NamedTuple):
    """A built-in solid (:func:`shape`): its mesh, and the primitive of every face."""

    name: str
    vertices: np.ndarray  #: (n, 3) float64
    faces: np.ndarray  #: (m, 3) uint32, counter-clockwise seen from outside
    labels: np.ndarray  #: int32 per face: the index of its primitive (the ground truth)
    primitives: list  #: per primitive: name, kind, a, b, radius, volume (dicts)
    analytic_volume: float  #: the exact volume of the union of the primitives
    voxel_size: float  #: of the level set the mesh was made from

    def over_segment(self, patches_per_primitive: int = 4) -> np.ndarray:
        """Labels finer than the primitives (``sealdec shape --regions``): several patches each."""
        return _core.over_segment(self.vertices, self.faces, self.labels, patches_per_primitive)


def default_options() -> dict:
    """The defaults of :func:`decompose`'s options, read from the library (they are the CLI's)."""
    return dict(_core.default_options())


#: The keyword options decompose and decompose_file hand to the library, in the library's
#: order; each function's signature spells them out with their defaults.
_OPTION_NAMES = tuple(_core.default_options())


def _options(arguments: dict) -> dict:
    """The options among a call's arguments (its ``locals()`` on entry)."""
    return {name: arguments[name] for name in _OPTION_NAMES}


def _run(call: Callable[..., Decomposition], progress: Optional[ProgressCallback], cancel: Optional[CancelFlag],
         *args) -> Decomposition:
    if cancel is not None and not callable(getattr(cancel, "is_set", None)):
        raise InvalidArgumentError(f"cancel must have an is_set() method, like threading.Event; got {cancel!r}")
    if progress is not None and not callable(progress):
        raise InvalidArgumentError(f"progress must be callable as progress(stage, fraction); got {progress!r}")
    on_cut = None
    if progress is not None:
        progress(Stage("start"), 0.0)

        def on_cut(cuts: int, parts: int) -> None:
            progress(Stage("cut", cuts, parts), None)

    decomposition = call(*args, on_cut, cancel)
    for line in decomposition.warnings:
        warnings.warn(line, SealdecWarning, stacklevel=3)
    if progress is not None:
        progress(Stage("done", len(decomposition.cuts), len(decomposition.parts)), 1.0)
    return decomposition


def decompose(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    labels: Optional[ArrayLike] = None,
    proxies: Union[int, str] = "auto",
    metric: str = "l21",
    surface_boundary: str = "free",
    lambda_: float = 100.0,
    concavity: float = 1.0,
    parts: int = 0,
    max_parts: int = 0,
    min_part: float = 0.002,
    min_score: float = 0.023,
    candidates: int = 2,
    neck_saliency: float = 0.3,
    convexity: float = 0.0,
    tet_quality: float = 2.0,
    max_tet_volume: float = 0.0,
    no_smooth: bool = False,
    exact_cuts: bool = False,
    repair: str = "auto",
    max_memory: Union[int, str, None] = None,
    threads: int = 0,
    progress: Optional[ProgressCallback] = None,
    cancel: Optional[CancelFlag] = None,
) -> Decomposition:
    """Split a closed triangle mesh into closed parts, as ``sealdec decompose`` does.

    vertices
        (n, 3) coordinates, any real dtype (float64 C-contiguous is read in place,
        others are converted). Must be finite.
    faces
        (m, 3) vertex indices, any integer dtype (int32 and uint32 C-contiguous are
        read in place), counter-clockwise seen from outside, each in 0..n-1.
    labels
        Optional surface segmentation, one integer per face (``--seg``); by default
        the surface is segmented by VSA beside TetGen.

    The options are ``sealdec decompose``'s, with the same defaults:

    proxies
        VSA proxies for a mesh without labels: a count or ``"auto"`` (``--proxies``).
    metric
        VSA metric: ``"l21"`` (normals) or ``"l2"`` (distances) (``--metric``).
    surface_boundary
        Where a cut may meet the surface: ``"free"`` (priced by dihedral angle) or
        ``"regions"`` (the paper: along region boundaries only) (``--surface-boundary``).
    lambda_
        Weight of the cut-area term (eq. 4), >= 0 (``--lambda``; ``lambda`` is a Python
        keyword).
    concavity
        A boundary is concave when its mean exterior angle is below this, in units of
        pi, strictly between 0 and 2 (``--concavity``).
    parts
        Exactly this many parts where the shape allows (else as many as it allows, with
        a warning); 0 = the default stopping rule (``--parts``). The cuts are ranked:
        ``parts=n + 1`` gives the parts of ``parts=n`` with one of them cut in two.
    max_parts
        At most this many parts, the best-ranked cuts; 0 = no bound (``--max-parts``).
    min_part
        No cut leaves a part below this fraction of its solid's volume, in [0, 0.5)
        (``--min-part``).
    min_score
        The default stopping rule: every candidate cut whose score reaches this is made
        (``--min-score``, expert; docs/cli.md, "The cut hierarchy"). Lower gives more
        parts; not used with ``parts``.
    candidates
        Each part is cut along this many of its most concave boundaries and the
        best-scoring cut is its candidate; 1 = the most concave boundary alone, about 1.4
        times faster; parts of more than 1,000,000 tets try one (``--candidates``,
        expert).
    neck_saliency
        Also cut parts at necks, where they narrow between two wider portions whether
        or not a region boundary runs there: a neck's cross-section is at most
        ``1 - neck_saliency`` of the widest on its narrower side. In [0, 1); 0 = cut
        along region boundaries only (``--neck-saliency``, expert).
    convexity
        Cut parts whose volume over their convex hull's is below this further, until each
        reaches it or ``max_parts`` stops it: for collision hulls (:func:`hulls`). In
        [0, 1]; 0 = off; not applied with ``parts`` (``--convexity``; the CLI's ``--hulls``
        implies 0.85 where :func:`hulls` implies nothing). The parts still below it are
        ``Decomposition.below_convexity``.
    tet_quality
        TetGen's radius-edge bound (-q); 0 = none (``--tet-quality``).
    max_tet_volume
        TetGen's maximum tet volume (-a); 0 = none (``--max-tet-volume``).
    no_smooth
        Leave the cut surfaces as the tets make them (``--no-smooth``).
    exact_cuts
        Cut every sub-mesh by the exact min cut; by default one of more than 1,000,000
        tets gets the multilevel banded cut, near the minimum and much faster where the
        exact max-flow is slow (``--exact-cuts``).
    repair
        What to do with a surface TetGen cannot take (open, non-manifold,
        self-intersecting): ``"never"`` (raise the check's error), ``"auto"`` (repair
        only when needed: locally where that suffices, else as a voxel level set),
        ``"voxel"`` (as auto, always the voxel rebuild), ``"always"`` (rebuild every
        mesh), ``"thicken"`` or ``"thicken=T"`` (an open or double-sided surface
        rebuilt as a shell T thick, by default 2% of the bounding box's diagonal; a
        closed solid is kept) (``--repair``).
    max_memory
        Refuse the mesh before any work, with :class:`ResourceLimitError` (a
        MemoryError), when its estimated peak memory is above this: bytes, or text like
        ``"512M"``, ``"8G"``; 0 or ``"none"`` = no limit; None = the machine's memory
        (``--max-memory``).
    threads
        Worker threads; 0 = all cores (``--threads``).
    progress
        Optional ``progress(stage, fraction)``, called in the calling thread: ``("start",
        0.0)``, then ``("cut", None)`` after cuts (at most once per 20 ms, with the latest
        counts in ``stage.cuts`` and ``stage.parts``; see :class:`Stage`), and ``("done",
        1.0)``. An exception it raises stops the run and is raised.
    cancel
        Optional object with ``is_set()`` (e.g. threading.Event), asked every 20 ms; once
        it is set the run stops at its next cut and raises :class:`CancelledError`.

    Returns a :class:`Decomposition`: ``parts`` (each with ``vertices``, ``faces``,
    ``volume``, ``area``, ``cut_area``, ``input_faces``; the arrays are read-only views on
    the result, which their ``base`` keeps alive), ``face_labels`` (the part of every input
    face, as ``faces.seg``), ``cuts`` (one dict per cut; ``convexity`` is True for the
    cuts made for the ``convexity`` option), ``below_convexity`` (a tuple of the indices
    of the parts still below ``convexity``: no cut that pays, or stopped by
    ``max_parts``; empty when it is 0), ``repair``, ``report`` (report.json's content), ``warnings``,
    ``surface`` (the surface decomposed, when the repair changed it) and
    ``write(out_dir, force=False, hulls=False, hull_vertices=64)``, which writes the CLI's
    output folder (with ``hulls``, each part's hull beside it and their figures in the
    report, as ``--hulls --hull-vertices N``).

    Raises :class:`sealdec.Error` subclasses with the CLI's meaning: InvalidArgumentError
    (a ValueError) for a bad array or option, MeshError subclasses for a surface the repair
    may not or cannot fix, ResourceLimitError for the memory limit, CancelledError; and
    KeyboardInterrupt when Ctrl-C stops the run.
    """
    options = _options(locals())
    return _run(_core.decompose, progress, cancel, vertices, faces, labels, options)


def decompose_file(
    path: PathLike,
    *,
    seg: Optional[PathLike] = None,
    proxies: Union[int, str] = "auto",
    metric: str = "l21",
    surface_boundary: str = "free",
    lambda_: float = 100.0,
    concavity: float = 1.0,
    parts: int = 0,
    max_parts: int = 0,
    min_part: float = 0.002,
    min_score: float = 0.023,
    candidates: int = 2,
    neck_saliency: float = 0.3,
    convexity: float = 0.0,
    tet_quality: float = 2.0,
    max_tet_volume: float = 0.0,
    no_smooth: bool = False,
    exact_cuts: bool = False,
    repair: str = "auto",
    max_memory: Union[int, str, None] = None,
    threads: int = 0,
    progress: Optional[ProgressCallback] = None,
    cancel: Optional[CancelFlag] = None,
) -> Decomposition:
    """Read a mesh file (OFF, OBJ, PLY, STL) and decompose it, as ``sealdec decompose MESH`` does.

    ``seg`` is an optional ``.seg`` file of regions (``--seg``); every other option is
    :func:`decompose`'s. Unlike :func:`decompose` on :func:`read_mesh`'s arrays, this keeps
    what the CLI knows of the file: its path in the report, the reader's warnings, and the
    labels of a file of polygons, which ``face_labels`` gives per polygon of the file.
    """
    options = _options(locals())
    return _run(_core.decompose_file, progress, cancel, os.fspath(path), "" if seg is None else os.fspath(seg),
                options)


def read_mesh(path: PathLike) -> Mesh:
    """Read an OFF, OBJ, PLY or STL file into (vertices, faces) arrays.

    Polygons are split into triangles (fans), with a :class:`SealdecWarning`, as the CLI
    warns. Raises MissingFileError, ParseError (naming the file and line) or
    InvalidArgumentError (an unknown extension).
    """
    vertices, faces, notes = _core.read_mesh(os.fspath(path))
    for line in notes:
        warnings.warn(line, SealdecWarning, stacklevel=2)
    return Mesh(vertices, faces)


def write_mesh(path: PathLike, vertices: ArrayLike, faces: ArrayLike, *, ascii: bool = False) -> None:
    """Write a mesh in the format of the path's extension (OFF, OBJ, PLY, STL).

    Coordinates round-trip exactly, except in binary STL (32-bit floats). ``ascii``
    chooses text PLY and STL (the default is binary; OFF and OBJ are always text).
    """
    _core.write_mesh(os.fspath(path), vertices, faces, bool(ascii))


_PART_FILE = re.compile(r"part-([0-9]+)\.obj")


def _check_folder(folder: Path, vertices: ArrayLike, faces: ArrayLike, voxel_size: float, topology: bool) -> dict:
    """`sealdec check DIR --input MESH`: the part files read back; the report and faces.seg
    only tell how many parts there should be, so that a missing part is named."""
    if not folder.is_dir():
        raise MissingFileError(f"{folder}: no such folder")
    input_faces = np.asarray(faces).shape[0] if np.ndim(faces) == 2 else 0
    failures: list[str] = []
    numbers = [int(m.group(1)) for p in folder.iterdir() if (m := _PART_FILE.fullmatch(p.name))]
    expected, expected_from = (max(numbers) + 1 if numbers else 0), "the part files present"
    report = folder / "report.json"
    if report.exists():
        try:
            parts = json.loads(report.read_text())["parts"]
            if not isinstance(parts, list):
                raise TypeError
            if len(parts) >= expected:
                expected, expected_from = len(parts), "report.json"
        except (ValueError, KeyError, TypeError):
            failures.append("report.json: cannot be read as a decomposition report")
    seg = folder / "faces.seg"
    if seg.exists():
        try:
            labels = _core.read_seg(os.fspath(seg))
            if labels.size != input_faces:
                failures.append(f"faces.seg: {labels.size} labels but the input has {input_faces} faces")
            if labels.size and int(labels.max()) + 1 > expected:
                expected, expected_from = int(labels.max()) + 1, "faces.seg"
        except Error as e:
            failures.append(f"faces.seg: {e}")
    meshes, names = [], []
    for i in range(expected):
        name = _core.part_file_name(i)
        if not (folder / name).exists():
            failures.append(f"{name}: missing ({expected_from} counts {expected} parts)")
            continue
        try:
            meshes.append(tuple(_core.read_mesh(os.fspath(folder / name))[:2]))
            names.append(name)
        except Error as e:
            failures.append(f"{name}: cannot be read: {e}")
    if expected == 0:
        failures.append(f"{folder}: no part files")
    # After a repair that rebuilt the input, the parts are of the surface written beside them.
    surface = folder / "surface.obj"
    if surface.exists():
        vertices, faces = _core.read_mesh(os.fspath(surface))[:2]
    result = _core.verify_meshes(vertices, faces, meshes, names, voxel_size, topology)
    result["failures"] = failures + result["failures"]
    result["ok"] = not result["failures"]
    result["files"] = {"expected_parts": expected, "ok": not failures}
    return result


def check(
    decomposition_or_dir: Union[Decomposition, PathLike],
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    voxel_size: float = 0.0,
    topology: bool = True,
) -> dict:
    """The independent check of a decomposition (``sealdec check``; sealdec/verify.h).

    Checks that the parts of a :class:`Decomposition`, or the part files of an output
    folder, are a sealed decomposition of the input (vertices, faces): every part closed,
    manifold and oriented (``topology``), its exact volume matching an OpenVDB voxel
    volume, the volumes summing to the input's, no overlaps, nothing missing, every input
    face in exactly one part. When the repair changed the input, the parts are checked
    against the surface decomposed (``Decomposition.surface``, or a folder's
    surface.obj). ``voxel_size`` 0 = the input's bounding-box diagonal / 256.

    Returns a dict: ``ok``, ``failures`` (one line each), and the figures of every test
    (``parts``, ``volume_sum``, ``overlaps``, ``missing_volume``, ``faces``, ``voxel_size``,
    ``seconds``).
    """
    if isinstance(decomposition_or_dir, Decomposition):
        return decomposition_or_dir._verify(vertices, faces, float(voxel_size), bool(topology))
    return _check_folder(Path(os.fspath(decomposition_or_dir)), vertices, faces, float(voxel_size), bool(topology))


def hulls(decomposition: Decomposition, *, max_vertices: int = 64) -> list[Hull]:
    """One convex collision hull per part of a decomposition, in part order (sealdec/hulls.h).

    Each :class:`Hull` contains every vertex of its part. A part whose exact convex hull has
    more than ``max_vertices`` vertices gets a reduced hull of at most that many (physics
    engines limit them; V-HACD's default is 64): an intersection of support planes of the
    part, so larger than the exact hull, with ``exact`` False; 0 = no limit, the exact hull
    of every part. The hulls ``sealdec decompose --hulls --hull-vertices N`` writes, as
    ``Decomposition.write(out_dir, hulls=True, hull_vertices=N)`` does.

    ``convexity`` is the part's volume over its hull's; with ``max_vertices=0`` it is the
    measure ``decompose(convexity=C)`` holds the parts to (a reduced hull gives less).
    Raises InvalidArgumentError for a ``max_vertices`` other than 0 or 4..1000000.
    """
    if not isinstance(decomposition, Decomposition):
        raise InvalidArgumentError(f"hulls takes a sealdec.Decomposition; got {decomposition!r}")
    return [Hull(h["part"], h["vertices"], h["faces"], h["volume"], h["exact"], h["convexity"])
            for h in decomposition._hulls(max_vertices)]


def segment(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    proxies: Union[int, str] = "auto",
    metric: str = "l21",
    max_iterations: int = 10,
) -> Segmentation:
    """Segment a surface into regions by Variational Shape Approximation (``sealdec segment``).

    ``proxies``: the number of regions K, or ``"auto"`` (50 for 4k-50k faces, see
    sealdec/segment.h); ``metric``: ``"l21"`` (normals) or ``"l2"`` (distances to planes);
    ``max_iterations``: the cap on Lloyd iterations after the last insertion. Any mesh is
    taken (open, several components). Deterministic.
    """
    if proxies == "auto":
        count = 0
    elif isinstance(proxies, (int, np.integer)) and not isinstance(proxies, bool) and proxies >= 1:
        count = int(proxies)
    else:
        raise InvalidArgumentError(f"proxies must be a positive whole number or 'auto'; got {proxies!r}")
    if metric not in ("l21", "l2"):
        raise InvalidArgumentError(f"metric must be one of 'l21', 'l2'; got {metric!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer)) or max_iterations < 0:
        raise InvalidArgumentError(f"max_iterations must be a whole number >= 0; got {max_iterations!r}")
    r = _core.segment(vertices, faces, count, metric, int(max_iterations))
    return Segmentation(r["labels"], r["proxies"], r["distortion"], r["iterations"], r["converged"])


def evaluate(labels: ArrayLike, humans: Union[ArrayLike, Sequence[ArrayLike]], vertices: ArrayLike,
             faces: ArrayLike) -> dict:
    """Score a segmentation against human ones with the Princeton benchmark's metrics (``sealdec eval``).

    ``labels`` and each of ``humans`` (one array, or a sequence of them) hold one label per
    face of the mesh (vertices, faces). Returns the mean over the humans of ``rand_index``
    (1 - Rand Index), ``gce``, ``lce`` (area based), ``gce_faces``, ``lce_faces``,
    ``hamming``, ``hamming_rm``, ``hamming_rf`` and ``cut_discrepancy`` (NaN when no human
    gives it a value: a segmentation without cuts), with ``humans`` and
    ``cut_discrepancy_defined`` (how many humans it was averaged over). All are distances:
    0 for identical segmentations.
    """
    if isinstance(humans, np.ndarray) and humans.ndim == 1:
        humans = [humans]
    elif isinstance(humans, np.ndarray):
        humans = list(humans)
    humans = list(humans)
    if not humans:
        raise InvalidArgumentError("humans is empty; give at least one human segmentation")
    return _core.evaluate(labels, humans, vertices, faces)


def shape(name: str, *, resolution: int = 48) -> Shape:
    """A built-in solid with its ground truth (``sealdec shape``): see :func:`shape_names`.

    ``resolution``: voxels across the shape's largest extent (faces grow with its square;
    the default gives 5-22 thousand faces). Deterministic.
    """
    s = _core.shape(name, resolution)
    return Shape(s["name"], s["vertices"], s["faces"], s["labels"], s["primitives"], s["analytic_volume"],
                 s["voxel_size"])


def shape_names() -> list:
    """The names :func:`shape` takes: sphere, box, dumbbell, table, lbracket, tpipe, ant, cup."""
    return list(_core.shape_names())


def tune_allocator() -> None:
    """Keep freed blocks of up to 32 MiB in the process for reuse (glibc's malloc; elsewhere nothing).

    Each candidate cut allocates and frees arrays of that size; with glibc's defaults every
    cut pays again for their pages. After this call the cut stage of a 22k-face mesh takes
    up to a third less time at the same peak memory. It changes the allocator of the whole
    Python process, so the module never calls it itself: a pipeline that decomposes many
    meshes calls it once at start. The ``sealdec`` program always does.
    """
    _core.tune_allocator()


def check_output_folder(path: PathLike, kind: str = "decomposition", inputs: Iterable[PathLike] = (),
                        force: bool = False) -> None:
    """Raise WriteFailedError unless sealdec may write an output folder there (sealdec/output_folder.h).

    A folder is taken when it does not exist, is empty, or is an earlier sealdec output of
    this ``kind`` (``"decomposition"`` or ``"batch"``), which is then replaced as a whole;
    one holding other files only with ``force`` (sealdec's files are then replaced, the
    others left alone). Never the root, the home folder, the working folder or one of its
    ancestors, nor a folder that is or holds one of ``inputs``.
    """
    _core.check_output_folder(os.fspath(path), kind, [os.fspath(p) for p in inputs], bool(force))
