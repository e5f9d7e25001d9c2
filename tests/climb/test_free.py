"""The free-wheel model (corner slip, leaving the corner, approach, rear and non-powered wheels)
tested by physics: its stick mode against the paper's model (an independent formulation in other
coordinates), limits in the friction coefficient and the wheel inertia, energy balance across
slip, leaving and re-contact, static force balance and virtual work."""

import math

import numpy as np
import pytest

from pysim.climb import free, inputs, model
from pysim.climb.domain import DomainError
from pysim.climb.freesim import (RTOL, FreeOptions, approach_input, equilibrium_free, free_vector, min_torque_free,
                                 rigid_static_free, simulate_free)
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.result import param_vector
from pysim.climb.simulate import equilibrium, simulate
from pysim.climb.statics import rigid_static
from pysim.climb.thresholds import min_torque
from pysim.core.errors import InputError

H16, H8 = 0.016, 0.00842
STEP16 = inputs.step(3.92, T0=0.73, t_on=3.0)
MASSLESS = P.replace(J_w=1e-9)          # the paper's wheel has no spin inertia


def _polar_to_free(th, c, thd, cd):
    R = P.r - c
    x, y = R * math.cos(th), R * math.sin(th)
    xd = -cd * math.cos(th) - R * math.sin(th) * thd
    yd = -cd * math.sin(th) + R * math.cos(th) * thd
    return np.array([x, y, -th]), np.array([xd, yd, -thd])


@pytest.mark.parametrize("seed", range(4))
def test_stick_mode_is_the_papers_model(seed):
    """With a massless wheel sticking on the corner, the free model's accelerations (in x, y, phi)
    are the paper's (in th, c) converted, and its friction force is the paper's F_T = T/R."""
    rng = np.random.default_rng(seed)
    th, c = 2.2 + 0.2 * rng.random(), 2e-3 * rng.random()
    thd, cd = rng.normal(0, 0.5), rng.normal(0, 0.02)
    T, contact = 0.5 + 4 * rng.random(), int(rng.integers(0, 2))
    q, qd = _polar_to_free(th, c, thd, cd)
    z = np.array(free.functions()["accel"](q, qd, free_vector(MASSLESS, H16, FreeOptions()), [contact, 1, 1, 0, 0, 0, 0, 0], T, [0, 0])).ravel()
    pp = param_vector(P, H16)
    thdd, cdd = np.array(model.functions()["accel"]([th, c], [thd, cd], pp, contact, T)).ravel()
    R, Rd, Rdd = P.r - c, -cd, -cdd
    xdd = Rdd * math.cos(th) - 2 * Rd * math.sin(th) * thd - R * math.cos(th) * thd ** 2 - R * math.sin(th) * thdd
    ydd = Rdd * math.sin(th) + 2 * Rd * math.cos(th) * thd - R * math.sin(th) * thd ** 2 + R * math.cos(th) * thdd
    np.testing.assert_allclose(z[:3], [xdd, ydd, -thdd], rtol=1e-7, atol=1e-9)
    assert -z[3] / R == pytest.approx(T / R, rel=1e-6)       # friction along -t, magnitude T / R


def test_standing_equilibrium_is_the_papers():
    q, mode = equilibrium_free(P, H16, FreeOptions(), 0.73)
    q0, contact = equilibrium(P, H16, 0.73)
    assert mode == (contact, 1, 1, 0, 0, 0, 0, 0)    # frictionless floor, no rolling resistance: no more modes
    assert math.atan2(q[1], q[0]) == pytest.approx(q0[0], abs=1e-12)
    assert P.r - math.hypot(q[0], q[1]) == pytest.approx(q0[1], abs=1e-14)


def test_no_slip_limit_trajectory():
    """mu = 100 (never reached: the climb needs at most 7.4) and a massless wheel: the paper's
    16 mm climb to 1e-6 s (measured 1e-9 s lift-off, 1.3e-7 s top) and the same states there."""
    paper = simulate(P, H16, STEP16)
    fr = simulate_free(MASSLESS, H16, STEP16, FreeOptions(mu=100))
    assert fr.verdict == paper.verdict == "climbed"
    assert fr.summary()["slip_distance"] == 0.0
    assert abs(fr.t_liftoff - paper.t_liftoff) < 1e-6
    assert abs(fr.t_top - paper.t_top) < 1e-6
    s = fr.series()
    for kind in ("lift-off", "top"):          # the state at the same events (both grids hold them)
        i, j = np.nonzero(fr.t == fr.event_time(kind))[0][-1], np.nonzero(paper.t == paper.event_time(kind))[0][-1]
        assert s["th"][i] == pytest.approx(paper.x[0, j], abs=1e-6)
        assert s["c"][i] == pytest.approx(paper.x[1, j], abs=1e-9)
        assert s["th_d"][i] == pytest.approx(paper.x[2, j], abs=1e-5)


def test_no_slip_limit_threshold():
    """The 16 mm step threshold of the massless free model at mu = 100 is the paper model's to
    1e-3 N m; at the assumed J_w the spin inertia alone lowers it by a few mN m, and raising mu
    further changes nothing (the corner never slips)."""
    paper = min_torque(P, H16)["torque"]
    # no slip: the verdict is monotone, no scan needed (resolution None)
    assert min_torque_free(MASSLESS, H16, FreeOptions(mu=100), resolution=None)["torque"] == pytest.approx(paper, abs=1e-3)
    a = min_torque_free(P, H16, FreeOptions(mu=100), resolution=None)["torque"]
    b = min_torque_free(P, H16, FreeOptions(mu=1000), resolution=None)["torque"]
    assert a == b
    assert abs(a - paper) < 0.01


@pytest.mark.parametrize("h", [H8, H16])
def test_ramp_threshold_never_below_no_slip(h):
    """For the slow ramp of Table II (0.5 N m/s) slip never lowers the threshold: at every mu that
    can hold the preload, the threshold is the no-slip one or above."""
    ref = min_torque_free(P, h, FreeOptions(mu=100), "ramp", 0.5, resolution=None)["torque"]
    for mu in (1.2, 2.0):     # the lowest torque seen to climb on a 0.2 N m scan (as the report's)
        assert min_torque_free(P, h, FreeOptions(mu=mu), "ramp", 0.5, resolution=0.2)["torque"] >= ref - 1e-3


def test_holding_friction_is_the_corner_force_balance():
    """With a frictionless lower ground and a free rear axle nothing else acts horizontally on the
    cart at rest, so the corner's force must be vertical: friction / normal = |cot th|.  Below that
    coefficient the cart cannot rest against the step (a clean refusal)."""
    q, _ = equilibrium_free(P, H16, FreeOptions(), 0.73)
    th = math.atan2(q[1], q[0])
    needed = abs(math.cos(th) / math.sin(th))
    equilibrium_free(P, H16, FreeOptions(mu=needed * 1.001), 0.73)
    with pytest.raises(DomainError, match=f"{needed:.3g}"):
        equilibrium_free(P, H16, FreeOptions(mu=needed * 0.999), 0.73)


def test_slip_energy_balance_and_accounting():
    fr = simulate_free(P, H16, STEP16, FreeOptions(mu=1.2))
    s = fr.summary()
    assert fr.verdict == "climbed"
    assert s["slip_distance"] > 0.1 and 0 < s["time_slipping"] <= fr.t_top - 3.0 + 1e-12
    # within ten times IDAS's relative tolerance (1e-8) of the work done (86 J; measured 1.3e-6 J)
    assert s["energy_balance_error"] < 10 * RTOL * float(np.max(np.abs(fr.work_in)))
    ser = fr.series()
    sliding = (ser["kappa"] > 0) & (ser["stick"] == 0)
    # in slip the friction is exactly mu F_N against the slip
    np.testing.assert_allclose(np.abs(ser["F_fric"][sliding]), 1.2 * ser["F_N"][sliding], rtol=1e-9)
    assert np.all(ser["F_fric"][sliding] * ser["v_s"][sliding] <= 0)


def test_leaving_and_recontact_energy_balance():
    """Approach at 0.1 m/s with both axles driven: the wheel hits the corner, leaves it, hits it
    again and climbs; work = change of energy + dissipation across all of it."""
    fr = simulate_free(P, H16, approach_input(P, "step", 3.0), FreeOptions(approach_speed=0.1, drive="all"))
    kinds = [e["kind"] for e in fr.events]
    assert fr.verdict == "climbed"
    assert "corner released" in kinds and kinds.index("corner contact") > kinds.index("corner released")
    assert fr.summary()["energy_balance_error"] < 10 * RTOL * float(np.max(np.abs(fr.work_in)))   # measured 1.7e-8 J


def test_thrown_back_keeps_its_momentum():
    """Off the corner nothing acts horizontally (frictionless ground, rear axle not driven): the
    centre of mass keeps its horizontal speed, which is why 'thrown back' is a failure proof."""
    fr = simulate_free(P, H16, approach_input(P, "step", 2.0), FreeOptions(approach_speed=0.1))
    assert fr.verdict == "failed" and fr.events[-1]["kind"] == "thrown back"
    t_rel = fr.event_time("corner released")
    ser = fr.series()
    off = fr.t > t_rel + 0.05
    xB = ser["xB"][off]
    vx = np.gradient(xB, fr.t[off])
    assert np.all(vx < 0)
    assert np.ptp(vx[5:-5]) < 1e-6


@pytest.mark.parametrize("h", [H8, H16])
def test_papers_cart_never_leaves_the_corner(h):
    """At the paper's cases (Table II thresholds, step and ramp) the corner always pushes."""
    for tin in (inputs.step(min_torque(P, h)["torque"], T0=0.73, t_on=3.0),
                inputs.ramp(5.0, rate=0.5, T0=0.73, t_on=3.0)):
        fr = simulate_free(P, h, tin, FreeOptions(mu=100))
        assert fr.verdict == "climbed"
        assert "corner released" not in [e["kind"] for e in fr.events]
        assert fr.summary()["F_N_max"] > 0 and np.min(fr.series()["F_N"][fr.t >= 3.0]) > 0


def test_rigid_statics_front_drive_is_the_papers():
    a, b = rigid_static_free(P, H16), rigid_static(P, H16)
    assert a["torque"] == pytest.approx(b["torque"], rel=1e-12)
    assert a["torque_peak"] == pytest.approx(b["torque_peak"], rel=1e-12)


@pytest.mark.parametrize("wheel,drive", [("front", "front"), ("rear", "front"), ("front", "rear"),
                                         ("front", "all"), ("rear", "rear")])
def test_rigid_statics_by_force_balance(wheel, drive):
    """Virtual work checked by the elastic model in the stiff limit: the ground's share of the
    climbing wheel's load, found by static equilibrium, vanishes at the rigid static torque."""
    stiff = P.replace(k_c=1e9, k_v=1e9)
    opts = FreeOptions(wheel=wheel, drive=drive)
    Ts = rigid_static_free(stiff, H16, opts)["torque"]
    p = free_vector(stiff, H16, opts)
    mon = free.compiled("monitor")
    d = []
    for T in (0.9 * Ts, 0.95 * Ts):
        q, mode = equilibrium_free(stiff, H16, opts, T)
        assert mode[0] == 1
        d.append(float(mon(q, np.zeros(3), p, list(mode), T, [0, 0])[0]))
    T0 = 0.9 * Ts - d[0] * (0.05 * Ts) / (d[1] - d[0])          # d is linear in T: extrapolate to d = 0
    assert T0 == pytest.approx(Ts, rel=2e-4)


def test_rear_wheel_and_non_powered_need_more_torque():
    """The paper's remarks: the rear wheel (the tilt moves the centre of mass back onto it) and a
    non-powered front wheel pushed by the rear axle both need more static torque; both axles
    driven need less."""
    base = rigid_static_free(P, H16)["torque"]
    assert rigid_static_free(P, H16, FreeOptions(wheel="rear"))["torque"] > base
    assert rigid_static_free(P, H16, FreeOptions(drive="rear"))["torque"] > base
    assert rigid_static_free(P, H16, FreeOptions(drive="all"))["torque"] < base


def test_bad_options():
    with pytest.raises(InputError, match="corner friction"):
        FreeOptions(mu=0)
    with pytest.raises(InputError, match="approach speed"):
        FreeOptions(approach_speed=-0.1)
    with pytest.raises(InputError, match="climbing wheel"):
        FreeOptions(wheel="middle")
    with pytest.raises(InputError, match="J_w"):
        simulate_free(P.replace(J_w=0.0), H16, STEP16, FreeOptions())


def test_slip_below_the_no_slip_threshold_is_energy_pumped_into_the_spin():
    """Why a slipping corner climbs below the no-slip step threshold (3.91 N m): the ideal torque
    source spins the slipping wheel far beyond rolling, and the spinning tyre, wedged into the
    corner (mu > |cot th|), pulls the cart up with a friction moment above the torque.  The energy
    comes from the spin, which the motor filled without a power limit: the lighter the wheel, the
    more (spin energy ~ 1/J_w).  T = 3.0 N m climbs with mu = 1.2 and stalls without slip."""
    tin = inputs.step(3.0, T0=0.73, t_on=3.0)
    assert simulate(P, H16, tin).verdict == "failed"
    peak = {}
    for J in (2e-3, 1e-4):
        run = simulate_free(P.replace(J_w=J), H16, tin, FreeOptions(mu=1.2))
        assert run.verdict == "climbed"
        s = run.series()
        after = run.t >= 3.0
        assert np.max(np.abs(run.x[5][after])) > 10 * np.max(np.abs(s["th_d"][after]))   # spin >> rolling
        assert np.max(np.abs(s["F_fric"][after]) * s["rho"][after]) > 2 * 3.0             # friction moment > 2 T
        peak[J] = np.max(0.5 * J * run.x[5] ** 2)
        assert peak[J] > s["U_gravity"][-1] - s["U_gravity"][0]          # more than the climb's potential energy
    assert peak[1e-4] > 10 * peak[2e-3]


@pytest.mark.parametrize("opts, tin", [
    (FreeOptions(mu=1.2), STEP16),                                          # slips at the torque step
    (FreeOptions(approach_speed=1e-300), approach_input(P, "step", 3.92)),  # meets the corner with F_N ~ 0
])
def test_the_reported_friction_need_never_exceeds_mu(opts, tin):
    """mu_needed_max counts the sticking samples only where sticking is consistent: it is <= mu,
    and every sticking sample that would need more than mu lies at a mode switch (an event, or the
    torque step), where the sample is still in the mode being left."""
    fr = simulate_free(P, H16, tin, opts)
    s = fr.summary()
    assert s["mu_needed_max"] is None or s["mu_needed_max"] <= opts.mu
    ser = fr.series()
    stick = (ser["stick"] > 0) & (ser["kappa"] > 0) & (ser["F_N"] > 0)
    over = stick & (np.abs(ser["F_fric"]) > opts.mu * ser["F_N"])
    switches = np.array([ev["t"] for ev in fr.events] + [tin.t_on])
    for t in fr.t[over]:
        assert np.min(np.abs(switches - t)) < 1e-9, t
