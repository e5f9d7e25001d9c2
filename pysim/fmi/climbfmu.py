"""The ``fmu-cs`` / ``fmu-me`` backends of the paper's model: one driver per FMI interface for the
cart FMU (``pysim.fmi.cart``) and, with a drive (``drive=``, a ``pysim.climb.drive.Drive``), for the
driven cart FMU (``pysim.fmi.drivecart``).

* ``fmu-cs``: a Python master on fmpy's low-level API steps the Co-Simulation interface at a fixed
  communication step (1 ms); the FMU's embedded Dormand-Prince solver handles the contact switches
  inside each step.  A step at whose end a contact switch, the top or a domain limit (model.rules)
  shows is taken again from a saved FMU state, its size bisected to 1e-10 s (``CoSimFMU.
  step_locating``, the free-wheel driver's strategy too), so every event is located, not
  interpolated.  The input is held over each step at its value at the step's midpoint.
* ``fmu-me``: ``fmpy.simulate_fmu`` integrates the Model Exchange interface with its CVODE, with
  the contact switches located through the FMU's event indicator; the input is given as a table.
  fmpy 0.3 applies a continuous input only at its output points, so a ramp reaches CVODE as a
  staircase of 1 ms steps (slow: every stair restarts the step-size control); a step input is an
  input event and exact.

Both return ``simulate.ClimbResult`` through ``simulate.sampled_result``: the same verdicts (top at
th = 90 deg; failure proven by the energy barrier applied to the FMU's own output H, with a drive
that of its standstill torque).  With a drive the result has the IDAS drive model's states and the
drive's series and summary (``Drive.finish``), the energies counted from the input's step.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from ..climb.domain import check_case, check_start, rule_values
from ..climb.drive import C_STATES, c_layout
from ..climb.inputs import TorqueInput
from ..climb.params import CartParams
from ..climb.result import ClimbResult
from ..climb.sampled import failure_proof, horizons, sampled_result
from ..climb.simulate import equilibrium
from ..core.errors import InputError, SimulationError
from . import cart, drivecart
from .cart import DEFAULT_DT
from .run import DEFAULT_RTOL, CoSimFMU, fmu_file

__all__ = ["simulate_cs", "simulate_me"]


class _CoSim(cart.CoSimCart):
    """The co-simulation instance of a ``_Model``'s FMU (the ideal or the driven cart)."""

    def __init__(self, fm: "_Model", *, version: str = "3", rtol: float = DEFAULT_RTOL):
        self.names = fm.names
        CoSimFMU.__init__(self, fm.spec, fm.start, version=version, rtol=rtol, flags=fm.flags)


def _check(params: CartParams, h: float, tin: TorqueInput, t_max, drive=None):
    if tin.kind not in ("step", "ramp"):
        raise InputError("the FMU backends take step and ramp inputs (drive the FMU yourself for others)")
    h = check_case(params, h, tin if drive is None else drive.stall_view(tin))
    check_start(params, h, equilibrium(params, h, _rest_torque(tin.T0, drive))[0])
    t_max = tin.horizon(t_max)
    return h, t_max


def _rest_torque(u: float, drive) -> float:
    """The wheel torque (N m) at standstill under the input u: u itself, or the drive's."""
    return u if drive is None else drive.rest_torque(u)


class _Model:
    """What the two FMU drivers need of the FMU they run: the ideal cart (StepClimbingCart, input T)
    or, with a ``pysim.climb.drive.Drive``, the driven cart (StepClimbingCartDriven, pysim.fmi.drivecart:
    input u, the drive's parameters, its states after the cart's), and the run's failure proof on the
    FMU's output H (``sampled.failure_proof``)."""

    def __init__(self, params: CartParams, h: float, tin: TorqueInput, drive=None):
        self.drive, self.tin = drive, tin
        if drive is None:
            self.spec, self.input, self.names = cart.SPEC, "T", cart.OUTPUT_NAMES
            self.start, self.flags = {**cart.parameter_values(params, h), "T": float(tin.T0)}, {}
        else:
            self.spec, self.input, self.names = drivecart.SPEC, "u", drivecart.OUTPUT_NAMES
            self.start, self.flags = drivecart.start_values(params, h, drive, tin.T0)
        self.proof = failure_proof(params, h, tin, drive)

    def result(self, params, h, backend, t, cols, *, stop_at_failure, stats) -> ClimbResult:
        """The run's ClimbResult (sampled_result's verdict and events); with a drive its states in the
        IDAS drive model's layout, the energies since the input's step (the FMU integrates the
        preload's standstill current before it, which IDAS and native do not), and Drive.finish's
        series and ``drive`` summary."""
        if self.drive is None:
            return sampled_result(params, h, self.tin, backend, t, cols, stop_at_failure=stop_at_failure,
                                  stats=stats, series=_measured(cols))
        t_on = self.tin.t_on
        for name in C_STATES[1:]:
            since = np.asarray(cols[name], dtype=float) - np.interp(t_on, t, cols[name])
            cols[name] = np.where(t < t_on, 0.0, since)
        cols["W_torque"], cols["E_dissipated"] = cols["W_cart"], cols["E_tyre"]
        res = sampled_result(params, h, self.tin, backend, t, cols, stop_at_failure=stop_at_failure, stats=stats,
                             drive=self.drive)
        X = np.vstack([np.asarray(cols[n], dtype=float)[:res.t.size] for n in drivecart.STATE_NAMES])
        return self.drive.finish(replace(res, x=c_layout(self.drive, X)))


def _columns(rows: list[dict], torque: list[float]) -> dict[str, np.ndarray]:
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    cols["torque"] = np.array(torque)
    return cols


# series keys the FMU reports itself -> its output columns; the rest (energies) come from its
# states through the CasADi output functions; work and dissipation are not FMU outputs
_MEASURED = {"th": "th", "c": "c", "th_dot": "th_dot", "c_dot": "c_dot", "al": "al", "d": "d",
             "F_ground": "F_ground", "F_N": "F_N", "F_T": "F_T", "mu_c": "mu_c", "F_ground_vert": "F_ground",
             "torque": "torque", "contact": "contact"}


def _measured(cols: dict) -> dict:
    out = {key: cols[col] for key, col in _MEASURED.items()}
    # pysim's series keep "undefined" as NaN: the FMU's 0 where its validity flag is 0
    out["mu_c"] = np.where(np.asarray(cols["mu_c_valid"]) > 0.5, cols["mu_c"], math.nan)
    return out


def _event(params: CartParams, h: float, before: dict, out: dict) -> str | None:
    """What happened between two co-simulation samples, by model.rules: the end of the run (the top
    or a domain limit, ``"top"`` / ``"invalid"``), a contact switch (``"contact"``), or None."""
    g = rule_values(params, h, out["th"], out["c"], out["contact"])
    if g["compressed"][0] > 0 or g["left_corner"][0] > 0:
        return "invalid"
    if g["top"][0] > 0:
        return "top"
    return "contact" if out["contact"] != before["contact"] else None


def simulate_cs(params: CartParams, h: float, torque_input: TorqueInput, *, t_max: float | None = None,
                rtol: float = DEFAULT_RTOL, dt: float = DEFAULT_DT, version: str = "3",
                stop_at_failure: bool = True, drive=None) -> ClimbResult:
    """The climb through the Co-Simulation FMU stepped at ``dt``; see the module docstring.  ``drive``
    (a ``pysim.climb.drive.Drive``): the driven cart FMU (StepClimbingCartDriven), the torque input
    then the driver's input (N m, or V), the result with the drive's series and summary."""
    tin = torque_input
    h, t_max = _check(params, h, tin, t_max, drive)
    wall0 = time.perf_counter()
    fm = _Model(params, h, tin, drive)
    rows, torque, times = [], [], []

    def record(out, T, t):
        rows.append(out)
        torque.append(T)
        times.append(t)

    def step(fmu, dt, T):
        fmu.set({fm.input: float(T)})
        fmu.do_step(dt)
        return fmu.outputs()

    with _CoSim(fm, version=version, rtol=rtol) as cart:
        record(cart.outputs(), tin.T0, 0.0)
        if tin.t_on > 0:                          # at rest until the torque changes: one long step
            record(step(cart, tin.t_on, tin.T0), tin.T0, tin.t_on)
        n_located = 0
        grid = tin.t_on + dt * np.arange(1, int(math.ceil((t_max - tin.t_on) / dt - 1e-9)) + 1)
        k = 0
        while cart.t < t_max - 1e-12:
            while k < grid.size - 1 and grid[k] <= cart.t + 1e-12:
                k += 1
            t_next = min(grid[k], t_max)
            span = t_next - cart.t
            T = tin.value(cart.t + 0.5 * span)
            cart.set({fm.input: float(T)})
            before = rows[-1]
            out, located, n = cart.step_locating(span, lambda o: _event(params, h, before, o) is not None)
            n_located += n
            record(out, T, cart.t)
            if located and _event(params, h, before, out) != "contact":
                break               # the top or a domain limit, located: sampled_result judges the run
            if (stop_at_failure and fm.proof is not None and cart.t >= tin.t_const - 1e-12
                    and fm.proof.proves_failure(out["H"], T, out["al"], out["th"])[0]):
                break
        messages = list(cart.messages)
    t = np.array(times)
    cols = _columns(rows, torque)
    stats = {"fmu": fmu_file(fm.spec, version), "fmi_version": version, "interface": "CoSimulation",
             "communication_step": dt, "steps": len(rows) - 1, "locating_steps": n_located, "rtol": rtol,
             "wall_s": time.perf_counter() - wall0, "log_messages": messages[-5:]}
    return fm.result(params, h, "fmu-cs", t, cols, stop_at_failure=stop_at_failure, stats=stats)


def simulate_me(params: CartParams, h: float, torque_input: TorqueInput, *, t_max: float | None = None,
                rtol: float = DEFAULT_RTOL, dt: float = DEFAULT_DT, version: str = "3",
                stop_at_failure: bool = True, drive=None) -> ClimbResult:
    """The climb through the Model Exchange FMU with fmpy's CVODE; see the module docstring.  ``drive``:
    the driven cart FMU, as in ``simulate_cs``."""
    import fmpy
    tin = torque_input
    h, t_max = _check(params, h, tin, t_max, drive)
    wall0 = time.perf_counter()
    fm = _Model(params, h, tin, drive)
    if tin.kind == "step":
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_on, tin.T1), (t_max + 1.0, tin.T1)]
    else:
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_const, tin.T1), (t_max + 1.0, tin.T1)]
    signal = np.array(table, dtype=[("time", np.float64), (fm.input, np.float64)])
    path = fmu_file(fm.spec, version)
    for runs, horizon in enumerate(horizons(tin, t_max, stop_at_failure), start=1):
        try:
            out = fmpy.simulate_fmu(path, fmi_type="ModelExchange", start_time=0.0, stop_time=horizon,
                                    output_interval=dt, relative_tolerance=rtol, start_values={**fm.start, **fm.flags},
                                    input=signal, output=list(fm.names) + ["contact", fm.input])
        except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status
            raise SimulationError(f"the model-exchange FMU failed: {str(exc).splitlines()[0]}") from None
        t = np.asarray(out["time"], dtype=float)
        cols = {k: np.asarray(out[k], dtype=float) for k in fm.names + ("contact",)}
        cols["torque"] = np.asarray(out[fm.input], dtype=float)      # as applied (fmpy holds it between outputs)
        stats = {"fmu": path, "fmi_version": version, "interface": "ModelExchange", "runs": runs,
                 "output_interval": dt, "rtol": rtol, "wall_s": time.perf_counter() - wall0}
        res = fm.result(params, h, "fmu-me", t, cols, stop_at_failure=stop_at_failure, stats=stats)
        if res.verdict != "undecided":
            break
    return res
