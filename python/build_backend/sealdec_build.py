"""A PEP 517 build backend that builds the Python module with the project's own CMake.

Debian bookworm packages no CMake-driven backend (scikit-build-core is not in it), and the
module is built by CMakeLists.txt anyway (python/CMakeLists.txt), so this backend only runs
CMake and packs what `cmake --install --component python` puts out into a wheel. It needs
nothing beyond the standard library, so that

    python3 -m pip install --no-build-isolation .

works offline, with the build dependencies from Debian's packages (tools/setup-deps).

Environment:
  SEALDEC_BUILD_DIR  package this build folder as it is built (cmake --install of its
                     python component) instead of building one; it must be for the
                     interpreter pip runs.
  CMAKE_ARGS         extra arguments for the configure step (e.g. a compiler launcher).
  CMAKE_BUILD_PARALLEL_LEVEL  build jobs (default: the cores).
By default the build folder is build-wheel-<python tag> in the source tree, kept between runs.
"""

from __future__ import annotations

import base64
import hashlib
import io
import os
import re
import shlex
import subprocess
import sys
import sysconfig
import tempfile
import zipfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]
NAME = "sealdec"
SUMMARY = "Split a closed triangle mesh into closed parts along its concave features"


def _version() -> str:
    text = (SOURCE / "CMakeLists.txt").read_text()
    match = re.search(r"project\(sealdec\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt names no project version")
    return match.group(1)


def _tag() -> str:
    python = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = python + getattr(sys, "abiflags", "")
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{python}-{abi}-{platform}"


def _metadata() -> str:
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {_version()}\nSummary: {SUMMARY}\n"
            "License: see LICENSE\nRequires-Python: >=3.8\nRequires-Dist: numpy\n"
            "Provides-Extra: distributed\nRequires-Dist: distributed; extra == \"distributed\"\n")


def _run(*command: str) -> None:
    print("sealdec_build:", " ".join(shlex.quote(c) for c in command), flush=True)
    subprocess.run(command, check=True)


def _cached(build: Path, variable: str) -> str | None:
    cache = build / "CMakeCache.txt"
    if not cache.exists():
        return None
    match = re.search(rf"^{variable}:[A-Z]+=(.*)$", cache.read_text(), re.MULTILINE)
    return match.group(1) if match else None


def _build_folder() -> Path:
    given = os.environ.get("SEALDEC_BUILD_DIR")
    if given:
        build = Path(given).resolve()
        python = _cached(build, "Python3_EXECUTABLE")
        if python is None:
            raise RuntimeError(f"SEALDEC_BUILD_DIR={given} is not a configured sealdec build with the Python module")
        if os.path.realpath(python) != os.path.realpath(sys.executable):
            raise RuntimeError(f"SEALDEC_BUILD_DIR={given} builds the module for {python}, but pip runs "
                               f"{sys.executable}; configure it with -DPython3_EXECUTABLE={sys.executable}")
        return build
    build = SOURCE / f"build-wheel-{_tag().split('-')[0]}"
    _run("cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
         f"-DPython3_EXECUTABLE={sys.executable}", "-DSEALDEC_PYTHON=ON", "-DSEALDEC_BUILD_TESTS=OFF",
         "-DSEALDEC_BUILD_TOOLS=OFF", *shlex.split(os.environ.get("CMAKE_ARGS", "")))
    return build


def _record_line(path: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{path},sha256={digest},{len(data)}"


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    build = _build_folder()
    if not os.environ.get("SEALDEC_BUILD_DIR"):
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        _run("cmake", "--build", str(build), "--target", "sealdec_python", "-j", jobs)
    with tempfile.TemporaryDirectory() as staging:
        _run("cmake", "--install", str(build), "--component", "python", "--prefix", staging)
        found = sorted(Path(staging).rglob("sealdec/__init__.py"))
        if not found:
            raise RuntimeError("cmake --install --component python installed no sealdec package")
        package = found[0].parent
        tag = _tag()
        dist_info = f"{NAME}-{_version()}.dist-info"
        wheel = Path(wheel_directory) / f"{NAME}-{_version()}-{tag}.whl"
        records = []
        with zipfile.ZipFile(wheel, "w", zipfile.ZIP_DEFLATED) as z:
            for file in sorted(p for p in package.rglob("*") if p.is_file() and "__pycache__" not in p.parts):
                name = f"{NAME}/{file.relative_to(package).as_posix()}"
                data = file.read_bytes()
                info = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
                info.external_attr = (file.stat().st_mode & 0o777 | 0o100000) << 16  # keeps sealdec-tetgen runnable
                info.compress_type = zipfile.ZIP_DEFLATED
                z.writestr(info, data)
                records.append(_record_line(name, data))
            meta = {
                "METADATA": _metadata(),
                "WHEEL": f"Wheel-Version: 1.0\nGenerator: sealdec_build\nRoot-Is-Purelib: false\nTag: {tag}\n",
                "top_level.txt": f"{NAME}\n",
            }
            if (SOURCE / "LICENSE").exists():
                meta["LICENSE"] = (SOURCE / "LICENSE").read_text()
            for name, text in meta.items():
                data = text.encode()
                z.writestr(f"{dist_info}/{name}", data)
                records.append(_record_line(f"{dist_info}/{name}", data))
            records.append(f"{dist_info}/RECORD,,")
            z.writestr(f"{dist_info}/RECORD", "\n".join(records) + "\n")
    return wheel.name


def get_requires_for_build_wheel(config_settings=None):
    return []  # cmake, a compiler and the libraries come from Debian's packages


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = Path(metadata_directory) / f"{NAME}-{_version()}.dist-info"
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata())
    return dist_info.name


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_sdist(sdist_directory, config_settings=None):
    """The tracked files of the source tree (git ls-files), as NAME-VERSION.tar.gz."""
    import tarfile

    files = subprocess.run(["git", "-C", str(SOURCE), "ls-files", "-z"], check=True, capture_output=True).stdout
    base = f"{NAME}-{_version()}"
    target = Path(sdist_directory) / f"{base}.tar.gz"
    with tarfile.open(target, "w:gz") as tar:
        for name in filter(None, files.decode().split("\0")):
            tar.add(SOURCE / name, arcname=f"{base}/{name}", recursive=False)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode()
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    return target.name


if __name__ == "__main__":  # a wheel without pip: python3 python/build_backend/sealdec_build.py DIR
    out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    out.mkdir(parents=True, exist_ok=True)
    print(build_wheel(str(out)))
