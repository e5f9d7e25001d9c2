"""Beyond the paper: what corner slip, the approach speed, the rear wheel and the driven axles do
to the thresholds of the paper's cart (the free-wheel model, docs/free_model.md).

Every number comes from runs of the free-wheel model on ``backend`` (default
``backends.FREE_THRESHOLD_DEFAULT``, native: the same switches, verdicts and slip as IDAS, see
tests/native/test_native_free.py); a case that has no threshold (the corner cannot hold the cart at
rest under the preload, or the run leaves the model's domain) is recorded with its reason instead of
a number.
"""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

from .. import backends
from ..climb.domain import DomainError
from ..climb.freesim import FreeOptions, min_torque_free, rigid_static_free
from ..climb.params import CartParams
from ..climb.statics import rigid_static
from ..climb.thresholds import min_torque
from ..core.errors import SimulationError

__all__ = ["HEIGHTS", "MU_GRID", "V_GRID", "TABLE_MU", "TABLE_V", "CASES", "threshold", "vs_mu", "vs_approach", "cases",
           "run"]

HEIGHTS = (0.00842, 0.016)                       # m, the paper's steps
MU_GRID = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0)
V_GRID = (0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3)  # m/s
TABLE_MU = (0.5, 0.8, 1.2)
TABLE_V = (0.05, 0.1, 0.2)
RESOLUTION = 0.2                                 # N m: the threshold scan (windows narrower than this can be missed)


def threshold(P: CartParams, h: float, opts: FreeOptions, kind: str = "step", rate: float | None = None,
              tol: float = 1e-3, backend: str = backends.FREE_THRESHOLD_DEFAULT) -> dict:
    """The free model's threshold as a dict: torque (N m per driven axle) or None with the reason;
    whether the corner let go (bounce) in the climbing run at the threshold."""
    simulate = backends.free_simulator(backend)
    try:
        res = min_torque_free(P, h, opts, kind, rate, tol=tol, resolution=RESOLUTION, simulate=simulate)
    except (DomainError, SimulationError) as exc:
        return {"torque": None, "reason": str(exc), **opts.to_dict(), "step_height": h}
    from ..climb.freesim import approach_input
    from ..climb.thresholds import make_input
    T = res["torque"]
    tin = approach_input(P, kind, T, rate) if opts.approach_speed > 0 else make_input(P, kind, T, rate)
    run = simulate(P, h, tin, opts)
    s = run.summary()
    ser = run.series()
    after = run.t >= tin.t_start
    return {**res, "bounces": s["corner_releases"], "slip_distance": s["slip_distance"],
            "time_slipping": s["time_slipping"], "t_top": s["t_top"],
            # how the run climbed: the wheel's spin against the rolling rate, the corner's friction
            # moment against the torque
            "spin_max": float(np.max(np.abs(run.x[5][after]))), "rolling_max": float(np.max(np.abs(ser["th_d"][after]))),
            "friction_moment_ratio": float(np.max(np.abs(ser["F_fric"][after]) * ser["rho"][after]) / T) if T > 0 else None}


def vs_mu(P: CartParams, progress: Callable | None = None, backend: str = backends.FREE_THRESHOLD_DEFAULT) -> dict:
    """Step thresholds against the corner friction coefficient for both steps, with the no-slip
    model (the paper's) beside them."""
    out = {}
    for h in HEIGHTS:
        rows = []
        for mu in MU_GRID:
            rows.append(threshold(P, h, FreeOptions(mu=mu), backend=backend))
            progress and progress()
        out[f"{h:g}"] = {"step_height": h, "rows": rows, "no_slip": min_torque(P, h)["torque"],
                         "no_slip_free": threshold(P, h, FreeOptions(), backend=backend)["torque"]}
        progress and progress()
    return out


def vs_approach(P: CartParams, progress: Callable | None = None,
                backend: str = backends.FREE_THRESHOLD_DEFAULT) -> dict:
    """Step thresholds against the approach speed (no slip: mu = MU_NO_SLIP) for both steps."""
    out = {}
    for h in HEIGHTS:
        rows = []
        for V in V_GRID:
            rows.append(threshold(P, h, FreeOptions(approach_speed=V), backend=backend))
            progress and progress()
        out[f"{h:g}"] = {"step_height": h, "rows": rows}
    return out


CASES = {
    "no slip (the paper's model + wheel inertia)": FreeOptions(),
    **{f"corner friction {mu:g}": FreeOptions(mu=mu) for mu in TABLE_MU},
    **{f"approach {V:g} m/s": FreeOptions(approach_speed=V) for V in TABLE_V},
    "rear wheel climbs (front drive)": FreeOptions(wheel="rear"),
    "rear wheel climbs (rear drive)": FreeOptions(wheel="rear", drive="rear"),
    "front wheel not powered (rear drive)": FreeOptions(drive="rear"),
    "both axles driven": FreeOptions(drive="all"),
}


def cases(P: CartParams, progress: Callable | None = None, backend: str = backends.FREE_THRESHOLD_DEFAULT) -> list[dict]:
    """The short table of the report: rigid static torque and step threshold of each case for both
    steps, and the whole cart (the harder of its front and rear wheels, front drive)."""
    rows = []
    for name, opts in CASES.items():
        row = {"case": name, **opts.to_dict()}
        for h in HEIGHTS:
            row[f"static_{h:g}"] = rigid_static_free(P, h, opts)["torque"]
            row[f"step_{h:g}"] = threshold(P, h, opts, backend=backend)
            progress and progress()
        rows.append(row)
    whole = {"case": "whole cart (front, then rear wheel; front drive)", **FreeOptions().to_dict()}
    for h in HEIGHTS:
        front = next(r for r in rows if r["case"].startswith("no slip"))[f"step_{h:g}"]
        rear = next(r for r in rows if r["case"] == "rear wheel climbs (front drive)")[f"step_{h:g}"]
        worst = max((front, rear), key=lambda r: -1 if r["torque"] is None else r["torque"])
        whole[f"static_{h:g}"] = max(rigid_static_free(P, h, dataclasses.replace(FreeOptions(), wheel=w))["torque"]
                                     for w in ("front", "rear"))
        whole[f"step_{h:g}"] = {**worst, "deciding_wheel": worst["wheel"]}
    rows.append(whole)
    return rows


def run(P: CartParams, progress: Callable | None = None, backend: str = backends.FREE_THRESHOLD_DEFAULT) -> dict:
    """Everything of the report's section: thresholds against mu and against V, the case table (the
    free model's thresholds on ``backend``)."""
    return {"J_w": P.J_w, "backend": backend,
            "rigid_static_paper": {f"{h:g}": rigid_static(P, h)["torque"] for h in HEIGHTS},
            "vs_mu": vs_mu(P, progress, backend), "vs_approach": vs_approach(P, progress, backend),
            "cases": cases(P, progress, backend)}
