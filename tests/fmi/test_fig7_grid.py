"""The Fig. 7 grid (K = 50, 146, 500, 2000; 30 step heights h/r = 0.05..0.5: 120 step thresholds)
through CasADi/IDAS, the co-simulation FMU and the native engine: point by point the same answer, i.e.
overlapping bisection brackets (so thresholds within the bisection tolerance), or no threshold in
both because the runs leave the model's domain.  Before the events were taken in time order,
several IDAS thresholds came out too high by up to 6.6e-3 N m (K = 2000, h/r = 0.5: 5.7365)."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import fmpy  # noqa: E402,F401  (pinned)

from pysim import backends                                        # noqa: E402
from pysim.climb.domain import DomainError                         # noqa: E402
from pysim.climb.params import WILHELM2007                         # noqa: E402
from pysim.climb.thresholds import make_input, min_torque          # noqa: E402

K_VALUES = (50.0, 146.0, 500.0, 2000.0)
H_OVER_R = tuple(float(v) for v in np.round(np.linspace(0.05, 0.5, 30), 6))
TOL = 1e-3
OTHERS = ("fmu-cs", "native")          # each compared with CasADi/IDAS


def _threshold(args):
    backend, K, x = args
    cart = WILHELM2007.replace(K=K)
    try:
        res = min_torque(cart, x * cart.r, "step", tol=TOL, backend=backends.get(backend))
        return ("ok", tuple(res["bracket"]))
    except DomainError as exc:
        return ("outside", str(exc))


@pytest.fixture(scope="module")
def grid():
    backends.get("fmu-cs").simulate(WILHELM2007, 0.016, make_input(WILHELM2007, "step", 3.92))   # build the FMU once
    jobs = [(b, K, x) for b in OTHERS + ("casadi",) for K in K_VALUES for x in H_OVER_R]
    with ProcessPoolExecutor(max_workers=2) as pool:
        out = list(pool.map(_threshold, jobs, chunksize=4))
    return dict(zip(jobs, out))


@pytest.mark.parametrize("other", OTHERS)
def test_the_fig7_grid_agrees_with_idas(grid, other):
    disagree, outside, compared = [], 0, 0
    for K in K_VALUES:
        for x in H_OVER_R:
            a, b = grid[("casadi", K, x)], grid[(other, K, x)]
            if a[0] != b[0]:
                disagree.append((K, x, a, b))
            elif a[0] == "ok":
                compared += 1
                (lo_a, hi_a), (lo_b, hi_b) = a[1], b[1]
                if not max(lo_a, lo_b) <= min(hi_a, hi_b) + 1e-9:      # the brackets share the threshold
                    disagree.append((K, x, a, b))
            else:
                outside += 1
    assert not disagree, disagree
    assert compared >= 90                # most of the grid has a threshold (the rest: no valid climb)
    print(f"Fig. 7 grid, {other} against IDAS: {compared} thresholds agree, {outside} points outside the domain in both")


def test_the_corrected_threshold_at_k2000_half_radius(grid):
    lo, hi = grid[("casadi", 2000.0, 0.5)][1]
    assert lo <= 5.7298 + TOL and hi >= 5.7298 - TOL and hi < 5.7365 - 5e-3
