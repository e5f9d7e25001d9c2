"""The generic threshold search (``thresholds.threshold_scan``) against an independent brute-force
scan of synthetic verdicts: climbing windows wider than the scan resolution are all found, the
lowest climbing torque and the torque above which every torque climbs are bracketed to ``tol``, and
the result is exactly the one bisection of a monotone verdict gives."""

import numpy as np
import pytest

from pysim.climb.domain import DomainError
from pysim.climb.thresholds import MAX_SCAN, threshold_scan
from pysim.core.errors import InputError

LO, HI, TOL = 0.73, 2.6, 1e-4


def verdict(windows, above):
    """Climbs inside each [a, b] of windows and above ``above`` (N m)."""
    def climbs(T):
        return T >= above or any(a <= T <= b for a, b in windows)
    return climbs


def brute_force(climbs, lo, hi, step=1e-5):
    """Independent reference: every torque of a dense grid, written as a plain loop."""
    grid = np.arange(lo + step, hi + step / 2, step)
    flags = [climbs(T) for T in grid]
    lowest = next(T for T, f in zip(grid, flags) if f)
    last_fail = max(T for T, f in zip(grid, flags) if not f)
    stretches, start = [], None
    for T, f in zip(grid, flags):
        if f and start is None:
            start = T
        if not f and start is not None:
            stretches.append((start, prev))
            start = None
        prev = T
    return lowest, last_fail, stretches


def test_the_issue_case_a_narrow_window_below_the_threshold():
    climbs = verdict([(1.88, 1.93)], 2.44)
    res = threshold_scan(climbs, LO, HI, resolution=0.02, tol=TOL)
    lowest, last_fail, stretches = brute_force(climbs, LO, HI)
    assert res["lowest_bracket"][0] < lowest <= res["lowest_bracket"][1] + 1e-5
    assert res["lowest_bracket"][1] - res["lowest_bracket"][0] <= TOL
    assert res["all_above_bracket"][0] <= last_fail + 1e-5 < res["all_above_bracket"][1] + 1e-5
    assert len(res["windows"]) == 1 == len(stretches)   # the window below the all-climbing part
    w = res["windows"][0]
    assert w["from"][0] < 1.88 <= w["from"][1] and w["to"][0] <= 1.93 < w["to"][1]
    assert res["lowest"] < 1.9 < res["all_above"]             # no single number contradicted by a run below it


@pytest.mark.parametrize("seed", range(20))
def test_random_windows_wider_than_the_resolution_are_all_found(seed):
    rng = np.random.default_rng(seed)
    res_step = 0.03
    edges = np.sort(rng.uniform(LO + 0.05, 2.3, 2 * int(rng.integers(1, 5))))
    windows = [(a, b) for a, b in zip(edges[::2], edges[1::2]) if b - a > 2 * res_step]
    gaps_ok = all(c - b > 2 * res_step for (_, b), (c, _) in zip(windows, windows[1:]))
    if not windows or not gaps_ok:
        windows = [(1.0, 1.1)]
    above = float(rng.uniform(2.35, 2.55))
    climbs = verdict(windows, above)
    res = threshold_scan(climbs, LO, HI, resolution=res_step, tol=TOL)
    lowest, last_fail, stretches = brute_force(climbs, LO, HI)
    assert res["lowest"] == pytest.approx(lowest, abs=TOL + 1e-5)
    assert res["all_above"] == pytest.approx(last_fail, abs=TOL + 1e-5)
    assert len(res["windows"]) == len(stretches)
    for w, (a, b) in zip(res["windows"], stretches):
        assert w["from"][0] < a <= w["from"][1] + 1e-5 and w["to"][0] - 1e-5 <= b < w["to"][1]
        assert w["from"][1] - w["from"][0] <= res_step + 1e-12


def test_a_monotone_verdict_gives_one_bracket_and_the_plain_bisection():
    climbs = verdict([], 1.7345)
    scanned = threshold_scan(climbs, LO, HI, resolution=0.05, tol=TOL)
    plain = threshold_scan(climbs, LO, HI, resolution=None, tol=TOL)
    for res in (scanned, plain):
        assert res["windows"] == [] and res["lowest_bracket"] == res["all_above_bracket"]
        assert res["lowest_bracket"][0] < 1.7345 <= res["lowest_bracket"][1] <= 1.7345 + TOL


def test_the_range_grows_until_the_highest_torque_climbs():
    res = threshold_scan(verdict([(1.0, 1.2)], 3.5), LO, HI, resolution=0.05, tol=TOL)
    assert res["scanned_to"] >= 3.5 and res["all_above"] == pytest.approx(3.5, abs=2 * TOL)
    assert len(res["windows"]) == 1


def test_a_window_narrower_than_the_resolution_can_be_missed():
    """The stated limit: a window between two scanned torques is not seen."""
    res = threshold_scan(verdict([(1.001, 1.009)], 2.0), 0.0, 2.4, resolution=0.1, tol=TOL)
    assert res["lowest"] == pytest.approx(2.0, abs=2 * TOL) and res["windows"] == []


def test_the_domain_end():
    def climbs(T):                    # climbs in [1.5, 1.52], leaves the domain from 1.6 on
        return None if T >= 1.6 else 1.5 <= T <= 1.52
    with pytest.raises(DomainError, match="leaves the model's domain"):
        threshold_scan(lambda T: None if T >= 1.6 else False, LO, HI, resolution=None, tol=TOL)
    res = threshold_scan(climbs, LO, HI, resolution=0.01, tol=TOL)
    assert res["lowest"] == pytest.approx(1.5, abs=2 * TOL) and res["domain_end"] <= 1.61
    assert res["all_above"] is None                 # the last torque inside the domain fails


def test_an_over_fine_resolution_is_refused_before_any_run():
    calls = []
    with pytest.raises(InputError, match=f"more than {MAX_SCAN} simulations"):
        threshold_scan(lambda T: calls.append(T), LO, HI, resolution=1e-9, tol=TOL)
    assert calls == []
