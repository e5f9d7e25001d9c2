"""Thresholds: calibration, monotonicity, and the ramp input."""
import numpy as np
import pytest

from pysim.climb import params
from pysim.climb.simulate import simulate
from pysim.climb.thresholds import calibrate_kv, make_input, min_torque


@pytest.fixture(scope="module")
def thr16(cart):
    return min_torque(cart, 0.016, "step")


def test_calibrated_kv_reproduces_3_91(cart, thr16):
    """Circular by construction (k_v was calibrated on this very number): a regression check that the
    stored KV_CALIBRATED still gives 3.91 N m with today's solver, not a validation of the model."""
    assert abs(thr16["torque"] - 3.91) <= 1e-3
    lo, hi = thr16["bracket"]
    assert hi - lo <= 1e-3 and lo < hi


def test_calibration_finds_the_stored_kv(cart):
    """Circular by construction (KV_CALIBRATED is this calibration's output): it checks that the
    calibration is reproducible, not that k_v is right; the predictions that k_v was not fitted on
    (8.42 mm, ramps, Fig. 7) are the tests of the model."""
    res = calibrate_kv(cart, 0.016, 3.91)
    assert res["k_v"] == pytest.approx(params.KV_CALIBRATED, rel=2e-3)
    assert abs(res["threshold"] - 3.91) < 1e-4


def test_climbing_is_monotone_in_torque(cart, thr16):
    lo, hi = thr16["bracket"]
    for T in np.linspace(hi, hi + 1.0, 6):
        assert simulate(cart, 0.016, make_input(cart, "step", T)).verdict == "climbed"
    for T in np.linspace(cart.T0 + 0.1, lo, 6):
        assert simulate(cart, 0.016, make_input(cart, "step", T)).verdict == "failed"


def test_step_threshold_below_static_and_ramp_between(cart, thr16):
    from pysim.climb.statics import quasi_static_threshold, rigid_static
    ramp = min_torque(cart, 0.016, "ramp", 0.5)
    qs = quasi_static_threshold(cart, 0.016)["torque"]
    assert thr16["torque"] < ramp["torque"] <= qs + 1e-3 < rigid_static(cart, 0.016)["torque"]
