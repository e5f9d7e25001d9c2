"""Simulation of the free-wheel cart (``free``, docs/free_model.md) with CasADi/IDAS.

The state is x = (x, y, phi, x', y', phi'), the algebraic variables z = (x'', y'', phi'', lam);
each mode (ground contact, corner contact, stick or slip direction) is a parameter of one IDAS
DAE.  ``FreeCase`` hands the model to the one event engine (``engine``: windows, conditions
located to 1e-10 s by re-integration, modes switched) with the conditions of ``free.rules``:

* ground: the penetration d changes sign;
* corner: the corner starts or stops pushing (min(k_c c, k_c c + k_d c') changes sign);
* friction: in stick, the friction needed reaches mu F_N; in slip, the slip velocity reaches zero;
* floor, roll: the same for the floor under the climbing wheel and the other axle's rolling resistance;
* top: the wheel centre passes over the corner (x = 0): ``climbed``;
* domain: the compression reaches the step height or the radius: ``invalid``.

``failed``: with the torque constant, the wheel
centre has come to rest below the top (speed below ``V_REST`` over a whole window, and, while
sticking, the state next to a stable static equilibrium: positive definite stiffness), or the cart is
thrown back: off the corner, with nothing that can drive it back (the other axle not driven, the
floor frictionless or the climbing wheel not driven), its centre of mass moving away so far that the
wheel can no longer reach the corner.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import casadi as ca
import numpy as np

from . import engine, free
from ..core.errors import InputError, SimulationError
from ..core.jit import in_jit_folder, jit_options
from ..core.newton import damped_newton
from .free import V_REST, VS_BAND
from .drive import DRIVE_SUMMARY_UNITS, INPUTS, MOTOR_NAMES, Motor, steady_wheel_torque
from .domain import (HALF_PI, TORQUE_LIMIT_FACTOR, DomainError, check_step_height, describe_violation,
                     theta_init_rigid)
from .inputs import TorqueInput
from .keys import SUMMARY_UNITS
from .params import CartParams
from .result import RunOutcome, param_vector
from .engine import HybridCase, Monitor, Schedule
from .idas import Integrator

__all__ = ["RTOL", "ATOL", "MU_NO_SLIP", "WHEELS", "DRIVES", "FreeOptions", "V_REST", "free_vector",
           "equilibrium_free", "start_state", "FreeResult", "simulate_free", "rigid_static_free",
           "approach_input", "evaluate_rules", "check_case", "describe_invalid", "EVENT_NAMES", "events_between",
           "N_OUT", "WINDOW", "WINDOW_FIRST", "min_torque_free", "FREE_SERIES_UNITS", "Release", "mu_needed"]

MU_NO_SLIP = 100.0       # a coefficient the paper's cart never needs (its largest need is about 7.4)
WHEELS = ("front", "rear")
DRIVES = ("front", "rear", "all")
N_OUT = 200
QUADS = ("W", "D", "SD", "ST", "FSD", "FD", "RD",   # work, dissipation, corner slip distance and time, floor slip,
         #                                          floor heat, rolling resistance heat,
         "EL", "CU", "GE", "FR", "TS")                # and with a motor: electrical energy, copper, gear and motor
#                                                    friction losses, time the driver saturated
DRIVE_QUADS = {"EL": "P_el_drive", "CU": "P_cu_drive", "GE": "P_gear_drive", "FR": "P_fric_drive", "TS": "sat_drive"}
N_QUAD = len(QUADS)
WINDOW = 0.2             # s: integration window ...
WINDOW_FIRST = 1e-3      # s: ... starting at this after every switch (switches come in clusters), x10 a window
RTOL, ATOL = 1e-8, 1e-10


@dataclass(frozen=True)
class FreeOptions:
    """What the free-wheel model adds to a run: corner friction coefficient ``mu`` (1), the climbing
    wheel (``front`` | ``rear``), the driven axles (``front`` | ``rear`` | ``all``; the same torque on
    each driven axle), the approach speed (m/s; 0: standing start against the corner) and the Coulomb
    friction coefficient of the floor under the climbing wheel ``ground_friction`` (1; 0: frictionless,
    the paper's floor) and the rolling resistance coefficient of the other axle ``rolling_resistance``
    (1, force over the axle's load; 0: none) and the drive train ``motor`` (a ``drive.Motor``: one such
    motor + gearbox + driver on each driven axle; None: the ideal torque source) with ``drive_input``
    ("torque": the input is the driver's torque command at the wheel, N m; "voltage": the motor voltage,
    V, the same on every driven axle) and ``inductance`` (True: the current is a state with the motor's
    L when L > 0; False: algebraic, the inductance neglected)."""
    mu: float = MU_NO_SLIP
    wheel: str = "front"
    drive: str = "front"
    approach_speed: float = 0.0
    ground_friction: float = 0.0
    rolling_resistance: float = 0.0
    motor: Motor | None = None
    drive_input: str = "torque"
    inductance: bool = True

    def __post_init__(self):
        if self.motor is not None and not isinstance(self.motor, Motor):
            raise InputError(f"motor must be a drive.Motor (or None: the ideal torque source), got {self.motor!r}")
        if self.drive_input not in INPUTS:
            raise InputError(f"unknown driver input {self.drive_input!r} ({', '.join(INPUTS)})")
        if self.drive_input == "voltage" and self.motor is None:
            raise InputError("a voltage input needs a motor (the ideal torque source takes a torque in N m)")
        if not isinstance(self.inductance, bool):
            raise InputError(f"inductance must be True or False, got {self.inductance!r}")
        for name, lo, hi in (("mu", 0.0, 1e3), ("approach_speed", 0.0, 5.0), ("ground_friction", 0.0, 1e3),
                             ("rolling_resistance", 0.0, 1.0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                what = {"ground_friction": "ground (floor) friction coefficient",
                        "rolling_resistance": "rolling resistance coefficient"}.get(name, name)
                raise InputError(f"{what} must be a finite number, got {v!r}")
            if name == "mu" and not (lo < v <= hi):
                raise InputError(f"corner friction coefficient must be > 0 and <= {hi:g}, got {v!r}")
            if name == "ground_friction" and not (lo <= v <= hi):
                raise InputError(f"ground (floor) friction coefficient must be >= 0 and <= {hi:g} "
                                 f"(0: frictionless floor), got {v!r}")
            if name == "rolling_resistance" and not (lo <= v <= hi):
                raise InputError(f"rolling resistance coefficient must be >= 0 and <= {hi:g} (0: none), got {v!r}")
            if name == "approach_speed" and not (lo <= v <= hi):
                raise InputError(f"approach speed must be between 0 and {hi:g} m/s, got {v!r}")
        if self.wheel not in WHEELS:
            raise InputError(f"unknown climbing wheel {self.wheel!r} (front, rear)")
        if self.drive not in DRIVES:
            raise InputError(f"unknown drive {self.drive!r} (front, rear, all)")

    @property
    def voltage_input(self) -> bool:
        """True when the input is the motor voltage (V), not a torque (N m)."""
        return self.drive_input == "voltage"

    @property
    def inductive(self) -> bool:
        """True when the motors' currents are states (a motor with L > 0, the inductance not neglected)."""
        return self.motor is not None and self.inductance and self.motor.L > 0

    def rest_torque(self, u: float) -> float:
        """The wheel torque (N m) of the input u at standstill (u itself for a torque input)."""
        return float(steady_wheel_torque(self.motor, u, 0.0, "voltage")[0]) if self.voltage_input else u

    @property
    def drive_climb(self) -> int:
        """1 if the climbing wheel is driven."""
        return int(self.drive in (self.wheel, "all"))

    @property
    def drive_other(self) -> int:
        """1 if the other axle is driven."""
        other = "rear" if self.wheel == "front" else "front"
        return int(self.drive in (other, "all"))

    def to_dict(self) -> dict:
        return {"corner_friction": self.mu, "wheel": self.wheel, "drive": self.drive,
                "approach_speed": self.approach_speed, "ground_friction": self.ground_friction,
                "rolling_resistance": self.rolling_resistance,
                **({"motor": self.motor.name, "drive_input": self.drive_input, "inductance": self.inductive}
                   if self.motor is not None else {})}


# the motor part of the parameter vector without a motor (unused there: the ideal source exactly)
_NO_MOTOR = {"R": 1.0, "L": 0.0, "k": 1.0, "J_m": 0.0, "I0": 0.0, "N": 1.0, "eta": 1.0, "J_g": 0.0,
             "V_s": math.inf, "I_max": math.inf}
UNLIMITED = 1e30          # an unlimited supply voltage (V) or current (A) in the parameter vector (C, XML)


def motor_vector(motor: Motor | None) -> list[float]:
    """``motor`` then the motor's values (free.MOTOR_PARAMS) for the parameter vector; inf as UNLIMITED."""
    vals = motor.values() if motor is not None else _NO_MOTOR
    return [float(motor is not None)] + [min(float(vals[n]), UNLIMITED) for n in MOTOR_NAMES]


def driver_flags(opts: "FreeOptions") -> list[float]:
    """free.DRIVER_FLAGS of the options: the voltage input, the inductive current (0 or 1)."""
    return [float(opts.voltage_input), float(opts.inductive)]


def free_vector(params: CartParams, h: float, opts: FreeOptions) -> list[float]:
    """The free model's parameter vector (free.PARAM_NAMES)."""
    return param_vector(params, h) + [float(opts.mu), float(opts.wheel == "rear"), float(opts.drive_climb),
                                      float(opts.drive_other), float(opts.ground_friction),
                                      float(opts.rolling_resistance)] + motor_vector(opts.motor) + driver_flags(opts)


def _check(params: CartParams, h, opts: FreeOptions) -> float:
    h = check_step_height(params, h)
    if not params.J_w > 0:
        raise InputError("the free-wheel model needs the wheel's spin inertia J_w > 0 kg m^2 (set --param J_w=...)")
    return h


def check_case(params: CartParams, h, tin: TorqueInput, opts: FreeOptions) -> float:
    """Refuse a case outside the model's domain (DomainError naming the rule); returns h (m)."""
    h = _check(params, h, opts)
    limit = TORQUE_LIMIT_FACTOR * params.m * params.g * params.r
    # a voltage input is checked as the wheel torque it gives at standstill
    volts = (lambda u: f"{u:g} V (a wheel torque of {opts.rest_torque(u):.4g} N m at standstill)") \
        if opts.voltage_input else (lambda u: f"{u:g} N m")
    for what, u in (("preload T0", tin.T0), ("voltage" if opts.voltage_input else "torque", tin.T1)):
        if abs(opts.rest_torque(u)) > limit:
            raise DomainError(f"{what} = {volts(u)} is beyond the plausible range |T| <= {limit:.4g} N m "
                              f"({TORQUE_LIMIT_FACTOR:g} m g r)")
    if opts.approach_speed == 0:
        T_static = _rigid_static_torque(params, h, opts)
        if opts.rest_torque(tin.T0) >= T_static:
            raise DomainError(f"the preload T0 = {volts(tin.T0)} is not below the rigid static torque "
                              f"{T_static:.4g} N m at the base of the {h * 1e3:g} mm step: the cart cannot rest "
                              "against the step before the torque changes")
    return h


@lru_cache(maxsize=512)
def _rigid_static_torque(params: CartParams, h: float, opts: FreeOptions) -> float:
    return rigid_static_free(params, h, opts, n=2)["torque"]


def approach_input(params: CartParams, kind: str, torque: float, rate: float | None = None) -> TorqueInput:
    """The torque input of an approach run: from the impact (t = 0) on, a step to ``torque`` or a
    ramp from T0 at ``rate`` (the cart arrives with speed; there is no resting preload phase)."""
    from . import inputs
    if kind == "step":
        return inputs.step(torque, T0=params.T0, t_on=0.0)
    if rate is None:
        raise InputError("a ramp input needs --rate (N m/s)")
    return inputs.ramp(torque, rate=rate, T0=params.T0, t_on=0.0)


# ----------------------------------------------------------------------------------------------
# start states
# ----------------------------------------------------------------------------------------------
@lru_cache(maxsize=512)
def equilibrium_free(params: CartParams, h: float, opts: FreeOptions, torque: float):
    """Static equilibrium against the corner, the tyre sticking on it (and on the floor where it has
    friction: both carrying the same fraction of their friction limits, free.functions()["static_floor"]):
    (q, mode) with q = (x, y, phi)."""
    h = _check(params, h, opts)
    f = free.functions()
    p = free_vector(params, h, opts)
    th0 = theta_init_rigid(params.r, h)
    p_corner = list(p)
    p_corner[free.PARAM_NAMES.index("mu_g")] = 0.0          # the corner alone (F_g = 0): the first stage
    behind = lambda c: c[0] < 0 and abs(math.hypot(*c) - params.r) < 0.5 * params.r    # the cart's branch
    for gamma in (1, 0):
        # damped Newton from the rigid contact with the corner alone, then (with floor friction) from
        # there with the load shared by floor and corner
        xy, ok = [params.r * math.cos(th0), params.r * math.sin(th0)], True
        for pv in ([p_corner, p] if gamma == 1 and opts.ground_friction > 0 else [p]):
            if ok:
                xy, ok = damped_newton(lambda v: f["static_floor"](v, pv, gamma, torque)[:2], xy, behind,
                                       iterations=80, tol=1e-15)
        if not ok:
            continue
        q = np.array([xy[0], xy[1], -math.atan2(xy[1], xy[0])])
        floor = int(gamma == 1 and opts.ground_friction > 0)
        mode = (gamma, 1, 1, 0, floor, 0, int(opts.rolling_resistance > 0), 0)      # the other axle held
        mon = _monitor1(q, np.zeros(3), p, list(mode), torque)
        if (gamma == 1) != (mon["d"] > 0) or mon["c"] <= 0:
            continue
        u = abs(float(f["static_floor"](xy, p, gamma, torque)[2]))
        if u > 1 and not floor:
            raise DomainError(f"the wheel cannot rest against the corner under the preload T0 = {torque:g} N m: it "
                              f"would need a friction factor {u * opts.mu:.3g} > mu = {opts.mu:g} (a floor with "
                              "friction, --ground-friction, can help hold it)")
        if u > 1:
            raise DomainError(f"floor and corner together cannot hold the wheel at rest under the preload T0 = "
                              f"{torque:g} N m: sharing the load they would need {u:.3g} times their friction "
                              f"(corner mu = {opts.mu:g}, floor mu = {opts.ground_friction:g})")
        q.setflags(write=False)
        return q, mode
    raise DomainError(f"no static equilibrium against the {h * 1e3:g} mm step under the torque {torque:g} N m")


def start_state(params: CartParams, h: float, opts: FreeOptions, T0: float):
    """Initial state (6,) and mode: at rest against the corner, or rolling at the approach speed
    with the tyre touching the corner (c = 0) at t = 0."""
    if opts.approach_speed == 0:
        q, mode = equilibrium_free(params, h, opts, T0)
        return np.r_[q, 0.0, 0.0, 0.0], list(mode)
    p = free_vector(params, h, opts)
    g = free.functions()["ground_static"]
    yv, _ = damped_newton(lambda v: g(v[0], p), [params.r - h], lambda v: True, tol=1e-15)
    y = float(yv[0])
    d0 = params.r - h - y
    if d0 <= 0:
        raise SimulationError("no static load on the lower ground at the start of the approach")
    x0 = -math.sqrt(params.r ** 2 - y ** 2)
    V = opts.approach_speed
    state = np.array([x0, y, 0.0, V, 0.0, V / (params.r - d0)])
    mon = _monitor1(state[:3], state[3:], p, [1, 1, 0, 0, 0, 0, 0, 0], T0)
    s = float(np.sign(mon["v_s"])) if abs(mon["v_s"]) > VS_BAND else 0.0
    # rolling: the floor sticks, the other axle rolls forward
    return state, [1, 1, 0 if s else 1, s, int(opts.ground_friction > 0), 0, 0, float(opts.rolling_resistance > 0)]


def _monitor1(q, qd, p, mode, T, i=(0.0, 0.0)) -> dict:
    f = free.compiled("monitor")
    out = f(q, qd, p, mode, T, i)
    return {k: float(v) for k, v in zip(f.name_out(), out)}


N_Q = 6                  # (x, y, phi, x', y', phi'): the mechanical states; the currents follow with the inductance


def currents_of(X) -> np.ndarray:
    """The motors' currents (free.CURRENTS, A) of states X (columns): the rows after the mechanical six,
    zeros where the current is not a state."""
    X = np.asarray(X, dtype=float)
    X2 = X.reshape(X.shape[0], -1)
    if X2.shape[0] > N_Q:
        return X2[N_Q:N_Q + len(free.CURRENTS)]
    return np.zeros((len(free.CURRENTS), X2.shape[1]))


def start_currents(x, p, T) -> np.ndarray:
    """The currents (A) an inductive run starts with: those the drive settles to at the start state x
    (the algebraic current at the wheels' speeds under the input T)."""
    return np.array(free.functions()["currents"](x[:3], x[3:6], p, [0] * len(free.MODE_NAMES), T,
                                                 [0.0] * len(free.CURRENTS))[1]).ravel()


# ----------------------------------------------------------------------------------------------
# integrator
# ----------------------------------------------------------------------------------------------
@lru_cache(maxsize=4)
def _integrator(rtol: float, atol: float, n_out: int = N_OUT, floor: bool = True, motor: bool = False,
                currents: bool = False) -> Integrator:
    """IDAS on the free model's DAE with the quadratures QUADS; without floor friction and rolling
    resistance (``floor`` False) the floor's three, which are zero there, are left out, so that IDAS's
    error norm and steps are those of the model before the floor had friction; the drive's five
    only with a ``motor`` (then the floor's are kept: the quadratures are positional).  With
    ``currents`` (an inductive drive) the states are followed by the currents free.CURRENTS; without
    it they are not states (zeros in the equations, where they are not used)."""
    floor = floor or motor
    S = free.symbols()
    E = S.e
    tau = ca.SX.sym("tau")
    a0, a1, t0, span = (ca.SX.sym(n) for n in ("a0", "a1", "t0", "span"))
    torque = a0 + a1 * (t0 + tau * span)
    fixed = (lambda e: e) if currents else (lambda e: ca.substitute(e, S.i, ca.DM.zeros(len(free.CURRENTS))))
    sub = lambda e: fixed(ca.substitute(e, S.torque, torque))
    x = ca.vertcat(S.q, S.qd, *([S.i] if currents else []))
    gamma, kappa, st, s, st_g, s_g = (S.mode[i] for i in range(6))
    dae = {"x": x, "z": S.z, "p": ca.vertcat(S.p, S.mode, a0, a1, t0, span), "t": tau,
           "ode": span * ca.vertcat(S.qd, S.z[:3], *([sub(E["di"])] if currents else [])),
           "alg": sub(E["residual"]),
           "quad": span * ca.vertcat(sub(E["power_in"]), 2 * E["D"] - E["slip_power"] - E["floor_power"] - E["roll_power"],
                                     kappa * (1 - st) * s * E["v_s"], kappa * (1 - st) * s * s,
                                     *([gamma * (1 - st_g) * s_g * E["v_g"], -E["floor_power"], -E["roll_power"]]
                                       if floor else []),
                                     *([sub(E[DRIVE_QUADS[k]]) for k in QUADS[7:]] if motor else []))}
    grid = np.linspace(0, 1, n_out + 1)[1:]
    opts = {"reltol": rtol, "abstol": atol, "suppress_algebraic": True, "max_num_steps": 200000, "quad_err_con": True,
            "disable_internal_warnings": True, **jit_options()}
    with in_jit_folder():
        F = ca.integrator("free_climb", "idas", dae, 0.0, list(grid), opts)
    return Integrator(F=F, tau=grid, dae=dae, opts=opts)


# ----------------------------------------------------------------------------------------------
# result
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FreeResult(RunOutcome):
    """One run of the free-wheel model.  ``x`` (6, n): x, y (m, wheel centre from the corner), phi
    (rad, spin, clockwise), their rates, then with an inductive drive (8, n) the currents free.CURRENTS
    (A); ``mode`` (4, n): gamma, kappa, stick, s; ``work_in`` (J)
    work of the torque; ``dissipated`` (J) by the dampers and the corner friction;
    ``slip_distance`` (m) and ``slip_time`` (s) accumulated at the corner; all since t = 0;
    ``tyre_energy`` (J) the elastic energy of a tyre relaxing off the corner (``Release``);
    ``floor_slip_distance`` (m) slid and ``floor_dissipated`` (J) heat at the floor under the climbing
    wheel, ``rolling_dissipated`` (J) heat of the other axle's rolling resistance (parts of ``dissipated``)."""
    verdict: str
    params: CartParams
    h: float
    torque_input: TorqueInput
    options: FreeOptions
    events: list
    t: np.ndarray
    x: np.ndarray
    mode: np.ndarray
    work_in: np.ndarray
    dissipated: np.ndarray
    slip_distance: np.ndarray
    slip_time: np.ndarray
    torque: np.ndarray
    stats: dict
    tyre_energy: np.ndarray | None = None
    floor_slip_distance: np.ndarray | None = None
    floor_dissipated: np.ndarray | None = None
    rolling_dissipated: np.ndarray | None = None
    invalid_reason: str = ""
    backend: str = "casadi"
    drive_energies: dict | None = None

    @cached_property
    def _series(self) -> dict:
        f = free.functions()["outputs"]
        n = self.t.size
        p = np.tile(np.array(free_vector(self.params, self.h, self.options))[:, None], (1, n))
        out = f.map(n)(self.x[:3], self.x[3:N_Q], p, self.mode, self.torque[None, :], currents_of(self.x))
        o = {k: np.array(v).ravel() for k, v in zip(f.name_out(), out)}
        o.update(t=self.t, x=self.x[0], y=self.x[1], phi=self.x[2], torque=self.torque,
                 W_torque=self.work_in, E_dissipated=self.dissipated, slip_distance=self.slip_distance,
                 slip_time=self.slip_time, E_tyre=(np.zeros(n) if self.tyre_energy is None else self.tyre_energy),
                 floor_slip_distance=(np.zeros(n) if self.floor_slip_distance is None else self.floor_slip_distance),
                 E_floor=(np.zeros(n) if self.floor_dissipated is None else self.floor_dissipated),
                 gamma=self.mode[0], kappa=self.mode[1], stick=self.mode[2],
                 s=self.mode[3], floor_stick=self.mode[4], s_g=self.mode[5], axle_held=self.mode[6],
                 s_o=self.mode[7],
                 E_roll=(np.zeros(n) if self.rolling_dissipated is None else self.rolling_dissipated))
        return o

    def series(self) -> dict:
        """Time series (SI units): the states, the free model's outputs (free.OUTPUTS), the modes, the
        work, dissipation and slip accumulators."""
        return self._series

    def summary(self) -> dict:
        """The run in one dict (SI units)."""
        s = self.series()
        need = mu_needed(s, self.options.mu)
        n_release = sum(ev["kind"] == "corner released" for ev in self.events)
        E = s["kinetic"] + s["U_corner"] + s["U_ground"] + s["U_gravity"] + s["E_tyre"]
        balance = (E - E[0]) - (self.work_in - self.dissipated)
        return {
            "backend": f"free-wheel model ({self.backend})", "verdict": self.verdict, "climbed": self.climbed,
            "valid": self.valid, "invalid_reason": self.invalid_reason or None, "step_height": self.h,
            **self.torque_input.describe(), **self.options.to_dict(), "J_w": self.params.J_w,
            "t_liftoff": self.t_liftoff, "t_top": self.t_top, "t_end": self.t_end,
            "slip_distance": float(self.slip_distance[-1]), "time_slipping": float(self.slip_time[-1]),
            "floor_slip_distance": _last(self.floor_slip_distance), "floor_dissipation": _last(self.floor_dissipated),
            "rolling_dissipation": _last(self.rolling_dissipated),
            "corner_releases": n_release, "c_max": float(np.max(s["c"])),
            "F_N_max": float(np.max(s["F_N"])), "mu_needed_max": float(np.max(need)) if need.size else None,
            "energy_balance_error": float(np.max(np.abs(balance))),
            "events": self.events, "stats": self.stats, "units": SUMMARY_UNITS,
            **({"drive": self.drive_summary()} if self.options.motor is not None else {}),
        }

    def drive_summary(self) -> dict:
        """The drive's block of the summary (drive.DRIVE_SUMMARY_UNITS): peaks from the samples; the
        energies, losses and the time saturated from the integrator's quadratures (None on a backend
        that does not integrate them); ``energy_balance_error`` (J) the largest deviation over the run
        of the electrical energy from the cart's energy change, its dissipation and the drive's losses."""
        s, m = self.series(), self.options.motor
        q = self.drive_energies
        summary = {"motor": m.name, "input": self.options.drive_input, "inductance": self.options.inductive,
                   "peak_current": float(np.max(np.abs(np.r_[s["i_c"], s["i_o"]]))),
                   "peak_motor_speed": float(np.max(np.abs(np.r_[s["w_m_c"], s["w_m_o"]]))),
                   "saturated": bool(np.any(s["sat_drive"] > 0) or (q is not None and q["TS"][-1] > 0))}
        if q is None:
            return {**summary, **dict.fromkeys(("electrical_energy", "copper_loss", "gear_loss", "friction_loss",
                                                "time_saturated", "energy_balance_error")), "units": DRIVE_SUMMARY_UNITS}
        E = s["kinetic"] + s["U_corner"] + s["U_ground"] + s["U_gravity"] + s["E_tyre"] + s["E_magnetic"]
        balance = q["EL"] - (E - E[0] + self.dissipated + q["CU"] + q["GE"] + q["FR"])
        return {**summary, "electrical_energy": float(q["EL"][-1]), "copper_loss": float(q["CU"][-1]),
                "gear_loss": float(q["GE"][-1]), "friction_loss": float(q["FR"][-1]),
                "time_saturated": float(q["TS"][-1]), "energy_balance_error": float(np.max(np.abs(balance))),
                "units": DRIVE_SUMMARY_UNITS}



def _last(a) -> float:
    return 0.0 if a is None else float(a[-1])


def mu_needed(series: dict, mu: float) -> np.ndarray:
    """|F_T| / F_N (1) at the samples where the tyre sticks to the corner with F_N > 0 and sticking is
    consistent (|F_T| <= mu F_N): the samples of a switch still in the mode being left (a torque step
    taken in stick before the slip starts, an impact at c = 0 with F_N ~ 0) are left out, so every value
    is <= mu by construction (keys.MU_NEEDED_DOC)."""
    F_N, F_T = series["F_N"], np.abs(series["F_fric"])
    stick = (series["stick"] > 0) & (series["kappa"] > 0) & (F_N > 0) & (F_T <= mu * F_N)
    return F_T[stick] / F_N[stick]


# ----------------------------------------------------------------------------------------------
# simulation
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Release:
    """The tyre after it let go of the corner still compressed (c0 > 0 at t0): massless, it relaxes
    through its own damper, delta(t) = c0 exp(-(t - t0) k_c / k_d), and touches the corner again
    where the compression c catches up with delta.  Its elastic energy 1/2 k_c delta^2 is kept as
    ``stored`` and the rest counted as dissipated."""
    t0: float
    c0: float
    tau: float              # k_d / k_c, s

    def delta(self, t):
        t = np.asarray(t, dtype=float)
        if self.tau <= 0:
            return np.zeros_like(t)
        return self.c0 * np.exp(-np.maximum(t - self.t0, 0.0) / self.tau)

    def stored(self, t, k_c: float):
        return 0.5 * k_c * self.delta(t) ** 2

    def dissipated(self, t, k_c: float):
        return 0.5 * k_c * self.c0 ** 2 - self.stored(t, k_c)


def evaluate_rules(X, p, mode, T, c_tyre) -> dict:
    """free.rules() at every sample (columns of X; T and c_tyre per sample): the switching functions
    and what the switches lead to, as arrays."""
    n = X.shape[1]
    f = free.compiled("rules", n) if n > 1 else free.compiled("rules")
    out = f(X[:3], X[3:6], np.asarray(c_tyre, float).reshape(1, -1), np.tile(np.array(p)[:, None], (1, n)),
            np.tile(np.array(mode, float)[:, None], (1, n)), np.asarray(T, float).reshape(1, -1), currents_of(X))
    r = dict(zip(f.name_out(), (np.array(v) for v in out)))
    shape = (len(free.MODE_NAMES), len(free.SWITCHES))
    r["next"] = r["next"].reshape(*shape, n, order="F") if n > 1 else r["next"].reshape(*shape, 1)
    return r


def _conditions(rules: dict, mode) -> dict:
    """Boolean arrays over the samples: which condition of free.CONDITIONS holds (free.rules: its
    switching function > 0; a switch only where it also changes the mode)."""
    g = rules["g"]
    m = np.array(mode, float)[:, None]
    out = {}
    for i, kind in enumerate(free.CONDITIONS):
        holds = g[i] > 0
        if kind in free.SWITCHES:
            holds = holds & np.any(rules["next"][:, i, :] != m, axis=0)
        out[kind] = holds
    return out


def _switch(kind: str, rules1: dict):
    """The mode and the tyre's own compression after a switch of the given kind (free.rules at the
    switch's state: one sample)."""
    i = free.SWITCHES.index(kind)
    return [float(v) for v in rules1["next"][:, i, 0]], float(np.ravel(rules1["c_tyre_next"])[i])


def _c_tyre(release, t):
    """The relaxing tyre's own compression at times t (0 while none relaxes)."""
    return np.zeros(np.size(t)) if release is None else np.atleast_1d(release.delta(t))


def describe_invalid(params: CartParams, h: float, c: float, t: float) -> str:
    """How an invalid run is reported: the tyre compression c (m) reached min(h, r) at time t (s)."""
    return describe_violation(params, h, "compressed", t, c, math.nan)


EVENT_NAMES = {("ground", 0): "lift-off", ("ground", 1): "touch-down", ("corner", 0): "corner released",
               ("corner", 1): "corner contact"}


def events_between(t: float, old: tuple, new: tuple) -> list[dict]:
    """The event names of a mode change old -> new (free.MODE_NAMES), for every engine: the contacts
    (EVENT_NAMES), the corner's stick/slip ("stick", "slip +", "slip -"), the floor's ("floor stick",
    "floor slip +", "floor slip -": a floor without friction has none) and the other axle's ("axle held",
    "axle rolls +", "axle rolls -": only with rolling resistance)."""
    ev = []
    if new[0] != old[0]:
        ev.append({"t": t, "kind": EVENT_NAMES[("ground", int(new[0]))]})
    if new[1] != old[1]:
        ev.append({"t": t, "kind": EVENT_NAMES[("corner", int(new[1]))]})
    if new[1] and (new[2] != old[2] or new[3] != old[3] or new[1] != old[1]):
        ev.append({"t": t, "kind": "stick" if new[2] else f"slip {'+' if new[3] > 0 else '-'}"})
    if len(new) > 4 and new[0] and (new[4] != old[4] or new[5] != old[5]):
        ev.append({"t": t, "kind": "floor stick" if new[4] else f"floor slip {'+' if new[5] > 0 else '-'}"})
    if len(new) > 6 and (new[6] != old[6] or new[7] != old[7]) and (new[6] or new[7]):
        ev.append({"t": t, "kind": "axle held" if new[6] else f"axle rolls {'+' if new[7] > 0 else '-'}"})
    return ev


class FreeCase(HybridCase):
    """One run of the free-wheel model: mode free.MODE_NAMES; free.rules gives the
    conditions, the mode each switch leads to and the relaxing tyre's reset; the monitors (while the
    torque is constant, on a window without a switch): thrown back, and at rest next to a stable
    equilibrium.  The one piece of state besides the mode is the tyre relaxing off the corner
    (``Release``), which the corner switches set and clear."""
    ends = free.ENDS
    switches = free.SWITCHES
    n_quad = N_QUAD              # QUADS: work, dissipation, slip distances and times, floor and axle heat
    schedule = Schedule(first=WINDOW_FIRST, window=WINDOW)

    def __init__(self, params: CartParams, h: float, opts: FreeOptions, T0: float, integ: Integrator,
                 max_events: int = 400):
        self.params, self.h, self.opts, self.integ, self.max_events = params, h, opts, integ, max_events
        self.p = free_vector(params, h, opts)
        self.x0, self.mode0 = start_state(params, h, opts, T0)
        if opts.inductive:                       # the currents follow the mechanical states
            self.x0 = np.r_[self.x0, start_currents(self.x0, self.p, T0)]
        self.release: Release | None = None
        self.D_release = 0.0      # J: tyre energy dissipated off the corner by completed releases
        self._accel = free.compiled("accel")

    def start(self):
        return self.x0.copy(), list(self.mode0)

    def accel(self, x, mode, T):
        return np.array(self._accel(x[:3], x[3:N_Q], self.p, mode, T, currents_of(x))).ravel()

    def rules(self, t, X, mode, T):
        return evaluate_rules(X, self.p, mode, T, _c_tyre(self.release, t))

    def conditions(self, rules, mode):
        return _conditions(rules, mode)

    def end(self, kind, t, x, mode, T):
        if kind == "top":
            return "climbed", "top", ""
        return "invalid", "invalid", describe_invalid(self.params, self.h, _monitor1(x[:3], x[3:N_Q], self.p, mode, T)["c"], t)

    def switch(self, kind, t, x, mode, T):
        new, c_after = _switch(kind, evaluate_rules(x[:, None], self.p, mode, [T], _c_tyre(self.release, t)))
        if kind == "corner" and new[1]:            # contact again: the relaxing tyre meets the corner
            if self.release is not None:
                self.D_release += float(self.release.dissipated(t, self.params.k_c))
            self.release = None
        elif kind == "corner":                      # let go: the tyre relaxes from its compression
            self.release = Release(t0=t, c0=c_after, tau=self.params.k_d / self.params.k_c)
        return new, events_between(float(t), tuple(mode), tuple(new))

    def monitor(self, w, lo, upto, T):
        if upto < w.t.size:                          # decided on whole windows without a switch only
            return None
        r = w.rules
        if r["thrown"].ravel()[-1] > 0:
            return Monitor(w.t.size - 1, "thrown back")
        if np.max(r["speed"]) < V_REST and r["rest_stable"].ravel()[-1] > 0:
            return Monitor(w.t.size - 1, "at rest")
        return None

    def extras(self, t):
        rel = self.release
        return {"D_release": self.D_release + (rel.dissipated(t, self.params.k_c) if rel is not None else 0.0),
                "E_tyre": rel.stored(t, self.params.k_c) if rel is not None else np.zeros(np.size(t))}


def simulate_free(params: CartParams, h: float, torque_input: TorqueInput, options: FreeOptions = FreeOptions(), *,
                  t_max: float | None = None, rtol: float = RTOL, atol: float = ATOL, max_events: int = 400) -> FreeResult:
    """Simulate the free-wheel cart (``engine.run`` with ``FreeCase``; the module docstring lists the
    events and verdicts)."""
    tin = torque_input
    if tin.kind == "callable":
        raise InputError("the free-wheel model takes step and ramp torque inputs")
    h = check_case(params, h, tin, options)
    integ = _integrator(rtol, atol, floor=options.ground_friction > 0 or options.rolling_resistance > 0,
                        motor=options.motor is not None, currents=options.inductive)
    case = FreeCase(params, h, options, tin.T0, integ, max_events)
    out = engine.run(case, tin, tin.horizon(t_max))
    d = out.data
    q = dict(zip(QUADS, d["q"]))
    stats = {**out.stats, "rtol": rtol, "atol": atol}
    return FreeResult(verdict=out.verdict, params=params, h=h, torque_input=tin, options=options, events=out.events,
                      t=d["t"], x=d["x"], mode=d["mode"], work_in=q["W"], dissipated=q["D"] + d["D_release"],
                      slip_distance=q["SD"], slip_time=q["ST"], torque=d["T"], floor_slip_distance=q["FSD"],
                      floor_dissipated=q["FD"], rolling_dissipated=q["RD"], tyre_energy=d["E_tyre"],
                      drive_energies={k: q[k] for k in QUADS[7:]} if options.motor is not None else None,
                      stats=stats, invalid_reason=out.invalid_reason)


# ----------------------------------------------------------------------------------------------
# rigid statics for any climbing wheel and drive
# ----------------------------------------------------------------------------------------------
def rigid_static_free(params: CartParams, h: float, options: FreeOptions = FreeOptions(), n: int = 401) -> dict:
    """Rigid-wheel static torque (N m) by virtual work, T d(drive) = m g d y_B, with the wheel rolling
    on the corner: at the base of the step and its peak along the climb (per driven axle)."""
    h = check_step_height(params, h)
    th0 = theta_init_rigid(params.r, h)
    th = np.linspace(th0, HALF_PI, n)
    f = free.functions()["static_rigid"].map(n)
    T, al = (np.array(a).ravel() for a in f(th[None, :], np.array(free_vector(params, h, options))))
    i = int(np.argmax(T))
    return {"torque": float(T[0]), "torque_peak": float(T[i]), "theta_peak_deg": math.degrees(th[i]),
            "theta_init_deg": math.degrees(th0), "step_height": h, **options.to_dict(),
            "curve": {"th": th, "T": T, "al": al}}


# ----------------------------------------------------------------------------------------------
# thresholds
# ----------------------------------------------------------------------------------------------


def min_torque_free(params: CartParams, h: float, options: FreeOptions = FreeOptions(), kind: str = "step",
                    rate: float | None = None, tol: float = 1e-3, simulate=None, resolution: float | None = 0.01,
                    **sim_kw) -> dict:
    """Climbing thresholds (N m per driven axle) of the free-wheel cart, by ``thresholds.threshold_scan``.

    With slip the verdict need not be monotone in the torque, so the torques between the lower end (the
    preload T0 for a standing start, 0 for an approach) and 1.05 times the rigid static peak are scanned
    every ``resolution`` N m before the edges are bisected to ``tol``: ``torque`` is the lowest torque
    seen to climb, ``all_above`` the torque above which every scanned torque climbs, ``windows`` the
    climbing stretches below it.  A run that stays undecided (with slip the wheel can keep stick-slipping
    against the corner, neither climbing nor coming to rest) counts as not climbing and its torque is
    listed in ``undecided``: every bracket's lower end then reads "does not climb".  With a motor the
    search takes the torque input and the current algebraic (``inductance`` False, as every threshold
    search of the paper's model).  ``simulate`` (default ``simulate_free``) runs one climb: another toolchain's, e.g. the FMU's."""
    from .thresholds import threshold_result, threshold_scan, verdict_of, make_input
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"tolerance must be > 0 N m, got {tol!r}")
    if options.voltage_input:
        raise InputError("a threshold search varies the wheel torque command: it takes the torque input, not a "
                         "voltage input")
    # the current algebraic in every threshold search, as in the paper's model (drive.Drive.barrier_torque)
    options = dataclasses.replace(options, inductance=False)
    n = 0

    def make(T):
        if options.approach_speed > 0:
            return approach_input(params, kind, T, rate)
        return make_input(params, kind, T, rate)

    def run(T, **extra):
        nonlocal n
        n += 1
        return (simulate or simulate_free)(params, h, make(T), options, **{**sim_kw, **extra})

    undecided: list[float] = []
    climbs = verdict_of(run, undecided)
    lo = 0.0 if options.approach_speed > 0 else params.T0
    v0 = climbs(lo)
    if v0 is None:
        raise DomainError(f"at T = {lo:.6g} N m the run leaves the model's domain, so no threshold is given")
    if v0:
        if options.approach_speed > 0:
            return {"torque": 0.0, "bracket": [0.0, 0.0], "simulations": n, "input": kind, "rate": rate,
                    "step_height": h, "tol": tol, **options.to_dict(), "note": "climbs without torque (momentum)"}
        raise SimulationError(f"the cart climbs already under the preload T0 = {lo} N m")
    scan = threshold_scan(climbs, lo, 1.05 * rigid_static_free(params, h, options, n=101)["torque_peak"],
                          resolution=resolution, tol=tol)
    return {**threshold_result(scan), "simulations": n, "input": kind, "rate": rate, "step_height": h,
            "undecided": sorted(set(undecided)), **options.to_dict()}


FREE_SERIES_UNITS = {
    "t": "s", "x": "m", "y": "m", "phi": "rad", "th": "rad", "c": "m", "al": "rad", "d": "m", "xB": "m", "yB": "m",
    "x_o": "m", "F_N": "N", "F_fric": "N", "F_ground": "N", "v_s": "m/s", "gamma": "1", "kappa": "1", "stick": "1",
    "s": "1", "floor_stick": "1", "s_g": "1", "axle_held": "1", "s_o": "1", "N_o": "N", "F_roll": "N", "E_roll": "J",
    "kinetic": "J", "U_corner": "J", "U_ground": "J", "U_gravity": "J", "W_torque": "J",
    "E_dissipated": "J", "E_tyre": "J", "slip_distance": "m", "slip_time": "s", "torque": "N m",
    "v_g": "m/s", "F_floor": "N", "N_g": "N", "floor_slip_distance": "m", "E_floor": "J",
    # the drive train (0 without a motor; _c the climbing wheel's drive, _o the other axle's)
    "i_c": "A", "i_o": "A", "w_m_c": "rad/s", "w_m_o": "rad/s", "T_w_c": "N m", "T_w_o": "N m", "sat_drive": "1",
    "P_el_drive": "W", "P_cu_drive": "W", "P_gear_drive": "W", "P_fric_drive": "W", "v_c": "V", "v_o": "V",
    "E_magnetic": "J",
}
