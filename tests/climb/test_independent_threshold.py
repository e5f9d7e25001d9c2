"""The pinned step threshold 5.7298 N m (K = 2000, h/r = 0.5; tests/climb/test_verdicts.py and the
Fig. 7 grid test) reproduced by a solver written separately from the product: its own equations of
motion of the model of docs/model.md section 1 (Lagrange's equations with the mass matrix, the
convective terms and the generalised forces written out by hand in (th, c), the pitch al eliminated
through b sin(al) = y_F - e), scipy's solve_ivp (LSODA) with events for the ground contact, the top
and the tyre leaving its range, and a plain horizon instead of the product's energy proof.  The solver
uses nothing of pysim but the parameter values."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from pysim.climb.params import WILHELM2007, with_overrides
from pysim.climb.thresholds import min_torque

PINNED = 5.7298          # N m
CART = with_overrides(WILHELM2007, {"K": 2000.0}, "test")
H = 0.5 * CART.r


class Cart:
    """The paper's cart (Table I values of pysim's preset) with its own equations of motion."""

    def __init__(self, P, h):
        self.m, self.I, self.b, self.r, self.cx, self.cy = P.m, P.I, P.b, P.r, P.c_x, P.c_y
        self.kc, self.kv, self.kd, self.kdv, self.g = P.k_c, P.k_v, P.k_d, P.k_dv, P.g
        self.T0, self.t_step, self.h, self.e = P.T0, P.t_step, h, P.r - h

    def geometry(self, q):
        """Wheel centre F = R (cos th, sin th), its Jacobian and Hessians, the pitch al with its
        Jacobian and Hessian, the body terms G(al) = B - F and their al-derivatives."""
        th, c = q
        R = self.r - c
        S, C = math.sin(th), math.cos(th)
        yF = R * S
        JF = np.array([[-R * S, -C], [R * C, -S]])
        HF = np.array([[[-R * C, S], [S, 0.0]], [[-R * S, -C], [-C, 0.0]]])
        s = (yF - self.e) / self.b
        al = math.asin(s)
        cal, sal = math.cos(al), math.sin(al)
        s_q = JF[1] / self.b
        Jal = s_q / cal
        Hal = HF[1] / self.b / cal + np.outer(s_q, s_q) * s / cal ** 3
        G1 = np.array([self.cx * sal - self.cy * cal, -self.cx * cal - self.cy * sal])      # dG/dal
        G2 = np.array([self.cx * cal + self.cy * sal, self.cx * sal - self.cy * cal])       # d2G/dal2
        JB = JF + np.outer(G1, Jal)
        return yF, JF, HF, Jal, Hal, G1, G2, JB

    def forces(self, q, qd, T, contact):
        yF, JF, _, Jal, _, _, _, JB = self.geometry(q)
        d, dd = self.e - yF, -JF[1] @ qd
        dU = np.array([0.0, self.kc * q[1]]) - contact * self.kv * d * JF[1] + self.m * self.g * JB[1]
        dD = np.array([0.0, self.kd * qd[1]]) - contact * self.kdv * dd * JF[1]
        Q = T * (Jal - np.array([1.0, 0.0]))            # virtual work T (dal - dth)
        return dU, dD, Q

    def rhs(self, t, x, T, contact):
        q, qd = x[:2], x[2:]
        yF, JF, HF, Jal, Hal, G1, G2, JB = self.geometry(q)
        dU, dD, Q = self.forces(q, qd, T, contact)
        ald, al_conv = Jal @ qd, qd @ Hal @ qd
        B_conv = np.array([qd @ HF[0] @ qd, qd @ HF[1] @ qd]) + G2 * ald ** 2 + G1 * al_conv
        M = self.m * JB.T @ JB + self.I * np.outer(Jal, Jal)
        f = Q - dU - dD - self.m * JB.T @ B_conv - self.I * Jal * al_conv
        return np.r_[qd, np.linalg.solve(M, f)]

    def rest(self, T):
        """The static equilibrium under T on the lower ground, from the rigid contact angle."""
        th0 = math.acos(-math.sqrt(self.h * (2 * self.r - self.h)) / self.r)

        def residual(q):
            dU, _, Q = self.forces(q, np.zeros(2), T, 1)
            return dU - Q
        q = fsolve(residual, [th0, 1e-5], xtol=1e-12)
        assert np.max(np.abs(residual(q))) < 1e-9 and self.e - self.geometry(q)[0] > 0
        return q

    def verdict(self, T, horizon=20.0):
        """climbed (th reaches 90 deg), invalid (c leaves [0, h]), failed (at rest below the top at
        the end of the horizon), else undecided."""
        x, t, contact = np.r_[self.rest(self.T0), 0.0, 0.0], self.t_step, 1
        end = self.t_step + horizon
        while t < end:
            ground = lambda tt, xx, *a: self.e - self.geometry(xx[:2])[0]
            ground.terminal, ground.direction = True, (-1.0 if contact else 1.0)
            top = lambda tt, xx, *a: xx[0] - math.pi / 2
            top.terminal = True
            out = lambda tt, xx, *a: min(xx[1], self.h - xx[1])
            out.terminal = True
            sol = solve_ivp(self.rhs, (t, end), x, method="LSODA", args=(T, contact), rtol=1e-9, atol=1e-12,
                            max_step=2e-3, events=(ground, top, out))
            if sol.status != 1:
                assert sol.status == 0, sol.message
                break
            if sol.t_events[1].size:
                return "climbed"
            if sol.t_events[2].size:
                return "invalid"
            x, t, contact = sol.y_events[0][0], sol.t_events[0][0], 1 - contact
        return "failed" if np.max(np.abs(sol.y[2:, -1])) < 1e-3 else "undecided"


@pytest.fixture(scope="module")
def independent():
    return Cart(CART, H)


def test_the_independent_equilibrium_is_a_rest_on_the_ground(independent):
    q = independent.rest(CART.T0)
    assert math.pi / 2 < q[0] < math.pi and 0 < q[1] < H


def test_the_pinned_threshold_is_bracketed_by_the_independent_solver(independent):
    """Fails 5 mN m below 5.7298 N m and climbs at it and 5 mN m above it; two bisection steps of
    the independent verdict narrow the threshold to 1.25 mN m, which overlaps the product's bracket."""
    assert independent.verdict(PINNED - 5e-3) == "failed"
    assert independent.verdict(PINNED) == "climbed"
    assert independent.verdict(PINNED + 5e-3) == "climbed"
    lo, hi = PINNED - 5e-3, PINNED
    for _ in range(2):
        mid = 0.5 * (lo + hi)
        v = independent.verdict(mid)
        assert v in ("climbed", "failed"), v
        lo, hi = (lo, mid) if v == "climbed" else (mid, hi)
    prod = min_torque(CART, H, "step")
    assert prod["torque"] == pytest.approx(PINNED, abs=1e-3)
    assert max(lo, prod["bracket"][0]) <= min(hi, prod["bracket"][1]) + 1e-3, (lo, hi, prod["bracket"])
