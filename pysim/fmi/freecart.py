"""The free-wheel cart (``pysim.climb.free``, docs/free_model.md) as an FMU "FreeWheelCart": its
variable table and generated code, and a driver that runs it like ``freesim.simulate_free``.

The generated C code (``freecart_casadi.c``) holds, from the CasADi functions of ``free``: the
ODE right-hand side in every mode, (q', accel(...)[0:3]) plus the integrands of the torque's work,
the dissipation and the slip accumulators; the outputs with the monitor values the switching rules
need; the two static problems of the starts; the switching rules (``free.rules`` as ``freecart_rules``:
conditions, the mode each switch leads to, the tyre's reset, the monitors), which
``fmu/src/models/freecart/freecart.c`` only applies.  The mode is one integer, bit 0 ground contact, bit 1
corner contact, bit 2 stick, bits 3/4 slip direction +1/-1 at the corner, bit 5 stick on the floor, bits 6/7
floor slip direction +1/-1, bit 8 the other axle held, bits 9/10 its rolling direction +1/-1 (rolling
resistance); the generated functions decode it.

``simulate_free_fmu`` drives the Co-Simulation interface at a fixed communication step (1 ms) and
locates every mode switch, the top and the domain limit to 1e-10 s by stepping again from a saved
FMU state (bisection on the step size), or the Model Exchange interface with fmpy's CVODE (the
switches, the top and the domain limit are event indicators).  It returns a
``freesim.FreeResult`` whose verdict follows freesim's rules.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import casadi as ca
import numpy as np

from ..climb import free, freesim
from ..climb.drive import MOTOR_NAMES, MOTOR_SPECS
from ..climb.inputs import TorqueInput
from ..climb.params import SPECS, WILHELM2007, CartParams
from ..core.errors import InputError, SimulationError
from . import docs as _docs
from .build import ROOT_SHIFT, Spec, Var, build as _build, generate_functions
from .run import DEFAULT_RTOL, CoSimFMU, fmu_file

__all__ = ["mode_classes", "class_of", "class_functions", "MODEL_ID", "SPEC", "OUTPUTS", "STATES", "MODE_BITS", "variables", "symbolic", "generate_casadi",
           "build", "parameter_values", "FreeCartCS", "simulate_free_fmu", "events_between", "mode_parts"]

MODEL_ID = "FreeWheelCart"
DEFAULT_H = 0.016
DEFAULT_DT = 1e-3
_UNIT = {"kg": "kg", "kg m^2": "kg.m2", "m": "m", "N/m": "N/m", "N s/m": "N.s/m", "m/s^2": "m/s2",
         "N m": "N.m", "s": "s"}
TUNABLE = {"k_d", "k_dv"}
_MOTOR_UNIT = {"ohm": "Ohm", "H": "H", "N m/A": "N.m/A", "kg m^2": "kg.m2", "A": "A", "1": "1", "V": "V"}
MODE_BITS = {"ground_contact": 0, "corner_contact": 1, "sticking": 2, "floor_sticking": 5, "axle_held": 8}

STATES = [
    ("x", "m", "x of the wheel centre W (step corner at the origin, climbing towards +x; climbed at x = 0)", 0.1),
    ("y", "m", "y of the wheel centre W (lower ground at y = -h, upper ground y = 0)", 0.1),
    ("phi", "rad", "spin angle of the climbing wheel (clockwise positive)", 1.0),
    ("x_dot", "m/s", "der(x)", 0.1),
    ("y_dot", "m/s", "der(y)", 0.1),
    ("phi_dot", "rad/s", "der(phi)", 1.0),
    ("W_torque", "J", "work of the drive torque since t = 0", 1.0),
    ("E_dissipated", "J", "energy dissipated by the dampers and the corner friction since t = 0", 1.0),
    ("slip_distance", "m", "distance slipped at the corner since t = 0 (integral of |v_s| while slipping)", 1e-3),
    ("slip_time", "s", "time spent slipping at the corner since t = 0", 0.1),
    ("c_tyre", "m", "the tyre's own compression at the corner: c while the corner pushes; off the corner it "
                    "relaxes through its damper, der(c_tyre) = -c_tyre k_c / k_d, and the corner touches again "
                    "where c catches up with it (freesim.Release)", 1e-3),
    ("floor_slip_distance", "m", "distance slipped on the floor under the climbing wheel since t = 0 (integral of "
                                 "|v_g| while slipping)", 1e-3),
    ("E_floor", "J", "energy dissipated by the floor's friction since t = 0 (part of E_dissipated)", 1.0),
    ("E_roll", "J", "energy dissipated by the other axle's rolling resistance since t = 0 (part of E_dissipated)", 1.0),
    ("i_c", "A", "armature current of the climbing wheel's motor while it is a state (motor and motor_inductive "
                 "true, the climbing wheel driven; else 0)", 1.0),
    ("i_o", "A", "armature current of the other axle's motor while it is a state (motor and motor_inductive "
                 "true, the other axle driven; else 0)", 1.0),
    # the drive train (motor = true; 0 without): every driven axle's together, since t = 0
    ("E_electric", "J", "electrical energy the drivers supplied since t = 0 (integral of v i over the driven axles; "
                        "0 without a motor)", 1.0),
    ("E_copper", "J", "copper loss of the motors since t = 0 (integral of R i^2)", 1.0),
    ("E_gear", "J", "gear loss since t = 0 (motor power less the power at the wheels)", 1.0),
    ("E_friction", "J", "motor friction loss since t = 0 (the no-load friction's power)", 1.0),
    ("t_saturated", "s", "time a driver limit (current or supply voltage) was active since t = 0", 1.0),
]
# the drive train's states and freesim's quadratures of the same integrands (freesim.DRIVE_QUADS)
X_CURRENTS = [row[0] for row in STATES].index(free.CURRENTS[0])     # the currents' place (free.CURRENTS)
DRIVE_STATES = {"E_electric": "EL", "E_copper": "CU", "E_gear": "GE", "E_friction": "FR", "t_saturated": "TS"}
assert [row[0] for row in STATES[-len(DRIVE_STATES):]] == list(DRIVE_STATES)    # last: see MODEL_NX_NORM
_DUNITS = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2", "J": "W", "s": "1", "A": "A/s"}

# outputs of freecart_out, in this order (then the monitor values R_* of freecart.c, not exposed)
OUTPUTS = [
    ("th", "rad", "angle of the line corner -> wheel centre against the x axis (the paper's th)"),
    ("c", "m", "radial tyre compression at the corner, r - |W|"),
    ("al", "rad", "pitch angle of the cart, nose up positive"),
    ("d", "m", "penetration of the undeformed tyre into the lower ground (event indicator)"),
    ("F_N", "N", "normal force of the corner on the tyre (0 off the corner)"),
    ("F_fric", "N", "friction force of the corner on the tyre along t = (-sin th, cos th)"),
    ("v_s", "m/s", "slip velocity of the tyre's material point at the corner, |W| (th' + phi')"),
    ("F_ground", "N", "vertical force of the lower ground on the tyre"),
    ("H", "J", "K + U - T drive: cannot rise while T is constant"),
    ("xB", "m", "x of the centre of mass"),
    ("yB", "m", "y of the centre of mass"),
    ("vxB", "m/s", "horizontal velocity of the centre of mass"),
    ("x_o", "m", "x of the other axle"),
    ("E_tyre", "J", "elastic energy of the tyre relaxing off the corner, 1/2 k_c c_tyre^2 (0 on the corner)"),
    ("s", "1", "slip direction at the corner (+1, -1; 0 while sticking or off the corner)"),
    ("F_floor", "N", "friction force of the floor on the tyre along x (0 on a frictionless floor)"),
    ("v_g", "m/s", "slip velocity of the tyre's material point on the floor along x, x' - (y + h) phi'"),
    ("s_g", "1", "slip direction on the floor (+1, -1; 0 while sticking, off the floor or without floor friction)"),
    ("F_roll", "N", "rolling resistance of the other axle on the cart along x (0 without rolling resistance)"),
    ("N_o", "N", "vertical load of the other axle"),
    ("s_o", "1", "rolling direction of the other axle under rolling resistance (+1, -1; 0 while held or without it)"),
]
# local variables after the outputs: the event indicators, free.rules()'s switching functions g
# less build.ROOT_SHIFT (a condition holds where g > 0, i.e. z > -ROOT_SHIFT; FMI 3.0 names each)
INDICATORS = [
    ("z_ground", "m", "ground switch: -d while the tyre touches the lower ground, d off it (each z_* is "
                      "free.rules' g less ROOT_SHIFT)"),
    ("z_corner", "m", "corner switch: on the corner -min(k_c c, k_c c + k_d c') / k_c (contact ends where it "
                      "turns positive), off it c - c_tyre (contact starts where it turns positive)"),
    ("z_friction", None, "friction switch: while sticking |F_stick| - mu F_N_raw (N), while slipping "
                         "VS_BAND - s v_s (m/s), -1 off the corner"),
    ("z_floor", None, "floor friction switch: while sticking |F_gstick| - mu_g N_g (N), while slipping "
                      "VS_BAND - s_g v_g (m/s), -1 off the floor or without floor friction"),
    ("z_roll", None, "rolling resistance switch: while held |F_ostick| - c_rr N_o (N), while rolling "
                     "VS_BAND - s_o x_o' (m/s), -1 without rolling resistance"),
    ("z_domain", "m", "c - min(h, r): the model's domain ends where it turns positive"),
    ("z_top", "m", "x: the top is reached where it turns positive"),
]
_MONITOR = ["d", "corner", "F_N_raw", "v_s", "F_stick", "c"]
_START = ["i_c0", "i_o0"]      # the currents an inductive start takes (free "currents": i_start; 0 without)


def variables() -> list[Var]:
    """The free-wheel cart FMU's variable table."""
    P = WILHELM2007
    out = [Var("time", "time", 0, "s", "simulation time", "independent", "continuous")]
    for i, name in enumerate(free.PARAM_NAMES):
        if name in ("T0", "t_step"):
            continue
        if name == "h":
            out.append(Var(name, "param", i, "m", "step height (the lower ground is y = -h)", "parameter", "fixed",
                           "exact", DEFAULT_H))
        elif name == "mu":
            out.append(Var(name, "param", i, "1", "Coulomb friction coefficient at the corner", "parameter",
                           "fixed", "exact", freesim.MU_NO_SLIP))
        elif name == "c_rr":
            out.append(Var(name, "param", i, "1", "rolling resistance coefficient of the other axle (force over its "
                           "load; 0: none)", "parameter", "fixed", "exact", 0.0))
        elif name == "mu_g":
            out.append(Var(name, "param", i, "1", "Coulomb friction coefficient of the floor under the climbing "
                           "wheel (0: frictionless, the paper's floor)", "parameter", "fixed", "exact", 0.0))
        elif name == "wheel":
            out.append(Var(name, "param", i, "1", "the climbing wheel: 0 front (the rear axle rolls on the lower "
                           "ground), 1 rear (the front axle rolls on the upper ground)", "parameter", "fixed",
                           "exact", 0.0))
        elif name in free.MOTOR_PARAMS:
            key = name[len("motor_"):]
            spec = MOTOR_SPECS[key]
            start = freesim.motor_vector(None)[1 + MOTOR_NAMES.index(key)]
            out.append(Var(name, "param", i, _MOTOR_UNIT[spec.unit], f"drive train (with motor = true): {spec.doc}"
                           + (f"; {freesim.UNLIMITED:g} = unlimited" if key in ("V_s", "I_max") else ""),
                           "parameter", "fixed", "exact", start))
        elif name == "motor":
            out.append(Var(name, "pflag", i, None, "a DC motor + gearbox + current-limited driver on each driven "
                           "axle (motor_* parameters): T is then the driver's torque command at the wheel, or the "
                           "motor voltage with motor_voltage; false: T is the ideal wheel torque",
                           "parameter", "fixed", "exact", False))
        elif name == "motor_voltage":
            out.append(Var(name, "pflag", i, None, "with motor: the input T is the motor voltage in V (clipped to "
                           "motor_V_s), not a wheel torque command", "parameter", "fixed", "exact", False))
        elif name == "motor_inductive":
            out.append(Var(name, "pflag", i, None, "with motor and motor_L > 0: the armature currents are the "
                           "states i_c, i_o (L di/dt = v - R i - k w_m; the torque command through a 1 kHz current "
                           "loop); false: the current is algebraic", "parameter", "fixed", "exact", False))
        elif name in ("drive_climb", "drive_other"):
            doc = "the torque T acts on the climbing wheel" if name == "drive_climb" else \
                "the torque T acts on the other axle"
            out.append(Var(name, "pflag", i, None, doc, "parameter", "fixed", "exact", name == "drive_climb"))
        else:
            out.append(Var(name, "param", i, _UNIT[SPECS[name].unit], SPECS[name].doc, "parameter",
                           "tunable" if name in TUNABLE else "fixed", "exact", float(getattr(P, name))))
    out.append(Var("V_approach", "aux", 0, "m/s", "approach speed: 0 = standing start at rest in the stick "
                   "equilibrium under T; > 0 = rolling on the lower ground, the tyre touching the corner at t = 0",
                   "parameter", "fixed", "exact", 0.0))
    out.append(Var("T", "input", 0, "N.m", "drive torque between cart and each driven wheel (positive climbs)",
                   "input", "continuous", None, P.T0))
    for i, (name, unit, doc, nom) in enumerate(STATES):
        caus = "local" if name in ("x_dot", "y_dot", "phi_dot") else "output"
        out.append(Var(name, "state", i, unit, doc, caus, "continuous", "calculated", nominal=nom))
    for i, (name, unit, _, _) in enumerate(STATES):
        out.append(Var(f"der({name})", "deriv", i, _DUNITS[unit], f"time derivative of {name}", "local",
                       "continuous", "calculated", derivative_of=name))
    for i, (name, unit, doc) in enumerate(OUTPUTS):
        out.append(Var(name, "output", i, unit, doc, "output", "discrete" if name == "s" else "continuous",
                       "calculated"))
    for i, (name, unit, doc) in enumerate(INDICATORS, start=len(OUTPUTS)):
        out.append(Var(name, "output", i, unit, doc, "local", "continuous", None))
    for name, bit in MODE_BITS.items():
        doc = {"ground_contact": "the tyre rests on the lower ground", "corner_contact": "the corner pushes the tyre",
               "sticking": "the tyre sticks on the corner (no slip)",
               "floor_sticking": "the tyre sticks on the floor (rolls without slip; floor friction only)",
               "axle_held": "the other axle is held by its rolling resistance (rolling resistance only)"}[name]
        out.append(Var(name, "mode", bit, None, doc, "output", "discrete", "calculated"))
    return out


def _p_default() -> list[float]:
    return freesim.free_vector(WILHELM2007, DEFAULT_H, freesim.FreeOptions())


def _extra() -> list[str]:
    n = len(OUTPUTS) + len(INDICATORS)
    lines = ["/* positions in the output vector of freecart_out: outputs, indicators, then the monitor values and "
             "the start currents; the currents' places in the state vector */",
             f"#define Y_Z_GROUND {len(OUTPUTS)}", f"#define FREE_NRAW {n + len(_MONITOR) + len(_START)}"]
    lines += [f"#define R_{k.upper()} {n + i}" for i, k in enumerate(_MONITOR + _START)]
    lines += [f"#define X_{k.upper()} {X_CURRENTS + i}" for i, k in enumerate(free.CURRENTS)]
    lines += ["/* freecart_rules (free.rules): switching functions (free.CONDITIONS), switches (free.SWITCHES), "
              "monitors */", f"#define FREE_NCOND {len(free.CONDITIONS)}", f"#define FREE_NSWITCH {len(free.SWITCHES)}",
              *[f"#define G_{k.upper()} {i}" for i, k in enumerate(free.CONDITIONS)],
              "#define MON_SPEED 0", "#define MON_REST_STABLE 1", "#define MON_THROWN 2",
              f"#define FREE_VS_BAND {free.VS_BAND!r}", f"#define FREE_V_REST {free.V_REST!r}",
              "/* the solver's error norm (solver.c): a sum over every state, its mean over the states before the",
              " * currents (0 unless the drive is inductive) and, with a motor, the drive train's energies (the last",
              " * ones, 0 without): a run without them takes the steps it took before they were states */",
              f"#define MODEL_NX_NORM(m) ((m)->p[P_motor] != 0.0 ? {X_CURRENTS + len(DRIVE_STATES)} : {X_CURRENTS})"]
    return lines


_PART_BITS = ((0,), (1,), (2,), (3, 4), (5,), (6, 7), (8,), (9, 10))   # a part's bit, or its (+1, -1) bits


# mode_parts: a part is its bit less its (-1) bit; bit 11 of an integer mode is always 0
_POS = np.array([b[0] for b in _PART_BITS])
_NEG = np.array([b[1] if len(b) == 2 else 11 for b in _PART_BITS])


def _decode(mode):
    """The mode vector (gamma, kappa, stick, s, stick_g, s_g, stick_o, s_o) of the integer mode (see
    freecart.c) as CasADi expressions of the mode symbol."""
    bit = lambda k: ca.fmod(ca.floor(mode / 2 ** k), 2)
    return ca.vertcat(*[bit(b[0]) if len(b) == 1 else bit(b[0]) - bit(b[1]) for b in _PART_BITS])


def _expressions(cls: tuple | None = None) -> dict:
    """The FMU's equations on the integer mode; with a mode class (``mode_classes``) the mode's
    contact and stick parts are those constants (only the slip directions decoded from the mode)."""
    f = free.functions()
    x = ca.SX.sym("x", len(STATES))
    q, qd, cur = x[:3], x[3:6], x[X_CURRENTS:X_CURRENTS + len(free.CURRENTS)]
    p = ca.SX.sym("p", len(free.PARAM_NAMES))
    mode, T = ca.SX.sym("mode"), ca.SX.sym("T")
    mv = _decode(mode) if cls is None else _class_vector(mode, cls)
    z = f["accel"](q, qd, p, mv, T, cur)
    o = f["outputs"](q=q, qd=qd, p=p, mode=mv, T=T, i=cur)
    mon = f["monitor"](q=q, qd=qd, p=p, mode=mv, T=T, i=cur)
    currents = f["currents"](q=q, qd=qd, p=p, mode=mv, T=T, i=cur)
    gamma, kappa, st, s, st_g, s_g, st_o, s_o = (mv[i] for i in range(8))
    k = lambda n: p[free.PARAM_NAMES.index(n)]
    # the tyre off the corner (freesim.Release): massless, it relaxes through its damper from the
    # compression it had when the corner let go; on the corner c_tyre follows c
    c_tyre, k_c, k_d = x[10], k("k_c"), k("k_d")
    damped = k_d > 0
    k_d_safe = ca.if_else(damped, k_d, 1.0)
    relax = ca.if_else(damped, -c_tyre * k_c / k_d_safe, 0.0)
    heat = ca.if_else(damped, k_c ** 2 * c_tyre ** 2 / k_d_safe, 0.0)       # = -d/dt (1/2 k_c c_tyre^2)
    dx = ca.vertcat(qd, z[:3], o["power_in"],
                    2 * o["D"] - o["slip_power"] - o["floor_power"] - o["roll_power"] + (1 - kappa) * heat,
                    kappa * (1 - st) * s * o["v_s"], kappa * (1 - st) * s * s,
                    kappa * o["c_d"] + (1 - kappa) * relax,
                    gamma * (1 - st_g) * s_g * o["v_g"], -o["floor_power"], -o["roll_power"], currents["di"],
                    *[o[freesim.DRIVE_QUADS[q]] for q in DRIVE_STATES.values()])
    g = free.rules()(q=q, qd=qd, c_tyre=c_tyre, p=p, mode=mv, T=T, i=cur)["g"]
    vals = {**{k_: o[k_] for k_ in o}, "vxB": mon["vxB"], "s": kappa * (1 - st) * s, "s_g": gamma * (1 - st_g) * s_g, "s_o": (1 - st_o) * s_o,
            "E_tyre": (1 - kappa) * 0.5 * k_c * c_tyre ** 2,
            **{f"z_{'domain' if kind == 'invalid' else kind}": g[i] - ROOT_SHIFT
               for i, kind in enumerate(free.CONDITIONS)}}
    y = ca.vertcat(*[vals[row[0]] for row in OUTPUTS + INDICATORS])
    extra = ca.vertcat(*[mon[k] for k in _MONITOR], currents["i_start"])
    return {"x": x, "u": T, "p": p, "mode": mode, "mv": mv, "dx": dx, "y": y, "extra": extra, "f": f}


def symbolic() -> dict:
    """The FMU's equations as CasADi expressions (source of the Jacobian code and the dependencies)."""
    e = _expressions()
    return {k: e[k] for k in ("x", "u", "p", "mode", "mv", "dx", "y")}


CSE = {"cse": True}


def generate_casadi(dest: Path) -> Path:
    """Write freecart_casadi.c: right-hand side, outputs with monitor values, the two statics."""
    e = _expressions()
    x, p, mode, T, f = e["x"], e["p"], e["mode"], e["u"], e["f"]
    ode = ca.Function("freecart_ode", [x, p, mode, T], [ca.densify(e["dx"])], ["x", "p", "mode", "T"], ["dx"], CSE)
    outs = ca.Function("freecart_out", [x, p, mode, T], [ca.densify(ca.vertcat(e["y"], e["extra"]))],
                       ["x", "p", "mode", "T"], ["y"], CSE)
    xy, gamma = ca.SX.sym("xy", 2), ca.SX.sym("gamma")
    res, jac, u = f["static_floor"](xy, p, gamma, T)
    static = ca.Function("freecart_static", [xy, p, gamma, T], [ca.densify(res), ca.densify(jac), u],
                         ["xy", "p", "gamma", "T"], ["res", "J", "u"], CSE)
    yv = ca.SX.sym("y")
    gres, gjac = f["ground_static"](yv, p)
    ground = ca.Function("freecart_ground_static", [yv, p], [gres, gjac], ["y", "p"], ["res", "J"], CSE)
    return generate_functions(dest, "freecart_casadi", (ode, outs, static, ground, rules_function(e)))


def mode_parts(mode) -> np.ndarray:
    """The mode vectors of ``_decode`` as rows (8, n) of the integer modes ``mode`` (n,), in numbers."""
    m = np.asarray(mode, dtype=float).ravel().astype(np.int64)
    bits = (m[None, :] >> np.arange(12)[:, None]) & 1                 # no BLAS: it wakes its threads
    return (bits[_POS] - bits[_NEG]).astype(float)


def _encode(mv):
    """The integer mode (see freecart.c) of a mode vector (gamma, kappa, stick, s)."""
    return mv[0] + 2 * mv[1] + 4 * mv[2] + 8 * (mv[3] > 0) + 16 * (mv[3] < 0) + 32 * mv[4] + 64 * (mv[5] > 0) \
        + 128 * (mv[5] < 0) + 256 * mv[6] + 512 * (mv[7] > 0) + 1024 * (mv[7] < 0)


def rules_function(e: dict | None = None) -> ca.Function:
    """``freecart_rules``: free.rules() on the FMU's state vector and integer mode: the switching
    functions g (free.CONDITIONS, a condition holds where g > 0), the integer mode each switch of
    free.SWITCHES leads to, the tyre's compression after it, and the verdict monitors speed,
    rest_stable and thrown.  The C model layer and the native engine take every switching rule from
    here: none is written in C."""
    e = e or _expressions()
    x, p, mode, T = e["x"], e["p"], e["mode"], e["u"]
    R = free.rules()(q=x[:3], qd=x[3:6], c_tyre=x[10], p=p, mode=e["mv"], T=T,
                     i=x[X_CURRENTS:X_CURRENTS + len(free.CURRENTS)])
    nxt = ca.vertcat(*[_encode(R["next"][:, i]) for i in range(len(free.SWITCHES))])
    return ca.Function("freecart_rules", [x, p, mode, T],
                       [ca.densify(R["g"]), ca.densify(nxt), ca.densify(R["c_tyre_next"]),
                        ca.densify(ca.vertcat(R["speed"], R["rest_stable"], R["thrown"]))],
                       ["x", "p", "mode", "T"], ["g", "next", "c_tyre_next", "monitors"], CSE)


# Mode classes (the native engine's specialised code, pysim/native/build.py): which contacts hold and
# which of them stick, the slip directions left to the mode.  The all-mode functions evaluate every
# mode's terms and select; a class's own right-hand side and switching functions keep only its terms
# (about half the operations).  Generated from the same expressions, they give the same numbers up to
# rounding; a mode outside every class (no such mode is reached) takes the all-mode functions.
CLASS_CORNER = ((0, 0), (1, 1), (1, 0))                          # (kappa, stick): off, sticking, slipping
CLASS_FLOOR = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 0, 1))       # (gamma, floor stick, slipping on the floor)
CLASS_ROLL = ((0, 0), (1, 0), (0, 1))                            # (other axle held, rolling against resistance)
N_MODES = 2 ** 11                                                # the integer mode's 11 bits (see freecart.c)


def mode_classes() -> list[tuple]:
    """The mode classes: (corner, floor, roll) of CLASS_CORNER x CLASS_FLOOR x CLASS_ROLL."""
    return [(c, f, r) for c in CLASS_CORNER for f in CLASS_FLOOR for r in CLASS_ROLL]


def _class_vector(mode, cls):
    (kappa, stick), (gamma, st_g, slip_g), (st_o, roll) = cls
    v = _decode(mode)
    return ca.vertcat(gamma, kappa, stick, v[3] if kappa and not stick else 0, st_g, v[5] if slip_g else 0,
                      st_o, v[7] if roll else 0)


def class_of(mode: int) -> int:
    """The position in ``mode_classes()`` of the integer mode's class, -1 if it is in none (both bits
    of a direction set, a slip direction without slip, ...)."""
    if not 0 <= mode < N_MODES:
        return -1
    gamma, kappa, stick, s, st_g, s_g, st_o, s_o = (int(v) for v in mode_parts([mode])[:, 0])
    if _encode((gamma, kappa, stick, s, st_g, s_g, st_o, s_o)) != mode:
        return -1
    cls = ((kappa, stick), (gamma, st_g, int(s_g != 0)), (st_o, int(s_o != 0)))
    classes = mode_classes()
    if cls not in classes or (s != 0) != (kappa == 1 and stick == 0):
        return -1
    return classes.index(cls)


def class_functions() -> list[tuple[ca.Function, ca.Function]]:
    """Per mode class (``mode_classes()``): its right-hand side ``free_ode_<k>`` and the switching
    functions of free.SWITCHES ``free_g_<k>`` (the first rows of freecart_rules' g), both on
    (x, p, mode, T) as freecart_ode and freecart_rules."""
    out = []
    for k, cls in enumerate(mode_classes()):
        e = _expressions(cls)
        args, names = [e["x"], e["p"], e["mode"], e["u"]], ["x", "p", "mode", "T"]
        g = rules_function(e)(*args)[0][:len(free.SWITCHES)]
        out.append((ca.Function(f"free_ode_{k}", args, [ca.densify(e["dx"])], names, ["dx"], CSE),
                    ca.Function(f"free_g_{k}", args, [ca.densify(g)], names, ["g"], CSE)))
    return out


# freesim's quadratures start at 0 in every start; the rest of the start state (stick statics or
# the rolling approach) is computed from the parameters and the torque
_INTEGRALS = ("W_torque", "E_dissipated", "slip_distance", "slip_time", *DRIVE_STATES)


def initial_state_deps(vars_: list[Var]) -> dict[str, list[str]]:
    """What each start state and the mode are computed from at initialisation."""
    every = [v.name for v in vars_ if v.causality in ("parameter", "input")]
    return {v.name: [] if v.name in _INTEGRALS else every for v in vars_ if v.kind in ("state", "mode")}


SPEC = Spec(key="freecart", id=MODEL_ID,
            description="Free-wheel cart climbing a step: free wheel centre and spin, unilateral corner with "
                        "Coulomb stick/slip (CasADi model equations, pysim FMI layer)",
            generated="freecart_casadi", variables=variables, generate=generate_casadi,
            p_names=tuple(free.PARAM_NAMES), p_default=_p_default, extra_defines=_extra, nz=len(free.CONDITIONS),
            indicator=tuple(row[0] for row in INDICATORS),
            symbolic=symbolic, initial_state_deps=initial_state_deps, about=lambda: _docs.freecart_about(),
            draw=lambda path: _docs.draw_freecart(path))


def build(out_dir: Path | None = None, only_if_changed: bool = False) -> dict:
    """Build the FreeWheelCart FMUs (FMI 3.0 and 2.0, ME + CS) into ``out_dir`` (default fmu/build)."""
    return _build([SPEC], out_dir, only_if_changed=only_if_changed)


# ----------------------------------------------------------------------------------------------
# driver
# ----------------------------------------------------------------------------------------------
_REAL_PARAMS = tuple(v.name for v in variables() if v.kind == "param")
_BOOL_PARAMS = ("drive_climb", "drive_other", "motor", *free.DRIVER_FLAGS)
_X = ("x", "y", "phi", "x_dot", "y_dot", "phi_dot", *free.CURRENTS)     # freesim's state rows (the currents: 0 unless states)
_READ = ("x", "y", "phi", "x_dot", "y_dot", "phi_dot", "W_torque", "E_dissipated", "slip_distance", "slip_time",
         "c_tyre", "E_tyre", "floor_slip_distance", "E_floor", "E_roll", *free.CURRENTS, *DRIVE_STATES,
         "c", "s", "s_g", "s_o", "z_domain", "z_top")


def parameter_values(params: CartParams, h: float, options: freesim.FreeOptions) -> tuple[dict, dict]:
    """Start values of the FMU's real and Boolean parameters for a cart, step height and options."""
    p = dict(zip(free.PARAM_NAMES, freesim.free_vector(params, h, options)))
    real = {k: float(p[k]) for k in _REAL_PARAMS}
    real["V_approach"] = float(options.approach_speed)
    return real, {k: bool(p[k]) for k in _BOOL_PARAMS}


class FreeCartCS(CoSimFMU):
    """The FreeWheelCart Co-Simulation FMU, initialised under the torque ``T_init``."""

    def __init__(self, params: CartParams, h: float, options: freesim.FreeOptions, T_init: float, *,
                 version: str = "3", rtol: float = DEFAULT_RTOL):
        real, flags = parameter_values(params, h, options)
        try:
            super().__init__(SPEC, {**real, "T": float(T_init)}, version=version, rtol=rtol, flags=flags)
        except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status; the FMU logged why
            detail = self.messages[-1] if getattr(self, "messages", None) else str(exc)
            raise SimulationError(f"the FreeWheelCart FMU refused the start: {detail}") from None

    def outputs(self) -> dict[str, float]:
        """The states, the outputs the driver needs and the mode parts."""
        out = dict(zip(_READ, self.get(_READ)))
        bools = self.fmu.getBoolean([self.vr[k] for k in MODE_BITS])
        out.update({k: float(bool(b)) for k, b in zip(MODE_BITS, bools)})
        return out


def _mode_of(out: dict) -> tuple:
    return (out["ground_contact"], out["corner_contact"], out["sticking"], out["s"], out["floor_sticking"], out["s_g"],
            out["axle_held"], out["s_o"])


events_between = freesim.events_between          # freesim's event names for a mode change old -> new


class _Windows:
    """freesim's failure rules and where it applies them: the ends of its integration windows, which
    start at WINDOW_FIRST after every switch (and at the start), grow tenfold up to WINDOW, and are
    cut at the ends of the torque input's segments.  At a window end, once the torque is constant:
    thrown back (off the corner, the other axle not driven, the centre of mass moving back so far that
    the wheel can no longer reach the corner), or at rest (the wheel centre's speed below V_REST over
    the window's samples, and free.rules' ``rest_stable``)."""

    def __init__(self, params: CartParams, h: float, options: freesim.FreeOptions, tin: TorqueInput,
                 t_max: float, t0: float):
        self.p = freesim.free_vector(params, h, options)
        self.t_const = tin.t_const
        self.bounds = [tb for _, tb, _, _ in tin.segments(t_max)]
        self.win = freesim.WINDOW_FIRST
        self.open(t0)

    def _segment_end(self, t: float) -> float:
        return next((tb for tb in self.bounds if tb > t + 1e-12), self.bounds[-1] if self.bounds else t)

    def open(self, t: float):
        """A window from t (after a switch: call restart first)."""
        self.start = t
        self.end = min(t + self.win, self._segment_end(t))
        self.speed = 0.0

    def restart(self, t: float):
        """A switch at t: the next window is WINDOW_FIRST long."""
        self.win = freesim.WINDOW_FIRST
        self.open(t)

    def sample(self, t: float, out: dict) -> str | None:
        """Feed a sample (in time order); at a window end, the failure it proves, if any."""
        self.speed = max(self.speed, math.hypot(out["x_dot"], out["y_dot"]))
        if t < self.end - 1e-12:
            return None
        why = None
        if t >= self.t_const - 1e-12:      # free.rules' verdict monitors at the sample
            x = np.array([[out[k]] for k in _X])
            rules = freesim.evaluate_rules(x, self.p, _mode_of(out), [out["T"]], [out["c_tyre"]])
            if rules["thrown"].ravel()[0] > 0:
                why = "thrown back"
            elif self.speed < free.V_REST and rules["rest_stable"].ravel()[0] > 0:
                why = "at rest"
        self.win = min(freesim.WINDOW, 10 * self.win)
        self.open(t)
        self.speed = math.hypot(out["x_dot"], out["y_dot"])          # the window's first sample
        return why


def _ends(out: dict) -> str | None:
    """The end condition of free.ENDS that holds (its switching function, an FMU indicator, > 0)."""
    for kind in free.ENDS:
        if out["z_domain" if kind == "invalid" else "z_" + kind] + ROOT_SHIFT > 0:
            return kind
    return None


def _result(params, h, tin, options, rows, events, verdict, invalid_reason, stats, backend):
    t = np.array([r["t"] for r in rows])
    X = np.array([[r[k] for r in rows] for k in _X[:freesim.N_Q + (len(free.CURRENTS) if options.inductive else 0)]])
    M = np.array([[r[k] for r in rows] for k in ("ground_contact", "corner_contact", "sticking", "s", "floor_sticking",
                                                 "s_g", "axle_held", "s_o")])
    col = lambda k: np.array([r[k] for r in rows])
    # the drive's energies since the torque starts to change (the FMU integrates the preload's
    # standstill current before it, which IDAS and native do not)
    since = lambda k: np.where(t < tin.t_start, 0.0, col(k) - np.interp(tin.t_start, t, col(k)))
    energies = {q: since(k) for k, q in DRIVE_STATES.items()} if options.motor is not None else None
    return freesim.FreeResult(verdict=verdict, params=params, h=h, torque_input=tin, options=options, events=events,
                              t=t, x=X, mode=M, work_in=col("W_torque"), dissipated=col("E_dissipated"),
                              slip_distance=col("slip_distance"), slip_time=col("slip_time"), torque=col("T"),
                              tyre_energy=col("E_tyre"), floor_slip_distance=col("floor_slip_distance"),
                              floor_dissipated=col("E_floor"), rolling_dissipated=col("E_roll"), stats=stats, invalid_reason=invalid_reason,
                              backend=backend, drive_energies=energies)


def _check(params, h, tin: TorqueInput, options, t_max):
    if tin.kind not in ("step", "ramp"):
        raise InputError("the free-wheel FMU driver takes step and ramp torque inputs")
    h = freesim.check_case(params, h, tin, options)
    t_max = tin.horizon(t_max)
    return h, t_max


def _invalid_reason(out: dict, t: float) -> str:
    return f"the tyre compression reached the step height (c = {out['c'] * 1e3:.4g} mm at t = {t:.6g} s)"


def _simulate_cs(params, h, tin, options, version, t_max, rtol, dt):
    rows, events = [], []
    verdict, invalid_reason = "undecided", ""
    n_steps = n_located = 0
    with FreeCartCS(params, h, options, tin.T0, version=version, rtol=rtol) as fmu:
        def record(out, T):
            out = {**out, "t": fmu.t, "T": T}
            rows.append(out)
            return out

        record(fmu.outputs(), tin.T0)
        if tin.t_start > 0:                       # at rest under the preload until the torque changes
            fmu.set({"T": tin.T0})
            fmu.do_step(tin.t_start)
            n_steps += 1
            record(fmu.outputs(), tin.T0)
        t0 = fmu.t
        windows = _Windows(params, h, options, tin, t_max, t0)
        windows.speed = math.hypot(rows[-1]["x_dot"], rows[-1]["y_dot"])
        k = 1
        while verdict == "undecided" and fmu.t < t_max - 1e-12:
            while t0 + k * dt <= fmu.t + 1e-12:
                k += 1
            t_next = min(t0 + k * dt, windows.end, t_max)      # the grid, freesim's window ends, the end
            before = rows[-1]
            span = t_next - fmu.t
            T = float(tin.value(fmu.t + 0.5 * span))
            fmu.set({"T": T})
            out, located, n = fmu.step_locating(
                span, lambda o: _mode_of(o) != _mode_of(before) or _ends(o) is not None)
            n_steps += 1
            n_located += n
            if located:                          # the first point past the switch, top or domain limit
                out = record(out, T)
                end = _ends(out)
                if end == "top":
                    events.append({"t": fmu.t, "kind": "top"})
                    verdict = "climbed"
                elif end == "invalid":
                    invalid_reason = _invalid_reason(out, fmu.t)
                    events.append({"t": fmu.t, "kind": "invalid"})
                    verdict = "invalid"
                else:
                    events += events_between(fmu.t, _mode_of(before), _mode_of(out))
                    windows.restart(fmu.t)
                    windows.speed = math.hypot(out["x_dot"], out["y_dot"])
                continue
            out = record(out, T)
            why = windows.sample(fmu.t, out)
            if why:
                events.append({"t": fmu.t, "kind": why})
                verdict = "failed"
        messages = list(fmu.messages)
    stats = {"fmu": fmu_file(SPEC, version), "fmi_version": version, "interface": "CoSimulation",
             "communication_step": dt, "steps": n_steps, "locating_steps": n_located, "rtol": rtol,
             "log_messages": messages[-5:]}
    return rows, events, verdict, invalid_reason, stats


def _judge_rows(rows, params, h, options, tin, t_max):
    """Events and verdict of ME samples (fmpy records every event before and after the update): the
    window ends are taken at the first sample at or after them."""
    events, verdict, invalid_reason, keep = [], "undecided", "", len(rows)
    t_first = tin.t_start
    i0 = next((i for i, r in enumerate(rows) if r["t"] >= t_first - 1e-12), 0)
    windows = _Windows(params, h, options, tin, t_max, rows[i0]["t"])
    windows.speed = math.hypot(rows[i0]["x_dot"], rows[i0]["y_dot"])
    for i in range(i0 + 1, len(rows)):
        row, prev = rows[i], rows[i - 1]
        end = _ends(row)
        if end:
            key = "z_top" if end == "top" else "z_domain"
            w = (-ROOT_SHIFT - prev[key]) / (row[key] - prev[key]) if row[key] != prev[key] else 1.0
            te = prev["t"] + w * (row["t"] - prev["t"])          # the crossing (at an event row: that row)
            events.append({"t": te, "kind": end})
            verdict = "climbed" if end == "top" else "invalid"
            if end == "invalid":
                invalid_reason = _invalid_reason(row, te)
            keep = i + 1
            break
        if _mode_of(row) != _mode_of(prev):
            events += events_between(row["t"], _mode_of(prev), _mode_of(row))
            windows.restart(row["t"])
            windows.speed = math.hypot(row["x_dot"], row["y_dot"])
            continue
        why = windows.sample(row["t"], row)
        if why:
            events.append({"t": row["t"], "kind": why})
            verdict, keep = "failed", i + 1
            break
    return rows[:keep], events, verdict, invalid_reason


def _cvode_rtol(rtol: float, options: freesim.FreeOptions) -> float:
    """The relative tolerance handed to fmpy's CVODE.  Its error norm is the root mean square over every
    state (absolute tolerances rtol x nominal); without an inductive drive the currents i_c, i_o stay 0
    with zero error, without a motor the drive train's energies too, and they would only dilute the mean:
    rtol is scaled by the root of the share of the other states, so that the norm over those, and with it
    every step, is the one before they were states (the solver.c engine does the same with MODEL_NX_NORM)."""
    active = X_CURRENTS + (len(free.CURRENTS) if options.inductive else 0) \
        + (len(DRIVE_STATES) if options.motor is not None else 0)
    return rtol * math.sqrt(active / len(STATES))


def _simulate_me(params, h, tin, options, version, t_max, rtol, dt):
    import fmpy
    real, flags = parameter_values(params, h, options)
    start = {**real, **flags, "T": tin.T0}
    if tin.kind == "step":
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_on, tin.T1), (t_max + 1.0, tin.T1)]
    else:
        table = [(0.0, tin.T0), (tin.t_on, tin.T0), (tin.t_const, tin.T1), (t_max + 1.0, tin.T1)]
    signal = np.array(table, dtype=[("time", np.float64), ("T", np.float64)])
    names = list(_READ) + list(MODE_BITS) + ["T"]
    path = fmu_file(SPEC, version)
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    live: list[dict] = []

    def finished(t, recorder):
        """Stop once the recorded samples decide the run (judged again on all of them below)."""
        fmu = recorder.fmu
        get = fmu.getFloat64 if version == "3" else fmu.getReal
        out = dict(zip(_READ, get([vr[k] for k in _READ])))
        out.update({k: float(bool(b)) for k, b in zip(MODE_BITS, fmu.getBoolean([vr[k] for k in MODE_BITS]))})
        out.update(t=t, T=float(tin.value(t)))
        live.append(out)
        if _ends(out):
            return False
        if len(live) % 50 == 0 and t >= tin.t_const:
            return _judge_rows(live, params, h, options, tin, t_max)[2] == "undecided"
        return True

    try:
        res = fmpy.simulate_fmu(path, fmi_type="ModelExchange", start_time=0.0, stop_time=t_max,
                                output_interval=dt, relative_tolerance=_cvode_rtol(rtol, options),
                                start_values=start, input=signal,
                                output=names, step_finished=finished)
    except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status
        raise SimulationError(f"the model-exchange FMU failed: {str(exc).splitlines()[0]}") from None
    rows = [{**{k: float(r[k]) for k in names}, "t": float(r["time"])} for r in res]
    rows, events, verdict, invalid_reason = _judge_rows(rows, params, h, options, tin, t_max)
    stats = {"fmu": path, "fmi_version": version, "interface": "ModelExchange", "output_interval": dt,
             "rtol": rtol, "samples": len(rows)}
    return rows, events, verdict, invalid_reason, stats


def simulate_free_fmu(params: CartParams, h: float, torque_input: TorqueInput,
                      options: freesim.FreeOptions = freesim.FreeOptions(), version: str = "3",
                      interface: str = "cs", t_max: float | None = None, *, rtol: float = DEFAULT_RTOL,
                      dt: float = DEFAULT_DT) -> freesim.FreeResult:
    """The free-wheel cart through the FreeWheelCart FMU (``interface`` "cs": Co-Simulation stepped
    at ``dt`` with every switch located to 1e-10 s; "me": Model Exchange with fmpy's CVODE), as a
    ``freesim.FreeResult`` with freesim's verdict rules: climbed at x >= 0, invalid at c >= min(h, r),
    failed at rest or thrown back once the torque is constant, judged where freesim judges them, at
    the ends of its integration windows (CS: communication points; ME: the first sample after)."""
    if version not in ("2", "3"):
        raise InputError(f"unknown FMI version {version!r} (2, 3)")
    if interface not in ("cs", "me"):
        raise InputError(f"unknown interface {interface!r} (cs, me)")
    tin = torque_input
    h, t_max = _check(params, h, tin, options, t_max)
    wall0 = time.perf_counter()
    run = _simulate_cs if interface == "cs" else _simulate_me
    rows, events, verdict, invalid_reason, stats = run(params, h, tin, options, version, t_max, rtol, dt)
    stats["wall_s"] = time.perf_counter() - wall0
    return _result(params, h, tin, options, rows, events, verdict, invalid_reason, stats, f"fmu-{interface}")
