"""Type stubs of sealdec._core, the C++ extension; the documented API is the sealdec package."""

from os import PathLike
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np

_Path = Union[str, PathLike[str]]

__version__: str
ERROR_CODES: dict[str, int]
HULL_MAX_VERTICES: int

class Part:
    """One closed part of a decomposition; its arrays are read-only views."""

    @property
    def vertices(self) -> np.ndarray:
        """(n, 3) float64: the part's vertices."""
    @property
    def faces(self) -> np.ndarray:
        """(m, 3) uint32: the part's triangles, counter-clockwise seen from outside."""
    @property
    def input_faces(self) -> np.ndarray:
        """uint32: the faces of the surface decomposed that the part holds, ascending."""
    @property
    def volume(self) -> float: ...
    @property
    def area(self) -> float: ...
    @property
    def cut_area(self) -> float: ...
    @property
    def tets(self) -> int: ...
    @property
    def index(self) -> int: ...

class Decomposition:
    """The result of sealdec.decompose."""

    @property
    def parts(self) -> list[Part]: ...
    @property
    def face_labels(self) -> np.ndarray:
        """uint32, one per input face: its part (faces.seg)."""
    @property
    def surface(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        """The surface decomposed (vertices, faces), when the repair changed the input."""
    @property
    def cuts(self) -> list[dict[str, Any]]:
        """One dict per cut; its ``convexity`` is True for a cut made for the convexity option."""
    @property
    def below_convexity(self) -> tuple[int, ...]:
        """The indices of the parts still below the convexity option (empty when it is 0)."""
    @property
    def repair(self) -> dict[str, Any]: ...
    @property
    def report(self) -> dict[str, Any]:
        """report.json's content (its write seconds 0)."""
    @property
    def warnings(self) -> list[str]: ...
    @property
    def seconds(self) -> float:
        """Wall seconds of the library's decompose() call, conversions excluded."""
    def write(self, out_dir: _Path, force: bool = False, hulls: bool = False, hull_vertices: int = 64) -> None:
        """Writes the output folder of `sealdec decompose -o` (parts, faces.seg, report.json);
        with hulls, each part's hull beside it (hull-NNN.obj), as `--hulls --hull-vertices N`."""
    def _verify(self, vertices: Any, faces: Any, voxel_size: float, topology: bool) -> dict[str, Any]: ...
    def _hulls(self, max_vertices: Any) -> list[dict[str, Any]]:
        """computeHulls: per part its index, vertices, faces, volume, exact and convexity."""

def default_options() -> dict[str, Any]: ...
def check_options(options: dict[str, Any]) -> None: ...
def decompose(vertices: Any, faces: Any, labels: Any, options: dict[str, Any],
              progress: Optional[Callable[[int, int], Any]], cancel: Any) -> Decomposition: ...
def decompose_file(path: _Path, seg: str, options: dict[str, Any], progress: Optional[Callable[[int, int], Any]],
                   cancel: Any) -> Decomposition: ...
def run_batch_mesh(mesh: _Path, out_dir: _Path, options: dict[str, Any], force: bool, threads: int,
                   cancel: Any) -> str: ...
def plan_batch(source: Union[_Path, Sequence[_Path]], out_dir: _Path, force: bool) -> tuple[list[str], bool]: ...
def finish_batch(source: str, out_dir: _Path, workers: str, jobs: int, threads: int, meshes: Sequence[_Path],
                 answers: Sequence[str], seconds: float, replacing: bool) -> dict[str, Any]: ...
def read_mesh(path: _Path) -> tuple[np.ndarray, np.ndarray, list[str]]: ...
def write_mesh(path: _Path, vertices: Any, faces: Any, ascii: bool) -> None: ...
def read_seg(path: _Path) -> np.ndarray: ...
def verify_meshes(vertices: Any, faces: Any, parts: list[tuple[Any, Any]], names: list[str], voxel_size: float,
                  topology: bool) -> dict[str, Any]: ...
def segment(vertices: Any, faces: Any, proxies: int, metric: str, max_iterations: int) -> dict[str, Any]: ...
def evaluate(labels: Any, humans: list[Any], vertices: Any, faces: Any) -> dict[str, Any]: ...
def shape(name: str, resolution: int) -> dict[str, Any]: ...
def shape_names() -> list[str]: ...
def over_segment(vertices: Any, faces: Any, labels: Any, patches: int) -> np.ndarray: ...
def check_output_folder(dir: _Path, kind: str, inputs: list[_Path], force: bool) -> None: ...
def helpers() -> dict[str, str]: ...
def part_file_name(index: int) -> str: ...
