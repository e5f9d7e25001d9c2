"""Robot descriptions in TOML: body, wheels, and (optionally) the step-climbing data of the driven wheel.

    name = "differential_drive"
    [body]
    mass = 30.0                  # kg
    cm = [0.0, -0.05]            # m, centre of mass in the robot frame R
    yaw_inertia = 1.5            # kg m^2, about the vertical axis through the CM
    cm_height = 0.25             # m above the floor (optional: normal loads, step climbing)
    pitch_inertia = 1.2          # kg m^2 (optional: step climbing)

    [[wheels]]
    name = "right"
    type = "fixed"               # fixed | orientable | castor | swedish
    position = [0.25, 0.0]       # m, in R (or: l = 0.25, alpha_deg = 0)
    beta_deg = 0                 # angle from x_R to the wheel axle (castor: to its steering link),
                                 # or axle_through = [x, y]: steer the axle line through a point
    radius = 0.1                 # m
    actuated = ["phi"]           # which of this wheel's velocities are driven ...
    sensed = ["phi"]             # ... and which are measured (encoders)

Castor wheels add ``d`` (m, offset of the contact point along the steering link) and
``delta_deg``; Swedish wheels add ``gamma_deg`` (roller angle) and ``roller_radius`` (m).
A wheel may carry a ``[wheels.tyre]`` table (``k_c`` or ``K``, ``k_v``, ``k_d``, ``k_dv``): the
driven wheel of the step-climbing cart; ``params.load_toml`` then reads the cart from this file.
Every error names the file and the field and is raised as ``InputError`` (exit status 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from ..core.errors import InputError
from .wheels import VELOCITIES, WHEEL_TYPES, Wheel

__all__ = ["Body", "Robot", "parse", "load", "step_climbing_values"]


@dataclass(frozen=True)
class Body:
    mass: float
    cm: tuple[float, float] = (0.0, 0.0)
    yaw_inertia: float = 0.0
    cm_height: float | None = None
    pitch_inertia: float | None = None


@dataclass(frozen=True)
class Robot:
    name: str
    body: Body
    wheels: tuple[Wheel, ...]
    source: str = "<memory>"
    step_climbing: dict = field(default_factory=dict, compare=False, hash=False)

    def wheel(self, name: str) -> Wheel:
        for w in self.wheels:
            if w.name == name:
                return w
        raise InputError(f"{self.source}: no wheel named {name!r} (wheels: {', '.join(w.name for w in self.wheels)})")

    def with_steering(self, angles: dict[str, float]) -> "Robot":
        """The robot with some steering angles (radians) replaced."""
        wheels = []
        for w in self.wheels:
            if w.name in angles:
                if not w.steerable:
                    raise InputError(f"wheel {w.name!r} is {w.type}: it has no steering angle to set")
                w = w.with_beta(angles[w.name])
            wheels.append(w)
        unknown = set(angles) - {w.name for w in self.wheels}
        if unknown:
            raise InputError(f"{self.source}: no wheel named {sorted(unknown)[0]!r}")
        return Robot(self.name, self.body, tuple(wheels), self.source, self.step_climbing)


class _Reader:
    def __init__(self, source: str):
        self.source = source

    def fail(self, where: str, msg: str):
        raise InputError(f"{self.source}: {where}: {msg}")

    def number(self, table: dict, key: str, where: str, *, default=None, positive=False, minimum=None):
        if key not in table:
            if default is None:
                self.fail(f"{where}.{key}", "missing")
            return default
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(f"{where}.{key}", f"must be a finite number, got {v!r}")
        if positive and v <= 0:
            self.fail(f"{where}.{key}", f"must be > 0, got {v!r}")
        if minimum is not None and v < minimum:
            self.fail(f"{where}.{key}", f"must be >= {minimum}, got {v!r}")
        return float(v)

    def pair(self, table: dict, key: str, where: str, default=None):
        if key not in table:
            if default is None:
                self.fail(f"{where}.{key}", "missing")
            return default
        v = table[key]
        if (not isinstance(v, list) or len(v) != 2 or
                any(isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) for x in v)):
            self.fail(f"{where}.{key}", f"must be two finite numbers [x, y] in m, got {v!r}")
        return (float(v[0]), float(v[1]))

    def names(self, table: dict, key: str, where: str, allowed: tuple) -> tuple:
        v = table.get(key, [])
        if not isinstance(v, list) or any(not isinstance(x, str) for x in v):
            self.fail(f"{where}.{key}", f"must be a list of velocity names, got {v!r}")
        for x in v:
            if x not in allowed:
                self.fail(f"{where}.{key}", f"unknown velocity {x!r} for this wheel (it has: {', '.join(allowed)})")
        if len(set(v)) != len(v):
            self.fail(f"{where}.{key}", "lists a velocity twice")
        return tuple(v)


_WHEEL_KEYS = {"name", "type", "position", "l", "alpha_deg", "beta_deg", "axle_through", "radius", "d", "delta_deg", "gamma_deg",
               "roller_radius", "actuated", "sensed", "tyre", "note"}
_BODY_KEYS = {"mass", "cm", "yaw_inertia", "cm_height", "pitch_inertia", "note"}


def parse(data: dict, source: str = "<memory>") -> Robot:
    """A Robot from a parsed TOML dict; errors name the file and field."""
    rd = _Reader(source)
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        rd.fail("name", "must be a string")
    if "body" not in data or not isinstance(data["body"], dict):
        rd.fail("body", "missing table [body]")
    b = data["body"]
    for key in b:
        if key not in _BODY_KEYS:
            rd.fail(f"body.{key}", f"unknown field (known: {', '.join(sorted(_BODY_KEYS))})")
    body = Body(mass=rd.number(b, "mass", "body", positive=True),
                cm=rd.pair(b, "cm", "body", default=(0.0, 0.0)),
                yaw_inertia=rd.number(b, "yaw_inertia", "body", default=0.0, minimum=0.0),
                cm_height=rd.number(b, "cm_height", "body", positive=True) if "cm_height" in b else None,
                pitch_inertia=rd.number(b, "pitch_inertia", "body", positive=True) if "pitch_inertia" in b else None)
    wheels_raw = data.get("wheels")
    if not isinstance(wheels_raw, list) or not wheels_raw:
        rd.fail("wheels", "missing: give at least one [[wheels]] table")
    wheels, seen = [], set()
    for i, w in enumerate(wheels_raw):
        where = f"wheels[{i}]"
        if not isinstance(w, dict):
            rd.fail(where, "must be a table")
        for key in w:
            if key not in _WHEEL_KEYS:
                rd.fail(f"{where}.{key}", f"unknown field (known: {', '.join(sorted(_WHEEL_KEYS))})")
        wname = w.get("name", f"w{i + 1}")
        if not isinstance(wname, str) or not wname or not wname.replace("_", "").isalnum():
            rd.fail(f"{where}.name", f"must be a name of letters, digits and _, got {wname!r}")
        if wname in seen:
            rd.fail(f"{where}.name", f"duplicate wheel name {wname!r}")
        seen.add(wname)
        where = f"wheels[{i}] ({wname})"
        wtype = w.get("type")
        if wtype not in WHEEL_TYPES:
            rd.fail(f"{where}.type", f"unknown wheel type {wtype!r} (known: {', '.join(WHEEL_TYPES)})")
        if "position" in w:
            if "l" in w or "alpha_deg" in w:
                rd.fail(f"{where}.position", "give either position or l and alpha_deg, not both")
            x, y = rd.pair(w, "position", where)
            l, alpha = math.hypot(x, y), math.atan2(y, x)
        else:
            l = rd.number(w, "l", where, minimum=0.0)
            alpha = math.radians(rd.number(w, "alpha_deg", where, default=0.0))
        kw = {}
        if wtype == "castor":
            kw["d"] = rd.number(w, "d", where, positive=True)
            kw["delta"] = math.radians(rd.number(w, "delta_deg", where, default=0.0))
        elif "d" in w or "delta_deg" in w:
            rd.fail(f"{where}.d", f"only castor wheels have an offset d (this one is {wtype})")
        if wtype == "swedish":
            kw["gamma"] = math.radians(rd.number(w, "gamma_deg", where))
            kw["r_roller"] = rd.number(w, "roller_radius", where, positive=True)
        elif "gamma_deg" in w or "roller_radius" in w:
            rd.fail(f"{where}.gamma_deg", f"only Swedish wheels have rollers (this one is {wtype})")
        extra = {}
        if "tyre" in w:
            if not isinstance(w["tyre"], dict):
                rd.fail(f"{where}.tyre", "must be a table")
            extra["tyre"] = dict(w["tyre"])
        if "axle_through" in w:
            # steer so that the axle line passes through a point (a common instantaneous centre of
            # rotation makes steering consistent, e.g. Ackermann) instead of a rounded angle
            if "beta_deg" in w:
                rd.fail(f"{where}.axle_through", "give either beta_deg or axle_through, not both")
            if wtype not in ("fixed", "orientable"):
                rd.fail(f"{where}.axle_through", "only for fixed and orientable wheels")
            px, py = rd.pair(w, "axle_through", where)
            beta = math.atan2(py - l * math.sin(alpha), px - l * math.cos(alpha))
        else:
            beta = math.radians(rd.number(w, "beta_deg", where, default=0.0))
        wheels.append(Wheel(name=wname, type=wtype, l=l, alpha=alpha, beta=beta,
                            r=rd.number(w, "radius", where, positive=True),
                            actuated=rd.names(w, "actuated", where, VELOCITIES[wtype]),
                            sensed=rd.names(w, "sensed", where, VELOCITIES[wtype]), extra=extra, **kw))
    sc = data.get("step_climbing", {})
    if not isinstance(sc, dict):
        rd.fail("step_climbing", "must be a table")
    return Robot(name=name, body=body, wheels=tuple(wheels), source=source, step_climbing=dict(sc))


def load(path: str | Path) -> Robot:
    """A Robot from a TOML file."""
    from ..core.fileio import read_toml
    return parse(read_toml(path), str(path))


def step_climbing_values(robot: Robot) -> dict[str, float]:
    """The step-climbing cart's parameters (pysim.params names) from a robot description.

    The driven front wheel is the one with a ``tyre`` table; the other wheels are the rear wheels,
    all at the same distance behind it along y_R and of the same radius (the model's rear wheel
    pin slides on a line at the front wheel's centre height)."""
    src = robot.source
    front = [w for w in robot.wheels if "tyre" in w.extra]
    if len(front) != 1:
        raise InputError(f"{src}: the step-climbing cart needs exactly one wheel with a [wheels.tyre] table "
                         f"(the driven front wheel), found {len(front)}")
    front = front[0]
    rear = [w for w in robot.wheels if w is not front]
    if not rear:
        raise InputError(f"{src}: the step-climbing cart needs rear wheels besides {front.name!r}")
    y_front = float(front.contact_position[1])
    ys = {round(float(w.contact_position[1]), 12) for w in rear}
    if len(ys) != 1:
        raise InputError(f"{src}: the rear wheels of the step-climbing cart must share one axle (equal y)")
    if any(abs(w.r - front.r) > 1e-12 for w in rear):
        raise InputError(f"{src}: the step-climbing model needs rear wheels of the front wheel's radius")
    b = y_front - ys.pop()
    if b <= 0:
        raise InputError(f"{src}: the tyre wheel {front.name!r} must be ahead of the rear wheels (larger y)")
    body = robot.body
    where = f"{src}: body"
    if body.cm_height is None:
        raise InputError(f"{where}.cm_height: missing (the step-climbing model needs the CM height)")
    if body.pitch_inertia is None:
        raise InputError(f"{where}.pitch_inertia: missing (the step-climbing model needs it)")
    values = {"m": body.mass, "I": body.pitch_inertia, "b": b, "r": front.r,
              "c_x": y_front - body.cm[1], "c_y": body.cm_height - front.r}
    rd = _Reader(src)
    tyre = front.extra["tyre"]
    for key in tyre:
        if key not in ("k_c", "K", "k_v", "K_v", "k_d", "k_dv", "note"):
            rd.fail(f"wheels ({front.name}).tyre.{key}", "unknown field (k_c or K, k_v or K_v, k_d, k_dv)")
    for key in ("k_c", "K", "k_v", "K_v"):
        if key in tyre:
            values[key] = rd.number(tyre, key, f"wheels ({front.name}).tyre", positive=True)
    for key in ("k_d", "k_dv"):
        if key in tyre:
            values[key] = rd.number(tyre, key, f"wheels ({front.name}).tyre", minimum=0.0)
    return values
