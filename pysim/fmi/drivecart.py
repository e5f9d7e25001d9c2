"""The step-climbing cart with a real drive, for the C engine: the native backend's driven library
and the FMU ``StepClimbingCartDriven``.

The equations are ``pysim.climb.drive.c_model`` (the drive's CasADi expressions of
``pysim.climb.drive``, the same the IDAS backend integrates), generated into C under the cart's
function names (cart_ode, cart_out, cart_static, cart_rules, cart_start), so the cart's model layer
(``fmu/src/models/cart/cart.c``) runs it unchanged: a variant of the cart FMU, not a separate motor
FMU wired to it.  Why one FMU: the reflected rotor inertia J_m N^2 + J_g turns with the wheel and
enters the cart's accelerations, and the wheel speed the motor sees is a kinematic function of the
cart's state, so a motor FMU connected to the cart would form an algebraic loop through the torque
(torque depends on speed, acceleration on torque and on the inertia) that importers resolve badly.

Variables: the cart's parameters, the motor's (``pysim.climb.drive.MOTOR_SPECS``; V_s and I_max
finite, 1e300 standing for unlimited), the Boolean parameters ``voltage_input`` (the input u is the
motor voltage in V, else the wheel torque command in N m) and ``inductive`` (the current is a state,
needs L > 0; else algebraic); the input u; the states th, c, th', c', the current i (A) and the
accumulated E_electric, E_copper, E_gear, E_friction, E_tyre (J), t_saturated (s), W_cart (J, the
work of the torque between wheel and cart); the cart's outputs and the drive's.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca

from ..climb import drive, model
from . import cart
from . import docs as _docs
from .build import ROOT_SHIFT, Spec, Var, generate_functions

__all__ = ["SPEC", "variables", "OUTPUTS", "MOTOR_UNITS", "generate_casadi", "symbolic", "initial_state_deps",
           "start_values", "STATE_NAMES", "OUTPUT_NAMES"]

MODEL_ID = "StepClimbingCartDriven"
MOTOR_UNITS = {"ohm": "Ohm", "H": "H", "N m/A": "N.m/A", "kg m^2": "kg.m2", "A": "A", "1": "1", "V": "V"}
STATE_UNITS = {"i": "A", "E_electric": "J", "E_copper": "J", "E_gear": "J", "E_friction": "J", "E_tyre": "J",
               "t_saturated": "s", "W_cart": "J"}
STATE_DOCS = {"i": "motor current (a state while inductive; else the start value, unused)",
              "E_electric": "electrical energy supplied, integral of v i", "E_copper": "copper loss, integral of R i^2",
              "E_gear": "gear loss", "E_friction": "motor friction loss", "E_tyre": "energy dissipated in the tyre",
              "t_saturated": "time a driver limit (current or voltage) was active",
              "W_cart": "work of the torque between wheel and cart"}
STATE_NOMINALS = {"i": 1.0, "E_electric": 1.0, "E_copper": 1.0, "E_gear": 1.0, "E_friction": 1.0, "E_tyre": 1.0,
                  "t_saturated": 1.0, "W_cart": 1.0}
# the drive's outputs after the cart's (cart.OUTPUTS, with H including the rotor's energy)
DRIVE_OUTPUTS = [
    ("current", "A", "motor current"), ("voltage", "V", "motor terminal voltage"),
    ("motor_speed", "rad/s", "motor speed N psi'"), ("motor_torque", "N.m", "motor torque k i - friction"),
    ("wheel_torque", "N.m", "gearbox output torque at the wheel"),
    ("torque", "N.m", "torque between wheel and cart: gearbox torque less the reflected inertia's J_r psi''"),
    ("saturated", "1", "1 while a driver limit (current or supply voltage) is active"),
]
OUTPUTS = cart.OUTPUTS + DRIVE_OUTPUTS
_H_DOC = ("K + U + J_r psi'^2 / 2 - T_rest (al - th), T_rest the wheel torque at standstill under the input u: "
          "cannot rise while u is constant (the failure proof of pysim.climb.drive.Drive.barrier_torque)")


def variables() -> list[Var]:
    """The driven cart FMU's variable table: the cart's, with the motor's parameters and the two flags,
    the input u instead of T, the drive's states and their derivatives, the cart's and the drive's outputs."""
    n_model = len(model.PARAM_NAMES)
    out = []
    for v in cart.variables():
        if v.kind == "input":
            out.append(Var("u", "input", 0, None, "driver input: wheel torque command (N m), or the motor voltage "
                           "(V) with voltage_input", "input", "continuous", None, v.start))
            continue
        if v.kind in ("state", "deriv", "output", "mode"):
            continue
        out.append(v)
        if v.name == "c_start":
            for j, name in enumerate(drive.MOTOR_NAMES):
                spec = drive.MOTOR_SPECS[name]
                start = float(drive.load_motor("maxon_353297").vector()[j])
                out.append(Var(name, "param", n_model + j, MOTOR_UNITS[spec.unit], spec.doc + " (1e300: unlimited)"
                               if name in drive.UNBOUNDED else spec.doc, "parameter", "fixed", "exact", start))
            out.append(Var("voltage_input", "pflag", n_model + len(drive.MOTOR_NAMES), None,
                           "the input u is the motor voltage (V); else the wheel torque command (N m)",
                           "parameter", "fixed", "exact", False))
            out.append(Var("inductive", "pflag", n_model + len(drive.MOTOR_NAMES) + 1, None,
                           "the current is a state (the driver's current loop, needs L > 0); else algebraic",
                           "parameter", "fixed", "exact", False))
    mech = [v for v in cart.variables() if v.kind == "state"]
    states = mech + [Var(n, "state", 4 + j, STATE_UNITS[n], STATE_DOCS[n], "local", "continuous", "calculated",
                         nominal=STATE_NOMINALS[n]) for j, n in enumerate(drive.C_STATES)]
    out += states
    derivs = [v for v in cart.variables() if v.kind == "deriv"]
    out += derivs
    rate_units = {"A": "A/s", "J": "W", "s": "1"}
    for j, n in enumerate(drive.C_STATES):
        out.append(Var(f"der({n})", "deriv", 4 + j, rate_units[STATE_UNITS[n]], f"time derivative of {n}", "local",
                       "continuous", "calculated", derivative_of=n))
    for i, (name, unit, doc) in enumerate(OUTPUTS):
        out.append(Var(name, "output", i, unit, _H_DOC if name == "H" else doc, "output", "continuous", "calculated"))
    out.append(Var("z_ground", "output", len(OUTPUTS), "m", "event indicator: model.rules' ground switching "
                   "function less ROOT_SHIFT (the contact changes where it turns positive)", "local", "continuous", None))
    out.append([v for v in cart.variables() if v.kind == "mode"][0])
    return out


def _p_default() -> list[float]:
    m = drive.Drive(drive.load_motor("maxon_353297"), inductance=False)
    return cart.SPEC.p_default() + drive.c_parameters(m)


def _extra() -> list[str]:
    n = len(OUTPUTS)
    return ["/* positions in the output vector of cart_out: outputs, the indicator z_ground, d' */",
            f"#define CART_NRAW {n + 2}", f"#define Y_Z_GROUND {n}", f"#define Y_D_DOT {n + 1}",
            "/* cart_rules (model.rules): switching functions of model.CONDITIONS */",
            f"#define CART_NCOND {len(model.CONDITIONS)}",
            *[f"#define G_{k.upper()} {i}" for i, k in enumerate(model.CONDITIONS)],
            "/* the driven cart: states of the work into the cart and of the tyre's dissipation */",
            "#define CART_DRIVEN 1", f"#define CART_X_WORK {4 + drive.C_STATES.index('W_cart')}",
            f"#define CART_X_TYRE {4 + drive.C_STATES.index('E_tyre')}"]


def _expressions() -> dict:
    M = drive.c_model()
    S, f = M["S"], model.functions()
    o = f["outputs"](q=S.q, qd=S.qd, p=S.p, contact=S.contact, T=M["T_eff"])
    H = f["monitor"](S.q, S.qd, S.p, M["T_rest"])[2] + M["rotor"]
    loaded = o["F_N"] > 0
    mu_c = ca.if_else(loaded, o["F_T"] / o["F_N"], 0.0)
    g = model.rules()(S.q, S.qd, S.p, S.contact)[0]
    y = ca.vertcat(o["al"], o["d"], o["F_ground"], o["F_N"], o["F_T"], mu_c, o["xF"], o["yF"], H,
                   ca.if_else(loaded, 1.0, 0.0), M["i"], M["v"], M["w_m"], M["T_m"], M["T_w"], M["T_eff"], M["sat"],
                   g[model.CONDITIONS.index("ground")] - ROOT_SHIFT)
    return {"x": M["x"], "u": M["u"], "p": M["p"], "mode": S.contact, "dx": M["dx"], "y": y, "d_d": o["d_d"],
            "M": M, "S": S, "f": f}


def symbolic() -> dict:
    """The equations for the FMU's Jacobian code and dependencies: x, u, p, mode, dx, y."""
    e = _expressions()
    return {k: e[k] for k in ("x", "u", "p", "mode", "dx", "y")}


def initial_state_deps(vars_: list[Var]) -> dict[str, list[str]]:
    """The start state: the static equilibrium under the standstill torque of u (or th_start, c_start);
    the start current and every energy from the same knowns (the energies start at 0)."""
    e = _expressions()
    S, p = e["S"], e["p"]
    res = ca.vertcat(e["f"]["static"](S.q, S.p, S.contact, e["M"]["T_rest"]), e["M"]["i_rest"])
    used = [v.name for v in vars_ if v.kind in ("param", "pflag") and ca.depends_on(res, p[v.index])]
    deps = used + ["equilibrium_start", "th_start", "c_start", "u"]
    zero = {"th_dot", "c_dot", *[n for n in drive.C_STATES if n != "i"]}
    return {v.name: [] if v.name in zero else deps for v in vars_ if v.kind in ("state", "mode")}


def generate_casadi(dest: Path) -> Path:
    """cart_casadi.c for the driven cart: the cart's functions (same names and signatures, so the
    cart's model layer runs it) from drive.c_model."""
    e = _expressions()
    M, S, f = e["M"], e["S"], e["f"]
    x, p, contact, u = e["x"], e["p"], e["mode"], e["u"]
    args, names = [x, p, contact, u], ["x", "p", "contact", "T"]
    ode = ca.Function("cart_ode", args, [ca.densify(e["dx"])], names, ["dx"], cart.CSE)
    outs = ca.Function("cart_out", args, [ca.densify(ca.vertcat(e["y"], e["d_d"]))], names, ["y"], cart.CSE)
    st = f["static"](S.q, S.p, contact, M["T_rest"])
    J = f["static_jac"](S.q, S.p, contact, M["T_rest"])[0]
    static = ca.Function("cart_static", [S.q, p, contact, u], [ca.densify(st), ca.densify(J)],
                         ["q", "p", "contact", "T"], ["res", "J"], cart.CSE)
    R = model.rules()(S.q, S.qd, S.p, contact)
    rules = ca.Function("cart_rules", [x, p, contact], [ca.densify(R[0]), ca.densify(R[1])], ["x", "p", "contact"],
                        ["g", "next"], cart.CSE)
    x0 = ca.vertcat(S.q, ca.DM.zeros(2), M["i_rest"], ca.DM.zeros(len(drive.C_STATES) - 1))
    start = ca.Function("cart_start", [S.q, p, contact, u], [ca.densify(x0)], ["q", "p", "contact", "T"], ["x"],
                        cart.CSE)
    return generate_functions(dest, "cart_casadi", (ode, outs, static, rules, start))


SPEC = Spec(key="drivecart", id=MODEL_ID,
            description="Cart whose elastic front wheel climbs a step (Wilhelm et al. 2007), driven by a DC motor, "
                        "gearbox and driver: CasADi model equations, pysim FMI layer",
            generated="cart_casadi", variables=variables, generate=generate_casadi,
            p_names=tuple(model.PARAM_NAMES) + drive.MOTOR_NAMES + drive.C_FLAGS, p_default=_p_default,
            extra_defines=_extra, nz=1, indicator="z_ground", symbolic=symbolic,
            initial_state_deps=initial_state_deps, model_layer="cart",
            about=lambda: _docs.drivecart_about(), draw=lambda p: _docs.draw_cart(p))


# ----------------------------------------------------------------------------------------------
# What the FMU drivers (pysim.fmi.climbfmu.simulate_cs / simulate_me with drive=) read and set
# ----------------------------------------------------------------------------------------------
STATE_NAMES = tuple(v.name for v in variables() if v.kind == "state")
OUTPUT_NAMES = STATE_NAMES + tuple(name for name, _, _ in OUTPUTS)


def start_values(params, h: float, drv: "drive.Drive", u0: float) -> tuple[dict, dict]:
    """The FMU's real start values (the cart's parameters, the motor's with inf as 1e300, the input u)
    and its Boolean parameters for a cart, a step height (m), a drive and the start input u0."""
    motor = dict(zip(drive.MOTOR_NAMES, drive.c_parameters(drv)))
    flags = {"voltage_input": drv.input == "voltage", "inductive": drv.inductive}
    return {**cart.parameter_values(params, h), **motor, "u": float(u0)}, flags
