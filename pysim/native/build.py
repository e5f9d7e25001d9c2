"""Compiling the native climb library: ``fmu/src/native.c`` with the FMUs' solver and cart model
layer and their CasADi-generated equations (``pysim.fmi.cart.generate_casadi``), plus the
effective potential of the energy barrier generated from ``pysim.climb.model``.

The library goes into ``<fmu build dir>/native/`` with a fingerprint of everything it is made of
(every C source, the Python sources of the generated code, the compiler flags), so it is rebuilt exactly when something
changed; a fresh checkout builds it on the first native simulation (about 2 s).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

from ..climb import model
from ..core.errors import SimulationError
from ..core.fileio import check_output_dir
from ..core.resources import fmu_build_dir, fmu_sources
from ..fmi import cart
from ..fmi.build import generate_functions, write_variables_header

__all__ = ["C_FILES", "library_path", "ensure_built"]

LIB_NAME = "libpysim_native.so"
C_FILES = ["native.c", "solver.c", "model_common.c", "models/cart/cart.c"]
CFLAGS = ["-O3", "-march=native", "-fno-math-errno", "-std=c99", "-Wall", "-Wextra", "-Wno-unused-parameter", "-fPIC", "-shared"]


def _generate_native(dest: Path) -> Path:
    """native_casadi.c: V, V_c, V_cc of the effective potential (the energy barrier's function) and
    the energy of the mode being integrated, K + U - T (al - th) with the ground spring's energy
    contact * k_v d^2 / 2 (the quantity that cannot rise while T is constant)."""
    f = model.functions()["landscape"]
    land = ca.Function("native_landscape", f.sx_in(), f.call(f.sx_in()), f.name_in(), f.name_out(), cart.CSE)
    S = model.symbols()
    E = S.e
    x = ca.vertcat(S.q, S.qd)
    H = E["kinetic"] + E["U"] - S.torque * (E["al"] - S.q[0])
    energy = ca.Function("native_energy", [x, S.p, S.contact, S.torque], [H], ["x", "p", "contact", "T"], ["H"], cart.CSE)
    return generate_functions(dest, "native_casadi", (land, energy))


def _generate(gen: Path):
    cart.generate_casadi(gen)
    _generate_native(gen)
    write_variables_header(gen, cart.SPEC, cart.SPEC.variables())


# the Python sources the generated C code is made from (equations, parameter defaults, variable
# table, code generation): hashed instead of generating the code, so an up-to-date library costs
# nothing to check (every worker process of a sweep checks it)
_GENERATORS = ["climb/model.py", "climb/params.py", "fmi/cart.py", "fmi/build.py", "native/build.py"]


def _fingerprint(flags: list[str]) -> str:
    src = fmu_sources()
    pkg = Path(__file__).resolve().parents[1]
    h = hashlib.sha256(" ".join(flags + [ca.__version__]).encode())
    for p in sorted(src.rglob("*.[ch]")) + [pkg / g for g in _GENERATORS]:
        h.update(str(p.relative_to(p.parents[1])).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def library_path() -> Path:
    """Where the native shared library is built."""
    return fmu_build_dir() / "native" / LIB_NAME


def build(force: bool = False) -> dict:
    """Generate and compile the library if it is missing or its sources changed."""
    out_dir = fmu_build_dir() / "native"
    check_output_dir(out_dir, "FMU build folder (PYSIM_FMU_DIR)")
    out_dir.mkdir(parents=True, exist_ok=True)
    lib = out_dir / LIB_NAME
    stamp = out_dir / "fingerprint"
    flags = list(CFLAGS)
    fp = _fingerprint(flags)
    if not force and lib.exists() and stamp.exists() and stamp.read_text() == fp:
        return {"library": str(lib), "rebuilt": False}
    with tempfile.TemporaryDirectory(prefix="native_") as tmp:
        gen = Path(tmp)
        _generate(gen)
        if shutil.which("gcc") is None:
            raise SimulationError("gcc is needed to build the native climb library")
        src = fmu_sources()
        part = out_dir / f".{LIB_NAME}.{os.getpid()}"
        cmd = ["gcc", *flags, f"-I{src}", f"-I{gen}", "-o", str(part),
               *(str(src / f) for f in C_FILES), str(gen / "cart_casadi.c"), str(gen / "native_casadi.c"), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise SimulationError(f"gcc failed building the native climb library:\n{proc.stderr.strip()}")
        os.replace(part, lib)              # atomic: a concurrent process sees the old or the new file
        stamp.write_text(fp)
    return {"library": str(lib), "rebuilt": True}


_built: Path | None = None


def ensure_built() -> Path:
    """The library, built first if needed (checked once per process)."""
    global _built
    if _built is None:
        build()
        _built = library_path()
    return _built
