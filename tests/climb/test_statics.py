"""Rigid statics: eq. (1), the general closed form, eq. (3) and Table II's static column."""
import math

import pytest

from pysim.climb.statics import nondimensional_static, quasi_static_threshold, rigid_static


def closed_form_base(m, g, b, r, c_x, h):
    """Virtual work at the base (al = 0), derived by hand: independent of the AD implementation."""
    ct = -math.sqrt(h * (2 * r - h)) / r
    return -m * g * r * ct * (b - c_x) / (b - r * ct)


@pytest.mark.parametrize("h", [0.004, 0.00842, 0.016, 0.03])
def test_eq1_special_case_c_x_half_b(cart, h):
    P = cart.replace(c_x=cart.b / 2)
    ct = -math.sqrt(h * (2 * P.r - h)) / P.r                      # eq. (2)
    eq1 = 0.5 * (-P.m * P.g * P.b * P.r * ct) / (P.b - P.r * ct)   # eq. (1)
    assert rigid_static(P, h)["torque"] == pytest.approx(eq1, rel=1e-12)


@pytest.mark.parametrize("c_y", [0.0, 0.25, -0.1])
def test_general_c_x_and_c_y_drop_out_at_base(cart, c_y):
    P = cart.replace(c_y=c_y)
    expected = closed_form_base(P.m, P.g, P.b, P.r, P.c_x, 0.016)
    assert rigid_static(P, 0.016)["torque"] == pytest.approx(expected, rel=1e-12)


def test_peak_is_at_the_base(cart):
    res = rigid_static(cart, 0.016)
    assert res["torque_peak"] == pytest.approx(res["torque"], rel=1e-12)
    assert res["theta_peak_deg"] == pytest.approx(res["theta_init_deg"], abs=1e-9)


@pytest.mark.parametrize("h_r,b_r", [(0.1, 6.0), (0.3, 3.0), (0.5, 10.0)])
def test_nondimensional_eq3_corrected(h_r, b_r):
    s = math.sqrt(h_r * (2 - h_r))
    assert nondimensional_static(h_r, b_r) == pytest.approx(0.5 * s / (b_r + s), rel=1e-12)


@pytest.mark.parametrize("h,published,unc", [(0.00842, 3.53, 0.29), (0.016, 4.63, 0.43)])
def test_static_inside_table2_uncertainty(cart, h, published, unc):
    assert abs(rigid_static(cart, h)["torque"] - published) <= unc


@pytest.mark.parametrize("h", [0.00842, 0.016])
def test_stiff_limit_quasi_static_equals_rigid(cart, h):
    stiff = cart.replace(k_c=1e8, k_v=1e8)
    rigid = rigid_static(cart, h)["torque"]
    assert quasi_static_threshold(stiff, h)["torque"] == pytest.approx(rigid, rel=2e-4)
    # and the elastic tyre needs less, by a clear margin
    assert quasi_static_threshold(cart, h)["torque"] < 0.99 * rigid
