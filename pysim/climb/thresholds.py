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

__all__ = ["DEFAULT_TOL", "make_input", "upper_end", "bisect", "min_torque", "calibrate_kv"]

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


def _outcome(run: Callable, T: float):
    """The verdict with T ("climbed", "failed" or "invalid") and the run; a run that is undecided
    is repeated once with a 4x longer horizon (near the quasi-static threshold the cart can hang
    close to a very low barrier)."""
    res = run(T)
    if res.verdict == "undecided":
        horizon = res.t_end - res.torque_input.t_start
        res = run(T, t_max=res.torque_input.t_start + 4 * horizon)
    if res.verdict == "undecided":
        raise SimulationError(f"the simulation at T = {T:.6g} N m neither climbed nor proved a failure "
                              f"by t = {res.t_end:.3g} s")
    return res.verdict, res


def _verdict(run: Callable, T: float) -> bool:
    """True if the cart climbs with T, False if it fails; a run that leaves the model's domain
    stops the search with an error."""
    verdict, res = _outcome(run, T)
    if verdict == "invalid":
        raise DomainError(f"at T = {T:.6g} N m the run leaves the model's domain, so no threshold is given: "
                          f"{res.invalid_reason}")
    return verdict == "climbed"


def upper_end(run: Callable, lo: float, hi: float, tol: float) -> tuple[float, float]:
    """A verified bracket [lo fails, hi climbs] from a failing lo and a first guess hi: hi grows by
    1.5 while it fails; once a run leaves the model's domain (a torque step so large that the wheel
    would leave the corner), the search for a climbing torque bisects between the highest failing
    torque and the lowest invalid one instead, and gives up (an error) when they are tol apart."""
    grow = 0
    invalid = None                       # (lowest torque seen invalid, its run)
    while True:
        verdict, res = _outcome(run, hi)
        if verdict == "climbed":
            return lo, hi
        if verdict == "failed":
            lo = hi
            if invalid is None:
                grow += 1
                if grow > 8:
                    raise SimulationError(f"no climb found up to {hi:.4g} N m")
                hi = 1.5 * hi
                continue
        else:
            invalid = (hi, res)
        if invalid[0] - lo <= tol:
            raise DomainError(f"at T = {invalid[0]:.6g} N m the run leaves the model's domain, so no threshold is "
                              f"given (no climbing torque inside it above {lo:.6g} N m): {invalid[1].invalid_reason}")
        hi = 0.5 * (lo + invalid[0])


def bisect(run: Callable, lo: float, hi: float, tol: float) -> tuple[float, float]:
    """Bisection of a verified bracket [lo fails, hi climbs] down to a width <= tol."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if _verdict(run, mid):
            hi = mid
        else:
            lo = mid
    return lo, hi


def min_torque(params: CartParams, h: float, kind: str = "step", rate: float | None = None,
               tol: float = DEFAULT_TOL, backend: Backend = CASADI, **sim_kw) -> dict:
    """Smallest torque (to ``tol``) with which the cart climbs, for a step or capped-ramp input.

    The lower end of the bracket is the preload T0 (the cart rests there), checked to fail; the
    upper end starts at the rigid static torque and grows until a climb is seen (or, where a run
    leaves the model's domain, is halved towards the lower end).  Every bisection point is
    simulated to a verdict; an undecided simulation stops the search with an error (SimulationError),
    an invalid one inside the bracket too (DomainError: no threshold inside the model's domain).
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

    lo = params.T0
    if _verdict(run, lo):
        raise SimulationError(f"the cart climbs already under the preload T0 = {lo} N m")
    lo, hi = upper_end(run, lo, 1.05 * rigid_static(params, h)["torque_peak"], tol)
    lo, hi = bisect(run, lo, hi, tol)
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
        lo, hi = sorted((fa + target, fb + target))
        raise InputError(f"target {target} N m is not reachable: k_v in [{a:g}, {b:g}] N/m gives thresholds from "
                         f"{lo:.4f} to {hi:.4f} N m at this step height; give a target in that range")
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
