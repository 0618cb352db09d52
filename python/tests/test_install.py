"""The module installed: by `cmake --install` into a prefix, and by pip into a virtual
environment (the in-tree PEP 517 backend, offline). Each runs from outside the build tree
and must find its helpers (the OpenVDB module, the TetGen worker) beside itself."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

BUILD = os.environ.get("SEALDEC_BUILD_DIR")
SOURCE = os.environ.get("SEALDEC_SOURCE_DIR")
pytestmark = pytest.mark.skipif(not BUILD or not SOURCE, reason="SEALDEC_BUILD_DIR and SEALDEC_SOURCE_DIR not set")

# Decomposes a built-in shape (which needs the OpenVDB module) and says where the helpers were.
PROBE = """
import json, sealdec
s = sealdec.shape("dumbbell", resolution=24)
d = sealdec.decompose(s.vertices, s.faces)
print(json.dumps({"file": sealdec.__file__, "parts": len(d.parts), **sealdec._core.helpers()}))
"""


def probe(python: str, env: dict, cwd: Path) -> dict:
    clean = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "SEALDEC", "LD_"))}
    result = subprocess.run([python, "-c", PROBE], env={**clean, **env}, cwd=cwd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def inside(path: str, folder: Path) -> bool:
    return Path(path).resolve().is_relative_to(folder.resolve())


def test_cmake_install_puts_a_working_package_into_the_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True)
    cache = (Path(BUILD) / "CMakeCache.txt").read_text()
    site = re.search(r"^SEALDEC_PYTHON_INSTALL_DIR:STRING=(.*)$", cache, re.MULTILINE).group(1)
    package = prefix / site / "sealdec"
    assert (package / "py.typed").exists() and (package / "_core.pyi").exists()
    found = probe(sys.executable, {"PYTHONPATH": str(prefix / site)}, tmp_path)
    assert found["parts"] == 3 and inside(found["file"], package)
    assert inside(found["openvdb_module"], package / "_helpers")
    assert inside(found["tetgen_worker"], package / "_helpers")


def test_pip_installs_the_package_offline_without_build_isolation(tmp_path):
    venv = tmp_path / "venv"
    made = subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], capture_output=True,
                          text=True)
    if made.returncode != 0:
        pytest.skip(f"no virtual environment with pip (Debian: python3-venv): {made.stderr.strip()}")
    python = str(venv / "bin" / "python")
    # SEALDEC_BUILD_DIR: the backend packages this build instead of configuring a new one.
    install = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir",
                              SOURCE], env={**os.environ, "SEALDEC_BUILD_DIR": BUILD}, capture_output=True,
                             text=True)
    assert install.returncode == 0, install.stdout + install.stderr
    listed = subprocess.run([python, "-m", "pip", "show", "-f", "sealdec"], capture_output=True, text=True).stdout
    assert "Version: 0.1.0" in listed and "Requires: numpy" in listed
    found = probe(python, {}, tmp_path)
    site = venv / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages" / "sealdec"
    assert found["parts"] == 3 and inside(found["file"], site)
    assert inside(found["openvdb_module"], site / "_helpers") and inside(found["tetgen_worker"], site / "_helpers")
