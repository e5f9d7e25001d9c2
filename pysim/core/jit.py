"""Options for compiling CasADi functions with gcc, shared by every CasADi model of the package."""

from __future__ import annotations

import os
import shutil

__all__ = ["jit_enabled", "jit_options"]


def jit_enabled() -> bool:
    """Compile CasADi functions with gcc (set PYSIM_JIT=0 to interpret them instead)."""
    return os.environ.get("PYSIM_JIT", "1") != "0" and shutil.which("gcc") is not None


def jit_options() -> dict:
    """CasADi Function options that JIT-compile the function with gcc -O2 (empty without gcc)."""
    if not jit_enabled():
        return {}
    return {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O2"], "verbose": False}}
