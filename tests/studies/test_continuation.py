"""Bracket continuation: verified bracket ends from a prediction, fewer simulations, the same
thresholds as cold searches (within the bisection tolerance)."""

from __future__ import annotations

import numpy as np
import pytest

from pysim import backends
from pysim.climb.params import WILHELM2007
from pysim.climb.thresholds import make_input, min_torque
from pysim.studies import continuation, sweep

NATIVE = backends.get("native")
P = WILHELM2007


@pytest.mark.parametrize("guess, width", [(3.9, 0.002), (3.0, 0.01), (4.6, 0.001), (3.9101, 1e-4)])
def test_near_threshold_verifies_both_ends_whatever_the_guess(guess, width):
    cold = min_torque(P, 0.016, "step", backend=NATIVE)
    res = continuation.near_threshold(P, 0.016, "step", None, guess, width, backend=NATIVE)
    lo, hi = res["bracket"]
    assert hi - lo <= res["tol"]
    assert NATIVE.simulate(P, 0.016, make_input(P, "step", lo)).verdict == "failed"
    assert NATIVE.simulate(P, 0.016, make_input(P, "step", hi)).verdict == "climbed"
    assert abs(res["torque"] - cold["torque"]) <= res["tol"]
    if abs(guess - cold["torque"]) < width:          # a good guess: a few simulations
        assert res["simulations"] <= 6


def test_a_line_needs_fewer_simulations_and_finds_the_same_thresholds():
    pts = sweep.grid(P, {}, None, [float(v) for v in np.round(np.linspace(0.1, 0.3, 8), 6)])
    (line_pts,) = continuation.chains(pts, length=20)
    warm = sweep.compute_chain(line_pts, ("step",), continuation=True)
    cold = sweep.compute_chain(line_pts, ("step",), continuation=False)
    for w, c in zip(warm, cold):
        assert not w["error"] and abs(w["step"] - c["step"]) <= 1e-3
    assert sum(r["step_simulations"] for r in warm) < 0.7 * sum(r["step_simulations"] for r in cold)


def test_chains_group_lines_by_cart_and_height():
    pts = sweep.grid(P, {"K": [146.0, 500.0]}, None, [0.3, 0.1, 0.2])
    ch = continuation.chains(pts, length=2)
    assert [len(c) for c in ch] == [2, 1, 2, 1]
    for c in ch:
        assert len({p["changes"]["K"] for p in c}) == 1
        assert [p["h"] for p in c] == sorted(p["h"] for p in c)


def test_sweep_reports_simulations_per_threshold(tmp_path):
    pts = sweep.grid(P, {}, None, [0.15, 0.2, 0.25, 0.3])
    res = sweep.run(pts, tmp_path, quantities=("step",), workers=1, progress=False)
    assert res["continuation"] and res["backend"] == "native"
    spt = res["simulations_per_threshold"]["step"]
    assert spt == pytest.approx(np.mean([r["step_simulations"] for r in res["rows"]]))
    assert 1 < spt < 15
