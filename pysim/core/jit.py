"""Options for compiling CasADi functions with gcc, shared by every CasADi model of the package.

The compiler's intermediate files (C source, object, shared library, uniquely named, removed by
CasADi with the function) go into one folder of the system's temporary directory, never into the
user's working folder.  The compiled objects are also kept in a cache folder (jit_cache()), so that
the next process that builds the same functions links them without compiling (about 1 to 3 CPU s
saved per command)."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

__all__ = ["jit_enabled", "jit_cache", "jit_options", "in_jit_folder"]


def jit_enabled() -> bool:
    """Compile CasADi functions with gcc (set PYSIM_JIT=0 to interpret them instead)."""
    return os.environ.get("PYSIM_JIT", "1") != "0" and shutil.which("gcc") is not None


@lru_cache(maxsize=1)
def _folder() -> str:
    path = os.path.join(tempfile.gettempdir(), f"pysim_jit_{os.getuid()}")
    os.makedirs(path, mode=0o700, exist_ok=True)
    return path


CACHE_VARIABLE = "PYSIM_JIT_CACHE"


def jit_cache() -> Path | None:
    """Where compiled CasADi functions are kept between processes: $PYSIM_JIT_CACHE (``0``: keep
    none), else $XDG_CACHE_HOME/pysim/jit (default ~/.cache/pysim/jit).  The objects are named by
    the SHA-256 of the compiler's version, its flags and the generated C source, so a changed model
    or compiler compiles anew; deleting the folder at any time is safe."""
    text = os.environ.get(CACHE_VARIABLE, "").strip()
    if text == "0":
        return None
    if text:
        return Path(text)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "pysim" / "jit"


@lru_cache(maxsize=None)
def _compiler(cache: Path | None) -> str | None:
    """The compiler command for CasADi's shell compiler: gcc through jitcc.sh (which keeps the
    objects in ``cache``), or None (CasADi's own gcc call) without a cache, sh or sha256sum, or with
    a path that a shell command line would split."""
    script = Path(__file__).with_name("jitcc.sh")
    sh = shutil.which("sh")
    if cache is None or sh is None or shutil.which("sha256sum") is None or not script.is_file():
        return None
    words = (sh, str(script), str(cache), "gcc")
    if any(not w or any(ch.isspace() or ch in "'\"$`\\;&|<>()*?[]#~" for ch in w) for w in words):
        return None
    return " ".join(words)


def jit_options() -> dict:
    """CasADi Function options that JIT-compile the function with gcc -O2 (empty without gcc),
    reusing the objects of earlier processes from jit_cache()."""
    if not jit_enabled():
        return {}
    options = {"flags": ["-O2"], "verbose": False, "directory": _folder()}
    compiler = _compiler(jit_cache())
    if compiler is not None:
        options["compiler"] = compiler
    return {"jit": True, "compiler": "shell", "jit_options": options}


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
