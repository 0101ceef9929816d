"""Where the project's shared libraries and programs are: the CMake build directory.

TRK_BUILD_DIR names it (the Makefile sets it); the default is <repo>/build.  Every binding
loads the real library from there, so the tools always run the code that was just built.
"""
from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def build_dir() -> Path:
    """The build directory: $TRK_BUILD_DIR, else <repo>/build."""
    env = os.environ.get("TRK_BUILD_DIR")
    return Path(env).resolve() if env else REPO / "build"


def artefact(*parts: str) -> Path:
    """Path of a file inside the build directory."""
    return build_dir().joinpath(*parts)


class MissingBuild(RuntimeError):
    """A library or program the tool needs has not been built."""


def need(path: Path, what: str) -> Path:
    """path, or MissingBuild with a message saying what to build."""
    if not path.exists():
        raise MissingBuild(
            f"{what} not found at {path} (build it with `cmake -S {REPO} -B {build_dir()} -G Ninja"
            f" && cmake --build {build_dir()}`, or point TRK_BUILD_DIR at a build directory)")
    return path


def load_library(cdef: str, *parts: str):
    """(cffi.FFI, library) of the shared library at artefact(*parts), declared by cdef (ABI
    mode: the caller checks the struct sizes the library reports)."""
    import cffi
    ffi = cffi.FFI()
    ffi.cdef(cdef)
    return ffi, ffi.dlopen(str(need(artefact(*parts), parts[-1])))
