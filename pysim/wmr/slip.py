"""Kinematic models with slip (Gracia & Tornero 2007, Sec. 3).

* ``ls``: the plain least-squares solution (15) of the split no-slip equation A_na q_na = -A_a q_a;
* ``three_row_ls``: the same with a third, angular row per wheel (16) as in Muir & Neuman: its
  least squares no longer keeps that row exact, i.e. it breaks the rigid-body constraint;
* ``wls``: the weighted least squares (54)-(56), per-wheel diagonal weights (mu_x, mu_y);
* ``quasi_static``: the quasi-static slip model (45)-(52) for any traction law, with or without
  the centripetal term: the generalised frictional forces conjugate to every non-assigned velocity
  vanish (their torques are zero), A_na^T F(A q) = Q_centripetal,na;
* ``normal_loads``: static wheel loads from the centre of mass;
* ``two_wheel_counterexample``: minimising the dissipation functional (eqs. 17-23) is not the
  quasi-static motion for a general friction law.

With the linear law F_i = -F_Ni diag(c_x, c_y) v_slip,i, the quasi-static equations without the
centripetal term are A_na^T W A q = 0, W = blockdiag(F_Ni c_i): exactly the normal equations of the
WLS with mu_i = F_Ni c_i (eqs. 58-62 against 45-52).  The tests check this numerically.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq, minimize_scalar, root

from ..core.errors import InputError, SimulationError
from .kinematics import Kinematics, rank
from .robot import Robot

__all__ = ["weights", "wls", "ls", "three_row_ls", "normal_loads", "quasi_static",
           "linear_friction_equivalent", "two_wheel_counterexample"]


def _split(kin: Kinematics, assigned: dict[str, float]):
    names = list(assigned)
    idx = kin.index(names)
    na = [j for j in range(kin.k) if j not in idx]
    qa = np.array([float(assigned[n]) for n in names])
    if not np.all(np.isfinite(qa)):
        raise InputError("assigned velocities must be finite numbers")
    return idx, na, qa


def _assemble(kin: Kinematics, idx, na, qa, q_na) -> np.ndarray:
    q = np.zeros(kin.k)
    q[idx] = qa
    q[na] = q_na
    return q


def weights(kin: Kinematics, mu: dict[str, tuple[float, float]] | None) -> np.ndarray:
    """Diagonal weights (mu_x, mu_y) per wheel, in the row order of A (default 1, 1)."""
    mu = dict(mu or {})
    unknown = set(mu) - {w.name for w in kin.robot.wheels}
    if unknown:
        raise InputError(f"weights for unknown wheel {sorted(unknown)[0]!r}")
    out = []
    for w in kin.robot.wheels:
        mx, my = mu.get(w.name, (1.0, 1.0))
        for v in (mx, my):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise InputError(f"weights of wheel {w.name!r} must be finite numbers > 0, got {mu.get(w.name)!r}")
        out += [float(mx), float(my)]
    return np.array(out)


def wls(kin: Kinematics, assigned: dict[str, float], mu: dict | None = None) -> dict:
    """Weighted least squares (56): the non-assigned velocities minimising
    J = v_slip^T diag(mu) v_slip (57).  Equal weights give the plain LS (15)."""
    idx, na, qa = _split(kin, assigned)
    w = weights(kin, mu)
    sw = np.sqrt(w)[:, None]
    A_na, A_a = sw * kin.A[:, na], sw * kin.A[:, idx]
    if rank(A_na) < len(na):
        raise InputError("the non-assigned velocities are not determined by least squares here "
                         f"(rank {rank(A_na)} < {len(na)}): a singular configuration or too few equations")
    q_na = -np.linalg.solve(A_na.T @ A_na, A_na.T @ (A_a @ qa))
    q = _assemble(kin, idx, na, qa, q_na)
    v = kin.slip(q)
    return {"q": q, "v_slip": v, "J": float(v @ (w * v)), "weights": w}


def ls(kin: Kinematics, assigned: dict[str, float]) -> dict:
    """The plain least-squares solution (15)."""
    return wls(kin, assigned, None)


def three_row_ls(robot: Robot, assigned: dict[str, float]) -> dict:
    """LS with three-row wheel equations as in Muir & Neuman: each wheel gives the body velocity at
    R through its own velocities and the angular velocity omega_E of its frame (a velocity that is
    neither sensed nor actuated),

        v + omega_E z x r_i + Rot(theta_E) A_w,i q_w,i = 0,      omega - omega_E + beta_dot = 0  (16).

    Solved exactly these rows say the same as the two-row equations; in least squares the angular
    row is one residual among others, and omega_E, which also enters the translational rows, is
    traded against them: the solution violates the rigid-body identity omega_E = omega.  Returns
    the solution and that violation (fixed, orientable and Swedish wheels)."""
    kin = Kinematics(robot)
    names = kin.names + [f"{w.name}.omega_E" for w in robot.wheels]
    A = np.zeros((3 * len(robot.wheels), len(names)))
    angular_rows, col = [], 3
    for i, w in enumerate(robot.wheels):
        if w.type == "castor":
            raise InputError("the three-row demonstration covers fixed, orientable and Swedish wheels")
        _, Aw = w.matrices()
        c, s_ = math.cos(w.frame_angle), math.sin(w.frame_angle)
        rot = np.array([[c, -s_], [s_, c]])
        r = w.contact_position
        n = Aw.shape[1]
        A[3 * i:3 * i + 2, 0:2] = np.eye(2)
        A[3 * i:3 * i + 2, col:col + n] = rot @ Aw
        A[3 * i:3 * i + 2, kin.k + i] = [-r[1], r[0]]
        A[3 * i + 2, 2] = 1.0
        A[3 * i + 2, kin.k + i] = -1.0
        angular_rows.append(3 * i + 2)
        col += n
    idx = [names.index(n) for n in assigned]
    na = [j for j in range(len(names)) if j not in idx]
    qa = np.array([float(assigned[n]) for n in assigned])
    sol, *_ = np.linalg.lstsq(A[:, na], -A[:, idx] @ qa, rcond=None)
    q = np.zeros(len(names))
    q[idx], q[na] = qa, sol
    res = A @ q
    return {"names": names, "q": q, "angular_row_violation": float(np.max(np.abs(res[angular_rows]))),
            "two_row_ls": ls(kin, assigned)["q"]}


def normal_loads(robot: Robot, g: float = 9.81) -> np.ndarray:
    """Static normal loads (N) of the wheels: force and moment balance about the contact points
    (statically determinate for three wheels; the least-norm distribution for more)."""
    P = np.array([w.contact_position for w in robot.wheels])
    M = np.vstack([np.ones(len(P)), P[:, 0], P[:, 1]])
    rhs = robot.body.mass * g * np.array([1.0, robot.body.cm[0], robot.body.cm[1]])
    if np.linalg.matrix_rank(M) < min(3, len(P)):
        raise InputError(f"{robot.source}: the wheels' contact points are collinear: the loads are not defined")
    N, *_ = np.linalg.lstsq(M, rhs, rcond=None)
    if np.any(N <= 0):
        raise InputError(f"{robot.source}: the centre of mass lies outside the support polygon "
                         f"(a wheel would carry {N.min():.3g} N)")
    return N


def _centripetal(kin: Kinematics, q: np.ndarray, mass: float, cm) -> np.ndarray:
    """Generalised inertia force of the uniform curvilinear motion, -M (dv_MC/dq)^T a_MC with
    a_MC = omega z x v_MC (eq. 44): nonzero on (v_x, v_y, omega) only."""
    vx, vy, w = q[:3]
    cx, cy = cm
    v_mc = np.array([vx - w * cy, vy + w * cx])
    a = w * np.array([-v_mc[1], v_mc[0]])
    J = np.array([[1.0, 0.0, -cy], [0.0, 1.0, cx]])
    Q = np.zeros(kin.k)
    Q[:3] = -mass * (J.T @ a)
    return Q


def quasi_static(kin: Kinematics, assigned: dict[str, float], laws: dict, *, loads: np.ndarray | None = None,
                 centripetal: bool = False, g: float = 9.81, x0: np.ndarray | None = None) -> dict:
    """Solve the quasi-static slip model (45)-(52) for the non-assigned velocities with a traction
    law per wheel (``laws``: wheel name -> law, or one law for all)."""
    robot = kin.robot
    idx, na, qa = _split(kin, assigned)
    N = normal_loads(robot, g) if loads is None else np.asarray(loads, dtype=float)
    law_of = [laws if callable(laws) else laws[w.name] for w in robot.wheels]

    def forces(q):
        v = kin.slip(q)
        F = np.zeros_like(v)
        for i, w in enumerate(robot.wheels):
            ground = kin.A[2 * i:2 * i + 2, :3] @ q[:3]          # velocity of the body's point at the wheel
            F[2 * i:2 * i + 2] = law_of[i](v[2 * i:2 * i + 2], N[i], float(np.hypot(*ground)))
        return F

    def residual(q_na):
        q = _assemble(kin, idx, na, qa, q_na)
        r = kin.A[:, na].T @ forces(q)
        if centripetal:
            r = r + _centripetal(kin, q, robot.body.mass, robot.body.cm)[na]
        return r

    if x0 is None:
        x0 = wls(kin, assigned)["q"][na]
    scale = max(1.0, float(np.max(N)))
    tol = 1e-9 * scale * max(1.0, float(np.max(np.abs(qa))) if qa.size else 1.0)
    sol = root(lambda z: residual(z) / scale, x0, method="hybr", options={"xtol": 1e-14})
    if np.max(np.abs(residual(sol.x))) > tol:        # judged by the equations, not the solver's flag
        raise SimulationError(f"the quasi-static slip model did not converge: {sol.message}")
    q = _assemble(kin, idx, na, qa, sol.x)
    F = forces(q)
    return {"q": q, "v_slip": kin.slip(q), "F_fric": F, "loads": N,
            "residual": float(np.max(np.abs(residual(sol.x))))}


def linear_friction_equivalent(kin: Kinematics, assigned: dict[str, float], c: dict, g: float = 9.81) -> dict:
    """The WLS weights mu_i = F_Ni c_i that make (56) equal the quasi-static model with the linear
    law F_i = -F_Ni diag(c_i) v_i and no centripetal term."""
    N = normal_loads(kin.robot, g)
    return {w.name: (N[i] * c[w.name][0], N[i] * c[w.name][1]) for i, w in enumerate(kin.robot.wheels)}


# ----------------------------------------------------------------------------------------------
# The dissipation functional (eqs. 17-23)
# ----------------------------------------------------------------------------------------------
def two_wheel_counterexample(f, N1: float, N2: float, u1: float, u2: float) -> dict:
    """A 1-D robot on two fixed, independently driven wheels (the paper's Sec. 3.6 example) with rim
    speeds u1 < u2 and normal loads N1, N2; the body speed v makes the wheels slide at v - u_i
    against the friction force -N_i f(|s|) sign(s).

    quasi-static motion: the friction forces balance,          sum N_i f(|s_i|) sign(s_i) = 0;
    dissipation minimum:  d/dv sum N_i |s_i| f(|s_i|) = 0, i.e. sum N_i (f + |s| f') sign(s_i) = 0.
    They agree when f + |s| f' = k f (eq. 23: f a power of |s|), and not otherwise."""
    if not u1 < u2:
        raise InputError("two_wheel_counterexample needs u1 < u2")

    def balance(v):
        s1, s2 = v - u1, v - u2
        return N1 * f(abs(s1)) * math.copysign(1, s1) + N2 * f(abs(s2)) * math.copysign(1, s2)

    def dissipation(v):
        return N1 * abs(v - u1) * f(abs(v - u1)) + N2 * abs(v - u2) * f(abs(v - u2))

    eps = 1e-12 * (u2 - u1)
    if balance(u1 + eps) > 0 or balance(u2 - eps) < 0:
        raise InputError("one wheel's friction dominates: it sticks and the other slides "
                         "(choose loads and laws for which both wheels slide)")
    v_qs = brentq(balance, u1 + eps, u2 - eps, xtol=1e-15)
    v_min = minimize_scalar(dissipation, bounds=(u1, u2), method="bounded",
                            options={"xatol": 1e-13 * max(1.0, abs(u2))}).x
    return {"v_quasi_static": float(v_qs), "v_min_dissipation": float(v_min),
            "difference": float(v_min - v_qs)}
