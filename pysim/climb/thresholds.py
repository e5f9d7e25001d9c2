"""Minimum climbing torques by bisection on verified brackets, and the calibration of k_v."""

from __future__ import annotations

import math
from typing import Callable

from . import inputs
from .backend import CASADI, Backend
from .domain import DomainError
from ..core.errors import InputError, SimulationError
from .params import CartParams
from .statics import rigid_static

__all__ = ["DEFAULT_TOL", "make_input", "min_torque", "calibrate_kv"]

DEFAULT_TOL = 1e-3      # N m


def make_input(params: CartParams, kind: str, torque: float, rate: float | None = None) -> inputs.TorqueInput:
    """The torque input of a threshold search: a step from the preload T0 to ``torque`` (N m) at
    the cart's t_step, or a ramp from T0 at ``rate`` (N m/s) capped at ``torque``."""
    if kind == "step":
        return inputs.step(torque, T0=params.T0, t_on=params.t_step)
    if kind == "ramp":
        if rate is None:
            raise InputError("a ramp input needs --rate (N m/s)")
        return inputs.ramp(torque, rate=rate, T0=params.T0, t_on=params.t_step)
    raise InputError(f"unknown input type {kind!r} (step, ramp)")


def _verdict(run: Callable, T: float):
    """The verdict of a run with T ("climbed", "failed" or "invalid") and the run; a run that is
    undecided is repeated once with a 4x longer horizon (near the quasi-static threshold the cart
    can hang close to a very low barrier), then it is an error."""
    res = run(T)
    if res.verdict == "undecided":
        horizon = res.t_end - res.torque_input.t_start
        res = run(T, t_max=res.torque_input.t_start + 4 * horizon)
    if res.verdict == "undecided":
        raise SimulationError(f"the simulation at T = {T:.6g} N m neither climbed nor proved a failure "
                              f"by t = {res.t_end:.3g} s")
    return res.verdict, res


def min_torque(params: CartParams, h: float, kind: str = "step", rate: float | None = None,
               tol: float = DEFAULT_TOL, backend: Backend = CASADI, **sim_kw) -> dict:
    """Smallest torque (to ``tol``) with which the cart climbs, for a step or capped-ramp input.

    The lower end of the bracket is the preload T0 (the cart rests there), checked to fail; the
    upper end starts at the rigid static torque and grows until a climb is seen.  A run that
    leaves the model's domain (verdict "invalid", e.g. a torque step so hard that it throws the
    wheel off the corner) is no bracket end: below such a torque a valid climbing torque is looked
    for by halving the gap.  Every bracket end is simulated to a verdict; an undecided simulation
    stops the search with an error, and an invalid run inside the final bracket makes the
    threshold undefined (a DomainError with the reason).
    Returns a dict: ``torque`` (N m) the smallest torque seen to climb, ``bracket`` [fails, climbs]
    (N m), ``simulations`` (count), the input, rate (N m/s), step height (m) and tolerance (N m).
    """
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"tolerance must be > 0 N m, got {tol!r}")
    n = 0

    def run(T, **extra):
        nonlocal n
        n += 1
        return backend.simulate(params, h, make_input(params, kind, T, rate), **{**sim_kw, **extra})

    def invalid(T, res):
        return DomainError(f"at T = {T:.6g} N m the run leaves the model's domain, so no threshold is given: "
                           f"{res.invalid_reason}")

    lo = params.T0
    verdict, res = _verdict(run, lo)
    if verdict == "invalid":
        raise invalid(lo, res)
    if verdict == "climbed":
        raise SimulationError(f"the cart climbs already under the preload T0 = {lo} N m")
    hi = 1.05 * rigid_static(params, h)["torque_peak"]
    for _ in range(8):
        verdict, res = _verdict(run, hi)
        if verdict == "climbed":
            break
        if verdict == "failed":
            lo, hi = hi, 1.5 * hi
            continue
        first_invalid = (hi, res)            # look below for a valid climb
        for _ in range(12):
            if hi - lo <= tol:
                raise invalid(*first_invalid)
            mid = 0.5 * (lo + hi)
            verdict, res = _verdict(run, mid)
            if verdict == "climbed":
                hi = mid
                break
            if verdict == "failed":
                lo = mid
            else:
                hi = mid
        else:
            raise invalid(*first_invalid)
        if verdict == "climbed":
            break
    else:
        raise SimulationError(f"no climb found up to {hi:.4g} N m")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        verdict, res = _verdict(run, mid)
        if verdict == "invalid":
            raise invalid(mid, res)
        if verdict == "climbed":
            hi = mid
        else:
            lo = mid
    return {"torque": hi, "bracket": [lo, hi], "simulations": n, "input": kind, "rate": rate,
            "step_height": h, "tol": tol}


def calibrate_kv(params: CartParams, h: float, target: float, kind: str = "step", rate: float | None = None,
                 kv_range: tuple[float, float] = (3e4, 1e5), tol_torque: float = 2e-5,
                 backend: Backend = CASADI) -> dict:
    """k_v (N/m) for which the minimum torque at step height h equals ``target`` (N m).

    The threshold is computed to ``tol_torque`` at each trial; k_v is bisected in log space on a
    bracket whose ends give thresholds on either side of the target.
    """
    if not (isinstance(target, (int, float)) and math.isfinite(target) and target > params.T0):
        raise InputError(f"target torque must exceed the preload T0 = {params.T0} N m, got {target!r}")
    trials = []

    def thr(kv):
        res = min_torque(params.replace(k_v=kv), h, kind, rate, tol=tol_torque, backend=backend)
        trials.append({"k_v": kv, "torque": res["torque"]})
        return res["torque"] - target

    a, b = kv_range
    fa, fb = thr(a), thr(b)
    if fa * fb > 0:
        raise SimulationError(f"target {target} N m is not reached for k_v in [{a:g}, {b:g}] N/m "
                              f"(thresholds {fa + target:.4f} and {fb + target:.4f} N m)")
    for _ in range(60):
        m = math.sqrt(a * b)
        fm = thr(m)
        if abs(fm) <= tol_torque or b / a < 1 + 1e-6:
            break
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b, fb = m, fm
    return {"k_v": m, "threshold": fm + target, "target": target, "step_height": h, "input": kind,
            "trials": trials, "tol_torque": tol_torque}
