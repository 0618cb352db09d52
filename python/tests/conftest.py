"""Fixtures of the Python module's tests (run by ctest, see python/CMakeLists.txt).

ctest sets PYTHONPATH to the build tree's package, SEALDEC_CLI to the sealdec executable and
SEALDEC_BUILD_DIR to the build folder; tests that need one of them skip without it. The
module itself is imported with pytest.importorskip, so that a build without it skips.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

np = pytest.importorskip("numpy")
sealdec = pytest.importorskip("sealdec")


@pytest.fixture(scope="session")
def cli() -> Path:
    path = os.environ.get("SEALDEC_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("SEALDEC_CLI does not name the sealdec executable")
    return Path(path)


def run_cli(cli: Path, *args, cwd=None, check=True) -> subprocess.CompletedProcess:
    """The sealdec executable with `args`; its status, stdout and stderr."""
    result = subprocess.run([str(cli), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"sealdec {' '.join(map(str, args))} exited {result.returncode}: {result.stderr}")
    return result


@pytest.fixture(scope="session")
def dumbbell():
    return sealdec.shape("dumbbell", resolution=24)


def files_of(folder: Path) -> dict:
    """Every file of an output folder and its bytes, report.json aside."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.name != "report.json"}


def report_without_times(folder: Path) -> dict:
    """report.json without what differs between two runs of one input: the seconds and the input's path."""
    report = json.loads((folder / "report.json").read_text())
    report.pop("seconds")
    report["segmentation"].pop("seconds")
    report["input"].pop("path")
    return report
