"""The FreeWheelCart FMU (pysim.fmi.freecart) against the free-wheel model's IDAS simulation
(pysim.climb.freesim.simulate_free): verdicts, event times and states of the paper's cart at the
16 mm step, standing start with and without slip, and an approach that bounces off the corner.

The reference is simulate_free at rtol 1e-10, atol 1e-12: at its default 1e-8 IDAS itself is
off by up to 3.4e-7 s in the top time of case (a), while the FMU's Dormand-Prince at 1e-8 is
within 3e-9 s of the converged answer (it and IDAS at 1e-10 agree on every switch to ~1e-10 s,
the location tolerance of both)."""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

import fmpy  # noqa: E402  (pinned)

from pysim.climb import free, inputs                                 # noqa: E402
from pysim.climb.drive import load_motor                             # noqa: E402
from pysim.climb.freesim import (FreeOptions, approach_input, currents_of, equilibrium_free,  # noqa: E402
                                 free_vector, rigid_static_free, simulate_free)
from pysim.climb.params import WILHELM2007 as P                      # noqa: E402
from pysim.fmi import freecart                                       # noqa: E402

if shutil.which("gcc") is None:
    print("test_freecart_fmu: skipped, gcc is needed to build the FMUs")
pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is needed to build the FMUs")

H = 0.016
REF_TOL = {"rtol": 1e-10, "atol": 1e-12}
STEP = inputs.step(3.92, T0=0.73, t_on=3.0)
CASES = {
    "a": (STEP, FreeOptions(mu=100.0)),                                  # sticks throughout, climbs
    "b": (STEP, FreeOptions(mu=1.2)),                                    # slips at once, climbs
    "c": (approach_input(P, "step", 2.0), FreeOptions(mu=100.0, approach_speed=0.1)),   # thrown back
    # a real drive (the maxon example, its current limit lowered so that the driver saturates): slips, sticks, climbs
    "d": (STEP, FreeOptions(mu=1.2, motor=load_motor("maxon_353297").with_overrides(current_limit=3.3),
                            inductance=False)),
    # the same motor on a voltage step (from the 0.24 V that holds the preload to 1.6 V), its current a state
    "e": (inputs.step(1.6, T0=load_motor("maxon_353297").rest_voltage(0.73), t_on=3.0),
          FreeOptions(mu=1.2, motor=load_motor("maxon_353297"), drive_input="voltage")),
}
# measured on case e (the stiff current state): IDAS's top at rtol 1e-10 is 2.0e-8 s early, at 1e-11 3.3e-9 s,
# at 1e-12 1.4e-9 s against the FMU's and native's 5.8466527794 s (the same to 6e-11 s from rtol 1e-8 to 1e-12)
REF_TOL_CASE = {"e": {"rtol": 1e-12, "atol": 1e-14}}
SWITCHES = ("lift-off", "touch-down", "corner contact", "corner released", "stick", "slip +", "slip -")


@pytest.fixture(scope="module")
def fmus():
    return freecart.build(only_if_changed=True)["fmus"]


_refs: dict = {}


def reference(case):
    if case not in _refs:
        tin, opts = CASES[case]
        _refs[case] = simulate_free(P, H, tin, opts, **REF_TOL_CASE.get(case, REF_TOL))
    return _refs[case]


def run_fmu(case, **kw):
    tin, opts = CASES[case]
    return freecart.simulate_free_fmu(P, H, tin, opts, **kw)


def reference_at(r, tq):
    """The reference's states at times tq: cubic Hermite on its samples with the derivatives
    (velocities, accelerations; the currents' rates where they are states), both ends of an interval
    in the mode and torque of its left sample (a switch is recorded twice, in the old mode at the end
    of one interval and in the new mode at the start of the next)."""
    n = r.t.size
    acc = free.compiled("accel", n - 1)
    rates = free.compiled("currents", n - 1)
    p = np.tile(np.array(free_vector(r.params, r.h, r.options))[:, None], (1, n - 1))
    ends = []
    for k in (slice(0, n - 1), slice(1, n)):
        X = r.x[:, k]
        args = (X[:3], X[3:6], p, r.mode[:, :-1], r.torque[None, :-1], currents_of(X))
        A = np.array(acc(*args))[:3]
        di = [np.array(rates(*args)[0])] if X.shape[0] > 6 else []
        ends.append((X, np.vstack([X[3:6], A, *di])))
    (Y0, F0), (Y1, F1) = ends
    out = np.empty((r.x.shape[0], tq.size))
    for j, t in enumerate(tq):
        i = min(max(int(np.searchsorted(r.t, t, side="right")) - 1, 0), n - 2)
        while r.t[i + 1] <= r.t[i]:
            i += 1
        h = r.t[i + 1] - r.t[i]
        s = (t - r.t[i]) / h
        h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
        h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
        out[:, j] = h00 * Y0[:, i] + h10 * h * F0[:, i] + h01 * Y1[:, i] + h11 * h * F1[:, i]
    return out


def state_errors(r, f) -> np.ndarray:
    """max |FMU - reference| of each state over the FMU's samples up to the shorter run's end,
    relative to the state's range in the reference."""
    tq = f.t[f.t <= min(r.t[-1], f.t[-1])]
    err = np.max(np.abs(reference_at(r, tq) - f.x[:, :tq.size]), axis=1)
    span = np.ptp(r.x, axis=1)
    # a state that stays put (the undriven axle's current: 0, IDAS's corrector leaves 1e-24 A): absolute
    return err / np.where(span > 1e-9, span, 1.0)


def switches(res):
    return [(e["kind"], e["t"]) for e in res.events if e["kind"] in SWITCHES]


def assert_same_events(r, f, tol):
    a, b = switches(r), switches(f)
    assert [k for k, _ in a] == [k for k, _ in b], (a, b)
    worst = max((abs(ta - tb) for (_, ta), (_, tb) in zip(a, b)), default=0.0)
    assert worst < tol, (a, b)
    return worst


# measured (FMU-CS FMI 3.0, rtol 1e-8, 1 ms steps): switch times within 3.1e-10 s, top within 2.2e-9 s (a)
# and 3e-10 s (b); states within 3e-8 (a), 1.8e-8 (b), 7e-9 (c) of each state's range
CS_STATE_TOL = 2e-7
def test_a_no_slip_climbs_as_in_idas(fmus):
    r, f = reference("a"), run_fmu("a")
    assert r.verdict == f.verdict == "climbed"
    assert [k for k, _ in switches(f)] == ["lift-off"]
    assert assert_same_events(r, f, 1e-9) < 1e-9
    assert abs(f.t_top - r.t_top) < 2e-8
    assert np.all(state_errors(r, f) < CS_STATE_TOL), state_errors(r, f)
    assert f.slip_distance[-1] == 0.0 and f.slip_time[-1] == 0.0


def test_b_slips_at_once_and_climbs_as_in_idas(fmus):
    r, f = reference("b"), run_fmu("b")
    assert r.verdict == f.verdict == "climbed"
    # the stick -> slip switch at the torque step, no return to stick before the top
    assert [k for k, _ in switches(f)] == ["slip +", "lift-off"]
    assert abs(f.event_time("slip +") - r.event_time("slip +")) < 1e-9
    assert f.event_time("slip +") - STEP.t_on < 1e-9
    assert assert_same_events(r, f, 1e-9) < 1e-9
    assert abs(f.t_top - r.t_top) < 2e-8
    assert np.all(state_errors(r, f) < CS_STATE_TOL), state_errors(r, f)
    # the slip accumulators (extra states of the FMU) and the work, against IDAS's quadratures
    assert math.isclose(f.slip_distance[-1], r.slip_distance[-1], rel_tol=1e-6)
    assert abs(f.slip_time[-1] - r.slip_time[-1]) < 2e-8
    assert math.isclose(f.work_in[-1], r.work_in[-1], rel_tol=1e-6)
    assert math.isclose(f.dissipated[-1], r.dissipated[-1], rel_tol=1e-6)


def test_c_approach_bounces_off_the_corner_and_is_thrown_back(fmus):
    r, f = reference("c"), run_fmu("c")
    assert r.verdict == f.verdict == "failed"
    for res in (r, f):
        kinds = [e["kind"] for e in res.events]
        assert "corner released" in kinds and kinds[-1] == "thrown back", kinds
    # the approach slips at the impact and sticks after 7.3 us (the slip -> stick switch), leaves the
    # ground, lands, slips again and the corner lets go
    assert [k for k, _ in switches(f)] == ["stick", "lift-off", "touch-down", "slip +", "corner released"]
    assert abs(f.event_time("stick") - r.event_time("stick")) < 1e-11
    assert assert_same_events(r, f, 1e-9) < 1e-9
    # "thrown back" is judged at the ends of freesim's windows, which the driver steps to (measured 4e-11 s)
    assert abs(f.events[-1]["t"] - r.events[-1]["t"]) < 1e-9
    assert np.all(state_errors(r, f) < CS_STATE_TOL), state_errors(r, f)
    # the tyre let go still compressed relaxes through its damper (freesim.Release): its stored energy and
    # what it dissipates, and the energy balance of the whole run (measured 1.2e-9 J)
    assert math.isclose(np.max(f.tyre_energy), np.max(r.tyre_energy), rel_tol=1e-6)
    assert math.isclose(f.dissipated[-1], r.dissipated[-1], rel_tol=1e-6)
    assert f.summary()["energy_balance_error"] < 1e-8


@pytest.mark.parametrize("version, interface, tol_t, tol_x", [("2", "cs", 2e-8, CS_STATE_TOL),
                                                                ("3", "me", 2e-6, 5e-5)])
def test_d_fmi2_and_model_exchange_on_case_a(fmus, version, interface, tol_t, tol_x):
    # measured: FMI 2.0 CS = FMI 3.0 CS bit for bit; ME (fmpy's CVODE, rtol 1e-8): lift-off within 2e-8 s,
    # top within 5.5e-7 s, states within 1.2e-5 of their range
    r, f = reference("a"), run_fmu("a", version=version, interface=interface)
    assert f.verdict == "climbed" and f.backend == f"fmu-{interface}"
    assert assert_same_events(r, f, tol_t) < tol_t
    assert abs(f.t_top - r.t_top) < tol_t
    assert np.all(state_errors(r, f) < tol_x), state_errors(r, f)
    if interface == "cs":
        f3 = run_fmu("a")
        assert np.array_equal(f3.t, f.t) and np.array_equal(f3.x, f.x)


VARIANTS = {   # the options reach the FMU: both axles driven, the rear wheel climbing, only the other axle
    # driven with slip, an approach fast enough to climb.  The FMU at rtol 1e-10 here: with both axles
    # driven the wheel leaves the corner and hits it again, and at rtol 1e-8 that impact comes 4.4e-9 s
    # early, which puts phi' 1.3e-6 of its range off for a millisecond (1e-10: 2.5e-10 s, 7e-8)
    "all-drive": (FreeOptions(mu=100.0, drive="all"), 3.0),
    "rear-wheel": (FreeOptions(mu=100.0, wheel="rear", drive="rear"), None),
    "rear-drive-slip": (FreeOptions(mu=0.8, drive="rear"), 6.0),
    "approach-climbs": (FreeOptions(mu=100.0, approach_speed=0.3), None),
}


@pytest.mark.parametrize("name", VARIANTS)
def test_wheel_drive_and_approach_options_act_as_in_idas(fmus, name):
    opts, torque = VARIANTS[name]
    if torque is None:
        torque = 1.2 * rigid_static_free(P, H, opts)["torque_peak"]
    if opts.approach_speed:
        tin = approach_input(P, "step", torque)
    else:
        T0 = P.T0 if opts.wheel == "front" else 0.5 * rigid_static_free(P, H, opts)["torque"]
        tin = inputs.step(torque, T0=T0, t_on=1.0)
    r = simulate_free(P, H, tin, opts, **REF_TOL)
    f = freecart.simulate_free_fmu(P, H, tin, opts, rtol=1e-10)
    assert r.verdict == f.verdict == "climbed"
    assert assert_same_events(r, f, 2e-9) < 2e-9
    assert abs(f.t_top - r.t_top) < 2e-8
    assert np.all(state_errors(r, f) < 5e-7), state_errors(r, f)


def test_e_model_descriptions_validate_and_describe_the_model(fmus):
    from fmpy.validation import validate_fmu
    for key in ("freecart_fmi3", "freecart_fmi2"):
        assert validate_fmu(fmus[key]) == [], key
    md3 = fmpy.read_model_description(fmus["freecart_fmi3"])
    md2 = fmpy.read_model_description(fmus["freecart_fmi2"])
    assert len(md3.eventIndicators) == 7 and md2.numberOfEventIndicators == 7      # free.CONDITIONS
    for md in (md3, md2):
        assert md.modelExchange is not None and md.coSimulation is not None
        names = {v.name: v for v in md.modelVariables}
        for p in ("m", "I", "b", "r", "c_x", "c_y", "k_c", "k_v", "k_d", "k_dv", "g", "J_w", "h", "mu", "mu_g", "c_rr", "wheel",
                  "drive_climb", "drive_other", "V_approach"):
            assert names[p].causality == "parameter", p
        for out in ("th", "c", "al", "d", "F_N", "F_fric", "v_s", "H", "xB", "yB", "x_o", "ground_contact",
                    "corner_contact", "sticking", "s", "slip_distance", "slip_time", "x", "y", "phi",
                    "floor_sticking", "s_g", "F_floor", "v_g", "floor_slip_distance", "E_floor",
                    "axle_held", "s_o", "F_roll", "N_o", "E_roll"):
            assert names[out].causality == "output", out
        assert names["T"].causality == "input"
        assert [v.name for v in md.modelVariables if v.derivative is not None] == [
            f"der({s[0]})" for s in freecart.STATES]


def test_standing_start_is_freesims_equilibrium(fmus):
    tin, opts = CASES["a"]
    q, mode = equilibrium_free(P, H, opts, tin.T0)
    with freecart.FreeCartCS(P, H, opts, tin.T0) as fmu:
        out = fmu.outputs()
    assert np.max(np.abs(np.array([out["x"], out["y"], out["phi"]]) - q)) < 1e-12
    assert (out["ground_contact"], out["corner_contact"], out["sticking"], out["s"], out["floor_sticking"],
            out["s_g"], out["axle_held"], out["s_o"]) == mode


def _driven_case_as_in_idas(case):
    """A driven case's FMU run against IDAS: verdict, switches, top, states (the currents too where they
    are states) and the drive's work."""
    r, f = reference(case), run_fmu(case)
    assert r.verdict == f.verdict == "climbed"
    assert len(switches(f)) >= 3
    assert assert_same_events(r, f, 1e-8) < 1e-8
    assert abs(f.t_top - r.t_top) < 2e-8
    assert np.all(state_errors(r, f) < CS_STATE_TOL), state_errors(r, f)
    assert math.isclose(f.work_in[-1], r.work_in[-1], rel_tol=1e-6)
    return r, f


def test_d_a_motor_acts_as_in_idas(fmus):
    """The drive train is in the generated equations: the FMU follows IDAS with a motor whose driver
    saturates (current limit) through slip, stick and lift-off."""
    r, f = _driven_case_as_in_idas("d")
    # the drive's energies: states of the FMU (since the torque step), quadratures of IDAS
    da, db = r.summary()["drive"], f.summary()["drive"]
    for key in ("electrical_energy", "copper_loss", "gear_loss", "friction_loss"):
        assert db[key] > 0 and math.isclose(db[key], da[key], rel_tol=1e-6), key
    assert da["saturated"] and db["saturated"] and abs(db["time_saturated"] - da["time_saturated"]) < 1e-7
    real, flags = freecart.parameter_values(P, H, CASES["d"][1])
    assert flags["motor"] and real["motor_I_max"] == 3.3 and not flags["motor_inductive"]


def test_e_a_voltage_step_with_the_inductive_current_acts_as_in_idas(fmus):
    """The voltage input and the current as a state are in the generated equations: the FMU's states
    i_c, i_o (its start: the current settled under the preload's voltage) follow IDAS's currents."""
    r, f = _driven_case_as_in_idas("e")
    assert r.x.shape[0] == f.x.shape[0] == 8
    assert f.x[6, 0] == pytest.approx(load_motor("maxon_353297").rest_voltage(0.73) / 0.365, rel=1e-12)
    real, flags = freecart.parameter_values(P, H, CASES["e"][1])
    assert flags["motor"] and flags["motor_voltage"] and flags["motor_inductive"]


def test_bad_parameters_are_refused(fmus):
    from pysim.core.errors import SimulationError
    from pysim.fmi.run import CoSimFMU
    log: list[str] = []

    class Logged(CoSimFMU):
        def _log3(self, env, status, category, message):
            log.append(message.decode() if isinstance(message, bytes) else str(message))

    with pytest.raises(Exception):
        Logged(freecart.SPEC, {"wheel": 0.5})
    assert any("wheel must be 0" in m for m in log), log
    with pytest.raises(Exception):
        Logged(freecart.SPEC, {"motor_eta": 1.5}, flags={"motor": True})
    assert any("0 < motor_eta <= 1" in m for m in log), log
    with pytest.raises(Exception):
        Logged(freecart.SPEC, {"motor_L": -1e-3}, flags={"motor": True, "motor_inductive": True})
    assert any("motor_L, motor_J_m, motor_J_g and motor_I0 >= 0" in m for m in log), log
    with pytest.raises(SimulationError, match="friction factor .* > mu = 0.01"):
        # the preload cannot hold the wheel sticking against the corner with mu = 0.01
        freecart.FreeCartCS(P, H, FreeOptions(mu=0.01), 0.73)


def test_model_exchange_ends_a_slip_at_the_located_root(fmus):
    """Model exchange hands the mode logic the state at the located root itself (v_s = 0, not yet
    reversed); the slip must end there.  The approach at 0.2 m/s with 4 N m sticks 10 us after the
    impact, bounces off the corner, slips again at the re-contact and climbs: the same switches in
    the same order as IDAS (a slip that did not end there once gave a top at 0.063 s, not 0.179 s,
    and a negative slip distance)."""
    opts = FreeOptions(approach_speed=0.2)
    tin = approach_input(P, "step", 4.0)
    r = simulate_free(P, H, tin, opts, **REF_TOL)
    f = freecart.simulate_free_fmu(P, H, tin, opts, interface="me")
    assert [e["kind"] for e in f.events] == [e["kind"] for e in r.events]
    assert abs(f.t_top - r.t_top) < 1e-6
    assert f.slip_distance[-1] >= 0
    assert math.isclose(f.slip_distance[-1], r.slip_distance[-1], rel_tol=1e-5)
