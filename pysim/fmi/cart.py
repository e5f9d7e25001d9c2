"""The step-climbing cart as an FMU: its variable table and generated code (from the CasADi
equations of ``pysim.climb.model``), and the ``fmu-cs`` / ``fmu-me`` backends that drive it.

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
th = 90 deg; failure proven by the energy barrier applied to the FMU's own output H).
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import casadi as ca
import numpy as np

from ..climb import model
from ..climb.inputs import TorqueInput
from ..climb.params import SPECS, WILHELM2007, CartParams
from ..climb.result import ClimbResult
from ..climb.sampled import failure_proof, horizons, sampled_result
from ..climb.domain import check_case, check_start, rule_values
from ..climb.simulate import equilibrium
from ..core.errors import InputError, SimulationError
from . import docs as _docs
from .build import ROOT_SHIFT, Spec, Var, generate_functions
from .run import DEFAULT_RTOL, CoSimFMU, fmu_file

__all__ = ["SPEC", "variables", "OUTPUTS", "FMU_PARAMS", "OUTPUT_NAMES", "parameter_values", "CoSimCart",
           "simulate_cs", "simulate_me"]

MODEL_ID = "StepClimbingCart"
DEFAULT_H = 0.016                  # m, the published 16 mm step
DEFAULT_DT = 1e-3                  # s, communication step (CS) and output interval (ME)
_SPEC_UNIT = {"kg": "kg", "kg m^2": "kg.m2", "m": "m", "N/m": "N/m", "N s/m": "N.s/m", "m/s^2": "m/s2",
              "N m": "N.m", "s": "s"}


# outputs computed by cart_outputs() in fmu/src/models/cart/cart.c, in this order
OUTPUTS = [
    ("al", "rad", "pitch angle of the cart, nose up positive"),
    ("d", "m", "penetration of the undeformed tyre into the lower ground (contact while > 0)"),
    ("F_ground", "N", "vertical force of the lower ground on the tyre"),
    ("F_N", "N", "normal force of the step corner on the tyre, along corner -> wheel centre"),
    ("F_T", "N", "tangential force of the step corner on the tyre (T / R)"),
    ("mu_c", "1", "friction coefficient the corner must provide, F_T / F_N while F_N > 0; 0 while the corner "
                  "carries no load (mu_c_valid = 0)"),
    ("x_F", "m", "x of the wheel centre (step corner at the origin, climbing towards +x)"),
    ("y_F", "m", "y of the wheel centre (lower ground at y = -h)"),
    ("H", "J", "K + U - T (al - th); cannot rise while T is constant"),
    ("mu_c_valid", "1", "1 while the corner carries load (F_N > 0) and mu_c = F_T / F_N is defined, 0 otherwise"),
]
TUNABLE = {"k_d", "k_dv"}          # changing damping mid-run keeps the state consistent
# typical magnitudes of the states: the tyre compression is ~2e-4 m, its rate ~1e-2 m/s, so an
# importer's solver scales their errors accordingly (nominal 1 would let c drift by ~1e-4 m)
STATE_NOMINALS = {"th": 1.0, "c": 1e-3, "th_dot": 1.0, "c_dot": 1e-2}


def variables() -> list[Var]:
    """The cart FMU's variable table: parameters, flags, the input T, states, derivatives, outputs."""
    P = WILHELM2007
    out = [Var("time", "time", 0, "s", "simulation time", "independent", "continuous")]
    for i, name in enumerate(model.PARAM_NAMES):
        if name in ("T0", "t_step"):
            continue                 # the torque profile is the input's business, not the model's
        if name == "J_w":
            continue                 # the paper's model has a massless wheel (the free-wheel FMU has J_w)
        if name == "h":
            unit, doc, start = "m", "step height (the lower ground is y = -h)", DEFAULT_H
        else:
            unit, doc, start = _SPEC_UNIT[SPECS[name].unit], SPECS[name].doc, float(getattr(P, name))
        out.append(Var(name, "param", i, unit, doc, "parameter",
                       "tunable" if name in TUNABLE else "fixed", "exact", start))
    out.append(Var("equilibrium_start", "flag", 0, None,
                   "start at rest in the static equilibrium under the torque input (else at th_start, c_start)",
                   "parameter", "fixed", "exact", True))
    out.append(Var("th_start", "aux", 0, "rad", "start wheel angle if not equilibrium_start",
                   "parameter", "fixed", "exact", 2.27046436562))
    out.append(Var("c_start", "aux", 1, "m", "start tyre compression if not equilibrium_start",
                   "parameter", "fixed", "exact", 1.90110155729e-4))
    out.append(Var("T", "input", 0, "N.m", "drive torque between cart and wheel (positive climbs)",
                   "input", "continuous", None, WILHELM2007.T0))
    states = [("th", "rad", "wheel angle: corner -> wheel centre against the x axis (climbed at pi/2)"),
              ("c", "m", "radial tyre compression at the corner"),
              ("th_dot", "rad/s", "der(th)"), ("c_dot", "m/s", "der(c)")]
    for i, (name, unit, doc) in enumerate(states):
        caus = "output" if name in ("th", "c") else "local"
        out.append(Var(name, "state", i, unit, doc, caus, "continuous", "calculated", nominal=STATE_NOMINALS[name]))
    dunits = ["rad/s", "m/s", "rad/s2", "m/s2"]
    for i, (name, _, _) in enumerate(states):
        out.append(Var(f"der({name})", "deriv", i, dunits[i], f"time derivative of {name}", "local",
                       "continuous", "calculated", derivative_of=name))
    for i, (name, unit, doc) in enumerate(OUTPUTS):
        out.append(Var(name, "output", i, unit, doc, "output", "continuous", "calculated"))
    out.append(Var("z_ground", "output", len(OUTPUTS), "m", "event indicator: model.rules' ground switching "
                   "function less ROOT_SHIFT, -d - ROOT_SHIFT in contact, d - ROOT_SHIFT off it (the contact "
                   "changes where it turns positive)", "local", "continuous", None))
    out.append(Var("contact", "mode", 0, None, "the tyre rests on the lower ground", "output", "discrete",
                   "calculated"))
    return out


def _cart_p_default() -> list[float]:
    P = WILHELM2007
    return [DEFAULT_H if n == "h" else float(getattr(P, n)) for n in model.PARAM_NAMES]


def _cart_extra() -> list[str]:
    return ["/* positions in the output vector of cart_out: outputs, the indicator z_ground, d' */",
            f"#define CART_NRAW {len(OUTPUTS) + 2}", f"#define Y_Z_GROUND {len(OUTPUTS)}",
            f"#define Y_D_DOT {len(OUTPUTS) + 1}",
            "/* cart_rules (model.rules): switching functions of model.CONDITIONS */",
            f"#define CART_NCOND {len(model.CONDITIONS)}",
            *[f"#define G_{k.upper()} {i}" for i, k in enumerate(model.CONDITIONS)]]


def _expressions() -> dict:
    """The cart's equations as CasADi expressions: states x = (th, c, th', c'), input T, the whole
    parameter vector p, the contact mode; state derivatives, the exposed outputs (order of
    OUTPUTS) and d' (for the contact logic, not exposed)."""
    f = model.functions()
    x = ca.SX.sym("x", 4)
    q, qd = x[:2], x[2:]
    p = ca.SX.sym("p", len(model.PARAM_NAMES))
    contact, T = ca.SX.sym("contact"), ca.SX.sym("T")
    qdd = f["accel"](q, qd, p, contact, T)
    o = f["outputs"](q=q, qd=qd, p=p, contact=contact, T=T)
    H = f["monitor"](q, qd, p, T)[2]
    # F_T / F_N is undefined without corner load: no output may be NaN (importers drop such rows),
    # so mu_c is 0 there and the separate flag mu_c_valid says which rows hold the ratio
    loaded = o["F_N"] > 0
    mu_c = ca.if_else(loaded, o["F_T"] / o["F_N"], 0.0)
    mu_c_valid = ca.if_else(loaded, 1.0, 0.0)
    g = model.rules()(q, qd, p, contact)[0]
    y = ca.vertcat(o["al"], o["d"], o["F_ground"], o["F_N"], o["F_T"], mu_c, o["xF"], o["yF"], H, mu_c_valid,
                   g[model.CONDITIONS.index("ground")] - ROOT_SHIFT)
    return {"x": x, "u": T, "p": p, "mode": contact, "dx": ca.vertcat(qd, qdd), "y": y, "d_d": o["d_d"],
            "q": q, "qd": qd, "f": f}


def symbolic() -> dict:
    e = _expressions()
    return {k: e[k] for k in ("x", "u", "p", "mode", "dx", "y")}


def initial_state_deps(vars_: list[Var]) -> dict[str, list[str]]:
    """The start state and contact mode: the static equilibrium under T (damped Newton on the
    static residual: the parameters that residual depends on, read off its CasADi expression) or
    (th_start, c_start), as equilibrium_start says."""
    e = _expressions()
    q, p, contact, T = e["q"], e["p"], e["mode"], e["u"]
    res = e["f"]["static"](q, p, contact, T)
    used = [v.name for v in vars_ if v.kind == "param" and ca.depends_on(res, p[v.index])]
    deps = used + ["equilibrium_start", "th_start", "c_start", "T"]
    at_rest = {"th_dot", "c_dot"}                 # both starts are at rest: 0 whatever is set
    return {v.name: [] if v.name in at_rest else deps for v in vars_ if v.kind in ("state", "mode")}


# common subexpression elimination in the generated code: the expression graphs repeat sin th,
# cos th, asin ... many times over; merging identical nodes keeps every value bit for bit and
# shortens the generated functions by a quarter
CSE = {"cse": True}


def generate_casadi(dest: Path) -> Path:
    """Write cart_casadi.c: the ODE right-hand side, the outputs and the static residual."""
    e = _expressions()
    x, p, contact, T, q, f = e["x"], e["p"], e["mode"], e["u"], e["q"], e["f"]
    ode = ca.Function("cart_ode", [x, p, contact, T], [ca.densify(e["dx"])], ["x", "p", "contact", "T"], ["dx"], CSE)
    outs = ca.Function("cart_out", [x, p, contact, T], [ca.densify(ca.vertcat(e["y"], e["d_d"]))],
                       ["x", "p", "contact", "T"], ["y"], CSE)
    st = f["static"](q, p, contact, T)
    J = f["static_jac"](q, p, contact, T)[0]
    static = ca.Function("cart_static", [q, p, contact, T], [ca.densify(st), ca.densify(J)],
                         ["q", "p", "contact", "T"], ["res", "J"], CSE)
    R = model.rules()(q, e["qd"], p, contact)
    rules = ca.Function("cart_rules", [x, p, contact], [ca.densify(R[0]), ca.densify(R[1])], ["x", "p", "contact"],
                        ["g", "next"], CSE)
    # the start state at rest at the coordinates q (the driven cart's variant adds its start current)
    start = ca.Function("cart_start", [q, p, contact, T], [ca.densify(ca.vertcat(q, ca.DM.zeros(2)))],
                        ["q", "p", "contact", "T"], ["x"], CSE)
    return generate_functions(dest, "cart_casadi", (ode, outs, static, rules, start))


SPEC = Spec(key="cart", id=MODEL_ID,
            description="Cart whose elastic front wheel climbs a step (Wilhelm et al. 2007): "
                        "CasADi model equations, pysim FMI layer",
            generated="cart_casadi", variables=variables, generate=generate_casadi,
            p_names=tuple(model.PARAM_NAMES), p_default=_cart_p_default, extra_defines=_cart_extra,
            nz=1, indicator="z_ground", symbolic=symbolic, initial_state_deps=initial_state_deps, about=lambda: _docs.cart_about(), draw=lambda p: _docs.draw_cart(p))

# The FMU's parameters and outputs, read from the variable table (the step height h is set apart)
FMU_PARAMS = tuple(v.name for v in variables() if v.kind == "param" and v.name != "h")
OUTPUT_NAMES = tuple(v.name for v in variables() if v.kind in ("state", "output"))


def parameter_values(params: CartParams, h: float) -> dict[str, float]:
    """Start values of the FMU's parameters for a cart and a step height."""
    return {**{k: float(getattr(params, k)) for k in FMU_PARAMS}, "h": float(h)}


class CoSimCart(CoSimFMU):
    """The cart FMU, initialised at rest in the static equilibrium under ``T_init``."""

    def __init__(self, params: CartParams, h: float, T_init: float, *, version: str = "3",
                 rtol: float = DEFAULT_RTOL, t0: float = 0.0):
        super().__init__(SPEC, {**parameter_values(params, h), "T": float(T_init)}, version=version,
                         rtol=rtol, t0=t0)

    names = OUTPUT_NAMES

    def outputs(self) -> dict[str, float]:
        out = dict(zip(self.names, self.get(self.names)))
        out["contact"] = float(bool(self.fmu.getBoolean([self.vr["contact"]])[0]))
        return out

    def step(self, dt: float, T: float) -> dict[str, float]:
        """Hold the torque T over [t, t + dt], step, and return the outputs at t + dt."""
        self.set({"T": float(T)})
        self.do_step(dt)
        return self.outputs()


class _CoSim(CoSimCart):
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
            self.spec, self.input, self.names = SPEC, "T", OUTPUT_NAMES
            self.start, self.flags = {**parameter_values(params, h), "T": float(tin.T0)}, {}
        else:
            from . import drivecart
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
        from ..climb.drive import C_STATES, c_layout
        from . import drivecart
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
