"""The elastic-wheel model: equilibrium, energy balance, an independent formulation."""
import math

import casadi as ca
import numpy as np
import pytest

from pysim.climb import inputs, model
from pysim.climb.simulate import equilibrium, simulate


def test_zero_residual_at_preload_equilibrium(cart):
    p = cart.vector() + [0.016]
    q, contact = equilibrium(cart, 0.016, cart.T0)
    assert contact == 1
    res = np.array(model.functions()["residual"](q, [0, 0], [0, 0], p, contact, cart.T0)).ravel()
    assert np.max(np.abs(res)) < 1e-10
    # and it stays there: a run without torque change never moves
    r = simulate(cart, 0.016, inputs.step(cart.T0, cart.T0, cart.t_step), t_max=cart.t_step + 0.5)
    assert np.max(np.abs(r.x[:2] - q[:, None])) < 1e-9


def test_energy_balance_without_damping_across_contact_switches(cart):
    # Without damping the tyre rebounds until the corner would have to pull (F_N < 0): the run ends
    # there as invalid, after a lift-off, a touch-down and a second lift-off; energy is conserved
    # over all of it.
    P = cart.replace(k_d=0.0, k_dv=0.0)
    r = simulate(P, 0.016, inputs.step(3.9, P.T0, P.t_step), rtol=1e-10, atol=1e-12)
    kinds = [e["kind"] for e in r.events]
    assert kinds == ["lift-off", "touch-down", "lift-off", "invalid"] and r.verdict == "invalid"
    assert "leaves the corner" in r.invalid_reason
    s = r.series()
    E = s["E_kin"] + s["E_corner"] + s["E_ground"] + s["E_gravity"] - s["W_torque"]
    scale = np.max(np.abs(s["W_torque"]))
    assert np.max(np.abs(E - E[0])) / scale < 1e-8
    assert np.max(np.abs(s["E_dissipated"])) == 0.0


def test_energy_balance_with_damping(cart):
    r = simulate(cart, 0.016, inputs.step(3.92, cart.T0, cart.t_step))
    s = r.series()
    E = s["E_kin"] + s["E_corner"] + s["E_ground"] + s["E_gravity"] + s["E_dissipated"] - s["W_torque"]
    assert np.max(np.abs(E - E[0])) / np.max(np.abs(s["W_torque"])) < 1e-6
    assert s["E_dissipated"][-1] > 0


def _independent_accel(P, h, state, T, contact):
    """al as a third coordinate with a Lagrange multiplier for b sin(al) = R sin(th) - e."""
    th, c, al = ca.SX.sym("th"), ca.SX.sym("c"), ca.SX.sym("al")
    q = ca.vertcat(th, c, al)
    qd = ca.SX.sym("qd", 3)
    R, e = P.r - c, P.r - h
    B = ca.vertcat(R * ca.cos(th) - P.c_x * ca.cos(al) - P.c_y * ca.sin(al),
                   R * ca.sin(th) - P.c_x * ca.sin(al) + P.c_y * ca.cos(al))
    vB = ca.jtimes(B, q, qd)
    K = 0.5 * P.m * ca.dot(vB, vB) + 0.5 * P.I * qd[2] ** 2
    d = e - R * ca.sin(th)
    U = 0.5 * P.k_c * c ** 2 + contact * 0.5 * P.k_v * d ** 2 + P.m * P.g * B[1]
    dd = ca.jtimes(d, q, qd)
    D = 0.5 * P.k_d * qd[1] ** 2 + contact * 0.5 * P.k_dv * dd ** 2
    L = K - U
    M = ca.hessian(L, qd)[0]
    rhs = -(ca.jacobian(ca.gradient(L, qd), q) @ qd - ca.gradient(L, q) + ca.gradient(D, qd)) + ca.vertcat(-T, 0, T)
    phi = P.b * ca.sin(al) - R * ca.sin(th) + e
    G = ca.jacobian(phi, q)
    gam = -ca.jtimes(ca.jtimes(phi, q, qd), q, qd)
    A = ca.blockcat([[M, -G.T], [G, ca.SX.zeros(1, 1)]])
    sol = ca.solve(A, ca.vertcat(rhs, gam))
    f = ca.Function("f", [q, qd], [sol[:3]])
    thv, cv, thd, cd = state
    alv = math.asin(((P.r - cv) * math.sin(thv) - e) / P.b)
    Gv = np.array(ca.Function("G", [q], [G])([thv, cv, alv])).ravel()
    ald = -(Gv[0] * thd + Gv[1] * cd) / Gv[2]
    return np.array(f([thv, cv, alv], [thd, cd, ald])).ravel()[:2]


@pytest.mark.parametrize("seed", range(6))
def test_equations_of_motion_match_independent_formulation(cart, seed):
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.005, 0.03)
    state = [rng.uniform(1.6, 2.3), rng.uniform(-1e-3, 4e-3), rng.uniform(-3, 3), rng.uniform(-0.2, 0.2)]
    T, contact = rng.uniform(0, 6), int(rng.integers(0, 2))
    acc = np.array(model.functions()["accel"](state[:2], state[2:], cart.vector() + [h], contact, T)).ravel()
    ref = _independent_accel(cart, h, state, T, contact)
    assert acc == pytest.approx(ref, rel=1e-9, abs=1e-9)


def test_paper_event_times_16mm(cart):
    """Fig. 5/6: lift-off at 3.07 s and top at 3.66 s for the torque step to 3.91 N m."""
    r = simulate(cart, 0.016, inputs.step(3.92, cart.T0, cart.t_step))
    assert r.verdict == "climbed"
    assert abs(r.t_liftoff - 3.07) < 0.02
    assert abs(r.t_top - 3.66) < 0.05


def test_user_callable_torque_input(cart):
    fn = lambda t: cart.T0 + (4.2 - cart.T0) * 0.5 * (1 + ca.tanh(20 * (t - 0.5)))
    r = simulate(cart, 0.016, inputs.from_callable(fn, cart.T0), t_max=3.0)
    assert r.verdict == "climbed"       # a callable has no failure proof: climbed or undecided
