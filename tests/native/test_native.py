"""The native engine (one compiled call per climb) against the CasADi/IDAS reference: the energy
barrier point for point, verdicts and event times on a grid of cases, the event-ordering case of
issue 12, the domain of validity, and the thresholds of the Fig. 7 grid."""

from __future__ import annotations


import numpy as np
import pytest

from pysim import backends
from pysim.climb import simulate as S
from pysim.climb.params import WILHELM2007, with_overrides
from pysim.climb.statics import rigid_static
from pysim.climb.thresholds import make_input, min_torque
from pysim.core.errors import InputError, SimulationError
from pysim.native import engine

P = WILHELM2007
NATIVE = backends.get("native")
EVENT_TOL = 1e-5          # s, native = IDAS for contact switches and the top
GRID_DT = 1e-3            # s, IDAS tests its failure proof on its 1 ms output grid


def cart(K=None):
    return P if K is None else with_overrides(P, {"K": float(K)}, "test")


@pytest.mark.parametrize("K, h, T", [(None, 0.016, 3.92), (None, 0.00842, 2.0), (2000, 0.02, 4.0), (50, 0.03, 1.5)])
def test_barrier_is_the_python_barrier_point_for_point(K, h, T):
    c = cart(K)
    q0, _ = S.equilibrium(c, h, c.T0)
    ref = S.energy_barrier(c, h, T, float(q0[0]))
    nat = engine.barrier(c, h, T, float(q0[0]))
    assert nat["th"].size == ref.th.size
    assert np.array_equal(nat["th"], ref.th)
    scale = c.m * c.g * c.r
    assert np.max(np.abs(nat["Vmax"] - ref.Vmax)) < 1e-12 * scale


def _cases():
    out = []
    for K in (None, 50, 2000):
        c = cart(K)
        for h_r in (0.114, 0.217, 0.35):
            h = round(h_r * c.r, 6)
            st = rigid_static(c, h)["torque"]
            for f in (0.5, 0.75, 0.9, 1.0, 1.1):
                out.append((K, h, "step", round(f * st, 4)))
            for f in (0.95, 1.05):
                out.append((K, h, "ramp", round(f * st, 4)))
    return out


def _compare(nat, ida):
    """Assert native = IDAS: verdict, event kinds in order, times (failure: on IDAS's grid)."""
    assert nat.verdict == ida.verdict
    assert [e["kind"] for e in nat.events] == [e["kind"] for e in ida.events]
    for a, b in zip(nat.events, ida.events):
        if a["kind"] in ("failure proven", "invalid"):   # located exactly by native; on its output grid by IDAS
            assert -EVENT_TOL <= b["t"] - a["t"] <= GRID_DT + EVENT_TOL, (a, b)
        else:
            assert abs(a["t"] - b["t"]) <= EVENT_TOL, (a, b)


@pytest.mark.parametrize("K, h, kind, T", _cases())
def test_native_equals_idas_on_a_grid_of_cases(K, h, kind, T):
    c = cart(K)
    tin = make_input(c, kind, T, 0.5)
    nat = NATIVE.simulate(c, h, tin)
    ida = S.simulate(c, h, tin)
    if nat.verdict == "invalid" and ida.verdict != "invalid":
        # IDAS checks the domain on its 1 ms grid: its own trajectory leaves the domain there too
        s = ida.series()
        bad = (s["c"] >= h) | (s["c"] < 0)
        assert bad.any(), nat.invalid_reason
        t_bad = s["t"][np.argmax(bad)]
        assert -EVENT_TOL <= t_bad - nat.event_time("invalid") <= GRID_DT + EVENT_TOL
        before = [e for e in ida.events if e["t"] < nat.event_time("invalid")]
        assert [e["kind"] for e in before] == [e["kind"] for e in nat.events[:-1]]
        nat = NATIVE.simulate(c, h, tin, check_domain=False)        # like for like from here
    if nat.verdict == "climbed" and ida.verdict == "failed":
        # the IDAS ordering defect (issue 12): its own trajectory, run on, must reach the top
        ida = S.simulate(c, h, tin, stop_at_failure=False)
        assert ida.t_top is not None, "IDAS's failure proof is not contradicted by its own trajectory"
        assert abs(ida.t_top - nat.t_top) <= EVENT_TOL
        assert abs(ida.t_liftoff - nat.t_liftoff) <= EVENT_TOL
        return
    _compare(nat, ida)
    if nat.verdict == "climbed":            # the state at the top
        assert abs(nat.x[1, -1] - ida.x[1, -1]) < 1e-8 + 1e-5 * abs(ida.x[1, -1])
        assert abs(nat.x[2, -1] - ida.x[2, -1]) < 1e-5 * abs(ida.x[2, -1])


def test_event_ordering_case_of_issue_12_climbs():
    """K = 2000, h/r = 0.376, T = 5.148 N m: the tyre lifts off at 3.027 s, and the climb goes on to the
    top; a failure proof drawn from a state integrated past the lift-off in the ground-contact mode
    (energy without the tensile ground spring's share) would wrongly call it failed."""
    c = cart(2000)
    h = 0.376 * c.r
    tin = make_input(c, "step", 5.148)
    res = NATIVE.simulate(c, h, tin)
    assert res.verdict == "climbed"
    assert [e["kind"] for e in res.events] == ["lift-off", "top"]
    ref = engine.simulate(c, h, tin, rtol=1e-12)
    assert abs(res.t_top - ref.t_top) < 1e-6 and abs(res.t_liftoff - ref.t_liftoff) < 1e-6
    ida = S.simulate(c, h, tin, stop_at_failure=False)      # IDAS's trajectory agrees
    assert abs(ida.t_top - res.t_top) < EVENT_TOL


def test_events_are_in_time_order_and_the_mode_is_right_between_them():
    c = cart(50)
    h = 0.35 * c.r
    tin = make_input(c, "step", 0.9 * rigid_static(c, h)["torque"])
    res = NATIVE.simulate(c, h, tin, stop_at_failure=False, t_max=tin.t_on + 3)
    times = [e["t"] for e in res.events]
    assert times == sorted(times)
    d = res.series()["d"]
    inside = np.ones(res.t.size, bool)
    for e in res.events:                 # away from the switches, contact <=> d > 0
        inside &= np.abs(res.t - e["t"]) > 1e-9
    assert np.all((d[inside] > -1e-9) == (res.contact[inside] == 1) | (np.abs(d[inside]) < 1e-9))


def test_energy_balance_of_the_recorded_series():
    """Work of the torque = kinetic + potential energy gained + dissipated (ramp: the work integral)."""
    for kind, T in (("step", 3.92), ("ramp", 4.6)):
        res = NATIVE.simulate(P, 0.016, make_input(P, kind, T, 0.5))
        s = res.series()
        E = s["E_kin"] + s["E_corner"] + s["E_ground"] + s["E_gravity"]
        assert np.max(np.abs(s["W_torque"] - (E - E[0]) - s["E_dissipated"])) < 1e-9
        assert np.all(np.diff(s["E_dissipated"]) > -1e-7)      # integration error of J-sized energies
        ida = S.simulate(P, 0.016, make_input(P, kind, T, 0.5))
        assert abs(s["W_torque"][-1] - ida.work_in[-1]) < 1e-5 * abs(ida.work_in[-1])


def test_invalid_domain_compression_reaches_the_step_height():
    c = cart(50)                       # a soft tyre at a low step (Fig. 7's corner) is squeezed flat
    h = 0.05 * c.r
    res = NATIVE.simulate(c, h, make_input(c, "step", 1.05 * rigid_static(c, h)["torque_peak"]))
    assert res.verdict == "invalid" and not res.valid
    assert "c =" in res.invalid_reason and "step height" in res.invalid_reason and "t =" in res.invalid_reason
    t_inv = res.event_time("invalid")
    assert res.x[1, -1] == pytest.approx(h, abs=1e-12)
    assert np.all(res.x[1, res.t < t_inv] < h)
    off = NATIVE.simulate(c, h, res.torque_input, check_domain=False, t_max=t_inv + 0.01)
    assert np.max(off.x[1]) > h                  # without the rule the run goes on past it


def test_invalid_domain_the_wheel_leaves_the_corner():
    # without corner damping the tyre rebounds until its spring would have to pull (c < 0)
    c = P.replace(k_d=0.0)
    res = NATIVE.simulate(c, 0.016, make_input(c, "step", 4.2))
    assert res.verdict == "invalid", res.events
    assert "leaves the corner" in res.invalid_reason
    t_inv = res.event_time("invalid")
    assert res.x[1, -1] == pytest.approx(0.0, abs=1e-9)           # located at c = 0 (to 1 nm)
    assert np.all(res.x[1, res.t < t_inv] > 0)
    ida = S.simulate(c, 0.016, make_input(c, "step", 4.2))
    assert ida.verdict == "invalid" and 0 <= ida.event_time("invalid") - t_inv <= GRID_DT + EVENT_TOL


def test_undecided_at_t_max_and_input_errors():
    res = NATIVE.simulate(P, 0.016, make_input(P, "step", 3.92), t_max=3.2)
    assert res.verdict == "undecided" and res.t_end == pytest.approx(3.2)
    with pytest.raises(InputError):
        NATIVE.simulate(P, 0.016, make_input(P, "step", 3.92), t_max=2.0)
    with pytest.raises(InputError):
        NATIVE.simulate(P, 0.08, make_input(P, "step", 3.92))


def test_a_failing_integration_is_a_simulation_error():
    with pytest.raises(SimulationError, match="native engine"):
        NATIVE.simulate(P, 0.016, make_input(P, "step", 3.92), max_events=0)


@pytest.mark.parametrize("kind", ["step", "ramp"])
def test_threshold_native_equals_idas(kind):
    nat = min_torque(P, 0.016, kind, 0.5, backend=NATIVE)
    ida = min_torque(P, 0.016, kind, 0.5)
    assert abs(nat["torque"] - ida["torque"]) <= nat["tol"]


def test_calibrate_kv_on_native_reproduces_the_preset():
    """The preset's k_v was calibrated with IDAS on the 16 mm step threshold 3.91 N m."""
    from pysim.climb.thresholds import calibrate_kv
    res = calibrate_kv(P, 0.016, 3.91, backend=NATIVE)
    assert abs(res["k_v"] / P.k_v - 1) < 1e-4
    assert abs(res["threshold"] - 3.91) <= res["tol_torque"]


@pytest.mark.slow          # the engine compiled and run under ASan and UBSan
def test_engine_is_clean_under_address_and_undefined_behaviour_sanitizers(tmp_path):
    """fmu/tests/native_check.c drives native_climb through its verdicts and error returns."""
    from sanitized import run_check
    assert run_check(tmp_path, "paper", "native_check").count("ok  ") == 15
