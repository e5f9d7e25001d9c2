"""Compiling the native climb libraries.

* ``libpysim_native.so``, the paper's model: ``fmu/src/native.c`` with the FMUs' solver and cart
  model layer and their CasADi-generated equations (``pysim.fmi.cart.generate_casadi``), plus the
  effective potential of the energy barrier generated from ``pysim.climb.model``;
* ``libpysim_native_drive.so``, the paper's model with a real drive: the same ``native.c`` and cart
  model layer on the driven cart's generated code (``pysim.fmi.drivecart.generate_casadi``, from the
  drive's CasADi expressions of ``pysim.climb.drive``) and its energy with the rotor's;
* ``libpysim_native_free.so``, the free-wheel model: ``fmu/src/native_free.c`` with the same solver,
  the FreeWheelCart FMU's model layer and its generated code (``pysim.fmi.freecart.generate_casadi``:
  the equations and free.rules() as ``freecart_rules``).  A second library because the model layer
  and the solver are sized by each model's own variables.h.

Each library goes into ``<fmu build dir>/native/`` with a fingerprint of everything it is made of
(every C source, the Python sources of the generated code, the compiler flags), so it is rebuilt exactly
when something changed; `make fmu` builds all three, a fresh checkout otherwise on its first native
simulation (2-4 s each; the free-wheel library, with its mode classes, some 12 s).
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

__all__ = ["C_FILES", "FREE_C_FILES", "library_path", "library_flags", "ensure_built", "generate_sources"]

LIB_NAME = "libpysim_native.so"
FREE_LIB_NAME = "libpysim_native_free.so"
DRIVE_LIB_NAME = "libpysim_native_drive.so"
C_FILES = ["native.c", "solver.c", "model_common.c", "models/cart/cart.c"]
FREE_C_FILES = ["native_free.c", "solver.c", "model_common.c", "models/freecart/freecart.c"]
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


def _generate_native_drive(dest: Path) -> Path:
    """native_casadi.c of the driven cart: the effective potential (as the paper's: the rotor's energy
    is kinetic, the barrier the same) and the energy of the mode being integrated with the rotor's
    J_r psi'^2 / 2, for the torque T of the failure proof (Drive.barrier_torque)."""
    from ..climb import drive
    f = model.functions()["landscape"]
    land = ca.Function("native_landscape", f.sx_in(), f.call(f.sx_in()), f.name_in(), f.name_out(), cart.CSE)
    M = drive.c_model()
    S = M["S"]
    E = S.e
    T = ca.SX.sym("T")
    H = E["kinetic"] + E["U"] - T * (E["al"] - S.q[0]) + M["rotor"]
    energy = ca.Function("native_energy", [M["x"], M["p"], S.contact, T], [H], ["x", "p", "contact", "T"], ["H"],
                         cart.CSE)
    return generate_functions(dest, "native_casadi", (land, energy))


def _generate_drive(gen: Path):
    from ..fmi import drivecart
    drivecart.generate_casadi(gen)
    _generate_native_drive(gen)
    write_variables_header(gen, drivecart.SPEC, drivecart.SPEC.variables())


def _generate(gen: Path):
    cart.generate_casadi(gen)
    _generate_native(gen)
    write_variables_header(gen, cart.SPEC, cart.SPEC.variables())


def _generate_free(gen: Path):
    """freecart_casadi.c (the FMU's code) and native_free_casadi.c: the FMU's output E_tyre alone
    (``native_free_tyre``, for the engine's output rows) and the switching functions of the ends of
    a run alone (``native_free_ends``: the rows of free.ENDS of freecart_rules' g, in that order;
    evaluated after every step, far cheaper than all the rules)."""
    from ..climb import free
    from ..fmi import freecart
    freecart.generate_casadi(gen)
    write_variables_header(gen, freecart.SPEC, freecart.SPEC.variables())
    e = freecart.symbolic()
    args, names = [e["x"], e["p"], e["mode"], e["u"]], ["x", "p", "mode", "T"]
    i = [row[0] for row in freecart.OUTPUTS].index("E_tyre")
    tyre = ca.Function("native_free_tyre", args, [e["y"][i]], names, ["E_tyre"], freecart.CSE)
    g = freecart.rules_function(e)(*args)[0]
    ends = ca.vertcat(*[g[free.CONDITIONS.index(kind)] for kind in free.ENDS])
    ends_f = ca.Function("native_free_ends", args, [ca.densify(ends)], names, ["g"], freecart.CSE)
    generate_functions(gen, "native_free_casadi", (tyre, ends_f))
    _generate_mode_classes(gen)


def _generate_mode_classes(gen: Path):
    """native_free_modes_casadi.c (per mode class of freecart.mode_classes(): its right-hand side and
    switching functions) and native_free_modes.c, the table from every integer mode to its class's
    functions (NULL where freecart.class_of gives none: the all-mode functions are taken there).
    Built with NATIVE_MODE_CLASSES, the model layer (models/freecart/freecart.c) takes them."""
    from ..fmi import freecart
    fns = freecart.class_functions()
    generate_functions(gen, "native_free_modes_casadi", [f for pair in fns for f in pair])
    classes = [freecart.class_of(m) for m in range(freecart.N_MODES)]
    rows = [", ".join(str(c) for c in classes[i:i + 32]) for i in range(0, len(classes), 32)]
    lines = ["/* generated by pysim.native.build: integer mode -> its mode class's generated functions */",
             '#include "native_free_modes_casadi.h"', '#include "native_free_modes.h"', "",
             f"static const signed char CLASS[{freecart.N_MODES}] = {{", *(f"    {r}," for r in rows), "};",
             f"static const native_free_fn ODE[{len(fns)}] = {{{', '.join(f.name() for f, _ in fns)}}};",
             f"static const native_free_fn G[{len(fns)}] = {{{', '.join(g.name() for _, g in fns)}}};", "",
             "native_free_fn native_free_mode_ode(int mode) {",
             f"    return mode >= 0 && mode < {freecart.N_MODES} && CLASS[mode] >= 0 ? ODE[(int)CLASS[mode]] : 0;", "}",
             "native_free_fn native_free_mode_g(int mode) {",
             f"    return mode >= 0 && mode < {freecart.N_MODES} && CLASS[mode] >= 0 ? G[(int)CLASS[mode]] : 0;", "}"]
    (gen / "native_free_modes.c").write_text("\n".join(lines) + "\n")
    (gen / "native_free_modes.h").write_text("\n".join([
        "/* generated by pysim.native.build: the mode classes' functions (NULL: none, take the all-mode ones) */",
        "#ifndef NATIVE_FREE_MODES_H", "#define NATIVE_FREE_MODES_H",
        "typedef int (*native_free_fn)(const double **arg, double **res, long long int *iw, double *w, int mem);",
        "native_free_fn native_free_mode_ode(int mode);", "native_free_fn native_free_mode_g(int mode);",
        "#endif"]) + "\n")


# the Python sources the generated C code is made from (equations, parameter defaults, variable
# table, code generation): hashed instead of generating the code, so an up-to-date library costs
# nothing to check (every worker process of a sweep checks it)
_GENERATORS = ["climb/model.py", "climb/params.py", "fmi/cart.py", "fmi/build.py", "native/build.py"]
_DRIVE_GENERATORS = _GENERATORS + ["climb/drive.py", "fmi/drivecart.py"]
_FREE_GENERATORS = ["climb/model.py", "climb/free.py", "climb/params.py", "climb/freesim.py", "fmi/freecart.py",
                    "fmi/build.py", "native/build.py"]

# name: (library file, C sources, generated C sources, generator, Python sources of the generated code)
_LIBRARIES = {
    "paper": (LIB_NAME, C_FILES, ("cart_casadi.c", "native_casadi.c"), _generate, _GENERATORS),
    "drive": (DRIVE_LIB_NAME, C_FILES, ("cart_casadi.c", "native_casadi.c"), _generate_drive, _DRIVE_GENERATORS),
    "free": (FREE_LIB_NAME, FREE_C_FILES, ("freecart_casadi.c", "native_free_casadi.c", "native_free_modes_casadi.c",
                                            "native_free_modes.c"), _generate_free, _FREE_GENERATORS),
}
# what a library is compiled with beyond CFLAGS
_FLAGS = {"free": ["-DNATIVE_MODE_CLASSES"]}


def library_flags(which: str = "paper") -> list[str]:
    """The preprocessor flags a library's sources are compiled with (a build of one's own needs them)."""
    return list(_FLAGS.get(which, []))


def generate_sources(gen: Path, which: str = "paper") -> list[str]:
    """Write a library's generated C code and variables.h into gen; returns the generated C files'
    names (for a build of one's own, e.g. the sanitizer tests')."""
    _, _, generated, generate, _ = _LIBRARIES[which]
    generate(gen)
    return list(generated)


def _fingerprint(flags: list[str], generators: list[str]) -> str:
    src = fmu_sources()
    pkg = Path(__file__).resolve().parents[1]
    h = hashlib.sha256(" ".join(flags + [ca.__version__]).encode())
    for p in sorted(src.rglob("*.[ch]")) + [pkg / g for g in generators]:
        h.update(str(p.relative_to(p.parents[1])).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def library_path(which: str = "paper") -> Path:
    """Where a native shared library is built (``paper``: the paper's model, ``drive``: the paper's model
    with a drive, ``free``: the free-wheel model)."""
    return fmu_build_dir() / "native" / _LIBRARIES[which][0]


def build(force: bool = False, which: str = "paper") -> dict:
    """Generate and compile a library if it is missing or its sources changed."""
    name, c_files, generated, generate, generators = _LIBRARIES[which]
    out_dir = fmu_build_dir() / "native"
    check_output_dir(out_dir, "FMU build folder (PYSIM_FMU_DIR)")
    out_dir.mkdir(parents=True, exist_ok=True)
    lib = out_dir / name
    stamp = out_dir / ("fingerprint" if which == "paper" else f"fingerprint.{which}")
    flags = list(CFLAGS) + library_flags(which)
    fp = _fingerprint(flags, generators)
    if not force and lib.exists() and stamp.exists() and stamp.read_text() == fp:
        return {"library": str(lib), "rebuilt": False}
    with tempfile.TemporaryDirectory(prefix="native_") as tmp:
        gen = Path(tmp)
        generate(gen)
        if shutil.which("gcc") is None:
            raise SimulationError("gcc is needed to build the native climb library")
        src = fmu_sources()
        part = out_dir / f".{name}.{os.getpid()}"
        cmd = ["gcc", *flags, f"-I{src}", f"-I{gen}", "-o", str(part),
               *(str(src / f) for f in c_files), *(str(gen / f) for f in generated), "-lm"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise SimulationError(f"gcc failed building the native climb library {name}:\n{proc.stderr.strip()}")
        os.replace(part, lib)              # atomic: a concurrent process sees the old or the new file
        stamp.write_text(fp)
    return {"library": str(lib), "rebuilt": True}


_built: dict[str, Path] = {}


def ensure_built(which: str = "paper") -> Path:
    """A library (``paper``, ``drive`` or ``free``), built first if needed (checked once per process)."""
    if which not in _built:
        build(which=which)
        _built[which] = library_path(which)
    return _built[which]
