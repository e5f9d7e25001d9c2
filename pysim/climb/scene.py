"""What an animation of a climb shows, independent of the model that produced it.

A `Scene` is the motion in the step's frame (corner C at the origin, lower ground y = -h for x < 0,
upper ground y = 0 for x > 0), sampled over frames: the climbing wheel's centre W and spin angle,
the other wheel's centre O, the centre of mass B, the body's pitch, the tyre's compression at the
corner and penetration into the lower ground, whether the tyre slips on the corner, the corner's
normal force and the drive torque.  Any model can fill it: `scene_from_result` does it for the
paper's model (a `ClimbResult`); the free-wheel model adds its own conversion.

Conventions (SI units; angles in rad):

* ``phi``: the climbing wheel's spin angle, clockwise positive (a wheel rolling towards +x turns
  with phi' > 0).  In the paper's model the wheel rolls on the corner with the line C -> W, so
  phi = th(0) - th;
* ``al``: the body's pitch, nose up positive;
* ``c``: the tyre's radial compression at the corner, r - |W| (c <= 0: the tyre does not touch it);
* ``d``: how far an undeformed tyre round W would reach below y = -h (d > 0: pressing on it);
* ``wheel``: which wheel climbs, "front" (the other axle rolls on the lower ground, y_O = r - h)
  or "rear" (the front wheel is up already, y_O = r).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..core.errors import InputError
from . import model
from .result import ClimbResult, param_vector

__all__ = ["Scene", "SERIES", "scene_from_result", "scene_from_free", "resample"]

# The per-frame arrays of a Scene, in order, with their units.
SERIES = {"t": "s", "xW": "m", "yW": "m", "phi": "rad", "al": "rad", "xO": "m", "yO": "m", "xB": "m",
          "yB": "m", "c": "m", "d": "m", "slipping": "1", "F_N": "N", "torque": "N m"}


@dataclass(frozen=True)
class Scene:
    """A climb as the animation draws it (see the module's docstring for the conventions).

    Arrays over n frames: ``t`` (s, non-decreasing; a time may appear twice at a switch, the state
    before and after), ``xW``, ``yW`` the climbing wheel's centre (m), ``phi`` its spin angle (rad,
    clockwise positive), ``al`` the pitch (rad, nose up positive), ``xO``, ``yO`` the other wheel's
    centre (m), ``xB``, ``yB`` the centre of mass (m), ``c`` the tyre compression at the corner (m;
    <= 0: not touching), ``d`` the penetration into the lower ground (m), ``slipping`` (bool) the
    tyre sliding on the corner, ``F_N`` the corner's normal force (N), ``torque`` the drive torque
    (N m).  Scalars: ``r`` wheel radius (m), ``h`` step height (m), ``b`` wheelbase (m), ``wheel``
    "front" or "rear" (the one climbing), ``title``.
    """
    t: np.ndarray
    xW: np.ndarray
    yW: np.ndarray
    phi: np.ndarray
    al: np.ndarray
    xO: np.ndarray
    yO: np.ndarray
    xB: np.ndarray
    yB: np.ndarray
    c: np.ndarray
    d: np.ndarray
    slipping: np.ndarray
    F_N: np.ndarray
    torque: np.ndarray
    r: float
    h: float
    b: float
    wheel: str = "front"
    title: str = ""

    def __post_init__(self):
        n = None
        for name in SERIES:
            raw = getattr(self, name)
            arr = np.asarray(raw, dtype=bool if name == "slipping" else float).ravel()
            if n is None:
                n = arr.size
            if arr.size != n:
                raise InputError(f"scene: {name} has {arr.size} frames, t has {n}")
            if name != "slipping" and not np.all(np.isfinite(arr)):
                raise InputError(f"scene: {name} is not finite everywhere")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if n == 0:
            raise InputError("scene: no frames")
        if np.any(np.diff(self.t) < 0):
            raise InputError("scene: t must not decrease")
        for name in ("r", "h", "b"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value <= 0:
                raise InputError(f"scene: {name} must be a finite number > 0, got {getattr(self, name)!r}")
            object.__setattr__(self, name, value)
        if self.wheel not in ("front", "rear"):
            raise InputError(f"scene: wheel must be 'front' or 'rear', got {self.wheel!r}")

    @property
    def n(self) -> int:
        """Number of frames."""
        return int(self.t.size)


def scene_from_result(result: ClimbResult) -> Scene:
    """The Scene of a climb of the paper's model: positions from the model's output functions
    (W = (xF, yF), the rear pin (xR, r - h), B = (xB, yB)), phi = th(0) - th (the wheel rolls on
    the corner without slipping, so ``slipping`` is all False), the front wheel climbing."""
    f = model.functions()["outputs"]
    n = result.t.size
    p = np.tile(np.array(param_vector(result.params, result.h))[:, None], (1, n))
    out = f.map(n)(result.x[:2], result.x[2:], p, np.asarray(result.contact, float)[None, :],
                   np.asarray(result.torque, float)[None, :])
    o = dict(zip(f.name_out(), (np.array(a).ravel() for a in out)))
    P = result.params
    th = np.asarray(result.x[0], float)
    tin = result.torque_input
    if tin.kind == "callable":
        drive = "T(t)"
    elif tin.kind == "ramp":
        drive = f"ramp {tin.T0:g} -> {tin.T1:g} N m at {tin.rate:g} N m/s"
    else:
        drive = f"step {tin.T0:g} -> {tin.T1:g} N m at {tin.t_on:g} s"
    title = f"{P.name}: h = {result.h * 1e3:.3g} mm, {drive}: {result.verdict}"
    return Scene(t=result.t, xW=o["xF"], yW=o["yF"], phi=th[0] - th, al=o["al"], xO=o["xR"],
                 yO=np.full(n, P.r - result.h), xB=o["xB"], yB=o["yB"], c=result.x[1], d=o["d"],
                 slipping=np.zeros(n, bool), F_N=o["F_N"], torque=result.torque, r=P.r, h=result.h,
                 b=P.b, wheel="front", title=title)


def scene_from_free(result) -> Scene:
    """The Scene of a run of the free-wheel model (``freesim.FreeResult``): the wheel centre and
    its spin straight from the states, the other axle and the centre of mass from the model's
    outputs, ``slipping`` where the corner pushes and the tyre slides on it, c = r - |W| (<= 0 off
    the corner)."""
    s = result.series()
    P, o, tin = result.params, result.options, result.torque_input
    u = "V" if o.voltage_input else "N m"            # a voltage input's values are volts
    drive = (f"ramp {tin.T0:g} -> {tin.T1:g} {u} at {tin.rate:g} {u}/s" if tin.kind == "ramp"
             else f"step {tin.T0:g} -> {tin.T1:g} {u} at {tin.t_on:g} s")
    extra = [f"mu = {o.mu:g}"] + ([f"approach {o.approach_speed:g} m/s"] if o.approach_speed else []) + \
            ([f"{o.wheel} wheel climbs"] if o.wheel != "front" else []) + ([f"{o.drive} drive"] if o.drive != "front" else [])
    title = f"{P.name}: h = {result.h * 1e3:.3g} mm, {drive}, {', '.join(extra)}: {result.verdict}"
    slipping = (s["kappa"] > 0) & (s["stick"] == 0)
    return Scene(t=result.t, xW=s["x"], yW=s["y"], phi=s["phi"] - s["phi"][0], al=s["al"], xO=s["x_o"],
                 yO=np.full(result.t.size, float(s["y_o"][0])), xB=s["xB"], yB=s["yB"], c=s["c"], d=s["d"],
                 slipping=slipping, F_N=s["F_N"], torque=result.torque, r=P.r, h=result.h, b=P.b,
                 wheel=o.wheel, title=title)


def resample(scene: Scene, times) -> Scene:
    """The scene at the given times (s, within [t[0], t[-1]]): every series interpolated linearly,
    ``slipping`` taken from the sample at or before each time.  At a time held twice (a switch) the
    state after it is used."""
    tq = np.asarray(times, dtype=float).ravel()
    t = scene.t
    if tq.size == 0:
        raise InputError("resample: no times")
    if np.any(tq < t[0] - 1e-12) or np.any(tq > t[-1] + 1e-12):
        raise InputError(f"resample: times must lie within the scene's [{t[0]:g}, {t[-1]:g}] s")
    if t.size == 1:
        idx = np.zeros(tq.size, int)
        nxt, w = idx, np.zeros(tq.size)
    else:
        last = np.searchsorted(t, tq, side="right") - 1          # last sample at or before each time
        idx = np.clip(last, 0, t.size - 2)
        nxt = idx + 1
        span = t[nxt] - t[idx]
        w = np.where(span > 0, (tq - t[idx]) / np.where(span > 0, span, 1.0), 1.0)
        w = np.clip(w, 0.0, 1.0)
        idx_step = np.clip(last, 0, t.size - 1)
    values = {}
    for f in fields(Scene):
        name = f.name
        if name not in SERIES:
            values[name] = getattr(scene, name)
        elif name == "t":
            values[name] = tq
        elif name == "slipping":
            values[name] = scene.slipping[idx] if t.size == 1 else scene.slipping[idx_step]
        else:
            a = getattr(scene, name)
            values[name] = (1.0 - w) * a[idx] + w * a[nxt]        # exact at the samples
    return Scene(**values)
