"""Builds the Python package's native module with this tree's CMake project (pip's side of
docs/python.md#installing). The version is the CMake project's.

Environment:
  CAMBENCH_BUILD_DIR   a CMake build folder to build the module in (and reuse: an up-to-date one
                       builds nothing); default: a folder under setuptools' build_temp
  CAMBENCH_CMAKE_ARGS  extra arguments for the configuration, e.g. "-DCAMBENCH_NATIVE=OFF" for a
                       package that other CPUs can load
  CAMBENCH_JOBS        parallel build jobs (default: the CPU count)
"""

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*cambench\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError(f"{ROOT / 'CMakeLists.txt'}: no `project(cambench VERSION ...)` line")
    return match.group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        if shutil.which("cmake") is None:
            raise RuntimeError("cmake is needed to build cambench's native module (bash scripts/setup.sh installs it)")
        build_dir = pathlib.Path(os.environ.get("CAMBENCH_BUILD_DIR") or pathlib.Path(self.build_temp) / "cmake")
        build_dir = build_dir.resolve()
        if not (build_dir / "CMakeCache.txt").exists():
            configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                         f"-DPython3_EXECUTABLE={sys.executable}", "-DCAMBENCH_BUILD_TESTS=OFF",
                         "-DCAMBENCH_BUILD_BENCHMARKS=OFF", "-DCAMBENCH_WITH_MPI=OFF"]
            if shutil.which("ninja"):
                configure += ["-G", "Ninja"]
            configure += shlex.split(os.environ.get("CAMBENCH_CMAKE_ARGS", ""))
            subprocess.run(configure, check=True)
        jobs = os.environ.get("CAMBENCH_JOBS") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "cambench_python_native", "-j", jobs],
                       check=True)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = build_dir / "python" / "cambench" / f"_native{suffix}"
        if not built.exists():
            found = sorted(p.name for p in (build_dir / "python" / "cambench").glob("_native*"))
            raise RuntimeError(f"{build_dir}: no _native{suffix} for this interpreter ({sys.executable}); "
                               f"the folder has {found or 'none'} (configured for another Python?)")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


def setuptools_folders():
    """With CAMBENCH_BUILD_DIR, setuptools' own build and egg-info folders go there too, leaving the
    source tree as it was."""
    if not os.environ.get("CAMBENCH_BUILD_DIR"):
        return {}
    base = pathlib.Path(os.environ["CAMBENCH_BUILD_DIR"]).resolve() / "setuptools"
    base.mkdir(parents=True, exist_ok=True)
    return {"build": {"build_base": str(base)}, "egg_info": {"egg_base": str(base)}}


setup(version=project_version(), ext_modules=[CMakeExtension("cambench._native")], cmdclass={"build_ext": CMakeBuild},
      options=setuptools_folders())
