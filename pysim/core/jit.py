"""Options for compiling CasADi functions with gcc, shared by every CasADi model of the package.

The compiler's intermediate files (C source, object, shared library, uniquely named, removed by
CasADi with the function) go into one folder of the system's temporary directory, never into the
user's working folder."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from functools import lru_cache

__all__ = ["jit_enabled", "jit_options", "in_jit_folder"]


def jit_enabled() -> bool:
    """Compile CasADi functions with gcc (set PYSIM_JIT=0 to interpret them instead)."""
    return os.environ.get("PYSIM_JIT", "1") != "0" and shutil.which("gcc") is not None


@lru_cache(maxsize=1)
def _folder() -> str:
    path = os.path.join(tempfile.gettempdir(), f"pysim_jit_{os.getuid()}")
    os.makedirs(path, mode=0o700, exist_ok=True)
    return path


def jit_options() -> dict:
    """CasADi Function options that JIT-compile the function with gcc -O2 (empty without gcc)."""
    if not jit_enabled():
        return {}
    return {"jit": True, "compiler": "shell",
            "jit_options": {"flags": ["-O2"], "verbose": False, "directory": _folder()}}


@contextmanager
def in_jit_folder():
    """Run a CasADi construction with the JIT folder as working folder: CasADi's integrators write
    one generated C file relative to the working folder whatever the ``directory`` option says."""
    cwd = os.getcwd()
    os.chdir(_folder() if jit_enabled() else cwd)
    try:
        yield
    finally:
        os.chdir(cwd)
