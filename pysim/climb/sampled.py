"""Verdicts from sampled trajectories: the one place where backends that return a trajectory on a
grid (Modelica/rumoca, the FMUs) get their events, top time and failure proof."""

from __future__ import annotations

import math

import numpy as np

from .inputs import TorqueInput
from .params import CartParams
from . import model
from .domain import HALF_PI, first_violation, rule_values
from .result import ClimbResult, param_vector
from .simulate import energy_barrier, equilibrium

__all__ = ["crossings", "horizons", "sampled_result", "FailureProof", "failure_proof"]


def crossings(t: np.ndarray, g: np.ndarray, rising: bool) -> list[float]:
    """Times where the sampled g crosses zero upwards or downwards (linear interpolation)."""
    a, b = g[:-1], g[1:]
    idx = np.nonzero((a <= 0) & (b > 0) if rising else (a > 0) & (b <= 0))[0]
    return [float(t[k] + (t[k + 1] - t[k]) * a[k] / (a[k] - b[k])) for k in idx]


def horizons(tin: TorqueInput, t_max: float, stop_at_failure: bool = True, after=(1.0, 3.0)) -> list[float]:
    """End times for backends that cannot continue a run: short runs first (most verdicts come
    within a second of the torque becoming constant), t_max last."""
    if not stop_at_failure:
        return [t_max]
    return sorted({min(tin.t_const + dt, t_max) for dt in after} | {t_max})


class FailureProof:
    """The energy proof of a failure for a sampled run (``simulate.energy_barrier``) with the torque T_bar
    held: the ideal source's final torque, or a drive's standstill torque under the final input
    (``Drive.barrier_torque``).  ``energy`` turns a backend's output H, which carries the torque at
    standstill under the sample's input u (K + U - T_rest(u) (al - th), with a drive the rotor's energy
    too), into the barrier's K + U - T_bar (al - th)."""

    def __init__(self, params: CartParams, h: float, tin: TorqueInput, T_bar: float, drive=None):
        self.drive, self.T_bar = drive, T_bar
        q0, _ = equilibrium(params, h, tin.T0 if drive is None else drive.rest_torque(tin.T0))
        self.barrier = energy_barrier(params, h, T_bar, float(q0[0]))

    def energy(self, H, u, al, th, H_torque=None) -> np.ndarray:
        """``H_torque``: the torque H was formed with where it is not the standstill torque under u
        (the Modelica driven carts form it with the torque acting between wheel and cart)."""
        u = np.atleast_1d(np.asarray(u, dtype=float))
        if H_torque is not None:
            rest = np.asarray(H_torque, dtype=float)
        elif self.drive is None:
            rest = u
        else:                             # the standstill torque of each distinct input value
            values, back = np.unique(u, return_inverse=True)
            rest = np.array([self.drive.rest_torque(float(v)) for v in values])[back]
        return np.asarray(H, dtype=float) + (rest - self.T_bar) * (np.asarray(al) - np.asarray(th))

    def proves_failure(self, H, u, al, th, H_torque=None) -> np.ndarray:
        return self.barrier.proves_failure(np.atleast_1d(np.asarray(th, dtype=float)), self.energy(H, u, al, th, H_torque))


def failure_proof(params: CartParams, h: float, tin: TorqueInput, drive=None) -> FailureProof | None:
    """The run's failure proof, or None where there is none (a callable input whose torque never
    becomes constant, or a drive with an inductive current: ``Drive.barrier_torque``)."""
    if not math.isfinite(tin.t_const):
        return None
    T_bar = tin.T1 if drive is None else drive.barrier_torque(tin.T1)
    return None if T_bar is None else FailureProof(params, h, tin, T_bar, drive)


def sampled_result(params: CartParams, h: float, tin: TorqueInput, backend: str, t: np.ndarray, cols: dict,
                   *, stop_at_failure: bool = True, series: dict | None = None,
                   stats: dict | None = None, drive=None) -> ClimbResult:
    """A ClimbResult from a sampled trajectory: the verdict, events and series as the CasADi backend
    gives them.  ``cols`` holds th, c, th_dot, c_dot, d, contact, al and H (K + U - T (al - th) with
    the torque of that sample); ``series`` (all SERIES_UNITS keys), if given, replaces the series
    derived from the states with the CasADi output functions.  With a ``drive`` (pysim.climb.drive.Drive)
    ``torque`` is the driver's input u and H the driven cart's (with the rotor's energy and the
    standstill torque under u); the failure proof is then the drive's (``failure_proof``).

    climbed: the first sample with th <= 90 deg (the top time interpolated); failed: the first
    sample after the torque became constant whose energy, taken with the final torque, lies below
    the energy barrier; invalid: the first sample outside the model's domain
    (``domain.first_violation``, with the corner force of the model's own definition); whichever
    comes first; else undecided.

    ``drive`` (a ``pysim.climb.drive.Drive`` whose motor gave the torque): the start is the
    equilibrium under its standstill torque, the failure proof takes its barrier torque T*
    (``Drive.barrier_torque``; None: no proof) in place of T1, and ``H`` must then hold the rotor's
    kinetic energy too (as the CasADi backend's drive monitor)."""
    th = cols["th"]
    n = t.size
    top = np.nonzero(rule_values(params, h, th, cols["c"])["top"] > 0)[0]
    k_top = int(top[0]) if top.size else None
    mon = model.functions()["monitor"].map(n)
    F_N = np.array(mon(np.vstack([th, cols["c"]]), np.vstack([cols["th_dot"], cols["c_dot"]]),
                       np.array(param_vector(params, h)), 0.0)[3]).ravel()
    bad = first_violation(params, h, t, th, np.asarray(cols["c"]), F_N)
    k_bad = bad[0] if bad else None
    k_fail = None
    proof = failure_proof(params, h, tin, drive)
    if proof is not None:
        late = np.nonzero(t >= tin.t_const - 1e-12)[0]
        H_torque = cols.get("H_torque")
        proven = late[proof.proves_failure(*(np.asarray(cols[k])[late] for k in ("H", "torque", "al")), np.asarray(th)[late],
                                           None if H_torque is None else np.asarray(H_torque)[late])]
        k_fail = int(proven[0]) if proven.size else None
    if k_bad is not None and all(k is None or k_bad <= k for k in (k_top, k_fail)):
        verdict, n = "invalid", k_bad + 1
    elif k_top is not None and (k_fail is None or k_top <= k_fail):
        verdict, n = "climbed", k_top + 1
    elif k_fail is not None:
        verdict = "failed"
        n = k_fail + 1 if stop_at_failure else n
    else:
        verdict = "undecided"
    t = t[:n]
    cut = {k: np.asarray(v)[:n] for k, v in cols.items()}
    events = [{"t": te, "kind": "lift-off"} for te in crossings(t, cut["d"], rising=False)]
    events += [{"t": te, "kind": "touch-down"} for te in crossings(t, cut["d"], rising=True)]
    if verdict == "climbed":
        k = n - 1
        t_top = float(t[k]) if k == 0 or th[k] == HALF_PI else float(
            t[k - 1] + (t[k] - t[k - 1]) * (th[k - 1] - HALF_PI) / (th[k - 1] - th[k]))
        events.append({"t": t_top, "kind": "top"})
    elif verdict == "failed":
        events.append({"t": float(t[k_fail]), "kind": "failure proven"})
    elif verdict == "invalid":
        events.append({"t": float(t[k_bad]), "kind": "invalid"})
    events.sort(key=lambda e: e["t"])
    return ClimbResult(verdict=verdict, params=params, h=h, torque_input=tin, backend=backend, events=events,
                       t=t, x=np.vstack([cut["th"], cut["c"], cut["th_dot"], cut["c_dot"]]),
                       contact=cut["contact"].astype(float),
                       work_in=cut.get("W_torque", np.full(n, math.nan)),
                       dissipated=cut.get("E_dissipated", np.full(n, math.nan)), torque=cut["torque"],
                       stats=dict(stats or {}), invalid_reason=bad[1] if verdict == "invalid" else "",
                       series_overrides={k: np.asarray(v)[:n] for k, v in (series or {}).items()})
