"""Equations of the step-climbing cart, written once, as CasADi expressions.

Coordinates (Wilhelm et al. 2007, Figs. 1 and 3, with the conventions of docs/model.md):

* the step corner C is the origin, the lower ground is the line y = -h, the vehicle comes from the
  left (-x) and climbs to the right;
* the front wheel centre is F = R (cos th, sin th) with the effective radius R = r - c, where c is
  the radial tyre compression; th starts above 90 deg and climbing means th falls to 90 deg;
* the rear wheel pin slides on the horizontal line y = e = r - h, so the pitch angle al (nose up
  positive) follows from b sin(al) = y_F - e: it is eliminated, al = al(th, c);
* the centre of mass is B = F - c_x (cos al, sin al) + c_y (-sin al, cos al);
* the ground penetration of the front tyre is d = e - R sin th; the ground spring-damper acts only
  while d > 0 (the paper's contact-switching text has this sign reversed);
* the drive torque T acts between the massless wheel and the cart; rolling on the corner turns the
  wheel with the line CF, so its virtual work is T (d al - d th) (eqs. 12-13): Q_al = +T, Q_th = -T.

The equations of motion are obtained from the Lagrangian L = K - U and the Rayleigh function D by
automatic differentiation (nothing is expanded by hand): with p = dL/dqd,

    (dp/dqd) qdd + (dp/dq) qd - dL/dq + dD/dqd - Q = 0.

The printed equations (18)-(20), (38)-(39) of the paper contain errors (doubled translational
inertia, mixed k_v/k_d, missing signs of the dissipative forces); they are not used.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca

from ..core.jit import jit_options
from .params import SPECS

__all__ = ["PARAM_NAMES", "Symbols", "geometry", "symbols", "functions", "compile_function", "compiled",
           "SWITCHES", "ENDS", "CONDITIONS", "rules"]

PARAM_NAMES = list(SPECS) + ["h"]      # CasADi parameter vector: cart parameters, then step height


@dataclass
class Symbols:
    q: ca.SX
    qd: ca.SX
    qdd: ca.SX
    p: ca.SX
    contact: ca.SX
    torque: ca.SX
    e: dict              # named expressions


def _param(p: ca.SX, name: str) -> ca.SX:
    return p[PARAM_NAMES.index(name)]


def geometry(th, c, p):
    """Positions as functions of (th, c) and the parameter vector: one definition for everything."""
    P = {n: _param(p, n) for n in PARAM_NAMES}
    R = P["r"] - c
    e = P["r"] - P["h"]
    xF, yF = R * ca.cos(th), R * ca.sin(th)
    s = (yF - e) / P["b"]
    al = ca.asin(s)
    xB = xF - P["c_x"] * ca.cos(al) - P["c_y"] * ca.sin(al)
    yB = yF - P["c_x"] * ca.sin(al) + P["c_y"] * ca.cos(al)
    xR = xF - P["b"] * ca.cos(al)
    d = e - yF
    return dict(R=R, e=e, xF=xF, yF=yF, al=al, xB=xB, yB=yB, xR=xR, d=d)


@lru_cache(maxsize=None)
def symbols() -> Symbols:
    th, c = ca.SX.sym("th"), ca.SX.sym("c")
    q = ca.vertcat(th, c)
    qd = ca.SX.sym("qd", 2)
    qdd = ca.SX.sym("qdd", 2)
    p = ca.SX.sym("p", len(PARAM_NAMES))
    contact = ca.SX.sym("contact")         # 1 while the tyre touches the lower ground, else 0
    torque = ca.SX.sym("T")                # drive torque on the wheel, N m (positive climbs)
    P = {n: _param(p, n) for n in PARAM_NAMES}
    G = geometry(th, c, p)

    def rate(expr):
        return ca.jtimes(expr, q, qd)

    vB = ca.vertcat(rate(G["xB"]), rate(G["yB"]))
    al_d = rate(G["al"])
    d_d = rate(G["d"])
    c_d = qd[1]

    kinetic = 0.5 * P["m"] * ca.dot(vB, vB) + 0.5 * P["I"] * al_d ** 2
    U_corner = 0.5 * P["k_c"] * c ** 2
    U_ground = contact * 0.5 * P["k_v"] * G["d"] ** 2
    U_gravity = P["m"] * P["g"] * G["yB"]
    U = U_corner + U_ground + U_gravity
    D = 0.5 * P["k_d"] * c_d ** 2 + contact * 0.5 * P["k_dv"] * d_d ** 2     # Rayleigh function
    Q = torque * ca.jacobian(G["al"] - th, q).T                                # virtual work T (dal - dth)

    L = kinetic - U
    mom = ca.gradient(L, qd)
    M = ca.jacobian(mom, qd)
    residual = M @ qdd + ca.jacobian(mom, q) @ qd - ca.gradient(L, q) + ca.gradient(D, qd) - Q

    F_ground = contact * (P["k_v"] * G["d"] + P["k_dv"] * d_d)   # vertical force of the ground on the wheel
    F_N = P["k_c"] * c + P["k_d"] * c_d                          # radial force of the corner (eq. 35)
    F_T = torque / G["R"]                                        # tangential force at the corner (eq. 36)
    # Vertical components of the corner force on the wheel (Fig. 6).  The normal part pushes along
    # C->F, n = (cos th, sin th).  A positive torque spins the wheel clockwise, so the corner's
    # friction on the wheel points along -t, t = (-sin th, cos th): vertical part -F_T cos th.
    F_N_vert = F_N * ca.sin(th)
    F_T_vert = -F_T * ca.cos(th)
    e = dict(G, vB=vB, al_d=al_d, d_d=d_d, kinetic=kinetic, U=U, U_corner=U_corner, U_ground=U_ground,
             U_gravity=U_gravity, D=D, Q=Q, M=M, residual=residual, power_in=torque * (al_d - qd[0]),
             F_ground=F_ground, F_N=F_N, F_T=F_T, F_N_vert=F_N_vert, F_T_vert=F_T_vert)
    return Symbols(q=q, qd=qd, qdd=qdd, p=p, contact=contact, torque=torque, e=e)


@lru_cache(maxsize=None)
def functions() -> dict[str, ca.Function]:
    """Numerical CasADi functions of the model (not compiled; cheap to call from Python)."""
    S = symbols()
    E = S.e
    rhs = -ca.substitute(E["residual"], S.qdd, ca.DM.zeros(2))          # M qdd = rhs
    qdd_expl = ca.solve(E["M"], rhs)
    args = [S.q, S.qd, S.p, S.contact, S.torque]
    names = ["q", "qd", "p", "contact", "T"]
    f = {
        "residual": ca.Function("residual", [S.q, S.qd, S.qdd, S.p, S.contact, S.torque],
                                [E["residual"]], ["q", "qd", "qdd", "p", "contact", "T"], ["res"]),
        "accel": ca.Function("accel", args, [qdd_expl], names, ["qdd"]),
        "mass": ca.Function("mass", [S.q, S.p], [E["M"]], ["q", "p"], ["M"]),
    }
    # static force balance: generalised forces at rest (zero velocity), should vanish at equilibrium
    static = ca.substitute(E["residual"], ca.vertcat(S.qd, S.qdd), ca.DM.zeros(4))
    f["static"] = ca.Function("static", [S.q, S.p, S.contact, S.torque], [static],
                              ["q", "p", "contact", "T"], ["res"])
    f["static_jac"] = ca.Function("static_jac", [S.q, S.p, S.contact, S.torque],
                                  [ca.jacobian(static, S.q), ca.jacobian(static, S.torque)],
                                  ["q", "p", "contact", "T"], ["dq", "dT"])
    outs = ["al", "al_d", "d", "d_d", "R", "xF", "yF", "xB", "yB", "xR", "kinetic", "U_corner",
            "U_ground", "U_gravity", "D", "F_ground", "F_N", "F_T", "F_N_vert", "F_T_vert", "power_in"]
    f["outputs"] = ca.Function("outputs", args, [E[k] for k in outs], names, outs)
    # Effective potential of a constant torque, V = U - T (al - th), with the ground term switched
    # on by penetration (max(d, 0)), and the total energy H = K + V.  H never increases while T is
    # constant (the dampers only dissipate), which is what the failure test rests on.
    th, c = S.q[0], S.q[1]
    U_ground_pen = 0.5 * _param(S.p, "k_v") * ca.fmax(E["d"], 0) ** 2
    V = E["U_corner"] + U_ground_pen + E["U_gravity"] - S.torque * (E["al"] - th)
    f["landscape"] = ca.Function("landscape", [S.q, S.p, S.torque],
                                 [V, ca.gradient(V, c), ca.hessian(V, c)[0]], ["q", "p", "T"],
                                 ["V", "V_c", "V_cc"])
    # quasi-static equilibrium along the climb: V_q = 0 solved for (c, T) at a given th, with the
    # ground contact as a given mode (each branch is smooth)
    Vq = ca.gradient(E["U"] - S.torque * (E["al"] - th), S.q)
    cT = ca.vertcat(c, S.torque)
    f["quasi_static"] = ca.Function("quasi_static", [S.q, S.p, S.contact, S.torque],
                                    [Vq, ca.jacobian(Vq, cT), E["d"]],
                                    ["q", "p", "contact", "T"], ["V_q", "dV_q_dcT", "d"])
    # rigid wheel (c = 0): virtual work m g dyB - T (dal - dth) = 0 along the climb
    yB0, al0 = ca.substitute([E["yB"], E["al"]], [c], [ca.SX(0)])
    T_rigid = _param(S.p, "m") * _param(S.p, "g") * ca.jacobian(yB0, th) / (ca.jacobian(al0, th) - 1)
    f["static_rigid"] = ca.Function("static_rigid", [th, S.p], [T_rigid, al0], ["th", "p"], ["T", "al"])
    f["monitor"] = ca.Function("monitor", [S.q, S.qd, S.p, S.torque],
                               [E["d"], E["d_d"], E["kinetic"] + V, E["F_N"]], ["q", "qd", "p", "T"],
                               ["d", "d_d", "H", "F_N"])
    f["geometry"] = ca.Function("geometry", [S.q, S.p], [E["d"], E["al"], E["yB"]], ["q", "p"], ["d", "al", "yB"])
    return f


def compile_function(f: ca.Function, n: int = 1) -> ca.Function:
    """``f`` compiled with gcc (jit), evaluated column-wise over n columns when n > 1 (a loop over
    one copy of f in the generated code)."""
    if n == 1:
        return ca.Function(f"{f.name()}_c", f.sx_in(), f.call(f.sx_in()), f.name_in(), f.name_out(), jit_options())
    ins = [ca.MX.sym(f.name_in(i), f.size1_in(i), f.size2_in(i) * n) for i in range(f.n_in())]
    outs = f.map(n)(*ins)
    outs = outs if isinstance(outs, (list, tuple)) else [outs]
    return ca.Function(f"{f.name()}_{n}", ins, list(outs), f.name_in(), f.name_out(), jit_options())


# ----------------------------------------------------------------------------------------------
# the hybrid model: switching functions and transitions, written once
# ----------------------------------------------------------------------------------------------
SWITCHES = ("ground",)                       # the one mode switch: the tyre's contact with the lower ground
ENDS = ("compressed", "left_corner", "top")  # conditions that end a run (in this order, before the switch)
CONDITIONS = SWITCHES + ENDS                 # the order of the rows of ``rules()["g"]``


@lru_cache(maxsize=None)
def rules() -> ca.Function:
    """The paper model's hybrid rules as one CasADi function of (q, qd, p, contact).

    ``g`` (4): a switching function per condition of CONDITIONS, the condition holding where it is
    > 0: ground: the contact with the lower ground changes (the tyre touches while d > 0);
    compressed: the tyre compression exceeds min(h, r) (out of the model's domain); left_corner:
    c < 0, the tyre's spring would have to pull (the wheel leaves the corner: out of the domain);
    top: the wheel passes the top of the step, th < 90 deg.  ``next``: the contact mode after the
    ground switch.  The energy-barrier failure proof is not a switching rule: it compares the
    energy with a barrier computed for the run (``simulate.energy_barrier``)."""
    S = symbols()
    E = S.e
    th, c = S.q[0], S.q[1]
    g = ca.vertcat((1 - 2 * S.contact) * E["d"],
                   c - ca.fmin(_param(S.p, "h"), _param(S.p, "r")),
                   -c,
                   ca.pi / 2 - th)
    return ca.Function("cart_rules", [S.q, S.qd, S.p, S.contact], [g, 1 - S.contact],
                       ["q", "qd", "p", "contact"], ["g", "next"])


@lru_cache(maxsize=None)
def compiled(name: str, n: int = 1) -> ca.Function:
    """A function of `functions()` (or ``rules``), evaluated column-wise over n columns, compiled with gcc."""
    return compile_function(rules() if name == "rules" else functions()[name], n)
