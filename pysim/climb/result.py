"""The result of one simulated climb, the same type for every backend, and its derived series."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import model
from .inputs import TorqueInput
from .params import CartParams

__all__ = ["RunOutcome", "ClimbResult", "SERIES_UNITS", "derived_series", "param_vector"]


def param_vector(params: CartParams, h: float) -> list[float]:
    """The CasADi parameter vector of the model: the cart's parameters, then the step height."""
    return params.vector() + [float(h)]


class RunOutcome:
    """What every climb result answers from its verdict, times and events (``ClimbResult`` of the
    paper's model, ``freesim.FreeResult`` of the free-wheel model)."""

    @property
    def valid(self) -> bool:
        """False when the state left the model's domain of validity during the run."""
        return self.verdict != "invalid"

    @property
    def t_end(self) -> float:
        """End of the simulated interval, s."""
        return float(self.t[-1])

    @property
    def climbed(self) -> bool | None:
        """True if climbed, False if a failure was proven, None if undecided or invalid."""
        return {"climbed": True, "failed": False}.get(self.verdict)

    def event_time(self, kind: str) -> float | None:
        """Time (s) of the first event of a kind, or None."""
        for ev in self.events:
            if ev["kind"] == kind:
                return ev["t"]
        return None

    @property
    def t_liftoff(self):
        """Time (s) the tyre first leaves the lower ground, or None."""
        return self.event_time("lift-off")

    @property
    def t_top(self):
        """Time (s) the wheel reaches the top of the step (th = 90 deg), or None."""
        return self.event_time("top")


@dataclass(frozen=True)
class ClimbResult(RunOutcome):
    """One simulated climb, from any backend.

    Arrays are sampled on the backend's output grid (n points): ``t`` in s; ``x`` (4, n) the
    states th (rad), c (m), th' (rad/s), c' (m/s); ``contact`` 1 while the tyre touches the lower
    ground, else 0; ``work_in`` the work of the drive torque since t = 0 (J); ``dissipated`` the
    energy dissipated by the dampers since t = 0 (J) (NaN where a backend does not report it);
    ``torque`` the drive torque acting at each sample (N m).  At an input step and at every event
    the grid holds the time twice: the state just before (old torque or contact mode) and just
    after.
    ``events`` are dicts {"t": s, "kind": "lift-off" | "touch-down" | "top" | "failure proven" |
    "invalid"} in time order.  ``series()`` gives every derived quantity with the units of SERIES_UNITS.
    """
    verdict: str                     # "climbed", "failed", "undecided" or "invalid"
    params: CartParams
    h: float                         # m, step height
    torque_input: TorqueInput
    backend: str
    events: list
    t: np.ndarray
    x: np.ndarray
    contact: np.ndarray
    work_in: np.ndarray
    dissipated: np.ndarray
    torque: np.ndarray
    stats: dict
    series_overrides: dict = field(default_factory=dict)   # columns a backend measured itself
    invalid_reason: str = ""         # why the run left the model's domain (verdict "invalid"), with the time

    @cached_property
    def _series(self) -> dict[str, np.ndarray]:
        return {**derived_series(self), **{k: np.asarray(v) for k, v in self.series_overrides.items()}}

    def series(self) -> dict[str, np.ndarray]:
        """Time series keyed as SERIES_UNITS (which gives their units): derived from the states with
        the CasADi output functions, with the columns a backend measured itself taking precedence."""
        return self._series

    def summary(self) -> dict:
        """The run in one dict (SI units): verdict, validity, event times (s), peak compression
        c_max (m), the largest friction factor the corner must provide mu_max (1, over the samples
        with a compressive corner force; the run is invalid where F_N < 0), F_N_min (N)."""
        s = self.series()
        pushing = s["F_N"] > 0
        return {
            "backend": self.backend,
            "verdict": self.verdict,
            "climbed": self.climbed,
            "valid": self.valid,
            "invalid_reason": self.invalid_reason or None,
            "step_height": self.h,
            **self.torque_input.describe(),
            "t_liftoff": self.t_liftoff,
            "t_top": self.t_top,
            "t_end": self.t_end,
            "c_max": float(np.max(s["c"])),
            "mu_max": float(np.max(s["mu_c"][pushing])) if np.any(pushing) else None,
            "F_N_min": float(np.min(s["F_N"])),
            "events": self.events,
            "stats": self.stats,
        }


SERIES_UNITS = {
    "t": "s", "th": "rad", "al": "rad", "c": "m", "th_dot": "rad/s", "al_dot": "rad/s", "c_dot": "m/s",
    "d": "m", "F_ground": "N", "F_N": "N", "F_T": "N", "mu_c": "1", "F_ground_vert": "N",
    "F_N_vert": "N", "F_T_vert": "N", "E_kin": "J", "E_corner": "J", "E_ground": "J", "E_gravity": "J",
    "W_torque": "J", "E_dissipated": "J", "torque": "N m", "contact": "1",
}


def derived_series(res: ClimbResult) -> dict[str, np.ndarray]:
    """Every quantity of SERIES_UNITS over the result's time grid, from its states through the
    CasADi output functions."""
    f = model.functions()["outputs"]
    n = res.t.size
    p = np.tile(np.array(param_vector(res.params, res.h))[:, None], (1, n))
    T = res.torque
    out = f.map(n)(res.x[:2], res.x[2:], p, res.contact[None, :], T[None, :])
    o = dict(zip(f.name_out(), (np.array(a).ravel() for a in out)))
    yB0 = o["yB"][0]
    return {
        "t": res.t, "th": res.x[0], "al": o["al"], "c": res.x[1], "th_dot": res.x[2], "al_dot": o["al_d"],
        "c_dot": res.x[3], "d": o["d"], "F_ground": o["F_ground"], "F_N": o["F_N"], "F_T": o["F_T"],
        "mu_c": o["F_T"] / o["F_N"], "F_ground_vert": o["F_ground"], "F_N_vert": o["F_N_vert"],
        "F_T_vert": o["F_T_vert"], "E_kin": o["kinetic"], "E_corner": o["U_corner"], "E_ground": o["U_ground"],
        "E_gravity": res.params.m * res.params.g * (o["yB"] - yB0), "W_torque": res.work_in,
        "E_dissipated": res.dissipated, "torque": T, "contact": res.contact,
    }
