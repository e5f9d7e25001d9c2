"""Modelica backend: the library in ``modelica/WheelGround`` compiled and simulated by rumoca.

The Modelica model is an independent formulation of the cart (acausal components, a closed
kinematic loop, the contact as a state event); nothing here passes it CasADi equations.  What the
two backends share is analysis, not physics:

* the start state: rumoca 0.10 cannot solve the steady-state initial problem of the closed loop,
  so the cart starts at rest at the static equilibrium found by ``simulate.equilibrium`` (the
  Modelica model then has to *stay* at rest during the preload, which the tests check);
* the failure proof: the Modelica model reports its own energy function H = K + U - T (al - th);
  a run is "failed" once H falls below the energy barrier of ``simulate.energy_barrier``, the same
  static property of the parameter set that the CasADi backend uses.

The climb is detected by the model itself (a ``when`` clause terminates the run at th = 90 deg).
"""

from __future__ import annotations

import hashlib
import math
import re
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..core.errors import InputError, SimulationError
from ..core.resources import modelica_root
from ..climb.inputs import TorqueInput
from ..climb.result import ClimbResult
from ..climb.sampled import horizons, sampled_result
from ..climb.domain import check_case, check_start
from ..climb.simulate import equilibrium
from ..climb.params import CartParams

__all__ = ["LIBRARY_ROOT", "PACKAGE", "RUMOCA_PIN", "rumoca_module", "CART_MODELS", "DEFAULT_RTOL", "DEFAULT_DT_OUT",
           "available", "ModelicaClass", "library_classes", "examples", "experiment", "reference_path",
           "load", "diagnostics", "run", "cart_parameters", "simulate", "MODELICA_COLUMNS",
           "REFERENCE_ROOT", "reference_dir", "REFERENCE_STEP", "REFERENCE_RTOL",
           "reference_variables", "simulate_example", "write_reference", "read_reference",
           "compare_reference", "check_library", "modification", "DRIVE_MODELS", "DRIVE_KEYS", "DRIVE_COLUMNS",
           "drive_modifiers"]

LIBRARY_ROOT = modelica_root()
PACKAGE = "WheelGround"
RUMOCA_PIN = "rumoca==0.10.2"
CART_MODELS = {"step": f"{PACKAGE}.Vehicles.StepClimbingCartStep",
               "ramp": f"{PACKAGE}.Vehicles.StepClimbingCartRamp"}
DEFAULT_RTOL = 1e-8
DEFAULT_DT_OUT = 1e-3      # s


def rumoca_module():
    """The rumoca module (an InputError naming its pin where it does not import)."""
    try:
        import rumoca
    except ImportError:
        raise InputError(f"the Modelica backend needs rumoca ({RUMOCA_PIN}, in requirements.txt)") from None
    return rumoca


def available() -> bool:
    """True if rumoca can be imported."""
    try:
        rumoca_module()
        return True
    except InputError:
        return False


# ----------------------------------------------------------------------------------------------
# The library's classes
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModelicaClass:
    name: str            # fully qualified
    kind: str            # model, package, connector, ...
    partial: bool
    path: Path
    has_experiment: bool


_EXPERIMENT = re.compile(r"\bexperiment\s*\(\s*\w+\s*=")
_HEAD = re.compile(r"^\s*(partial\s+)?(model|package|connector|record|block|type|function|class)\s+(\w+)", re.M)


def library_classes(root: Path = LIBRARY_ROOT) -> list[ModelicaClass]:
    """Every class stored in its own file of the library (one class per file, as package.order)."""
    out = []
    for path in sorted((root / PACKAGE).rglob("*.mo")):
        text = path.read_text()
        m = _HEAD.search(text)
        if not m:
            raise SimulationError(f"{path}: no class definition found")
        rel = path.relative_to(root).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "package":
            parts = parts[:-1]
        out.append(ModelicaClass(".".join(parts), m.group(2), bool(m.group(1)), path,
                                 bool(_EXPERIMENT.search(text))))
    return out


def examples(root: Path = LIBRARY_ROOT) -> list[ModelicaClass]:
    """The library's classes with an experiment annotation (the examples)."""
    return [c for c in library_classes(root) if c.name.startswith(f"{PACKAGE}.Examples.") and c.kind == "model"]


def experiment(cls: ModelicaClass) -> dict:
    """StartTime, StopTime, Interval and Tolerance of an example's experiment annotation."""
    text = cls.path.read_text()
    m = re.search(r"\bexperiment\s*\(\s*(\w+\s*=[^)]*)\)", text)
    if not m:
        raise SimulationError(f"{cls.name} has no experiment annotation")
    out = {}
    for key, val in re.findall(r"(\w+)\s*=\s*([-+0-9.eE]+)", m.group(1)):
        out[key] = float(val)
    return out


REFERENCE_ROOT = LIBRARY_ROOT / PACKAGE / "Resources" / "Reference"


def reference_dir(cls: ModelicaClass) -> Path:
    """Resources/Reference/<Package>/<path>/<Model>/ of an example (the layout Modelica libraries use)."""
    return REFERENCE_ROOT.joinpath(*cls.name.split("."))


def reference_path(cls: ModelicaClass) -> Path:
    """The reference trajectory stored for an example (Resources/Reference/.../reference.csv)."""
    return reference_dir(cls) / "reference.csv"


@lru_cache(maxsize=None)
def _session():
    rm = rumoca_module()
    return rm.Session(roots=[str(LIBRARY_ROOT)])


# What the rumoca path would set on top of the library's defaults: nothing.  The examples are
# simulated exactly as a user gets them: the cart's default steadyStart = false starts at rest at
# (th_start, c_start), the equilibrium each example sets (steadyStart = true asks for the
# steady-state initial problem of the closed loop, which rumoca 0.10 does not solve).
RUMOCA_MODIFIERS: tuple = ()
GROUND_LAWS = ("penetration", "clipped")


@lru_cache(maxsize=None)
def load(name: str, modifiers: tuple = ()):
    """Compile one class of the library with rumoca (cached), with RUMOCA_MODIFIERS and the given
    (name, value) modifiers on the parameters the class has (a wrapper model that extends it)."""
    rm = rumoca_module()
    try:
        model = _session().load(str(LIBRARY_ROOT / PACKAGE / "package.mo"), model=name)
        mods = [(k, v) for k, v in RUMOCA_MODIFIERS + tuple(modifiers) if k in model.parameters]
        if mods:
            # one class name per set of modifiers (a motor's values, a ground law)
            wrapper = f"RumocaPath_{name.replace('.', '_')}_{hashlib.sha256(repr(mods).encode()).hexdigest()[:8]}"
            source = f"model {wrapper}\n  extends {name}({modification(mods)});\nend {wrapper};\n"
            model = _session().loads(source, model=wrapper, filename=f"{wrapper}.mo")
        return model
    except rm.RumocaError as exc:
        diags = [d.message.strip().splitlines()[0] for d in getattr(exc, "diagnostics", [])[:3]]
        raise SimulationError(f"rumoca could not compile {name}: {str(exc).splitlines()[0]}"
                              + (f" ({'; '.join(diags)})" if diags else "")) from None


def modification(mods) -> str:
    """The Modelica class modification of (name, value) pairs whose names may be dotted:
    ``[("drive.R", 0.3), ("drive.N", 12), ("h", 0.016)]`` -> ``drive(R = 0.3, N = 12), h = 0.016``
    (rumoca takes the nested form only)."""
    groups: dict[str, list] = {}
    for key, value in mods:
        head, _, rest = key.partition(".")
        groups.setdefault(head, []).append((rest, value))
    parts = []
    for head, items in groups.items():
        nested = [(k, v) for k, v in items if k]
        own = [v for k, v in items if not k]
        if nested and own:
            raise SimulationError(f"modifier {head!r} is given a value and modifications")
        parts.append(f"{head}({modification(nested)})" if nested else f"{head} = {own[-1]}")
    return ", ".join(parts)


def diagnostics(cls: ModelicaClass) -> list:
    """rumoca's diagnostics for one file (errors and warnings)."""
    return list(rumoca_module().validate(str(cls.path)))


def run(name: str, t_end: float, *, params: dict | None = None, dt: float = DEFAULT_DT_OUT,
        rtol: float = DEFAULT_RTOL, atol: float | None = None, modifiers: tuple = ()):
    """Simulate a library model from 0 to t_end; returns rumoca's Result."""
    rm = rumoca_module()
    model = load(name, tuple(modifiers))
    cfg = rm.SimConfig(rtol=rtol, atol=rtol * 1e-2 if atol is None else atol)
    try:
        return model.simulate(t=(0.0, float(t_end)), dt=dt, config=cfg, params=dict(params or {}))
    except rm.RumocaError as exc:
        raise SimulationError(f"rumoca failed to simulate {name}: {str(exc).splitlines()[0]}") from None


# ----------------------------------------------------------------------------------------------
# The step-climbing cart
# ----------------------------------------------------------------------------------------------
def cart_parameters(params: CartParams, h: float, tin: TorqueInput, T_rest: float | None = None) -> dict[str, float]:
    """Values of the Modelica cart's top-level parameters for a pysim parameter set and input
    (``T_rest``: the torque that holds the start equilibrium, N m; default the input's T0)."""
    q0, _ = equilibrium(params, h, tin.T0 if T_rest is None else T_rest)
    out = {"m": params.m, "I": params.I, "b": params.b, "r": params.r, "c_x": params.c_x,
           "c_y": params.c_y, "g": params.g, "K": params.K, "k_v": params.k_v, "k_d": params.k_d,
           "k_dv": params.k_dv, "h": h, "T0": tin.T0, "t_on": tin.t_on,
           "th_start": float(q0[0]), "c_start": float(q0[1])}
    if tin.kind == "step":
        out["T1"] = tin.T1
    else:
        out["T_max"] = tin.T1
        out["rate"] = tin.rate
    return out


# ----------------------------------------------------------------------------------------------
# The cart with a real drive: a motor file's values as modifiers of the library's driven carts
# ----------------------------------------------------------------------------------------------
# the driven cart of each driver input (pysim.climb.drive.INPUTS); the command is a step in both
DRIVE_MODELS = {"torque": f"{PACKAGE}.Vehicles.StepClimbingCartDrive",
                "voltage": f"{PACKAGE}.Vehicles.StepClimbingCartVoltage"}
# the motor file's keys each cart takes (pysim.climb.drive.MOTOR_SPECS): StepClimbingCartDrive's
# Drives.DriveTrain takes them all; StepClimbingCartVoltage neglects L and its voltage driver has no
# current limit (as the Python drive with a voltage input)
DRIVE_KEYS = {"torque": ("R", "L", "k", "J_m", "I0", "N", "eta", "J_g", "V_s", "I_max"),
              "voltage": ("R", "k", "I0", "J_m", "N", "eta", "J_g", "V_s")}
# Modelica variable of each drive series (pysim.climb.drive.DRIVE_SERIES_UNITS) in each cart; the
# voltage cart integrates no energies (their series are NaN, their summary values null)
DRIVE_COLUMNS = {
    "torque": {"drive_command": "command.y", "current": "drive.i", "voltage": "drive.driver.v",
               "motor_speed": "drive.w_m", "motor_torque": "drive.T_m", "wheel_torque": "drive.gear.tau_b",
               "saturated": "drive.saturated", "E_electric": "drive.E_electric", "E_copper": "drive.E_copper",
               "E_gear": "drive.E_gear", "E_friction": "drive.E_friction", "t_saturated": "drive.t_saturated",
               "E_rotor": "drive.inertia.E_kin"},
    "voltage": {"drive_command": "command.y", "current": "motor.i", "voltage": "driver.v", "motor_speed": "motor.w",
                "motor_torque": "motor.T_m", "wheel_torque": "gear.tau_b", "saturated": "driver.saturated",
                "E_rotor": "inertia.E_kin"},
}
ENERGY_SERIES = ("E_electric", "E_copper", "E_gear", "E_friction", "t_saturated")   # integrals, from the torque step


def drive_modifiers(drive) -> tuple:
    """The (name, value) modifiers that put a motor file's values (``drive.motor``, SI units) into the
    driven cart of ``DRIVE_MODELS[drive.input]``; an unlimited supply or current (inf) is 1e300.  The
    voltage cart neglects the inductance: an inductive drive with a voltage input is refused."""
    from ..climb.drive import C_UNLIMITED
    m = drive.motor

    def num(x: float) -> str:
        return repr(float(x) if math.isfinite(x) else C_UNLIMITED)
    if drive.input == "torque":
        return (tuple((f"drive.{k}", num(getattr(m, k))) for k in DRIVE_KEYS["torque"])
                + (("drive.useInductance", "true" if drive.inductive else "false"),))
    if drive.inductive:
        raise InputError(f"the Modelica voltage-driven cart neglects the inductance (L = {m.L:g} H of {m.name}): "
                         "add --neglect-inductance")
    return tuple((k, num(getattr(m, k))) for k in DRIVE_KEYS["voltage"])


def _drive_model(drive) -> tuple[str, tuple]:
    """The driven cart's class and its drive modifiers, every one checked to exist in the class."""
    name = DRIVE_MODELS[drive.input]
    mods = drive_modifiers(drive)
    known = load(name).parameters
    missing = [k for k, _ in mods if k not in known]
    if missing:
        raise SimulationError(f"{name} has no parameter {', '.join(missing)}")
    return name, mods


def _drive_result(res: ClimbResult, drive, cols: dict) -> ClimbResult:
    """The run's result with the drive's series and summary (``Drive.summary``: the keys of the other
    backends), from the Modelica model's own variables; where the cart integrates no energies (the
    voltage cart) the energies, time_saturated and energy_balance_error are None and their series NaN.
    As on the other backends the energies count from the torque step t_on (the Modelica integrals
    start at t = 0 and hold the preload's copper loss before it)."""
    import dataclasses
    tin, t = res.torque_input, res.t
    n = t.size
    c = {k: np.asarray(v)[:n] for k, v in cols.items()}

    def since(x):
        return np.where(t >= tin.t_on, x - np.interp(tin.t_on, t, x), 0.0)
    series = {k: c[k] for k in ("drive_command", "current", "voltage", "motor_speed", "motor_torque",
                                "wheel_torque", "saturated")}
    series.update({k: since(c[k]) if k in c else np.full(n, math.nan) for k in ENERGY_SERIES},
                  E_tyre=since(c["E_dissipated"]))
    stored = None
    if "E_electric" in c:           # K + U of the cart, the rotor, the inductance's magnetic energy
        cart = c["body.E_kin"] + c["body.E_pot"] + c["tyre.E_spring"] + c["ground.E_spring"]
        magnetic = 0.5 * drive.motor.L * c["current"] ** 2 if drive.inductive else np.zeros(n)
        stored = since(cart) + since(c["E_rotor"]) + since(magnetic)
    return dataclasses.replace(res, series_overrides={**res.series_overrides, **series},
                               stats={**res.stats, "drive": drive.summary(res, series, stored, float(c["E_rotor"][-1]))})


def _column(result, name: str) -> np.ndarray:
    return np.asarray(result[name], dtype=float)


def simulate(params: CartParams, h: float, torque_input: TorqueInput, *, t_max: float | None = None,
             rtol: float = DEFAULT_RTOL, dt: float = DEFAULT_DT_OUT, stop_at_failure: bool = True,
             ground_law: str = "penetration", drive=None) -> ClimbResult:
    """Simulate the climb with the Modelica model; returns a ``ClimbResult``.

    Runs to t_const + 1 s, + 3 s and t_max until there is a verdict (a run is cheap and rumoca has
    no continuation).  A proven failure ends the result there unless ``stop_at_failure=False``
    (then the run goes on to ``t_max``, as ``simulate.simulate`` does with that flag).
    ``ground_law``: the cart's ``groundLaw``, penetration (the paper's, default) or clipped.

    ``drive`` (a ``pysim.climb.drive.Drive``): the library's driven cart (``DRIVE_MODELS``: the
    torque command through ``Drives.DriveTrain``, or the voltage) with the motor file's values as
    modifiers (``drive_modifiers``, one compiled class per motor); the torque input is the driver's
    command (N m, or V), a step.  The result's torque is the one acting between wheel and cart, its
    ``stats["drive"]`` the summary of the other backends (``Drive.summary``) from the model's variables."""
    tin = torque_input
    h = check_case(params, h, tin if drive is None else drive.stall_view(tin))
    T_rest = None if drive is None else drive.rest_torque(tin.T0)
    check_start(params, h, equilibrium(params, h, tin.T0 if T_rest is None else T_rest)[0])
    if tin.kind not in CART_MODELS:
        raise InputError("the Modelica backend takes step and ramp inputs only (no Python callables)")
    if drive is not None and tin.kind != "step":
        raise InputError(f"the Modelica driven carts ({', '.join(DRIVE_MODELS.values())}) take a step command, "
                         f"not a {tin.kind}: run ramps with a motor on the casadi or native backend")
    if tin.kind == "ramp" and tin.T1 < tin.T0:
        raise InputError(f"the Modelica ramp needs a cap T = {tin.T1} N m not below the preload T0 = {tin.T0} N m")
    if ground_law not in GROUND_LAWS:
        raise InputError(f"unknown ground law {ground_law!r} (one of {', '.join(GROUND_LAWS)})")
    wall0 = time.perf_counter()
    t_max = tin.horizon(t_max)
    modifiers = (("groundLaw", f"{PACKAGE}.Types.GroundLaw.{ground_law}"),)
    values = cart_parameters(params, h, tin, T_rest)
    if drive is None:
        name, names = CART_MODELS[tin.kind], MODELICA_COLUMNS
    else:
        name, motor = _drive_model(drive)
        modifiers += motor
        names = MODELICA_COLUMNS + tuple(DRIVE_COLUMNS[drive.input].values())
        if drive.input == "voltage":       # the voltage cart: the preload T0 stays a torque, V0 its stall voltage
            del values["T1"]
            values.update(T0=params.T0, V0=tin.T0, V1=tin.T1)
    for runs, horizon in enumerate(horizons(tin, t_max, stop_at_failure), start=1):
        result = run(name, horizon, params=values, dt=dt, rtol=rtol, modifiers=modifiers)
        t = np.asarray(result.time, dtype=float)
        c = {col: _column(result, col) for col in names}
        d = {} if drive is None else {k: c[v] for k, v in DRIVE_COLUMNS[drive.input].items()}
        # the energy function of the failure proof: with a drive the rotor's kinetic energy too
        H = c["H"] + (d["E_rotor"] if drive is not None else 0.0)
        cols = {"th": c["th"], "c": c["c"], "th_dot": c["th_dot"], "c_dot": c["c_dot"], "d": c["d"],
                "contact": c["ground.contact"], "al": c["al"], "H": H, "torque": c["T"], "H_torque": c["T"],
                "W_torque": c["W_torque"], "E_dissipated": c["E_dissipated"]}
        F_T = c["T"] / c["tyre.slide.s"]          # tangential corner force T / R
        series = {
            "t": t, "th": c["th"], "al": c["al"], "c": c["c"], "th_dot": c["th_dot"], "al_dot": c["body.w"],
            "c_dot": c["c_dot"], "d": c["d"], "F_ground": c["ground.F_ground"], "F_N": c["tyre.F_N"],
            "F_T": F_T, "mu_c": F_T / c["tyre.F_N"], "F_ground_vert": c["ground.F_ground"],
            "F_N_vert": c["tyre.F_N"] * np.sin(c["th"]), "F_T_vert": -F_T * np.cos(c["th"]),
            "E_kin": c["body.E_kin"], "E_corner": c["tyre.E_spring"], "E_ground": c["ground.E_spring"],
            "E_gravity": c["body.E_pot"] - c["body.E_pot"][0], "W_torque": c["W_torque"],
            "E_dissipated": c["E_dissipated"], "torque": c["T"], "contact": c["ground.contact"],
        }
        stats = {"rumoca_runs": runs, "output_points": int(t.size),
                 "rumoca_seconds": float((result.metrics or {}).get("simulate_seconds") or math.nan),
                 "wall_s": time.perf_counter() - wall0, "rtol": rtol, "model": name,
                 "rumoca": rumoca_module().version(), "termination": result.termination}
        res = sampled_result(params, h, tin, "modelica", t, cols, stop_at_failure=stop_at_failure,
                             series=series, stats=stats, drive=drive)
        if res.verdict != "undecided":
            break
    if drive is not None:
        res = _drive_result(res, drive, {**c, **d})
    return res


# the Modelica variables the result is made of
MODELICA_COLUMNS = ("th", "c", "th_dot", "c_dot", "al", "d", "H", "T", "W_torque", "E_dissipated", "tyre.F_N",
                    "tyre.slide.s", "ground.F_ground", "ground.contact", "body.w", "body.E_kin", "body.E_pot",
                    "tyre.E_spring", "ground.E_spring")


# ----------------------------------------------------------------------------------------------
# Examples as regression cases: reference trajectories beside each example
# ----------------------------------------------------------------------------------------------
REFERENCE_STEP = 0.02       # s, sampling of the stored reference trajectories
REFERENCE_RTOL = 1e-5       # deviation allowed, relative to the variable's range (or magnitude if larger)


def reference_variables(cls: ModelicaClass) -> list[str]:
    """The compared variables of an example: comparisonSignals.txt beside its reference, one a line
    (``time`` first, as BuildingsPy's layout has it; blank lines and ``//`` comments ignored)."""
    path = reference_dir(cls) / "comparisonSignals.txt"
    if not path.exists():
        raise SimulationError(f"{cls.name}: no {path.relative_to(LIBRARY_ROOT)}")
    names = [ln.split("//")[0].strip() for ln in path.read_text().splitlines()]
    names = [n for n in names if n]
    if not names or names[0] != "time":
        raise SimulationError(f"{path}: the first signal must be time")
    return names[1:]


def simulate_example(cls: ModelicaClass) -> tuple[np.ndarray, dict[str, np.ndarray], str | None]:
    """Run an example as its experiment annotation says; returns (t, columns, termination)."""
    ex = experiment(cls)
    res = run(cls.name, ex["StopTime"], dt=ex.get("Interval", DEFAULT_DT_OUT), rtol=ex.get("Tolerance", DEFAULT_RTOL))
    t = np.asarray(res.time, dtype=float)
    return t, {k: _column(res, k) for k in reference_variables(cls)}, res.termination


def _sample(t: np.ndarray, cols: dict, step: float) -> tuple[np.ndarray, dict]:
    ts = np.arange(t[0], t[-1], step)
    ts = np.append(ts, t[-1]) if t[-1] - ts[-1] > 1e-9 else ts
    return ts, {k: np.interp(ts, t, v) for k, v in cols.items()}


def write_reference(cls: ModelicaClass) -> Path:
    """Simulate an example and store its sampled trajectory as reference.csv (atomically)."""
    from ..core.fileio import write_csv
    t, cols, _ = simulate_example(cls)
    ts, sampled = _sample(t, cols, REFERENCE_STEP)
    path = reference_path(cls)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_csv(path, ["time"] + list(sampled), zip(ts, *sampled.values()), fmt="{:.9g}")
    return path


def read_reference(cls: ModelicaClass) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """An example's stored reference trajectory: times (s) and columns."""
    path = reference_path(cls)
    if not path.exists():
        raise SimulationError(f"{cls.name}: no reference trajectory {path.name} (pysim modelica references)")
    data = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    names = list(data.dtype.names)
    return np.asarray(data[names[0]]), {k: np.asarray(data[k]) for k in names[1:]}


def compare_reference(cls: ModelicaClass) -> dict:
    """Deviation of a fresh simulation from the stored reference, relative to each variable's range."""
    t_ref, ref = read_reference(cls)
    t, cols, _ = simulate_example(cls)
    out = {"example": cls.name, "t_end": float(t[-1]), "t_end_ref": float(t_ref[-1]), "deviation": {}}
    if abs(t[-1] - t_ref[-1]) > 1e-6:
        out["ok"] = False
        return out
    for k, v_ref in ref.items():
        if k not in cols:
            out["deviation"][k] = math.inf
            continue
        scale = max(float(np.ptp(v_ref)), float(np.max(np.abs(v_ref))), 1e-12)
        out["deviation"][k] = float(np.max(np.abs(np.interp(t_ref, t, cols[k]) - v_ref)) / scale)
    out["ok"] = all(d <= REFERENCE_RTOL for d in out["deviation"].values())
    return out


def check_library() -> dict:
    """Compile every class (no error diagnostics), check every example is balanced and still matches
    its reference trajectory.  Returns a report with ``ok``."""
    classes = library_classes()
    report = {"rumoca": rumoca_module().version(), "classes": [], "examples": []}
    for cls in classes:
        errors = [d.message.strip().splitlines()[0] for d in diagnostics(cls) if d.level == "error"]
        entry = {"class": cls.name, "kind": cls.kind, "errors": errors}
        if cls.kind == "model" and not cls.partial and not errors:
            try:
                st = load(cls.name).structure()
                entry.update(balanced=bool(st.is_balanced), equations=int(st.n_equations),
                             unknowns=int(st.n_unknowns))
            except SimulationError as exc:
                entry["errors"].append(str(exc))
        report["classes"].append(entry)
    for cls in examples():
        report["examples"].append(compare_reference(cls))
    report["ok"] = (all(not c["errors"] and c.get("balanced", True) for c in report["classes"])
                    and all(e["ok"] for e in report["examples"]))
    return report
