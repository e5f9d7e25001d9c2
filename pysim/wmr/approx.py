"""The paper's three approximation levels of the slip model used as forward velocity estimators
(Gracia & Tornero 2007, Sec. 4.3, eqs. 66, 67, 70), on the forklift plant of ``forklift.py``.

Given one sample (phi1', phi2', beta3), every level returns the body velocity (v_x, v_y, omega):

* ``qs66``: quasi-static with the centripetal term: the plant's own equations (eq. 65 with the
  plant's traction law) in steady curvilinear motion, i.e. the body-frame accelerations vanish,
  v_x' = v_y' = omega' = 0, with the normal loads of the steady centripetal acceleration;
* ``qs67``: the same without the centripetal term: the tyre forces and their moment about the MC
  balance (sum F = 0, sum M = 0) and the loads are static;
* ``wls70``: the linear-friction weighted least squares (70) with k11, k12 calibrated (J on the
  training runs).

All three get what a forward model can know: the true geometry, the rolling-radius model
r_i = r0_i - F_Ni / k and the payload; the tyre coefficients are the nominal ones (the plant draws
per-run variations that no model can know).  qs66 / qs67 are solved for all samples at once by
Newton's method on CasADi-generated, gcc-compiled residuals and Jacobians (start: the LS velocity),
each sample judged converged by its own residual (below 1e-6 m/s^2 per unit wheel rate); the
samples where it is not (no steady motion fits them, e.g. while the wheels spin up) are counted
and reported, and keep the best iterate.
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from ..core.jit import jit_options
from ..core.errors import SimulationError
from . import forklift as F

__all__ = ["CHUNK", "LEVELS", "residual_function", "solve", "bins_report"]

CHUNK = 1024
LEVELS = ("qs66", "qs67", "wls70")


@lru_cache(maxsize=4)
def residual_function(law: str, centripetal: bool, file: str = str(F.DEFAULT_FILE)) -> ca.Function:
    """(q (3), z = (phi1', phi2', beta) (3), p (plant)) -> (residual (3), d residual / d q (3x3)),
    mapped over CHUNK samples and compiled."""
    fk = F.load(file)
    q = ca.SX.sym("q", 3)
    z = ca.SX.sym("z", 3)
    p = ca.SX.sym("p", len(F.PLANT_PARAMS))
    P = {n: p[i] for i, n in enumerate(F.PLANT_PARAMS)}
    vx, vy, w = q[0], q[1], q[2]
    lmc = P["l_MC"]
    if centripetal:     # steady motion: the MC accelerates centripetally, the loads follow it
        ax, ay = -w * vy, w * (vx + w * lmc)
    else:
        ax, ay = 0.0, 0.0
    x = ca.vertcat(0, 0, 0, vx, vy, w, z[0], z[1], 0, 0, z[2], ax, ay)
    xdot, _ = F.plant_rhs(x, ca.vertcat(0, 0, z[2]), P, law, fk)
    vxd, vyd, wd = xdot[3], xdot[4], xdot[5]
    if centripetal:
        r = ca.vertcat(vxd, vyd, wd)
    else:               # forces / M and moment about the MC / I_T, no inertial term
        r = ca.vertcat(vxd + wd * lmc - w * vy, vyd + w * (vx + w * lmc), wd)
    f = ca.Function("qs_res", [q, z, p], [r, ca.jacobian(r, q)])
    Q = ca.MX.sym("Q", 3, CHUNK)
    Z = ca.MX.sym("Z", 3, CHUNK)
    Pm = ca.MX.sym("p", len(F.PLANT_PARAMS))
    rr, jj = f.map(CHUNK)(Q, Z, ca.repmat(Pm, 1, CHUNK))
    return ca.Function(f"qs_{law}_{int(centripetal)}", [Q, Z, Pm], [rr, jj], jit_options())


def solve(level: str, law: str, P: np.ndarray, phi1, phi2, beta, q0: np.ndarray, *, iterations: int = 40,
          file: str = str(F.DEFAULT_FILE)) -> tuple[np.ndarray, dict]:
    """Velocities (3, n) of qs66 / qs67 for the samples; q0 (3, n) the start."""
    f = residual_function(law, level == "qs66", file)
    n = len(phi1)
    Z = np.vstack([phi1, phi2, beta])
    out = np.array(q0, dtype=float, copy=True)
    worst, unconverged = 0.0, 0
    for a in range(0, n, CHUNK):
        b = min(a + CHUNK, n)
        m = b - a
        Qc = np.zeros((3, CHUNK))
        Zc = np.zeros((3, CHUNK))
        Qc[:, :m], Zc[:, :m] = out[:, a:b], Z[:, a:b]
        scale = np.maximum(1.0, np.abs(Zc[:2]).max(axis=0))
        R, J = f(Qc, Zc, P)
        R = np.array(R)
        norm = np.abs(R).max(axis=0) / scale
        for it in range(iterations):
            if norm[:m].max() < 1e-10:
                break
            J = np.array(J).reshape(3, CHUNK, 3).transpose(1, 0, 2)    # (CHUNK, 3 rows, 3 cols)
            step = np.linalg.solve(J + 1e-12 * np.eye(3), -R.T[:, :, None])[:, :, 0].T
            # backtracking per sample: halve the step until the residual decreases
            lam = np.ones(CHUNK)
            for _ in range(12):
                trial = Qc + lam * step
                Rt, Jt = f(trial, Zc, P)
                Rt = np.array(Rt)
                nt = np.abs(Rt).max(axis=0) / scale
                ok = nt < norm
                if ok.all() or (lam < 1e-3).all():
                    break
                lam = np.where(ok, lam, 0.5 * lam)
            accept = nt < norm
            Qc = np.where(accept, trial, Qc)
            R2, J2 = f(Qc, Zc, P)
            R, J = np.array(R2), J2
            norm = np.abs(R).max(axis=0) / scale
        R, _ = f(Qc, Zc, P)
        res = np.abs(np.array(R)).max(axis=0)[:m] / scale[:m]
        worst = max(worst, float(res.max()))
        unconverged += int(np.sum(res > 1e-6))
        out[:, a:b] = Qc[:, :m]
    if unconverged > 0.05 * n:
        raise SimulationError(f"the quasi-static model {level} did not converge on {unconverged} of {n} samples "
                              f"(largest residual {worst:.2e})")
    return out, {"largest_residual": worst, "unconverged": unconverged}


def bins_report(v_err: np.ndarray, speed: np.ndarray, curvature: np.ndarray) -> dict:
    """RMS of the translational velocity error (m/s) by speed and by curvature bins."""
    out = {"speed_m_per_s": {}, "curvature_per_m": {}}
    for lo, hi in ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, math.inf)):
        k = (speed >= lo) & (speed < hi)
        if k.sum() > 10:
            out["speed_m_per_s"][f"{lo:g}-{hi:g}"] = float(np.sqrt(np.mean(v_err[k] ** 2)))
    for lo, hi in ((0.0, 0.02), (0.02, 0.1), (0.1, 0.2), (0.2, math.inf)):
        k = (curvature >= lo) & (curvature < hi) & (speed > 0.5)
        if k.sum() > 10:
            out["curvature_per_m"][f"{lo:g}-{hi:g}"] = float(np.sqrt(np.mean(v_err[k] ** 2)))
    return out
