"""Bracket continuation: thresholds along a line of points (the same cart at rising step heights)
start from a prediction extrapolated from the thresholds already found on that line.

Only where the search starts changes: the first bracket is [guess - w, guess + w], and both of its
ends are simulated to a verdict (the lower one must fail, the upper one climb) before bisection;
an end with the wrong verdict becomes a verified end of the other side and the bracket widens
(doubling) until it holds.  So every answer rests on simulated bracket ends exactly as a cold
search (``thresholds.min_torque``) does, with about 5 simulations a threshold instead of 15 on the Fig. 7 grid.
A run that leaves the model's domain at a bracket end falls back to the cold search.
"""

from __future__ import annotations

import json
import math

from ..climb.params import CartParams
from ..climb.thresholds import DEFAULT_TOL, outcome, bisect, make_input, min_torque
from ..core.errors import SimulationError

__all__ = ["chains", "Line", "near_threshold"]

MAX_WIDENINGS = 12


def chains(points: list[dict], length: int = 15) -> list[list[dict]]:
    """The points grouped into lines of the same cart (``changes``), by rising step height, cut into
    pieces of at most ``length`` points (the unit of work of a worker: each piece starts cold)."""
    lines: dict[str, list[dict]] = {}
    for p in points:
        lines.setdefault(json.dumps(p["changes"], sort_keys=True), []).append(p)
    out = []
    for pts in lines.values():
        pts = sorted(pts, key=lambda p: p["h"])
        out += [pts[i:i + length] for i in range(0, len(pts), length)]
    return out


def near_threshold(params: CartParams, h: float, kind: str, rate: float | None, guess: float, width: float,
                   tol: float = DEFAULT_TOL, backend=None, **sim_kw) -> dict:
    """The threshold (as ``min_torque``) from a first bracket [guess - width, guess + width] whose
    ends are verified by simulation (widened by doubling until they are)."""
    n = 0

    def run(T, **extra):
        nonlocal n
        n += 1
        return backend.simulate(params, h, make_input(params, kind, T, rate), **{**sim_kw, **extra})

    def cold(reason: str) -> dict:
        res = min_torque(params, h, kind, rate, tol=tol, backend=backend, **sim_kw)
        return {**res, "simulations": res["simulations"] + n, "continued": False, "cold_reason": reason}

    width = max(width, tol)
    hi = guess + width
    lo = None
    for _ in range(MAX_WIDENINGS):                 # an upper end that climbs
        verdict, res = outcome(run, hi)
        if verdict == "invalid":
            return cold(res.invalid_reason)
        if verdict == "climbed":
            break
        lo, hi, width = hi, hi + 2 * width, 2 * width
    else:
        return cold("the upper bracket end kept failing")
    if lo is None:
        lo = guess - width
        for _ in range(MAX_WIDENINGS):             # a lower end that fails
            if lo <= params.T0:
                return cold("the bracket reached the preload")
            verdict, res = outcome(run, lo)
            if verdict == "invalid":
                return cold(res.invalid_reason)
            if verdict == "failed":
                break
            hi, lo, width = lo, lo - 2 * width, 2 * width
        else:
            return cold("the lower bracket end kept climbing")
    lo, hi = bisect(run, lo, hi, tol)
    return {"torque": hi, "bracket": [lo, hi], "simulations": n, "input": kind, "rate": rate,
            "step_height": h, "tol": tol, "continued": True}


class Line:
    """The thresholds found so far on one line of points, per input, and the next prediction.

    What is extrapolated in h is the ratio y = threshold / rigid static torque (it varies slowly
    along a line; the static torque is cheap): constant from one point, then linear and quadratic.
    The half-width of the first bracket is the spread between the two highest orders of
    extrapolation (2 % of the guess from one point), at least twice the tolerance."""

    def __init__(self, tol: float = DEFAULT_TOL):
        self.tol = tol
        self.seen: dict[str, list[tuple[float, float]]] = {}

    def predict(self, key: str, h: float, static: float) -> tuple[float, float] | None:
        pts = self.seen.get(key, [])[-3:]
        if not pts:
            return None
        if len(pts) == 1:
            guess = pts[0][1] * static
            return guess, max(0.02 * abs(guess), 2 * self.tol)
        high, low = _lagrange(pts, h), _lagrange(pts[1:], h)
        return high * static, max(abs(high - low) * static, 2 * self.tol)

    def threshold(self, params: CartParams, h: float, kind: str, rate: float | None, backend, **sim_kw) -> dict:
        from ..climb.statics import rigid_static
        key = f"{kind}:{rate}"
        static = rigid_static(params, h)["torque"]
        pred = self.predict(key, h, static)
        if pred is None:
            res = {**min_torque(params, h, kind, rate, tol=self.tol, backend=backend, **sim_kw), "continued": False}
        else:
            res = near_threshold(params, h, kind, rate, pred[0], pred[1], self.tol, backend, **sim_kw)
        if not math.isfinite(res["torque"]):
            raise SimulationError(f"threshold not finite at h = {h} m")
        self.seen.setdefault(key, []).append((h, res["torque"] / static))
        return res


def _lagrange(pts: list[tuple[float, float]], x: float) -> float:
    """The polynomial through the points (x_i, y_i), at x."""
    total = 0.0
    for i, (xi, yi) in enumerate(pts):
        w = 1.0
        for j, (xj, _) in enumerate(pts):
            if j != i:
                w *= (x - xj) / (xi - xj)
        total += w * yi
    return total
