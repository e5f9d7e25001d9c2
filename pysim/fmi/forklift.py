"""The forklift slip plant of ``pysim.wmr.forklift`` as an FMU: its variable table, generated
code, and a Co-Simulation driver that steps like the plant's own step function.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from ..wmr import forklift as F
from . import docs as _docs
from .build import Spec, Var, generate_functions
from .run import DEFAULT_RTOL, CoSimFMU

__all__ = ["SPEC", "forklift_variables", "ForkliftPlantFMU"]


_FORKLIFT_PARAM_UNITS = {
    "M": ("kg", "mass"), "I_T": ("kg.m2", "yaw inertia about the centre of mass"),
    "l12": ("m", "half the distance between the drive wheels"), "l3": ("m", "steer wheel behind the drive axle"),
    "l_MC": ("m", "centre of mass behind the drive axle"), "h_MC": ("m", "height of the centre of mass"),
    "r1": ("m", "unloaded radius of the right drive wheel"), "r2": ("m", "unloaded radius of the left drive wheel"),
    "I_r": ("kg.m2", "drive wheel and motor inertia"), "k_tyre": ("N/m", "radial tyre stiffness (rolling radius r - F_N/k)"),
    "load_lag": ("s", "lag of the load transfer"), "g": ("m/s2", "gravitational acceleration"),
    "steer_tau": ("s", "steering servo time constant"), "steer_rate": ("rad/s", "steering servo rate limit"),
    "c_x": ("s/m", "linear law, lateral (per unit load and sliding speed)"),
    "c_y": ("s/m", "linear law, longitudinal"), "Bx": ("1", "magic formula lateral B"), "Cx": ("1", "lateral C"),
    "Dx": ("1", "lateral D (peak friction)"), "Ex": ("1", "lateral E"), "By": ("1", "longitudinal B"),
    "Cy": ("1", "longitudinal C"), "Dy": ("1", "longitudinal D (peak friction)"), "Ey": ("1", "longitudinal E"),
    "magic": (None, "traction law: true = magic formula on the slips of eq. (39), false = linear law (eq. 63)"),
}
_FORKLIFT_STATES = [("X", "m", "x of frame R (mid drive axle) in the floor frame"), ("Y", "m", "y of frame R"),
                    ("theta", "rad", "heading: angle of the axis x_R (unwrapped)"),
                    ("vx", "m/s", "velocity of R along x_R"), ("vy", "m/s", "velocity of R along y_R (forward)"),
                    ("omega", "rad/s", "yaw rate"), ("phi1_dot", "rad/s", "right drive wheel rate (negative forward)"),
                    ("phi2_dot", "rad/s", "left drive wheel rate"), ("phi1", "rad", "right drive wheel angle (encoder)"),
                    ("phi2", "rad", "left drive wheel angle (encoder)"), ("beta3", "rad", "steering angle"),
                    ("ax_f", "m/s2", "lagged acceleration of the MC along x_R (load transfer)"),
                    ("ay_f", "m/s2", "lagged acceleration of the MC along y_R")]
BOOLEAN_PARAMS = {"magic"}
_DER_UNIT = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2", "m/s2": "m/s3"}


def _forklift_defaults():
    fk = F.load()
    return F.plant_parameters(fk, F.SCENARIOS["saturating"])


def forklift_variables() -> list[Var]:
    """The forklift FMU's variable table: plant parameters, start pose, inputs, states, loads."""
    P = _forklift_defaults()
    out = [Var("time", "time", 0, "s", "simulation time", "independent", "continuous")]
    for i, name in enumerate(F.PLANT_PARAMS):
        unit, doc = _FORKLIFT_PARAM_UNITS[name]
        if name in BOOLEAN_PARAMS:        # a switch, not a number: Boolean, stored as 0/1 for the equations
            out.append(Var(name, "pflag", i, None, doc, "parameter", "fixed", "exact", bool(P[i])))
        else:
            out.append(Var(name, "param", i, unit, doc, "parameter", "fixed", "exact", float(P[i])))
    for i, (name, doc) in enumerate((("X0", "start x of R"), ("Y0", "start y of R"), ("theta0", "start heading"))):
        out.append(Var(name, "aux", i, "rad" if name == "theta0" else "m", f"{doc} (at rest)", "parameter",
                       "fixed", "exact", 0.0))
    for i, (name, unit, doc) in enumerate((("tau1", "N.m", "drive torque, right wheel"),
                                           ("tau2", "N.m", "drive torque, left wheel"),
                                           ("beta_cmd", "rad", "steering command"))):
        out.append(Var(name, "input", i, unit, doc, "input", "continuous", None, 0.0))
    for i, (name, unit, doc) in enumerate(_FORKLIFT_STATES):
        out.append(Var(name, "state", i, unit, doc, "output", "continuous", "calculated"))
    for i, (name, unit, _) in enumerate(_FORKLIFT_STATES):
        out.append(Var(f"der({name})", "deriv", i, _DER_UNIT[unit], f"time derivative of {name}", "local",
                       "continuous", "calculated", derivative_of=name))
    for i, name in enumerate(("F_N1", "F_N2", "F_N3")):
        out.append(Var(name, "output", i, "N", f"normal load of wheel {i + 1}", "output", "continuous", "calculated"))
    return out


def symbolic() -> dict:
    """The plant's equations as CasADi expressions (no discrete mode)."""
    f = F.rhs_function("switch")
    x = ca.SX.sym("x", len(F.STATE))
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", len(F.PLANT_PARAMS))
    xdot, extra = f(x, u, p)
    return {"x": x, "u": u, "p": p, "mode": None, "dx": xdot, "y": extra[:3]}


def generate_forklift(dest: Path) -> Path:
    s = symbolic()
    x, u, p = s["x"], s["u"], s["p"]
    rhs = ca.Function("fl_rhs", [x, u, p], [ca.densify(s["dx"])], ["x", "u", "p"], ["xdot"])
    out = ca.Function("fl_out", [x, u, p], [ca.densify(s["y"])], ["x", "u", "p"], ["loads"])
    return generate_functions(dest, "forklift_casadi", (rhs, out))


SPEC = Spec(key="forklift", id="ForkliftSlipPlant",
            description="Tricycle forklift on a horizontal floor with slipping tyres "
                        "(Gracia & Tornero 2007, Fig. 4): the ground-truth plant of pysim.wmr.forklift",
            generated="forklift_casadi", variables=forklift_variables, generate=generate_forklift,
            p_names=tuple(F.PLANT_PARAMS), p_default=lambda: list(_forklift_defaults()), symbolic=symbolic,
            initial_state_deps=lambda vars_: {"X": ["X0"], "Y": ["Y0"], "theta": ["theta0"]},   # else at rest: 0
            about=lambda: _docs.forklift_about(), draw=lambda p: _docs.draw_forklift(p))


class ForkliftPlantFMU(CoSimFMU):
    """The forklift slip plant FMU stepped like ``forklift.plant_functions``'s step function:
    plant(x, u, P, T) -> x_next (x is read back from the FMU; the argument is ignored)."""

    def __init__(self, P, *, version: str = "3", rtol: float = DEFAULT_RTOL):
        self.names = list(F.STATE)
        values = {k: float(v) for k, v in zip(F.PLANT_PARAMS, P) if k not in BOOLEAN_PARAMS}
        flags = {k: bool(float(v)) for k, v in zip(F.PLANT_PARAMS, P) if k in BOOLEAN_PARAMS}
        super().__init__(SPEC, values, version=version, rtol=rtol, flags=flags)

    def __call__(self, x, u, P, T):
        self.set({"tau1": u[0], "tau2": u[1], "beta_cmd": u[2]})
        self.do_step(float(T))
        return np.array(self.get(self.names))
