"""Drive the cart's FMUs with fmpy: the ``fmu-me`` and ``fmu-cs`` backends and a co-simulation master.

* ``fmu-cs``: a Python master on fmpy's low-level API steps the Co-Simulation interface at a fixed
  communication step (1 ms); the FMU's embedded Dormand-Prince solver handles the contact switches
  inside each step.  The input is held over each step at its value at the step's midpoint.
* ``fmu-me``: ``fmpy.simulate_fmu`` integrates the Model Exchange interface with its CVODE, with
  the contact switches located through the FMU's event indicator; the input is given as a table.
  fmpy 0.3 applies a continuous input only at its output points, so a ramp reaches CVODE as a
  staircase of 1 ms steps (slow: every stair restarts the step-size control); a step input is an
  input event and exact.

Both return ``simulate.ClimbResult`` through ``simulate.sampled_result``: the same verdicts (top at
th = 90 deg; failure proven by the energy barrier applied to the FMU's own output H).
"""

from __future__ import annotations

import atexit
import math
import shutil
import tempfile
import time
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import fmubuild
from .errors import InputError, SimulationError
from .inputs import TorqueInput
from .params import CartParams

DEFAULT_RTOL = 1e-8
DEFAULT_DT = 1e-3             # s, communication step (CS) and output interval (ME)
FMU_PARAMS = ("m", "I", "b", "r", "c_x", "c_y", "k_c", "k_v", "k_d", "k_dv", "g")
OUTPUT_NAMES = ("th", "c", "th_dot", "c_dot", "al", "d", "F_ground", "F_N", "F_T", "mu_c", "x_F", "y_F", "H")


@lru_cache(maxsize=4)
def _unpacked(path: str, mtime: float):
    """Model description and extraction folder of one FMU file (cached per file version)."""
    from fmpy import extract, read_model_description
    md = read_model_description(path)
    folder = tempfile.mkdtemp(prefix="pysim_fmu_")
    atexit.register(shutil.rmtree, folder, True)
    extract(path, unzipdir=folder)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return md, folder, vr


def fmu_file(version: str = "3", model_key: str = "cart") -> str:
    if version not in ("2", "3"):
        raise InputError(f"unknown FMI version {version!r} (2, 3)")
    fmubuild.ensure_built()
    return str(fmubuild.fmu_path(version, model_key=model_key))


def parameter_values(params: CartParams, h: float) -> dict[str, float]:
    return {**{k: float(getattr(params, k)) for k in FMU_PARAMS}, "h": float(h)}


class CoSimFMU:
    """A Co-Simulation instance of one of the project's FMUs (FMI 3.0 or 2.0) on fmpy's low-level
    API: parameters and start inputs set, initialised; then step() and get()."""

    def __init__(self, model_key: str, values: dict[str, float], *, version: str = "3",
                 rtol: float = DEFAULT_RTOL, t0: float = 0.0):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        path = fmu_file(version, model_key)
        md, folder, self.vr = _unpacked(path, Path(path).stat().st_mtime)
        self.version = version
        self.messages: list[str] = []
        kw = dict(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=model_key)
        self.fmu = (FMU3Slave if version == "3" else FMU2Slave)(**kw)
        if version == "3":
            self.fmu.instantiate(logMessage=self._log3)
            self.fmu.enterInitializationMode(tolerance=rtol, startTime=t0)
        else:
            self.fmu.instantiate(callbacks=None)
            self.fmu.setupExperiment(tolerance=rtol, startTime=t0)
            self.fmu.enterInitializationMode()
        self.set(values)
        self.fmu.exitInitializationMode()
        self.t = t0

    def _log3(self, env, status, category, message):
        self.messages.append(message.decode() if isinstance(message, bytes) else str(message))

    def set(self, values: dict[str, float]):
        vrs, vals = [self.vr[k] for k in values], [float(v) for v in values.values()]
        if self.version == "3":
            self.fmu.setFloat64(vrs, vals)
        else:
            self.fmu.setReal(vrs, vals)

    def get(self, names) -> list[float]:
        get = self.fmu.getFloat64 if self.version == "3" else self.fmu.getReal
        return list(get([self.vr[n] for n in names]))

    def do_step(self, dt: float):
        try:
            self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=dt)
        except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status
            detail = self.messages[-1] if self.messages else str(exc)
            raise SimulationError(f"the co-simulation FMU failed at t = {self.t:.6g} s: {detail}") from None
        self.t += dt

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class CoSimCart(CoSimFMU):
    """The cart FMU, initialised at rest in the static equilibrium under ``T_init``."""

    def __init__(self, params: CartParams, h: float, T_init: float, *, version: str = "3",
                 rtol: float = DEFAULT_RTOL, t0: float = 0.0):
        super().__init__("cart", {**parameter_values(params, h), "T": float(T_init)}, version=version,
                         rtol=rtol, t0=t0)

    def outputs(self) -> dict[str, float]:
        out = dict(zip(OUTPUT_NAMES, self.get(OUTPUT_NAMES)))
        out["contact"] = float(bool(self.fmu.getBoolean([self.vr["contact"]])[0]))
        return out

    def step(self, dt: float, T: float) -> dict[str, float]:
        """Hold the torque T over [t, t + dt], step, and return the outputs at t + dt."""
        self.set({"T": float(T)})
        self.do_step(dt)
        return self.outputs()


class ForkliftPlantFMU(CoSimFMU):
    """The forklift slip plant FMU stepped like ``forklift.plant_functions``'s step function:
    plant(x, u, P, T) -> x_next (x is read back from the FMU; the argument is ignored)."""

    def __init__(self, P, *, version: str = "3", rtol: float = DEFAULT_RTOL):
        from .wmr import forklift as F
        self.names = list(F.STATE)
        super().__init__("forklift", dict(zip(F.PLANT_PARAMS, (float(v) for v in P))), version=version, rtol=rtol)

    def __call__(self, x, u, P, T):
        self.set({"tau1": u[0], "tau2": u[1], "beta_cmd": u[2]})
        self.do_step(float(T))
        return np.array(self.get(self.names))


def _check(params: CartParams, h: float, tin: TorqueInput, t_max):
    from .simulate import check_step_height
    h = check_step_height(params, h)
    if tin.kind not in ("step", "ramp"):
        raise InputError("the FMU backends take step and ramp inputs (drive the FMU yourself for others)")
    if t_max is None:
        t_max = tin.t_const + 10.0
    if t_max <= tin.t_start:
        raise InputError(f"t_max = {t_max} s must be after the start of the torque change ({tin.t_start} s)")
    return h, t_max


def _columns(rows: list[dict], torque: list[float]) -> dict[str, np.ndarray]:
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    cols["torque"] = np.array(torque)
    return cols


def _series(res, cols: dict) -> dict:
    """Series of the result: the FMU's own outputs where it has them, the rest (energies) derived
    from its states with the CasADi output functions; work and dissipation are not FMU outputs."""
    from .simulate import derived_series
    s = dict(derived_series(res))
    n = res.t.size
    for key, col in (("th", "th"), ("c", "c"), ("th_dot", "th_dot"), ("c_dot", "c_dot"), ("al", "al"),
                     ("d", "d"), ("F_ground", "F_ground"), ("F_N", "F_N"), ("F_T", "F_T"), ("mu_c", "mu_c"),
                     ("F_ground_vert", "F_ground"), ("torque", "torque"), ("contact", "contact")):
        s[key] = np.asarray(cols[col])[:n]
    return s


def simulate_cs(params: CartParams, h: float, torque_input: TorqueInput, *, t_max: float | None = None,
                rtol: float = DEFAULT_RTOL, dt: float = DEFAULT_DT, version: str = "3",
                stop_at_failure: bool = True):
    """The climb through the Co-Simulation FMU stepped at ``dt``; see the module docstring."""
    from .simulate import energy_barrier, equilibrium, sampled_result
    tin = torque_input
    h, t_max = _check(params, h, tin, t_max)
    wall0 = time.perf_counter()
    q0, _ = equilibrium(params, h, tin.T0)
    barrier = energy_barrier(params, h, tin.T1, float(q0[0]))
    rows, torque, times = [], [], []

    def record(out, T, t):
        rows.append(out)
        torque.append(T)
        times.append(t)

    with CoSimCart(params, h, tin.T0, version=version, rtol=rtol) as cart:
        record(cart.outputs(), tin.T0, 0.0)
        if tin.t_on > 0:                          # at rest until the torque changes: one long step
            record(cart.step(tin.t_on, tin.T0), tin.T0, tin.t_on)
        n_steps = int(math.ceil((t_max - tin.t_on) / dt - 1e-9))
        for i in range(n_steps):
            t0 = tin.t_on + i * dt
            step = min(dt, t_max - t0)
            T = tin.value(t0 + 0.5 * step)
            out = cart.step(step, T)
            record(out, T, t0 + step)
            if out["th"] <= 0.5 * math.pi:
                break
            if stop_at_failure and t0 + step >= tin.t_const - 1e-12:
                H1 = out["H"] + (T - tin.T1) * (out["al"] - out["th"])
                if barrier.proves_failure(np.array([out["th"]]), np.array([H1]))[0]:
                    break
        messages = list(cart.messages)
    t = np.array(times)
    cols = _columns(rows, torque)
    stats = {"fmu": fmu_file(version), "fmi_version": version, "interface": "CoSimulation",
             "communication_step": dt, "steps": len(rows) - 1, "rtol": rtol,
             "wall_s": time.perf_counter() - wall0, "log_messages": messages[-5:]}
    res = sampled_result(params, h, tin, "fmu-cs", t, cols, stop_at_failure=stop_at_failure, stats=stats)
    res._series = _series(res, cols)
    return res


def simulate_me(params: CartParams, h: float, torque_input: TorqueInput, *, t_max: float | None = None,
                rtol: float = DEFAULT_RTOL, dt: float = DEFAULT_DT, version: str = "3",
                stop_at_failure: bool = True):
    """The climb through the Model Exchange FMU with fmpy's CVODE; see the module docstring."""
    import fmpy
    from .simulate import horizons, sampled_result
    tin = torque_input
    h, t_max = _check(params, h, tin, t_max)
    wall0 = time.perf_counter()
    if tin.kind == "step":
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_on, tin.T1), (t_max + 1.0, tin.T1)]
    else:
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_const, tin.T1), (t_max + 1.0, tin.T1)]
    signal = np.array(table, dtype=[("time", np.float64), ("T", np.float64)])
    start = parameter_values(params, h)
    start["T"] = tin.T0
    for runs, horizon in enumerate(horizons(tin, t_max, stop_at_failure), start=1):
        try:
            out = fmpy.simulate_fmu(fmu_file(version), fmi_type="ModelExchange", start_time=0.0, stop_time=horizon,
                                    output_interval=dt, relative_tolerance=rtol, start_values=start,
                                    input=signal, output=list(OUTPUT_NAMES) + ["contact", "T"])
        except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status
            raise SimulationError(f"the model-exchange FMU failed: {str(exc).splitlines()[0]}") from None
        t = np.asarray(out["time"], dtype=float)
        cols = {k: np.asarray(out[k], dtype=float) for k in OUTPUT_NAMES + ("contact",)}
        cols["torque"] = np.asarray(out["T"], dtype=float)      # as applied (fmpy holds it between outputs)
        stats = {"fmu": fmu_file(version), "fmi_version": version, "interface": "ModelExchange", "runs": runs,
                 "output_interval": dt, "rtol": rtol, "wall_s": time.perf_counter() - wall0}
        res = sampled_result(params, h, tin, "fmu-me", t, cols, stop_at_failure=stop_at_failure, stats=stats)
        if res.verdict != "undecided":
            break
    res._series = _series(res, cols)
    return res

