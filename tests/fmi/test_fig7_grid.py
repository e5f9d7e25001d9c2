"""The Fig. 7 grid (K = 50, 146, 500, 2000; 30 step heights h/r = 0.05..0.5: 120 step thresholds)
through CasADi/IDAS, the co-simulation FMU and the native engine: point by point the same answer, or
no threshold in all because the runs leave the model's domain.  Before the events were taken in time
order, several IDAS thresholds came out too high by up to 6.6e-3 N m (K = 2000, h/r = 0.5: 5.7365).

The native engine runs the whole bisection at every point: its bracket must overlap the IDAS one.
The co-simulation FMU (a Python master stepping 1 ms: 0.1 s a run, ten times the native engine's
cost) is run where the answer is decided, at the two ends of the final IDAS bracket: it must fail at
the lower end and climb at the upper one, so its threshold lies inside the IDAS bracket (width <= the
bisection tolerance); where IDAS finds no threshold it must fail at the highest failing torque IDAS
saw and leave the domain at the lowest torque whose IDAS run left it.  The FMU's own bisection (the
same search code for every backend) is test_fmu.py's test_thresholds_through_the_cosimulation_fmu."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import fmpy  # noqa: E402,F401  (pinned)

from pysim import backends                                        # noqa: E402
from pysim.climb.domain import DomainError                         # noqa: E402
from pysim.climb.params import WILHELM2007                         # noqa: E402
from pysim.climb.thresholds import make_input, min_torque, outcome  # noqa: E402

K_VALUES = (50.0, 146.0, 500.0, 2000.0)
H_OVER_R = tuple(float(v) for v in np.round(np.linspace(0.05, 0.5, 30), 6))
TOL = 1e-3


class _Recording:
    """A backend that notes the torque and verdict of every run of a search."""

    def __init__(self, backend):
        self.backend, self.runs = backend, []

    def simulate(self, params, h, torque_input, **kw):
        res = self.backend.simulate(params, h, torque_input, **kw)
        self.runs.append((torque_input.T1, res.verdict))
        return res


def _threshold(args):
    """The bisection of one grid point on one backend: ("ok", bracket) or ("outside", message), and
    the (torque, verdict) of every run of the search."""
    backend, K, x = args
    cart = WILHELM2007.replace(K=K)
    rec = _Recording(backends.get(backend))
    try:
        res = min_torque(cart, x * cart.r, "step", tol=TOL, backend=rec)
        return ("ok", tuple(res["bracket"])), rec.runs
    except DomainError as exc:
        return ("outside", str(exc)), rec.runs


def _verdict(args):
    """The verdict of one run, as the threshold search takes it (an undecided run repeated once
    with a 4x longer horizon)."""
    backend, K, x, T = args
    cart = WILHELM2007.replace(K=K)
    b = backends.get(backend)
    return outcome(lambda T, **kw: b.simulate(cart, x * cart.r, make_input(cart, "step", T), **kw), T)[0]


def _decisive(answer, runs):
    """The torques where the IDAS answer of a point is decided, with their verdicts: the ends of the
    final bracket [fails, climbs], or, without a threshold, [the highest failing torque, the lowest
    torque whose run left the domain]."""
    final = {}
    for T, v in runs:                   # an undecided run is repeated: the last verdict counts
        final[T] = v
    if answer[0] == "ok":
        lo, hi = answer[1]
        assert final[lo] == "failed" and final[hi] == "climbed", (answer, final)
        return [(lo, "failed"), (hi, "climbed")]
    e = min(T for T, v in final.items() if v == "invalid")
    f = max(T for T, v in final.items() if v == "failed" and T < e)
    assert e - f <= TOL, (answer, final)
    return [(f, "failed"), (e, "invalid")]


@pytest.fixture(scope="module")
def grid():
    backends.get("fmu-cs").simulate(WILHELM2007, 0.016, make_input(WILHELM2007, "step", 3.92))   # build the FMU once
    points = [(K, x) for K in K_VALUES for x in H_OVER_R]
    jobs = [(b, K, x) for b in ("native", "casadi") for K, x in points]
    with ProcessPoolExecutor(max_workers=2) as pool:
        searched = dict(zip(jobs, pool.map(_threshold, jobs, chunksize=4)))
        checks = [(K, x, T, v) for K, x in points for T, v in _decisive(*searched[("casadi", K, x)])]
        seen = pool.map(_verdict, [("fmu-cs", K, x, T) for K, x, T, _ in checks], chunksize=8)
        fmu_cs = list(zip(checks, seen))
    return {"answers": {k: v[0] for k, v in searched.items()}, "fmu-cs": fmu_cs}


def test_the_native_fig7_grid_agrees_with_idas(grid):
    disagree, outside, compared = [], 0, 0
    answers = grid["answers"]
    for K in K_VALUES:
        for x in H_OVER_R:
            a, b = answers[("casadi", K, x)], answers[("native", K, x)]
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
    print(f"Fig. 7 grid, native against IDAS: {compared} thresholds agree, {outside} points outside the domain in both")


def test_the_cosimulation_fmu_decides_every_fig7_point_as_idas(grid):
    disagree = [(K, x, T, expected, seen) for (K, x, T, expected), seen in grid["fmu-cs"] if seen != expected]
    assert not disagree, disagree
    assert len(grid["fmu-cs"]) == 2 * len(K_VALUES) * len(H_OVER_R)
    inside = sum(expected == "climbed" for (_, _, _, expected), _ in grid["fmu-cs"])
    assert inside >= 90                  # most of the grid has a threshold (the rest: no valid climb)
    print(f"Fig. 7 grid, fmu-cs at the ends of the IDAS brackets: {inside} thresholds inside them, "
          f"{len(K_VALUES) * len(H_OVER_R) - inside} domain ends")


def test_the_corrected_threshold_at_k2000_half_radius(grid):
    lo, hi = grid["answers"][("casadi", 2000.0, 0.5)][1]
    assert lo <= 5.7298 + TOL and hi >= 5.7298 - TOL and hi < 5.7365 - 5e-3
