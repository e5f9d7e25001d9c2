"""The free-wheel cart of the Modelica library (``WheelGround.Vehicles.FreeWheelCart``) run by rumoca.

The model is the free-wheel model of docs/free_model.md written as acausal components: the climbing
wheel's centre moves with the cart, the wheel has its own spin angle and inertia
(``Parts.FreeWheel``), and the corner acts through a unilateral spring-damper with Coulomb friction
and a stick/slip switch (``Tyres.FrictionCorner``).  This module sets the Modelica parameters from a
pysim parameter set and run options, simulates, and returns the trajectory with a verdict.

What it shares with the CasADi toolchain is the standing start only: the static equilibrium under
the preload (``climb.simulate.equilibrium`` for the front wheel climbing and driven, which with the
tyre sticking is the same for the free-wheel cart as for the paper's cart;
``climb.freesim.equilibrium_free`` for the other wheels and drives); the tests check that the
Modelica cart stays at rest there.  The approach start (speed ``V``) is computed in the
Modelica source.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError
from ..climb.domain import TORQUE_LIMIT_FACTOR, DomainError, check_case, check_start, check_step_height
from ..climb.inputs import TorqueInput
from ..climb.params import CartParams
from ..climb.simulate import equilibrium
from . import backend as B

__all__ = ["FREE_MODEL", "FREE_COLUMNS", "VERDICTS", "REST_SPEED", "REST_WINDOW", "WHEELS", "DRIVES", "FreeRun",
           "drive_flags", "standing_equilibrium", "free_parameters", "standing_friction_need", "simulate_free"]

FREE_MODEL = f"{B.PACKAGE}.Vehicles.FreeWheelCart"
VERDICTS = ("climbed", "failed", "invalid", "undecided")
WHEELS = ("front", "rear")            # the climbing wheel
DRIVES = ("front", "rear", "all")     # the driven axles

# series name -> Modelica variable
FREE_COLUMNS = {
    "x": "x", "y": "y", "phi": "phi", "th": "th", "c": "c", "al": "al", "d": "d",
    "x_dot": "tyre.vx", "y_dot": "tyre.vy", "phi_dot": "wheel.w", "c_dot": "tyre.c_dot",
    "F_N": "F_N", "F": "F", "v_s": "v_s", "mode": "tyre.mode", "corner_contact": "tyre.contact",
    "ground_contact": "ground.contact", "F_ground": "ground.F_ground", "torque": "T",
    "x_B": "body.x", "x_B_dot": "body.vx", "E": "E", "E_kin": "body.E_kin", "E_spin": "wheel.E_kin", "E_gravity": "body.E_pot",
    "E_corner": "tyre.E_spring", "E_ground": "ground.E_spring", "delta": "tyre.delta",
    "W_torque": "W_torque", "E_dissipated": "E_dissipated", "P_friction": "tyre.P_friction",
    "P_corner_damper": "tyre.P_damper", "P_ground_damper": "ground.P_damper",
}

# a wheel centre slower than REST_SPEED (m/s) over REST_WINDOW (s) counts as at rest (the CasADi
# free model's V_REST over one of its 0.2 s windows)
REST_SPEED = 1e-4
REST_WINDOW = 0.2


@dataclass
class FreeRun:
    """A run of the Modelica free-wheel cart: times, series (see FREE_COLUMNS) and the verdict."""
    t: np.ndarray
    series: dict[str, np.ndarray]
    verdict: str
    reason: str
    termination: str | None
    options: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)

    def __getitem__(self, key: str) -> np.ndarray:
        return self.series[key]

    @property
    def t_end(self) -> float:
        """The last time of the run (s)."""
        return float(self.t[-1])

    @property
    def t_top(self) -> float | None:
        """Time at which the wheel centre passed over the corner (x = 0), or None."""
        return self.t_end if self.verdict == "climbed" else None

    def slip_fraction(self) -> float:
        """Share of the time in contact with the corner that the tyre slipped on it."""
        contact = self.series["corner_contact"] > 0.5
        slipping = contact & (np.abs(self.series["mode"]) == 1)
        return float(np.count_nonzero(slipping) / max(np.count_nonzero(contact), 1))


def drive_flags(wheel: str, drive: str) -> tuple[bool, bool]:
    """(driveClimbing, driveOther) of FreeWheelCart for the climbing wheel and the driven axles."""
    if wheel not in WHEELS:
        raise InputError(f"unknown climbing wheel {wheel!r} (front, rear)")
    if drive not in DRIVES:
        raise InputError(f"unknown drive {drive!r} (front, rear, all)")
    other = "rear" if wheel == "front" else "front"
    return drive in (wheel, "all"), drive in (other, "all")


def _options(wheel: str, drive: str):
    from ..climb.freesim import FreeOptions
    return FreeOptions(mu=1e3, wheel=wheel, drive=drive)


def standing_equilibrium(params: CartParams, h: float, T0: float, wheel: str = "front",
                         drive: str = "front") -> tuple[float, float]:
    """Static equilibrium (th, c) of the free-wheel cart standing against the corner under the
    torque T0, the tyre sticking: ``climb.freesim.equilibrium_free``, the same static property of the
    parameter set the CasADi model starts from (as the paper's cart takes ``simulate.equilibrium``);
    the Modelica cart must then stay at rest there, which the tests check."""
    from ..climb.freesim import equilibrium_free
    q, _ = equilibrium_free(_J(params), h, _options(wheel, drive), T0)
    return math.atan2(q[1], q[0]), params.r - math.hypot(q[0], q[1])


def _J(params: CartParams) -> CartParams:
    return params if params.J_w > 0 else params.replace(J_w=1e-6)     # statics do not depend on J_w


def free_parameters(params: CartParams, h: float, torque_input: TorqueInput, *, mu: float, J_w: float,
                    V: float = 0.0, wheel: str = "front", drive: str = "front") -> dict[str, float]:
    """Values of FreeWheelCart's run-time parameters for a pysim parameter set and run options.

    ``V = 0``: standing start in the static equilibrium under the preload (computed here);
    ``V > 0``: the approach start (computed by the model).  The climbing wheel, the drive and
    ``approach`` are structural modifiers of the model (see ``simulate_free``)."""
    tin = torque_input
    out = {"m": params.m, "I": params.I, "b": params.b, "r": params.r, "c_x": params.c_x, "c_y": params.c_y,
           "g": params.g, "K": params.K, "k_v": params.k_v, "k_d": params.k_d, "k_dv": params.k_dv, "h": h,
           "T0": tin.T0, "T1": tin.T1, "t_on": tin.t_on, "mu": float(mu), "J_w": float(J_w)}
    if V > 0:
        out["V_approach"] = float(V)
    elif wheel == "front" and drive == "front":
        q0, _ = equilibrium(params, h, tin.T0)
        out["th_start"], out["c_start"] = float(q0[0]), float(q0[1])
    else:
        out["th_start"], out["c_start"] = standing_equilibrium(params, h, tin.T0, wheel, drive)
    return out


def standing_friction_need(params: CartParams, h: float, T0: float, wheel: str = "front",
                           drive: str = "front") -> float:
    """Friction factor |F| / F_N the tyre needs to rest against the corner under the preload T0.

    At rest the climbing wheel's spin balances the drive torque on it against the friction moment,
    T0 = rho |F| (no friction if that wheel is not driven), and the corner's normal force is the
    spring force k_c c (the damper is idle), so the need is T0 / ((r - c) k_c c) at the equilibrium
    compression c."""
    driven, _ = drive_flags(wheel, drive)
    c0 = standing_equilibrium(params, h, T0, wheel, drive)[1]
    return abs(T0) * driven / ((params.r - c0) * params.k_c * c0)


def _verdict(params: CartParams, h: float, tin: TorqueInput, t: np.ndarray, s: dict, termination,
             wheel: str = "front", drive: str = "front"):
    """(verdict, reason, number of samples to keep): the rules of docs/free_model.md, decided on the
    samples as the CasADi free model decides them on its grid."""
    n = t.size
    if termination and str(termination).startswith("climbed"):
        return "climbed", "the wheel centre passed over the corner", n
    bad = np.nonzero(s["c"] >= min(h, params.r))[0]
    if bad.size:
        return "invalid", f"the compression reached {min(h, params.r) * 1e3:.3g} mm at t = {t[bad[0]]:.4g} s", bad[0] + 1
    const = t >= tin.t_const - 1e-12
    # thrown back: off the corner with the torque constant, nothing horizontal acts on the cart (the
    # lower ground and the rear rail carry no tangential force), its centre of mass moves away and
    # is so far that the wheel (at |W - B| from it) can no longer reach the corner
    reach = math.hypot((params.b if wheel == "rear" else 0.0) - params.c_x, params.c_y)
    pushed = drive_flags(wheel, drive)[1]            # a driven other axle can push the cart back
    away = const & (s["mode"] == 2) & (s["x_B_dot"] < 0) & (s["x_B"] + reach < -params.r) & (not pushed)
    first_away = int(np.nonzero(away)[0][0]) if np.any(away) else n
    # at rest: the wheel centre slower than REST_SPEED over a whole window with the torque constant
    speed = np.hypot(s["x_dot"], s["y_dot"])
    first_rest = n
    for k in np.nonzero(const & (t >= tin.t_const + REST_WINDOW))[0]:
        win = const & (t >= t[k] - REST_WINDOW) & (t <= t[k])
        if np.all(speed[win] < REST_SPEED):
            first_rest = int(k)
            break
    if first_away < n or first_rest < n:
        if first_away <= first_rest:
            return "failed", "thrown back: the tyre left the corner and the cart rolls away out of reach", first_away + 1
        return "failed", "the wheel centre came to rest below the top with the torque constant", first_rest + 1
    return "undecided", "no verdict by the end time", n


def _check_options(params: CartParams, h, tin: TorqueInput, wheel: str, drive: str, V: float) -> float:
    """The step height (m) after the domain checks: the paper's (check_case) for its configuration
    standing, else the step height and the torque bounds (the equilibrium search refuses the rest;
    an approach has no resting preload phase)."""
    if wheel == "front" and drive == "front" and V == 0:
        return check_case(params, h, tin)
    h = check_step_height(params, h)
    limit = TORQUE_LIMIT_FACTOR * params.m * params.g * params.r
    for what, T in {"preload T0": tin.T0, "torque": tin.T1}.items():
        if abs(T) > limit:
            raise DomainError(f"{what} = {T:g} N m is beyond the plausible range |T| <= {limit:.4g} N m "
                              f"({TORQUE_LIMIT_FACTOR:g} m g r)")
    return h


def simulate_free(params: CartParams, h: float, torque_input: TorqueInput, *, mu: float, J_w: float | None = None,
                  V: float = 0.0, wheel: str = "front", drive: str = "front", t_max: float | None = None,
                  rtol: float = B.DEFAULT_RTOL, dt: float = B.DEFAULT_DT_OUT) -> FreeRun:
    """Simulate the Modelica free-wheel cart; returns a ``FreeRun``.

    ``torque_input``: a step T0 -> T1 at t_on (``climb.inputs.step``), on every driven axle.
    ``mu``: Coulomb friction coefficient at the corner.  ``J_w``: spin inertia of the climbing wheel
    (default: ``params.J_w`` where the parameter set has one).  ``V``: approach speed (0: standing
    start in the preload equilibrium, sticking; > 0: rolling on the lower ground, the tyre touching
    the corner at t = 0).  ``wheel``: the climbing wheel (front | rear: the front wheel is up and
    rolls on the upper ground); ``drive``: the driven axles (front | rear | all).  ``t_max``: end
    time (default: 3 s after the torque becomes constant); a run with a verdict ends where it was
    decided (climbed: the top; failed: thrown back or at rest; invalid: the domain).

    Series (``FREE_COLUMNS``): x, y the climbing wheel's centre relative to the corner, phi its spin
    angle (clockwise positive), th = atan2(y, x), c = r - |W|, F_N and F the normal and friction
    forces of the corner on the tyre (F along t = (-sin th, cos th)), v_s the slip velocity, mode
    the friction mode (0 stick, +-1 slip, 2 off the corner), energies and powers."""
    tin = torque_input
    if tin.kind != "step":
        raise InputError("the Modelica free-wheel cart takes a torque step (climb.inputs.step) only")
    drive_climbing, drive_other = drive_flags(wheel, drive)
    if J_w is None:
        J_w = float(getattr(params, "J_w", 0.0) or 0.0)
    if not (J_w > 0 and math.isfinite(J_w)):
        raise InputError(f"the free wheel needs a positive spin inertia J_w (got {J_w!r})")
    if not (mu >= 0 and math.isfinite(mu)):
        raise InputError(f"the friction coefficient mu must be >= 0 (got {mu!r})")
    if not (V >= 0 and math.isfinite(V)):
        raise InputError(f"the approach speed V must be >= 0 (got {V!r})")
    h = _check_options(params, h, tin, wheel, drive, V)
    if V == 0:
        th0, c0 = standing_equilibrium(params, h, tin.T0, wheel, drive)
        check_start(params, h, (th0, c0))
        need = standing_friction_need(params, h, tin.T0, wheel, drive)
        if need > mu:
            raise DomainError(f"the wheel cannot rest against the corner under the preload T0 = {tin.T0:g} N m: it "
                              f"would need a friction factor {need:.3g} > mu = {mu:g}")
    if t_max is None:
        t_max = tin.t_const + 3.0
    if t_max <= 0:
        raise InputError(f"t_max = {t_max} s must be positive")
    wall0 = time.perf_counter()
    values = free_parameters(params, h, tin, mu=mu, J_w=J_w, V=V, wheel=wheel, drive=drive)
    modifiers = tuple(m for m, on in ((("approach", "true"), V > 0), (("rearClimbs", "true"), wheel == "rear"),
                                      (("driveClimbing", "false"), not drive_climbing),
                                      (("driveOther", "true"), drive_other)) if on)
    res = B.run(FREE_MODEL, t_max, params=values, dt=dt, rtol=rtol, modifiers=modifiers)
    t = np.asarray(res.time, dtype=float)
    series = {k: np.asarray(res[v], dtype=float) for k, v in FREE_COLUMNS.items()}
    verdict, reason, keep = _verdict(params, h, tin, t, series, res.termination, wheel, drive)
    t = t[:keep]
    series = {k: v[:keep] for k, v in series.items()}
    stats = {"model": FREE_MODEL, "rumoca": B.rumoca_module().version(), "termination": res.termination,
             "output_points": int(t.size), "wall_s": time.perf_counter() - wall0, "rtol": rtol,
             "rumoca_seconds": float((res.metrics or {}).get("simulate_seconds") or math.nan)}
    options = {"h": h, "mu": float(mu), "J_w": float(J_w), "V": float(V), "wheel": wheel, "drive": drive,
               "T0": tin.T0, "T1": tin.T1, "t_on": tin.t_on, "t_max": float(t_max)}
    return FreeRun(t=t, series=series, verdict=verdict, reason=reason, termination=res.termination,
                   options=options, stats=stats)
