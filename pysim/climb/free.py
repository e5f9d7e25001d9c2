"""Equations of the free-wheel cart (docs/free_model.md), written once, as CasADi expressions.

The paper's model (``model``) ties the climbing wheel to the corner and lets it roll there.  Here
the wheel centre W = (x, y) is free and the wheel has its own spin angle phi (clockwise positive)
and spin inertia J_w, so that the wheel can slip on the corner (Coulomb friction with a stick/slip
switch), leave it and hit it again (a unilateral spring-damper), arrive with speed, be the rear
wheel, or be pushed by the other axle.  The corner C is the origin, the lower ground y = -h.

Modes (numbers, so that one generated function serves every mode):

* ``gamma``: 1 while the tyre penetrates the lower ground (the paper's law, d > 0);
* ``kappa``: 1 while the corner pushes the tyre (c > 0 and k_c c + k_d c' > 0);
* ``stick``: 1 while the tyre sticks on the corner (theta' + phi' = 0, multiplier lam);
* ``s``: slip direction (+1, -1; 0 when sticking or off the corner): friction -s mu F_N;
* ``stick_g``, ``s_g``: the same at the floor under the climbing wheel (friction -s_g mu_g N_g; both 0
  off the floor or on a frictionless floor);
* ``stick_o``, ``s_o``: the other axle held by its rolling resistance, or rolling with direction s_o
  against -s_o c_rr N_o (both 0 without rolling resistance).

Run options in the parameter vector after the paper model's: ``mu`` (corner friction coefficient),
``wheel`` (0: the front wheel climbs, the rear axle rolls on the lower ground; 1: the rear wheel
climbs, the front axle rolls on the upper ground), ``drive_climb`` and ``drive_other`` (1 where the
torque T acts: on the climbing wheel, on the other axle), ``mu_g`` (floor friction coefficient) and
``c_rr`` (rolling resistance coefficient of the other axle), then the drive train: ``motor`` (1: a DC
motor + gearbox + current-limited driver of ``pysim.climb.drive`` on each driven axle, 0: the ideal
torque source, exactly), its values ``motor_R`` ... ``motor_I_max`` (drive.MOTOR_NAMES) and the
driver's variant DRIVER_FLAGS: ``motor_voltage`` (1: T is the motor voltage in V; 0: the driver's
wheel torque command in N m) and ``motor_inductive`` (1: the currents CURRENTS are states, the last
input of every function here, with the rates ``currents`` gives; 0: the current is algebraic and
that input unused).  Each driven wheel gets drive.drive_terms' wheel torque (drive.drive_variants)
at its own speed relative to the cart (the climbing wheel phi' + al', the other axle x_o'/r + al'),
and the rotor and gearbox add J_r w^2 / 2 (J_r = J_m N^2 + J_g) to the kinetic energy, so the
reflected inertia acts on the wheel's spin.  The statics take the drive's wheel torque at standstill
with the current settled.

The equations of motion follow from the Lagrangian by automatic differentiation; in stick the
constraint is adjoined with its multiplier:

    M qdd - st G^T lam = f + (1 - st) Q_slip,      st G qdd + (1 - st) lam = -st G' qd

with G = d(theta + phi)/dq.  The friction force on the tyre along t = (-sin th, cos th) is lam/rho
in stick and -s mu F_N in slip.  The floor's stick (v_g = x' - (y + h) phi' = 0, multiplier lam_g)
and the other axle's hold (x_o' = 0, multiplier lam_o) are adjoined the same way.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca

from .drive import MOTOR_NAMES, drive_variants
from .model import PARAM_NAMES as PAPER_NAMES, compile_function

__all__ = ["OPTION_NAMES", "PARAM_NAMES", "MODE_NAMES", "FreeSymbols", "geometry", "symbols", "functions",
           "compiled", "SWITCHES", "ENDS", "CONDITIONS", "VS_BAND", "V_REST", "rules"]

OPTION_NAMES = ["mu", "wheel", "drive_climb", "drive_other", "mu_g", "c_rr"]
# the drive train (pysim.climb.drive): ``motor`` 1 with a motor (0: the ideal torque source, exactly),
# then the motor parameters (drive.MOTOR_NAMES, prefixed), one motor + gearbox + driver per driven axle,
# and the driver's variant (DRIVER_FLAGS, 0 or 1): the input T is the motor voltage (V), the current a state
MOTOR_PARAMS = [f"motor_{n}" for n in MOTOR_NAMES]
DRIVER_FLAGS = ["motor_voltage", "motor_inductive"]
OPTION_NAMES += ["motor"] + MOTOR_PARAMS + DRIVER_FLAGS
PARAM_NAMES = PAPER_NAMES + OPTION_NAMES
MODE_NAMES = ["gamma", "kappa", "stick", "s", "stick_g", "s_g", "stick_o", "s_o"]
# the armature currents (A) of the climbing wheel's and the other axle's motor: the last input of the
# model's functions; states only with the inductance (motor_inductive), else unused (pass zeros)
CURRENTS = ["i_c", "i_o"]


@dataclass
class FreeSymbols:
    q: ca.SX
    qd: ca.SX
    z: ca.SX             # (qdd, lam, lam_g, lam_o)
    p: ca.SX
    mode: ca.SX          # MODE_NAMES
    torque: ca.SX
    i: ca.SX             # CURRENTS: the motors' armature currents (A), states with the inductance
    e: dict


def _P(p) -> dict:
    return {n: p[i] for i, n in enumerate(PARAM_NAMES)}


def geometry(q, p) -> dict:
    """Positions from q = (x, y, phi) and the parameter vector (docs/free_model.md)."""
    P = _P(p)
    x, y = q[0], q[1]
    w = P["wheel"]
    sigma = 1 - 2 * w
    y_o = P["r"] - (1 - w) * P["h"]            # centre height of the other axle
    al = ca.asin(sigma * (y - y_o) / P["b"])
    ux, uy = ca.cos(al), ca.sin(al)
    nx, ny = -uy, ux
    lever = w * P["b"] - P["c_x"]
    xB = x + lever * ux + P["c_y"] * nx
    yB = y + lever * uy + P["c_y"] * ny
    x_o = x - sigma * P["b"] * ux
    rho = ca.sqrt(x ** 2 + y ** 2)
    th = ca.atan2(y, x)
    return dict(al=al, xB=xB, yB=yB, x_o=x_o, y_o=y_o, rho=rho, th=th, c=P["r"] - rho,
                d=P["r"] - P["h"] - y, sigma=sigma)


@lru_cache(maxsize=None)
def symbols() -> FreeSymbols:
    q = ca.SX.sym("q", 3)
    qd = ca.SX.sym("qd", 3)
    z = ca.SX.sym("z", 6)
    qdd, lam, lam_g, lam_o = z[:3], z[3], z[4], z[5]
    p = ca.SX.sym("p", len(PARAM_NAMES))
    mode = ca.SX.sym("mode", len(MODE_NAMES))
    gamma, kappa, st, s, st_g, s_g, st_o, s_o = (mode[i] for i in range(8))
    T = ca.SX.sym("T")
    cur = ca.SX.sym("i", len(CURRENTS))
    P = _P(p)
    G = geometry(q, p)

    def rate(expr):
        return ca.jtimes(expr, q, qd)

    vB = ca.vertcat(rate(G["xB"]), rate(G["yB"]))
    al_d, c_d, d_d, th_d = rate(G["al"]), rate(G["c"]), rate(G["d"]), rate(G["th"])
    phi_d = qd[2]
    x_o_d = rate(G["x_o"])
    kinetic = 0.5 * P["m"] * ca.dot(vB, vB) + 0.5 * P["I"] * al_d ** 2 + 0.5 * P["J_w"] * phi_d ** 2
    U_corner = kappa * 0.5 * P["k_c"] * G["c"] ** 2
    U_ground = gamma * 0.5 * P["k_v"] * G["d"] ** 2
    U_gravity = P["m"] * P["g"] * G["yB"]
    U = U_corner + U_ground + U_gravity
    D = kappa * 0.5 * P["k_d"] * c_d ** 2 + gamma * 0.5 * P["k_dv"] * d_d ** 2
    # the torque's coordinates: the climbing wheel's angle and the other axle's rolling angle, both
    # relative to the cart; the ideal source's work is T d(drive)
    ang_c = q[2] + G["al"]
    ang_o = G["x_o"] / P["r"] + G["al"]
    drive = P["drive_climb"] * ang_c + P["drive_other"] * ang_o
    # the drive train (pysim.climb.drive): each driven axle's wheel torque from the input T (the wheel
    # torque command, or the voltage with motor_voltage) and that wheel's speed relative to the cart, the
    # current algebraic or (motor_inductive) the state cur; its rotor and gearbox turn with the wheel
    # (relative to the cart), so J_r = J_m N^2 + J_g adds J_r w^2 / 2 to the kinetic energy
    motor = P["motor"] == 1
    mp = ca.vertcat(*[p[PARAM_NAMES.index(n)] for n in MOTOR_PARAMS])
    # the current is a state only with an inductance (motor_inductive with motor_L = 0 is the algebraic current)
    volt = P["motor_voltage"]
    ind = ca.if_else(ca.logic_and(P["motor_inductive"] == 1, P["motor_L"] > 0), 1, 0)
    w_c, w_o = rate(ang_c), rate(ang_o)
    d_c, d_o = (drive_variants(T, w, i, mp, volt, ind) for w, i in ((w_c, cur[0]), (w_o, cur[1])))
    d_r = drive_variants(T, ca.SX(0), ca.SX(0), mp, volt, 0)       # at standstill, the current settled
    # the currents the drive settles to at the wheels' speeds (L di/dt = 0: the algebraic variant), the
    # start of an inductive current
    i_steady = [drive_variants(T, w, ca.SX(0), mp, volt, 0)["i"] for w in (w_c, w_o)]
    T_c = ca.if_else(motor, d_c["T_w"], T)                 # wheel torques, N m (= T exactly without a motor)
    T_o = ca.if_else(motor, d_o["T_w"], T)
    T_rest = ca.if_else(motor, d_r["T_w"], T)              # the wheel torque at standstill (statics)
    J_r = ca.if_else(motor, mp[MOTOR_NAMES.index("J_m")] * mp[MOTOR_NAMES.index("N")] ** 2
                     + mp[MOTOR_NAMES.index("J_g")], 0)
    kinetic = kinetic + 0.5 * J_r * (P["drive_climb"] * w_c ** 2 + P["drive_other"] * w_o ** 2)
    Q_T = P["drive_climb"] * T_c * ca.gradient(ang_c, q) + P["drive_other"] * T_o * ca.gradient(ang_o, q)
    power_in = P["drive_climb"] * T_c * w_c + P["drive_other"] * T_o * w_o
    dc, do = P["drive_climb"], P["drive_other"]
    on = ca.if_else(motor, 1, 0)
    inductive = on * ind
    L_m = mp[MOTOR_NAMES.index("L")]
    drive_out = {"i_c": on * dc * d_c["i"], "i_o": on * do * d_o["i"], "w_m_c": on * dc * d_c["w_m"],
                 "w_m_o": on * do * d_o["w_m"], "T_w_c": dc * T_c, "T_w_o": do * T_o,
                 "v_c": on * dc * d_c["v"], "v_o": on * do * d_o["v"],
                 "E_magnetic": inductive * 0.5 * L_m * (dc * cur[0] ** 2 + do * cur[1] ** 2),
                 "sat_drive": on * ca.fmax(dc * d_c["sat"], do * d_o["sat"]),
                 **{f"{k}_drive": on * (dc * d_c[k] + do * d_o[k]) for k in ("P_el", "P_cu", "P_gear", "P_fric")}}
    # the currents' rates (A/s; 0 when algebraic, without a motor and on an axle not driven)
    di = ca.vertcat(inductive * dc * d_c["di"], inductive * do * d_o["di"])
    i_start = ca.vertcat(inductive * dc * i_steady[0], inductive * do * i_steady[1])
    F_N_raw = P["k_c"] * G["c"] + P["k_d"] * c_d           # radial force the spring-damper would give
    F_N = kappa * F_N_raw
    v_s = G["rho"] * (th_d + phi_d)                        # slip of the tyre's material point at C
    jac_vs = ca.vertcat(-q[1] / G["rho"], q[0] / G["rho"], G["rho"])   # d v_s / d qd
    F_slip = -s * P["mu"] * F_N
    Q_slip = kappa * (1 - st) * F_slip * jac_vs
    # the floor under the climbing wheel: the tyre's material point at (x, -h) slides along x with v_g
    R_g = q[1] + P["h"]                                    # = r - d: wheel centre to floor contact
    v_g = qd[0] - R_g * phi_d
    jac_vg = ca.vertcat(1, 0, -R_g)                        # d v_g / d qd
    F_ground_raw = P["k_v"] * G["d"] + P["k_dv"] * d_d     # vertical force the ground spring-damper would give
    N_g = gamma * ca.fmax(F_ground_raw, 0)                 # normal force of the floor (never a pull)
    F_gslip = -s_g * P["mu_g"] * N_g
    Q_gslip = gamma * (1 - st_g) * F_gslip * jac_vg

    L = kinetic - U
    mom = ca.gradient(L, qd)
    M = ca.jacobian(mom, qd)
    f = -ca.jacobian(mom, q) @ qd + ca.gradient(L, q) - ca.gradient(D, qd) + Q_T
    Gc = ca.gradient(G["th"] + q[2], q).T                   # stick constraint theta' + phi' = 0
    Gdot_qd = ca.dot(qd, ca.jacobian(ca.gradient(G["th"], q), q) @ qd)
    Gg = jac_vg.T                                           # floor stick constraint v_g = 0
    Ggdot_qd = -qd[1] * phi_d
    F_fric = st * lam / G["rho"] + (1 - st) * kappa * F_slip     # friction on the tyre along t
    # the other axle: rolling resistance c_rr N_o against its motion, held (up to c_rr N_o) at rest.
    # N_o, the axle's vertical load (a constraint force of the coordinates), from the vertical momentum
    # of the cart: m yB'' = N_o + F_ground + (corner force)_y - m g; linear in z like the rest
    Go = ca.gradient(G["x_o"], q).T                          # x_o' = Go qd
    Godot_qd = ca.dot(qd, ca.jacobian(ca.gradient(G["x_o"], q), q) @ qd)
    yB_dd = ca.gradient(G["yB"], q).T @ qdd + ca.dot(qd, ca.jacobian(ca.gradient(G["yB"], q), q) @ qd)
    F_corner_y = F_N * q[1] / G["rho"] + F_fric * q[0] / G["rho"]
    N_o = P["m"] * yB_dd + P["m"] * P["g"] - gamma * F_ground_raw - F_corner_y
    F_oslip = -s_o * P["c_rr"] * N_o
    res_dyn = (M @ qdd - st * Gc.T * lam - st_g * Gg.T * lam_g - st_o * Go.T * lam_o - f - Q_slip - Q_gslip
               - (1 - st_o) * F_oslip * Go.T)
    res_con = st * (Gc @ qdd + Gdot_qd) + (1 - st) * lam
    res_con_g = st_g * (Gg @ qdd + Ggdot_qd) + (1 - st_g) * lam_g
    res_con_o = st_o * (Go @ qdd + Godot_qd) + (1 - st_o) * lam_o
    residual = ca.vertcat(res_dyn, res_con, res_con_g, res_con_o)
    F_roll = st_o * lam_o + (1 - st_o) * F_oslip                 # rolling resistance on the cart along x
    roll_power = F_roll * x_o_d                                  # <= 0: heat in the other axle's rolling
    slip_power = kappa * F_fric * v_s             # <= 0: heat at the corner (in stick on the band's slip, see floor_power)
    F_floor = st_g * lam_g + (1 - st_g) * gamma * F_gslip        # friction of the floor on the tyre along x
    # <= 0: heat at the floor, the friction's power on the slip (in stick on the slip velocity the
    # switch left, |v_g| <= VS_BAND, which the stick constraint keeps: counted so that the balance closes)
    floor_power = F_floor * v_g
    e = dict(G, vB=vB, al_d=al_d, c_d=c_d, d_d=d_d, th_d=th_d, x_o_d=x_o_d, kinetic=kinetic,
             U_corner=U_corner, U_ground=U_ground, U_gravity=U_gravity, U=U, D=D, drive=drive,
             power_in=power_in, F_N_raw=F_N_raw, F_N=F_N, v_s=v_s, F_fric=F_fric, slip_power=slip_power,
             F_ground=gamma * F_ground_raw, F_ground_raw=F_ground_raw, N_g=N_g, R_g=R_g, v_g=v_g, F_floor=F_floor,
             floor_power=floor_power, N_o=N_o, F_roll=F_roll, roll_power=roll_power, M=M, f=f, Gc=Gc, Gdot_qd=Gdot_qd,
             residual=residual, H=kinetic + U - T_rest * drive, T_rest=T_rest, J_r=J_r, di=di, i_start=i_start,
             **drive_out)
    return FreeSymbols(q=q, qd=qd, z=z, p=p, mode=mode, torque=T, i=cur, e=e)


# ----------------------------------------------------------------------------------------------
# the hybrid model: switching functions, transitions, resets and verdict monitors, written once
# ----------------------------------------------------------------------------------------------
SWITCHES = ("ground", "corner", "friction", "floor", "roll")   # mode switches, taken in this order where they coincide
ENDS = ("invalid", "top")                     # conditions that end a run (before any switch, in this order)
CONDITIONS = SWITCHES + ENDS                  # the order of the rows of ``rules()["g"]``
VS_BAND = 1e-9           # m/s: a slip velocity below this counts as zero (a contact starts sticking; a slip ends)
V_REST = 1e-4            # m/s: the wheel centre counts as at rest below this speed


@lru_cache(maxsize=None)
def rules() -> ca.Function:
    """The free model's hybrid rules as one CasADi function of (q, qd, c_tyre, p, mode, T).

    ``c_tyre`` is the tyre's own compression (= c while the corner pushes; off the corner it relaxes,
    see docs/free_model.md).  Outputs:

    * ``g`` (7): one switching function per condition of CONDITIONS; the condition holds where its
      value is > 0 (a sign change is an event for a root finder):
      ground: the tyre's contact with the lower ground changes (d > 0 while it touches);
      corner: the corner stops pushing (min(k_c c, k_c c + k_d c') < 0) or, off it, the compression
      c catches up with the relaxing tyre's; friction: in stick, the friction needed exceeds mu F_N;
      in slip, the slip velocity falls to the band VS_BAND or reverses; floor and roll: the same for
      the floor under the climbing wheel (-1 off it or with mu_g = 0) and for the other axle's rolling
      resistance (-1 with c_rr = 0); top: the wheel centre passes
      over the corner (x > 0); invalid: the compression exceeds min(h, r) (the model's domain).
    * ``next`` (8 x 5): the mode (MODE_NAMES) each switch of SWITCHES leads to.  A switch
      happens where its condition holds and its ``next`` differs from the present mode.
    * ``c_tyre_next`` (5): the tyre's compression after each switch (reset at a corner switch: the
      corner's c on contact, max(c, 0) when it lets go).
    * monitors of the verdict rules: ``speed`` (m/s) of the wheel centre, ``rest_stable`` (1 where a
      sticking state would rest in a stable equilibrium: the stiffness of the effective potential in
      (x, y) positive definite, or its curvature along the curve a floor stick or a held axle leaves;
      1 in every other mode), ``thrown`` (> 0 where the cart is thrown back: off the corner, nothing
      can drive it back (the other axle not driven, the floor frictionless or the climbing wheel not
      driven), its centre of mass moving back and so far behind that the wheel can no longer reach
      the corner)."""
    S = symbols()
    f = functions()
    q, qd, p, mode, T, cur = S.q, S.qd, S.p, S.mode, S.torque, S.i
    c_tyre = ca.SX.sym("c_tyre")
    P = _P(p)
    gamma, kappa, st, s, st_g, s_g, st_o, s_o = (mode[i] for i in range(8))
    mon = f["monitor"](q=q, qd=qd, p=p, mode=mode, T=T, i=cur)
    d, corner, F_N_raw, v_s, F_stick, c = (mon[k] for k in ("d", "corner", "F_N_raw", "v_s", "F_stick", "c"))
    v_g, F_gstick, N_g = mon["v_g"], mon["F_gstick"], mon["N_g"]
    v_o, F_ostick, N_o = mon["v_o"], mon["F_ostick"], mon["N_o"]
    on = kappa == 1
    floor = P["mu_g"] > 0                                    # the floor has friction at all
    rolling = P["c_rr"] > 0                                  # the other axle has rolling resistance
    g = ca.vertcat(
        (1 - 2 * gamma) * d,
        ca.if_else(on, -corner / P["k_c"], c - c_tyre),
        ca.if_else(on, ca.if_else(st == 1, ca.fabs(F_stick) - P["mu"] * F_N_raw, VS_BAND - s * v_s), -1.0),
        ca.if_else(ca.logic_and(gamma == 1, floor),
                   ca.if_else(st_g == 1, ca.fabs(F_gstick) - P["mu_g"] * N_g, VS_BAND - s_g * v_g), -1.0),
        ca.if_else(rolling, ca.if_else(st_o == 1, ca.fabs(F_ostick) - P["c_rr"] * N_o, VS_BAND - s_o * v_o), -1.0),
        c - ca.fmin(P["h"], P["r"]),
        q[0])
    holds = ca.fabs(F_stick) <= P["mu"] * F_N_raw            # the corner can hold the wheel: stick
    fr_stick = ca.if_else(holds, 1, 0)
    fr_s = ca.if_else(holds, 0, -ca.sign(F_stick))
    holds_g = ca.fabs(F_gstick) <= P["mu_g"] * N_g           # the floor can hold the wheel: stick
    fl_stick = ca.if_else(holds_g, 1, 0)
    fl_s = ca.if_else(holds_g, 0, -ca.sign(F_gstick))
    holds_o = ca.fabs(F_ostick) <= P["c_rr"] * N_o          # the rolling resistance can hold the axle
    ro_stick = ca.if_else(holds_o, 1, 0)
    ro_s = ca.if_else(holds_o, 0, -ca.sign(F_ostick))
    ro = ca.vertcat(st_o, s_o)                               # the other axle's mode as it is
    fl = ca.vertcat(st_g, s_g)                               # the floor's friction mode as it is
    co = ca.vertcat(kappa, st, s)                            # the corner's
    landing = ca.if_else(floor, ca.if_else(ca.fabs(v_g) > VS_BAND, ca.vertcat(0, ca.sign(v_g)),
                                           ca.vertcat(fl_stick, fl_s)), ca.vertcat(0, 0))
    nxt_ground = ca.if_else(gamma == 1, ca.vertcat(0, co, 0, 0, ro), ca.vertcat(1, co, landing, ro))
    rolling_in = ca.fabs(v_s) > VS_BAND                      # a contact starts slipping where it arrives sliding
    nxt_corner = ca.if_else(on, ca.vertcat(gamma, 0, 0, 0, fl, ro),
                            ca.if_else(rolling_in, ca.vertcat(gamma, 1, 0, ca.sign(v_s), fl, ro),
                                       ca.vertcat(gamma, 1, fr_stick, fr_s, fl, ro)))
    nxt_friction = ca.if_else(st == 1, ca.vertcat(gamma, kappa, 0, -ca.sign(F_stick), fl, ro),
                              ca.vertcat(gamma, kappa, fr_stick, fr_s, fl, ro))
    nxt_floor = ca.if_else(st_g == 1, ca.vertcat(gamma, co, 0, -ca.sign(F_gstick), ro),
                           ca.vertcat(gamma, co, fl_stick, fl_s, ro))
    nxt_roll = ca.if_else(st_o == 1, ca.vertcat(gamma, co, fl, 0, -ca.sign(F_ostick)),
                          ca.vertcat(gamma, co, fl, ro_stick, ro_s))
    nxt = ca.horzcat(nxt_ground, nxt_corner, nxt_friction, nxt_floor, nxt_roll)
    c_next = ca.vertcat(c_tyre, ca.if_else(on, ca.fmax(c, 0), c), c_tyre, c_tyre, c_tyre)
    _, J = f["static"](q[:2], p, gamma, T)
    Js = 0.5 * (J + J.T)
    stable = ca.logic_and(Js[0, 0] > 0, Js[0, 0] * Js[1, 1] - Js[0, 1] ** 2 > 0)
    on_floor = ca.logic_and(gamma == 1, st_g == 1)          # sticking on the floor too: rest on its curve
    held = st_o == 1                                         # the other axle held: rest on its line
    stable_floor = f["stable_on"](q[:2], p, T, gamma, 0) > 0
    stable_held = f["stable_on"](q[:2], p, T, gamma, 1) > 0
    stable_more = ca.if_else(ca.logic_and(on_floor, held), 1,             # locked: no motion is left
                             ca.if_else(on_floor, stable_floor, ca.if_else(held, stable_held, stable)))
    rest_stable = ca.if_else(ca.logic_and(on, st == 1), stable_more, 1)
    lever = P["wheel"] * P["b"] - P["c_x"]
    reach = ca.sqrt(lever ** 2 + P["c_y"] ** 2)               # |W - B|
    # thrown back: nothing horizontal can bring the cart back (the other axle not driven, and the floor
    # frictionless or the climbing wheel not driven)
    free_back = ca.logic_and(P["drive_other"] == 0, ca.logic_or(P["mu_g"] == 0, P["drive_climb"] == 0))
    thrown = ca.if_else(ca.logic_and(ca.logic_and(kappa == 0, free_back), mon["vxB"] < 0),
                        -(mon["xB"] + reach) - P["r"], -1.0)
    return ca.Function("free_rules", [q, qd, c_tyre, p, mode, T, cur],
                       [g, nxt, c_next, mon["speed"], rest_stable, thrown],
                       ["q", "qd", "c_tyre", "p", "mode", "T", "i"],
                       ["g", "next", "c_tyre_next", "speed", "rest_stable", "thrown"])


OUTPUTS = ["al", "al_d", "xB", "yB", "x_o", "y_o", "rho", "th", "th_d", "c", "c_d", "d", "d_d", "F_N", "F_N_raw",
           "F_ground", "v_s", "F_fric", "kinetic", "U_corner", "U_ground", "U_gravity", "H", "power_in",
           "slip_power", "D", "v_g", "F_floor", "N_g", "floor_power", "N_o", "F_roll", "roll_power"]
DRIVE_OUTPUTS = ["i_c", "i_o", "w_m_c", "w_m_o", "T_w_c", "T_w_o", "sat_drive", "P_el_drive", "P_cu_drive",
                 "P_gear_drive", "P_fric_drive", "v_c", "v_o", "E_magnetic"]
OUTPUTS += DRIVE_OUTPUTS


@lru_cache(maxsize=None)
def functions() -> dict[str, ca.Function]:
    """Numerical CasADi functions of the free-wheel model (not compiled)."""
    S = symbols()
    E = S.e
    A = ca.jacobian(E["residual"], S.z)                    # the residual is linear in z
    rhs = -ca.substitute(E["residual"], S.z, ca.DM.zeros(6))
    z_expl = ca.solve(A, rhs)
    args = [S.q, S.qd, S.p, S.mode, S.torque, S.i]
    names = ["q", "qd", "p", "mode", "T", "i"]
    f = {"residual": ca.Function("free_residual", [S.q, S.qd, S.z, S.p, S.mode, S.torque, S.i], [E["residual"]],
                                 ["q", "qd", "z", "p", "mode", "T", "i"], ["res"]),
         "accel": ca.Function("free_accel", args, [z_expl], names, ["z"]),
         # the currents' rates (A/s) and the currents the drive settles to at the wheels' speeds (A; the
         # start of an inductive current): zeros without the inductance
         "currents": ca.Function("free_currents", args, [E["di"], E["i_start"]], names, ["di", "i_start"])}
    # the stick friction forces whatever the present mode (for the switch tests): at the corner with
    # the floor's mode as it is, at the floor (on it) with the corner's mode as it is
    m = S.mode
    z_stick = ca.substitute(z_expl, S.mode, ca.vertcat(m[0], 1, 1, 0, m[4:8]))
    F_stick = z_stick[3] / E["rho"]
    F_gstick = ca.substitute(z_expl, S.mode, ca.vertcat(1, m[1], m[2], m[3], 1, 0, m[6], m[7]))[4]
    # the other axle held, the rest as it is: the force that holds it and its load then
    held = ca.vertcat(m[:6], 1, 0)
    F_ostick = ca.substitute(z_expl, S.mode, held)[5]
    N_o_held = ca.substitute(ca.substitute(E["N_o"], S.z, z_expl), S.mode, held)
    N_g_on = ca.substitute(E["N_g"], S.mode[0], 1)
    Eo = [ca.substitute(E[k], S.z, z_expl) for k in OUTPUTS]
    f["outputs"] = ca.Function("free_outputs", args, Eo, names, OUTPUTS)
    k_c = S.p[PARAM_NAMES.index("k_c")]
    f["monitor"] = ca.Function(
        "free_monitor", args,
        [E["d"], E["d_d"], ca.fmin(k_c * E["c"], E["F_N_raw"]), E["F_N_raw"], E["v_s"], F_stick, E["c"],
         E["H"], ca.norm_2(S.qd[:2]), E["xB"], E["vB"][0], E["v_g"], F_gstick, N_g_on, E["x_o_d"], F_ostick,
         N_o_held],
        names, ["d", "d_d", "corner", "F_N_raw", "v_s", "F_stick", "c", "H", "speed", "xB", "vxB", "v_g",
                "F_gstick", "N_g", "v_o", "F_ostick", "N_o"])
    # statics in stick on the corner: phi = -theta, coordinates (x, y)
    xy = ca.SX.sym("xy", 2)
    q_st = ca.vertcat(xy, -ca.atan2(xy[1], xy[0]))
    V = ca.substitute(E["U"] - E["T_rest"] * E["drive"], S.q, q_st)
    V = ca.substitute(V, S.mode[1], 1)
    gV = ca.gradient(V, xy)
    J_V = ca.jacobian(gV, xy)
    f["static"] = ca.Function("free_static", [xy, S.p, S.mode[0], S.torque], [gV, J_V],
                              ["xy", "p", "gamma", "T"], ["res", "jac"])
    f["static_floor"] = _static_floor(S, q_st, xy, gV, J_V)
    f["stable_on"] = _stable_on(S, q_st, xy, V, gV, J_V)
    # vertical equilibrium on the lower ground, off the corner (start of an approach)
    yv = ca.SX.sym("y")
    qv = ca.vertcat(-1.0, yv, 0.0)
    Vg = ca.substitute(ca.substitute(E["U"], S.mode, ca.vertcat(1, 0, 0, 0, 0, 0, 0, 0)), S.q, qv)
    f["ground_static"] = ca.Function("free_ground_static", [yv, S.p], [ca.gradient(Vg, yv), ca.hessian(Vg, yv)[0]],
                                     ["y", "p"], ["res", "jac"])
    # rigid wheel rolling on the corner (c = 0, phi = -theta): virtual work T d(drive) = m g d yB
    th = ca.SX.sym("th")
    r = S.p[PARAM_NAMES.index("r")]
    q_r = ca.vertcat(r * ca.cos(th), r * ca.sin(th), -th)
    yB_r, drive_r = (ca.substitute(E[k], S.q, q_r) for k in ("yB", "drive"))
    m_g = S.p[PARAM_NAMES.index("m")] * S.p[PARAM_NAMES.index("g")]
    T_rigid = m_g * ca.jacobian(yB_r, th) / ca.jacobian(drive_r, th)
    f["static_rigid"] = ca.Function("free_static_rigid", [th, S.p], [T_rigid, ca.substitute(E["al"], S.q, q_r)],
                                    ["th", "p"], ["T", "al"])
    return f


def _static_floor(S, q_st, xy, gV, J_V) -> ca.Function:
    """The standing start on floor and corner: both contacts stick, each carrying the same fraction u
    of its friction limit, in the same sense about the wheel axle (the member of the one-parameter
    family of equilibria with the largest margin against slip; docs/free_model.md).  At rest the
    friction forces are F_c = u mu k_c c (corner, along t) and F_g = -u mu_g k_v d (floor, along x), and
    the generalized forces balance the potential's gradient, grad V = F_c dv_s/dqd + F_g dv_g/dqd.  Its
    phi row gives u, the (x, y) rows the residual in xy; ``u`` is returned too (|u| <= 1: the contacts
    hold).  Without floor friction (mu_g = 0 or the tyre off the floor) the residual is ``static``'s
    (the corner alone, F_g = 0) to the last bit."""
    E, P = S.e, _P(S.p)
    gamma = S.mode[0]
    sub = lambda e: ca.substitute(ca.substitute(e, S.mode[1], 1), S.q, q_st)
    gq = sub(ca.gradient(E["U"] - E["T_rest"] * E["drive"], S.q))
    x, y = xy[0], xy[1]
    rho, c, d = sub(E["rho"]), sub(E["c"]), sub(E["d"])
    A_c = P["mu"] * P["k_c"] * c                          # friction limits at rest, N
    A_g = gamma * P["mu_g"] * P["k_v"] * ca.fmax(d, 0)
    R_g = y + P["h"]
    u = gq[2] / (A_c * rho + A_g * R_g)
    res = ca.vertcat(gq[0] - u * (-A_c * y / rho - A_g), gq[1] - u * A_c * x / rho)
    alone = ca.logic_or(P["mu_g"] == 0, gamma == 0)
    res_out = ca.if_else(alone, gV, res)
    jac_out = ca.if_else(alone, J_V, ca.jacobian(res, xy))
    return ca.Function("free_static_floor", [xy, S.p, gamma, S.torque], [res_out, jac_out, u],
                       ["xy", "p", "gamma", "T"], ["res", "jac", "u"])


def _stable_on(S, q_st, xy, V, gV, J_V) -> ca.Function:
    """Stiffness of a rest sticking on the corner with one more constraint a . d(x, y) = 0 in the
    (x, y) plane of the corner's stick (phi = -theta): ``which`` 0, the floor's stick
    (v_g = 0 with phi' = -theta': a = (1 + R_g theta_x, R_g theta_y)), 1, the other axle held
    (x_o' = 0: a = grad x_o).  The potential W along the constraint's curve: d2W/ds2 =
    t' J t - lam t' (da/dxy) t with t = (-a_y, a_x) and lam = grad W . a / |a|^2 (> 0: a stable rest)."""
    P = _P(S.p)
    which = ca.SX.sym("which")
    th = ca.atan2(xy[1], xy[0])
    R_g = xy[1] + P["h"]
    a_floor = ca.vertcat(1 + R_g * ca.jacobian(th, xy)[0], R_g * ca.jacobian(th, xy)[1])
    a_axle = ca.gradient(ca.substitute(S.e["x_o"], S.q, q_st), xy)
    a = ca.if_else(which == 0, a_floor, a_axle)
    t = ca.vertcat(-a[1], a[0])
    lam = ca.dot(gV, a) / ca.dot(a, a)
    Da = ca.jacobian(a, xy)
    k = ca.dot(t, J_V @ t) - lam * ca.dot(t, Da @ t)
    k = ca.substitute(k, S.mode[0], ca.if_else(which == 0, 1, S.mode[0]))
    return ca.Function("free_stable_on", [xy, S.p, S.torque, S.mode[0], which], [k], ["xy", "p", "T", "gamma", "which"],
                       ["k"])


@lru_cache(maxsize=None)
def compiled(name: str, n: int = 1) -> ca.Function:
    """A function of `functions()`, evaluated column-wise over n columns, compiled with gcc."""
    return compile_function(rules() if name == "rules" else functions()[name], n)
