"""Verdicts that can be trusted off the nominal case: events in time order, the model's domain of
validity, and the state recorded just before and after an input step.  Each test is a defect that
was found, reproduced, and fixed (the numbers in the docstrings are the old wrong answers)."""

from __future__ import annotations

import numpy as np
import pytest

from pysim.climb import inputs
from pysim.climb.domain import DomainError
from pysim.climb.params import with_overrides
from pysim.climb.simulate import simulate
from pysim.climb.thresholds import make_input, min_torque
from pysim.core.errors import InputError


def test_a_failure_is_never_drawn_from_a_state_integrated_past_a_contact_switch(cart):
    """K = 2000, h/r = 0.376, T = 5.148 N m was 'failure proven' at 3.028 s: the failure test saw a
    state integrated past the lift-off at 3.0270 s still in contact mode, whose energy left out the
    (then pulling) ground spring.  The same run without stopping reached the top."""
    P = with_overrides(cart, {"K": 2000.0}, "test")
    h, tin = 0.376 * P.r, make_input(P, "step", 5.148)
    stop, full = simulate(P, h, tin), simulate(P, h, tin, stop_at_failure=False)
    assert stop.verdict == full.verdict == "climbed"
    assert [e["kind"] for e in stop.events] == ["lift-off", "top"]
    assert stop.t_top == pytest.approx(full.t_top, abs=1e-9) and 3.7 < stop.t_top < 3.8
    assert stop.event_time("lift-off") == pytest.approx(3.02704, abs=1e-4)


def test_events_are_in_time_order(cart):
    for K, x, T in ((2000.0, 0.376, 5.148), (146.0, 0.2168, 3.92), (500.0, 0.3, 4.7)):
        P = with_overrides(cart, {"K": K}, "test")
        r = simulate(P, x * P.r, make_input(P, "step", T))
        times = [e["t"] for e in r.events]
        assert times == sorted(times)


def test_a_tyre_compressed_by_the_whole_step_under_the_preload_is_refused(cart):
    """A 200 kg cart 'climbed' a 16 mm step at the 0.73 N m preload: its tyre was compressed by
    16.7 mm, more than the step is high."""
    with pytest.raises(DomainError, match="compressed by 16.7 mm"):
        simulate(cart.replace(m=200.0), 0.016, make_input(cart, "step", 0.73))


def test_a_run_that_needs_the_corner_to_pull_ends_invalid(cart):
    """At h = 0.9 r the climb relied on the corner pulling the wheel (-122 N); with k_d = 0 a run
    'climbed' with a tensile corner force."""
    r = simulate(cart, 0.9 * cart.r, make_input(cart, "step", 12.0))
    assert r.verdict == "invalid" and not r.valid and "leaves the corner" in r.invalid_reason
    assert r.events[-1]["kind"] == "invalid" and r.summary()["invalid_reason"] == r.invalid_reason
    soft = cart.replace(k_d=0.0)
    r = simulate(soft, 0.016, make_input(soft, "step", 4.2))
    assert r.verdict == "invalid" and r.summary()["valid"] is False
    assert np.all(r.x[1, :-1] >= 0) and r.x[1, -1] < 0        # it ends at the first sample off the corner


def test_the_paper_cases_stay_inside_the_domain(cart):
    for h, T in ((0.016, 3.92), (0.016, 3.85), (0.00842, 2.7)):
        r = simulate(cart, h, make_input(cart, "step", T))
        assert r.valid and r.verdict in ("climbed", "failed")
        s = r.summary()
        assert s["F_N_min"] > 0 and s["mu_max"] is not None and np.isfinite(s["mu_max"])


@pytest.mark.parametrize("change, message", [
    ({"c_x": 1.0}, "outside the wheelbase"),
    ({"c_x": -0.1}, "must be >= 0"),
    ({"m": 1e300}, "must be <="),
    ({"T0": 5.0}, "not below the rigid static torque"),
])
def test_inputs_outside_the_domain_are_refused(cart, change, message):
    """c_x = 1.0 m (> b) gave a negative static torque with exit 0; m = 1e300 was accepted."""
    with pytest.raises(InputError, match=message):
        P = cart.replace(**change)
        simulate(P, 0.016, make_input(P, "step", 6.0))


def test_a_torque_beyond_the_plausible_range_is_refused_not_a_solver_failure(cart):
    """--torque 1e308 was reported as a solver failure (exit 3)."""
    with pytest.raises(DomainError, match="plausible range"):
        simulate(cart, 0.016, make_input(cart, "step", 1e308))


def test_a_threshold_through_invalid_runs_is_found_below_them_or_refused(cart):
    """A torque step of 1.05 x the static torque throws a stiff wheel off the corner; the threshold
    search looks for a valid climb below it.  Where every climbing run leaves the domain the
    threshold is undefined, said with the reason."""
    P = with_overrides(cart, {"K": 2000.0}, "test")
    res = min_torque(P, 0.5 * P.r, "step")
    assert 5.7 < res["torque"] < 5.75                          # 5.7298: tests/climb/test_independent_threshold.py
    with pytest.raises(DomainError, match="leaves the model's domain"):
        min_torque(P, 0.2 * P.r, "step")


def test_the_state_just_before_the_torque_step_is_recorded(cart):
    """The series had rows at t = 0 and t = t_step only before the step, and the t_step row already
    carried the new torque: figures interpolated the stepped torque and corner friction over
    0..3 s (mu_c about 4.4 shown where it is 0.84)."""
    r = simulate(cart, 0.016, make_input(cart, "step", 3.92))
    s = r.series()
    at = np.nonzero(s["t"] == cart.t_step)[0]
    assert len(at) == 2 and s["torque"][at[0]] == cart.T0 and s["torque"][at[1]] == 3.92
    mid = np.interp(1.5, s["t"][:at[0] + 1], s["mu_c"][:at[0] + 1])
    assert mid == pytest.approx(s["mu_c"][0]) and 0.8 < mid < 0.9
    assert s["mu_c"][at[1]] > 4
    # a ramp starts continuously: no duplicate row needed
    rr = simulate(cart, 0.016, inputs.ramp(4.6, 0.5, cart.T0, cart.t_step))
    assert np.all(np.diff(rr.series()["torque"]) >= -1e-12)
