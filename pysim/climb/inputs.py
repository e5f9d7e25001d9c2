"""Drive-torque inputs.

Each input is piecewise smooth; its breakpoints split the integration so that the integrator never
steps over a kink.  Built-in inputs are affine in time on every segment (T = a0 + a1 t); a user
callable T(t) is traced symbolically with CasADi (write it with numpy/CasADi functions of t) and
integrated from t = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..core.errors import InputError

__all__ = ["TorqueInput", "step", "ramp", "from_callable", "HORIZON"]

HORIZON = 10.0           # s: a run ends undecided this long after the torque has become constant


@dataclass(frozen=True)
class TorqueInput:
    kind: str                      # "step", "ramp" or "callable"
    T0: float                      # preload torque, N m (the torque of the initial equilibrium)
    T1: float                      # final torque: step target or ramp cap, N m
    t_on: float                    # time the torque leaves T0, s
    rate: float = 0.0              # ramp rate, N m/s
    fn: Callable | None = None     # user callable T(t) for kind == "callable"

    def __post_init__(self):
        for name in ("T0", "T1", "t_on", "rate"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise InputError(f"torque input {name} must be a finite number, got {v!r}")
        if self.kind not in ("step", "ramp", "callable"):
            raise InputError(f"unknown torque input {self.kind!r} (step, ramp)")
        if self.kind == "ramp" and self.rate <= 0:
            raise InputError(f"ramp rate must be > 0 N m/s, got {self.rate!r}")
        if self.kind == "callable" and not callable(self.fn):
            raise InputError("a callable torque input needs a function T(t)")

    @property
    def t_const(self) -> float:
        """From this time on the torque is constant (T1); inf for a callable."""
        if self.kind == "step":
            return self.t_on
        if self.kind == "ramp":
            return self.t_on + max(self.T1 - self.T0, 0.0) / self.rate
        return math.inf

    def horizon(self, t_max: float | None = None) -> float:
        """The end of a run, s: ``t_max``, by default HORIZON s after the torque has become constant
        (after it starts to change, for a callable); refused (InputError) unless after t_start."""
        if t_max is None:
            t_max = (self.t_const if math.isfinite(self.t_const) else self.t_on) + HORIZON
        if not t_max > self.t_start:
            raise InputError(f"t_max = {t_max} s must be after the start of the torque change ({self.t_start} s)")
        return float(t_max)

    @property
    def t_start(self) -> float:
        """Integration starts here; before it the cart rests in the preload equilibrium."""
        return 0.0 if self.kind == "callable" else self.t_on

    def segments(self, t_end: float) -> list[tuple[float, float, float, float]]:
        """(t_a, t_b, a0, a1) with T = a0 + a1 t on [t_a, t_b] for the built-in inputs."""
        if self.kind == "callable":
            raise ValueError("a callable input has no affine segments")
        segs = []
        t_c = self.t_const
        if self.kind == "ramp" and t_c > self.t_on:
            segs.append((self.t_on, min(t_c, t_end), self.T0 - self.rate * self.t_on, self.rate))
        if t_end > t_c:
            segs.append((t_c, t_end, self.T1, 0.0))
        return segs

    def value(self, t: float) -> float:
        if self.kind == "callable":
            return float(self.fn(t))
        if t < self.t_on:
            return self.T0
        if self.kind == "step":
            return self.T1
        return min(self.T0 + self.rate * (t - self.t_on), self.T1) if self.T1 >= self.T0 else self.T1

    def values(self, t: np.ndarray) -> np.ndarray:
        """The torque (N m) at the times t (s), as ``value`` (a step's new torque from t_on on)."""
        t = np.asarray(t, dtype=float)
        if self.kind == "callable":
            return np.array([self.value(v) for v in t])
        if self.kind == "step":
            return np.where(t < self.t_on, self.T0, self.T1)
        if self.T1 < self.T0:
            return np.where(t < self.t_on, self.T0, self.T1)
        return np.where(t < self.t_on, self.T0, np.minimum(self.T0 + self.rate * (t - self.t_on), self.T1))

    def describe(self) -> dict:
        d = {"input": self.kind, "T0": self.T0, "torque": self.T1, "t_on": self.t_on}
        if self.kind == "ramp":
            d["rate"] = self.rate
        return d


def step(T1: float, T0: float, t_on: float) -> TorqueInput:
    """A torque step from T0 to T1 (N m) at t_on (s)."""
    return TorqueInput("step", T0=T0, T1=T1, t_on=t_on)


def ramp(T_cap: float, rate: float, T0: float, t_on: float) -> TorqueInput:
    """A torque ramp from T0 (N m) at t_on (s) rising at ``rate`` (N m/s), capped at T_cap (N m)."""
    return TorqueInput("ramp", T0=T0, T1=T_cap, t_on=t_on, rate=rate)


def from_callable(fn: Callable, T0: float) -> TorqueInput:
    """A torque input given by a Python function T(t) (N m of s), traced by CasADi."""
    return TorqueInput("callable", T0=T0, T1=T0, t_on=0.0, fn=fn)
