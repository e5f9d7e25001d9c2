"""The step-climbing cart as an FMU: its variable table and generated code (from the CasADi
equations of ``pysim.climb.model``), and ``CoSimCart``, a co-simulation instance of it.  The
``fmu-cs`` / ``fmu-me`` backends that drive it (and its driven variant, ``pysim.fmi.drivecart``) are
``pysim.fmi.climbfmu``.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca

from ..climb import model
from ..climb.params import SPECS, WILHELM2007, CartParams
from . import docs as _docs
from .build import ROOT_SHIFT, Spec, Var, generate_functions
from .run import DEFAULT_RTOL, CoSimFMU

__all__ = ["SPEC", "variables", "OUTPUTS", "FMU_PARAMS", "OUTPUT_NAMES", "parameter_values", "CoSimCart"]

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
