"""Closed-loop co-simulation: an online controller stepped against the co-simulation FMU (through
fmpy's low-level API) and, the same way, against the IDAS model.

The controller raises the drive torque from the preload at a constant rate and, as soon as it sees
the tyre leave the lower ground (the FMU's ``contact`` output), holds the torque it has reached
plus a margin.  It only sees the plant's outputs at the communication points, as a real
controller would.

    pysim cosim --json
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError
from ..climb.domain import HALF_PI
from ..climb.params import CartParams

__all__ = ["LiftOffController", "run_fmu", "run_idas"]


@dataclass
class LiftOffController:
    """Ramp the torque at ``rate`` from ``T0`` at ``t_on``; after the lift-off is seen, hold the torque
    reached times ``1 + margin`` (capped at ``T_max``)."""
    T0: float
    rate: float = 2.0              # N m/s
    t_on: float = 3.0              # s
    margin: float = 0.1            # relative extra torque once the tyre is off the ground
    T_max: float = 10.0            # N m
    held: float | None = field(default=None, init=False)
    t_seen: float | None = field(default=None, init=False)

    def __post_init__(self):
        for name in ("T0", "rate", "t_on", "margin", "T_max"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise InputError(f"controller {name} must be a finite number, got {v!r}")
        if self.rate <= 0 or self.margin < 0 or self.T_max < self.T0:
            raise InputError("controller: rate > 0 N m/s, margin >= 0 and T_max >= T0 are required")

    def __call__(self, t: float, outputs: dict) -> float:
        """Torque for the step that starts at t, given the outputs measured at t."""
        if self.held is None and t > self.t_on and outputs["contact"] < 0.5:
            ramp = min(self.T0 + self.rate * (t - self.t_on), self.T_max)
            self.held = min(ramp * (1 + self.margin), self.T_max)
            self.t_seen = t
        if self.held is not None:
            return self.held
        if t < self.t_on:
            return self.T0
        return min(self.T0 + self.rate * (t - self.t_on), self.T_max)


def _run(plant_step, first_outputs, controller, dt: float, t_end: float) -> dict:
    t, out = 0.0, first_outputs
    rows = [{"t": t, "T": controller.T0, **out}]
    while t < t_end - 1e-12:
        T = controller(t, out)
        out = plant_step(dt, T)
        t = round(t + dt, 12)
        rows.append({"t": t, "T": T, **out})
        if out["th"] <= HALF_PI:
            break
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    climbed = bool(cols["th"][-1] <= HALF_PI)
    t_top = None
    if climbed:
        a, b = cols["th"][-2], cols["th"][-1]
        t_top = float(cols["t"][-2] + (cols["t"][-1] - cols["t"][-2]) * (a - HALF_PI) / (a - b))
    d = cols["d"]
    lo = np.nonzero((d[:-1] > 0) & (d[1:] <= 0))[0]
    t_lift = float(cols["t"][lo[0]] + dt * d[lo[0]] / (d[lo[0]] - d[lo[0] + 1])) if lo.size else None
    return {"climbed": climbed, "t_top": t_top, "t_liftoff": t_lift, "torque_held": controller.held,
            "t_liftoff_seen": controller.t_seen, "steps": len(rows) - 1, "series": cols}


def run_fmu(params: CartParams, h: float, controller: LiftOffController, *, dt: float = 1e-3,
            t_end: float = 8.0, version: str = "3") -> dict:
    """The closed-loop co-simulation with the cart FMU (fmpy) as the plant: a dict of the
    controller's events, the top time and the sampled series."""
    from ..fmi.cart import CoSimCart
    wall = time.perf_counter()
    with CoSimCart(params, h, controller.T0, version=version) as cart:
        res = _run(cart.step, cart.outputs(), controller, dt, t_end)
    res["wall_s"] = time.perf_counter() - wall
    res["plant"] = f"FMI {version}.0 co-simulation FMU (fmpy)"
    return res


def run_idas(params: CartParams, h: float, controller: LiftOffController, *, dt: float = 1e-3,
             t_end: float = 8.0) -> dict:
    """The same closed-loop co-simulation with the CasADi/IDAS model stepped as the plant."""
    from ..climb.simulate import Stepper
    wall = time.perf_counter()
    plant = Stepper(params, h, controller.T0)
    res = _run(plant.step, plant.outputs(controller.T0), controller, dt, t_end)
    res["wall_s"] = time.perf_counter() - wall
    res["plant"] = "CasADi/IDAS model (simulate.Stepper)"
    return res

