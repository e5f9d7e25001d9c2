"""The free-wheel model on the native engine (fmu/src/native_free.c) against the CasADi/IDAS
reference (``freesim.simulate_free`` at its default tolerances) on a grid of cases, the acceptance
climb through the command line, the energy balance of native runs (an independent check: the C
engine integrates the work and the dissipation, the energies are evaluated in Python from the
states), and the input checks."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim import backends
from pysim.climb.domain import DomainError
from pysim.climb.freesim import FreeOptions, approach_input, simulate_free
from pysim.climb.inputs import TorqueInput, step
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.thresholds import make_input
from pysim.core.errors import InputError
from pysim.native.free import DEFAULT_RTOL, simulate_free_native

EVENT_TOL = 1e-6           # s: every switch, the top, the ends and the failure proofs
SLIP_REL = 1e-6            # relative, slip distance at the end of the run
SLIP_FLOOR = 1e-12         # m, added where the slip distance is ~0 (below SLIP_TINY): a slip of 2e-8 m at an
SLIP_TINY = 1e-6           # m  approach's first contact differs by 3e-13 m (1.5e-5 relative) between IDAS's rtol 1e-8 and 1e-10
H8, H16 = 0.00842, 0.016

# (mu, approach speed m/s, climbing wheel, drive, step height m, step torque N m).  Chosen from the
# native thresholds of every configuration (pysim min-torque with the same options, tol 1e-3):
# for a third of the configurations, spread over mu, the approach speed, wheel, drive and both
# steps, 5 % below the failing end of the bracket and 5 % above the threshold.  The grid holds
# climbed, failed (at rest, thrown back) and undecided runs, with and without slip.
GRID = [
    (0.9, 0.0, 'front', 'front', 0.00842, 2.165),
    (0.9, 0.0, 'front', 'front', 0.00842, 2.394),
    (0.9, 0.0, 'front', 'rear', 0.016, 4.211),
    (0.9, 0.0, 'front', 'rear', 0.016, 4.655),
    (0.9, 0.0, 'front', 'all', 0.00842, 1.359),
    (0.9, 0.0, 'front', 'all', 0.00842, 1.503),
    (0.9, 0.0, 'rear', 'rear', 0.016, 2.606),
    (0.9, 0.0, 'rear', 'rear', 0.016, 2.88),
    (0.9, 0.0, 'rear', 'front', 0.00842, 2.505),
    (0.9, 0.0, 'rear', 'front', 0.00842, 2.77),
    (0.9, 0.0, 'rear', 'all', 0.016, 1.998),
    (0.9, 0.0, 'rear', 'all', 0.016, 2.209),
    (0.9, 0.05, 'rear', 'rear', 0.016, 3.241),
    (0.9, 0.05, 'rear', 'rear', 0.016, 3.583),
    (0.9, 0.1, 'rear', 'rear', 0.016, 3.019),
    (0.9, 0.1, 'rear', 'rear', 0.016, 3.338),
    (1.2, 0.0, 'front', 'front', 0.016, 2.842),
    (1.2, 0.0, 'front', 'front', 0.016, 3.141),
    (1.2, 0.0, 'front', 'rear', 0.00842, 2.633),
    (1.2, 0.0, 'front', 'rear', 0.00842, 2.911),
    (1.2, 0.0, 'front', 'all', 0.016, 2.03),
    (1.2, 0.0, 'front', 'all', 0.016, 2.244),
    (1.2, 0.0, 'rear', 'rear', 0.00842, 2.25),
    (1.2, 0.0, 'rear', 'rear', 0.00842, 2.488),
    (1.2, 0.0, 'rear', 'front', 0.016, 4.146),
    (1.2, 0.0, 'rear', 'front', 0.016, 4.584),
    (1.2, 0.0, 'rear', 'all', 0.00842, 1.298),
    (1.2, 0.0, 'rear', 'all', 0.00842, 1.435),
    (1.2, 0.05, 'front', 'front', 0.016, 3.297),
    (1.2, 0.05, 'front', 'front', 0.016, 3.645),
    (1.2, 0.05, 'rear', 'rear', 0.00842, 2.056),
    (1.2, 0.05, 'rear', 'rear', 0.00842, 2.273),
    (1.2, 0.1, 'front', 'front', 0.016, 3.107),
    (1.2, 0.1, 'front', 'front', 0.016, 3.435),
    (1.2, 0.1, 'rear', 'rear', 0.00842, 1.767),
    (1.2, 0.1, 'rear', 'rear', 0.00842, 1.954),
    (2.0, 0.0, 'front', 'front', 0.00842, 2.453),
    (2.0, 0.0, 'front', 'front', 0.00842, 2.712),
    (2.0, 0.0, 'front', 'rear', 0.016, 4.211),
    (2.0, 0.0, 'front', 'rear', 0.016, 4.655),
    (2.0, 0.0, 'front', 'all', 0.00842, 1.359),
    (2.0, 0.0, 'front', 'all', 0.00842, 1.503),
    (2.0, 0.0, 'rear', 'front', 0.00842, 2.505),
    (2.0, 0.0, 'rear', 'front', 0.00842, 2.77),
    (2.0, 0.0, 'rear', 'all', 0.016, 1.998),
    (2.0, 0.0, 'rear', 'all', 0.016, 2.209),
    (2.0, 0.05, 'front', 'front', 0.00842, 2.237),
    (2.0, 0.05, 'front', 'front', 0.00842, 2.474),
    (2.0, 0.1, 'front', 'front', 0.00842, 2.005),
    (2.0, 0.1, 'front', 'front', 0.00842, 2.217),
    (100.0, 0.0, 'front', 'front', 0.016, 3.711),
    (100.0, 0.0, 'front', 'front', 0.016, 4.102),
    (100.0, 0.0, 'front', 'rear', 0.00842, 2.633),
    (100.0, 0.0, 'front', 'rear', 0.00842, 2.911),
    (100.0, 0.0, 'front', 'all', 0.016, 2.03),
    (100.0, 0.0, 'front', 'all', 0.016, 2.244),
    (100.0, 0.0, 'rear', 'rear', 0.00842, 2.352),
    (100.0, 0.0, 'rear', 'rear', 0.00842, 2.6),
    (100.0, 0.0, 'rear', 'front', 0.016, 4.146),
    (100.0, 0.0, 'rear', 'front', 0.016, 4.584),
    (100.0, 0.0, 'rear', 'all', 0.00842, 1.298),
    (100.0, 0.0, 'rear', 'all', 0.00842, 1.435),
]
# the corner let go and hit again (approach, both axles driven; the report's bounce at 0.2 m/s)
BOUNCES = [
    (100.0, 0.1, "front", "all", H16, 3.0),
    (2.0, 0.1, "front", "all", H16, 3.0),
    (100.0, 0.2, "front", "front", H16, 4.0),
]
# capped ramps (standing start and approach): (mu, V, wheel, drive, h, cap N m, rate N m/s)
RAMPS = [
    (1.2, 0.0, "front", "front", H16, 4.2, 2.0),
    (0.9, 0.0, "front", "all", H8, 1.6, 1.0),
    (2.0, 0.1, "front", "front", H16, 3.5, 5.0),
    (100.0, 0.05, "rear", "rear", H8, 2.3, 4.0),
]


def _case(mu, V, wheel, drive, h, T, rate=None):
    o = FreeOptions(mu=mu, wheel=wheel, drive=drive, approach_speed=V)
    kind = "step" if rate is None else "ramp"
    tin = approach_input(P, kind, T, rate) if V > 0 else make_input(P, kind, T, rate)
    return o, h, tin


def _compare(o, h, tin):
    nat = simulate_free_native(P, h, tin, o)
    ida = simulate_free(P, h, tin, o)
    assert nat.verdict == ida.verdict
    assert [e["kind"] for e in nat.events] == [e["kind"] for e in ida.events]
    for a, b in zip(nat.events, ida.events):
        assert abs(a["t"] - b["t"]) < EVENT_TOL, (a, b)
    sd_n, sd_i = float(nat.slip_distance[-1]), float(ida.slip_distance[-1])
    if sd_i < SLIP_TINY:
        assert abs(sd_n - sd_i) <= SLIP_REL * sd_i + SLIP_FLOOR
    elif abs(sd_n - sd_i) > SLIP_REL * sd_i:
        # IDAS's own error at its default tolerances (rtol 1e-8) reaches 1.4e-6 relative on a
        # slip of 2 mm (case 2.0, 0.1, front, front, 8.42 mm, 2.005 N m): the referee is then IDAS at
        # rtol 1e-10, within 2e-8 of the native answer there
        tight = simulate_free(P, h, tin, o, rtol=1e-10, atol=1e-12)
        assert [e["kind"] for e in tight.events] == [e["kind"] for e in ida.events]
        assert sd_n == pytest.approx(float(tight.slip_distance[-1]), rel=SLIP_REL)
    return nat, ida


def _pysim(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True)


@pytest.mark.parametrize("mu, V, wheel, drive, h, T", GRID)
def test_native_is_idas_on_the_grid(mu, V, wheel, drive, h, T):
    _compare(*_case(mu, V, wheel, drive, h, T))


@pytest.mark.parametrize("mu, V, wheel, drive, h, T", BOUNCES)
def test_native_is_idas_where_the_corner_lets_go(mu, V, wheel, drive, h, T):
    nat, _ = _compare(*_case(mu, V, wheel, drive, h, T))
    kinds = [e["kind"] for e in nat.events]
    assert "corner released" in kinds and kinds.index("corner contact") > kinds.index("corner released")


def test_native_is_idas_where_the_run_leaves_the_domain():
    """A 2 m/s impact on a 4 mm step compresses the tyre to the step height: invalid, worded as freesim."""
    nat, ida = _compare(*_case(100.0, 2.0, "front", "front", 0.004, 2.0))
    assert nat.verdict == "invalid" and nat.events[-1]["kind"] == "invalid"
    assert nat.invalid_reason.startswith("the tyre compression reached the step height (c = 4 mm at t = ")
    assert nat.invalid_reason == ida.invalid_reason


@pytest.mark.parametrize("mu, V, wheel, drive, h, T, rate", RAMPS)
def test_native_is_idas_on_ramps(mu, V, wheel, drive, h, T, rate):
    _compare(*_case(mu, V, wheel, drive, h, T, rate))


def test_grid_covers_the_verdicts_and_slip():
    """The cases are what the comments say: every verdict, both failure proofs, slip and no slip,
    every factor value, every event (native runs: they equal IDAS by the tests above)."""
    runs = [simulate_free_native(P, h, tin, o) for o, h, tin in (_case(*c) for c in GRID)]
    assert len(GRID) >= 60
    verdicts = {r.verdict for r in runs}
    assert {"climbed", "failed"} <= verdicts
    assert {"at rest", "thrown back", "slip +", "stick", "lift-off", "touch-down", "corner released",
            "top"} <= {e["kind"] for r in runs for e in r.events}
    bounces = [simulate_free_native(P, h, tin, o) for o, h, tin in (_case(*c) for c in BOUNCES)]
    assert all("corner contact" in [e["kind"] for e in r.events] for r in bounces)
    slips = [float(r.slip_distance[-1]) > 1e-6 for r in runs]
    assert 10 < sum(slips) < len(runs) - 10
    for i, values in enumerate(({0.9, 1.2, 2.0, 100.0}, {0.0, 0.05, 0.1}, {"front", "rear"}, {"front", "rear", "all"},
                                {H8, H16})):
        assert {c[i] for c in GRID} == values


def test_acceptance_climb_on_the_command_line():
    """pysim climb --step-height 0.016 --torque 3.92 --corner-friction 1.2 --backend native: the IDAS
    answer, top 3.32258 s and 1.54260 m slipped."""
    r = _pysim("climb", "--step-height", "0.016", "--torque", "3.92", "--corner-friction", "1.2", "--backend",
               "native", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["backend"] == "free-wheel model (native)" and out["verdict"] == "climbed"
    assert round(out["t_top"], 5) == 3.32258
    assert round(out["slip_distance"], 5) == 1.54260
    ida = simulate_free(P, H16, step(3.92, T0=P.T0, t_on=P.t_step), FreeOptions(mu=1.2))
    assert abs(out["t_top"] - ida.t_top) < EVENT_TOL
    assert out["slip_distance"] == pytest.approx(float(ida.slip_distance[-1]), rel=SLIP_REL)


def test_free_threshold_runs_on_native_by_default():
    """pysim min-torque with a free-wheel option searches on native unless --backend says otherwise,
    and finds the threshold IDAS's runs confirm: it fails just below and climbs at it."""
    r = _pysim("min-torque", "--step-height", "0.016", "--corner-friction", "1.2", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["backend"] == "native" and out["model"] == "free-wheel"
    lo, hi = out["bracket"]
    assert hi - lo <= 1e-3
    o = FreeOptions(mu=1.2)
    assert simulate_free(P, H16, make_input(P, "step", hi), o).verdict == "climbed"
    assert simulate_free(P, H16, make_input(P, "step", lo), o).verdict == "failed"


def test_free_model_refuses_a_backend_without_it():
    r = _pysim("min-torque", "--step-height", "0.016", "--corner-friction", "1.2", "--backend", "modelica")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "the free-wheel model runs on casadi, native, fmu-cs, fmu-me, not 'modelica'" in r.stderr


@pytest.mark.parametrize("name, o, tin", [
    ("slip", FreeOptions(mu=1.2), step(3.92, T0=P.T0, t_on=P.t_step)),
    ("leave and hit again", FreeOptions(approach_speed=0.1, drive="all"), approach_input(P, "step", 3.0)),
    ("bounce, the tyre relaxing off the corner", FreeOptions(approach_speed=0.2), approach_input(P, "step", 4.0)),
    ("thrown back", FreeOptions(approach_speed=0.1), approach_input(P, "step", 2.0)),
])
def test_energy_balance_of_native_runs(name, o, tin):
    """work of the torque = change of K + U + E_tyre + dissipated, on every output row, within 1e-6 of
    the work done.  Measured at most 2.3e-7 (the engine's global error at its rtol 1e-8, falling with
    it: 7e-8 at 1e-9); a missing term would show far above: the relaxing tyre's energy in the bounce
    is 2e-4 of the work, the dissipation 0.3."""
    r = simulate_free_native(P, H16, tin, o)
    s = r.summary()
    assert DEFAULT_RTOL == 1e-8
    assert s["energy_balance_error"] < 1e-6 * float(np.max(np.abs(r.work_in)))
    if name.startswith("bounce"):
        assert s["corner_releases"] >= 1 and float(np.max(r.tyre_energy)) > 1e-4 * float(np.max(np.abs(r.work_in)))


def test_dense_output_and_series():
    """Rows on the output grid and at the events: time never goes back, the states at the top are
    IDAS's, the modes are freesim's (gamma, kappa, stick, s, stick_g, s_g, stick_o, s_o)."""
    o, tin = FreeOptions(mu=1.2), step(3.92, T0=P.T0, t_on=P.t_step)
    nat, ida = simulate_free_native(P, H16, tin, o), simulate_free(P, H16, tin, o)
    assert np.all(np.diff(nat.t) >= 0) and nat.t[0] == 0.0 and nat.t[-1] == nat.t_top
    assert nat.x.shape == (6, nat.t.size) and nat.mode.shape == (8, nat.t.size)
    np.testing.assert_allclose(nat.x[:, -1], ida.x[:, -1], atol=1e-6)
    assert set(map(tuple, nat.mode.T)) <= {(1, 1, 1, 0, 0, 0, 0, 0), (1, 1, 0, 1, 0, 0, 0, 0), (0, 1, 0, 1, 0, 0, 0, 0),
                                          (0, 1, 1, 0, 0, 0, 0, 0)}
    assert nat.torque[0] == P.T0 and nat.torque[-1] == 3.92
    assert nat.stats["steps"] > 0 and nat.backend == "native"


def test_registered_as_a_free_backend():
    assert "native" in backends.FREE_BACKENDS
    assert backends.free_simulator("native") is simulate_free_native


def test_bad_input_is_refused_like_freesim():
    o = FreeOptions(mu=1.2)
    with pytest.raises(InputError, match="step and ramp torque inputs"):
        simulate_free_native(P, H16, TorqueInput(kind="callable", T0=0.73, T1=1.0, t_on=0.0, fn=lambda t: 1.0), o)
    with pytest.raises(InputError, match="must be after the start of the torque change"):
        simulate_free_native(P, H16, step(3.92, T0=P.T0, t_on=3.0), o, t_max=2.0)
    with pytest.raises(DomainError, match="not below the rigid static torque"):
        simulate_free_native(P, H16, step(6.0, T0=5.0, t_on=3.0), o)
    with pytest.raises(DomainError, match="cannot rest against the corner"):
        simulate_free_native(P, H16, step(3.92, T0=P.T0, t_on=3.0), FreeOptions(mu=0.3))
    with pytest.raises(InputError, match="step height"):
        simulate_free_native(P, 0.2, step(3.92, T0=P.T0, t_on=3.0), o)


@pytest.mark.slow          # the engine compiled and run under ASan and UBSan
def test_engine_is_clean_under_address_and_undefined_behaviour_sanitizers(tmp_path):
    """fmu/tests/native_free_check.c drives native_free_climb through its verdicts and error returns."""
    from sanitized import run_check
    assert run_check(tmp_path, "free", "native_free_check").count("ok  ") == 13


def test_the_slip_threshold_finds_the_narrow_climbing_window_that_a_coarse_scan_missed():
    """8.42 mm step, corner friction 1.2: with slip the cart climbs in a window near 1.88-1.92 N m,
    fails above it up to about 2.45 N m.  min-torque's default scan (0.01 N m, native) must report the
    window (the IDAS reference agrees inside it).  Below the window the verdict is erratic near 1.72 N m
    (stick-slip runs that stay undecided, and a climb at 1.7175 N m narrower than any practical scan):
    an independent dense loop every 2.5 mN m checks that every climb below the reported torque lies
    within one scan step of a torque the search reported as undecided, so the answer flags where it
    can be contradicted instead of hiding it."""
    from pysim.climb.freesim import min_torque_free
    o = FreeOptions(mu=1.2)
    res = min_torque_free(P, 0.00842, o, simulate=simulate_free_native)
    assert 1.87 < res["torque"] < 1.9 and res["windows"], res
    assert res["all_above"] == pytest.approx(2.449, abs=0.005)
    lo, hi = res["bracket"]
    assert simulate_free(P, 0.00842, make_input(P, "step", hi), o).verdict == "climbed"      # IDAS agrees
    assert simulate_free(P, 0.00842, make_input(P, "step", 1.9), o).verdict == "climbed"
    step = res["scan_resolution"]
    for T in np.arange(P.T0 + 0.0025, lo, 0.0025):
        if simulate_free_native(P, 0.00842, make_input(P, "step", float(T)), o).verdict == "climbed":
            assert any(abs(T - u) <= step for u in res["undecided"]), (T, res["undecided"])
