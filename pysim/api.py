"""One-call entry points: the functions ``import pysim`` gives.  SI units throughout.

    >>> import pysim
    >>> cart = pysim.WILHELM2007                                  # the paper's cart (Table I)
    >>> pysim.static_torque(cart, 0.016).torque                   # N m, rigid wheel
    4.655...
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path


from . import backends as _backends
from .climb import params as _params
from .climb import statics as _statics
from .climb import freesim as _freesim
from .climb import thresholds as _thresholds
from .climb.backend import Backend
from .climb.freesim import FreeOptions, FreeResult
from .climb.params import WILHELM2007, CartParams
from .climb.result import ClimbResult
from .core.errors import InputError
from .wmr import estimators as _estimators
from .wmr import evaluate as _evaluate
from .wmr import kinematics as _kinematics
from .wmr import logs as _logs
from .wmr import robot as _robot
from .wmr.estimators import Geometry
from .wmr.evaluate import PathError
from .wmr.logs import Log
from .wmr.robot import Robot

__all__ = ["WILHELM2007", "CartParams", "ClimbResult", "StaticTorque", "Threshold", "Mobility", "Robot",
           "Geometry", "Log", "PathError", "ESTIMATORS", "load_cart", "static_torque", "climb", "min_torque",
           "FreeOptions", "FreeResult", "climb_free", "min_torque_free", "load_robot", "mobility", "read_log", "read_bag", "estimate"]

ESTIMATORS = ("wls", "ls", "kf1", "kf2", "dm")


class _Record:
    """A typed result that also reads as a plain dict (``to_dict``), e.g. for JSON."""

    def to_dict(self) -> dict:
        """The fields as a plain dict."""
        return asdict(self)


@dataclass(frozen=True)
class StaticTorque(_Record):
    """Rigid-wheel static torque at a step (virtual work on the rigid geometry).

    torque: N m, at the base of the step (where it is largest for the paper's cart);
    torque_peak: N m, the largest along the climb, at theta_peak_deg (deg);
    theta_init_deg: deg, contact angle at the base; torque_nd: torque / (m g b), dimensionless;
    step_height: m; h_over_r, b_over_r: dimensionless."""
    torque: float
    torque_peak: float
    theta_peak_deg: float
    theta_init_deg: float
    cos_theta_init: float
    torque_nd: float
    step_height: float
    h_over_r: float
    b_over_r: float


@dataclass(frozen=True)
class Threshold(_Record):
    """The smallest drive torque that climbs, found by bisection between simulated runs.

    torque: N m, the smallest torque seen to climb; bracket: [fails, climbs] in N m, narrower than
    tol (N m); simulations: runs used; input: "step" or "ramp"; rate: N m/s for a ramp (else
    None); step_height: m; backend: the backend's name; all_above: N m, the torque above which every
    scanned torque climbs, with all_above_bracket [fails, climbs] (None where the highest scanned
    torque fails); windows: the climbing stretches below it ({"from": [fails, climbs], "to": [climbs,
    fails]}, N m); scan_resolution: N m between scanned torques (None: no scan, a monotone verdict
    trusted)."""
    torque: float
    bracket: tuple[float, float]
    simulations: int
    input: str
    rate: float | None
    step_height: float
    tol: float
    backend: str
    all_above: float | None = None
    all_above_bracket: tuple[float, float] | None = None
    windows: tuple = ()
    scan_resolution: float | None = None


def _threshold(res: dict, backend: str) -> Threshold:
    ab = res.get("all_above_bracket")
    return Threshold(torque=res["torque"], bracket=tuple(res["bracket"]), simulations=res["simulations"],
                     input=res["input"], rate=res["rate"], step_height=res["step_height"], tol=res["tol"],
                     backend=backend, all_above=res.get("all_above"), all_above_bracket=None if ab is None else tuple(ab),
                     windows=tuple(res.get("windows", ())), scan_resolution=res.get("scan_resolution"))


@dataclass(frozen=True)
class Mobility(_Record):
    """Kinematic structure of a wheeled robot (Gracia & Tornero 2007, Sec. 2).

    k: number of velocities (body vx, vy, omega and the wheel rates); rank: rank of the compound
    matrix A; mobility: k - rank, the degrees of freedom of motion; assignable: for the actuated,
    sensed and body velocity sets, whether assigning them determines the motion; singular: True
    if this configuration is singular for one of these sets (listed in singular_sets)."""
    robot: str
    k: int
    rank: int
    mobility: int
    velocities: list
    assignable: dict
    singular: bool
    singular_sets: list
    wheels: list


def load_cart(path: str | Path) -> CartParams:
    """A cart from a TOML file (a ``[step_climbing]`` table, flat keys, or a robot description);
    ``preset = "wilhelm2007"`` fills the missing values from the paper's cart."""
    return _params.load_toml(path)


def static_torque(cart: CartParams, h: float) -> StaticTorque:
    """Rigid static torque (N m) to hold the cart at a step of height ``h`` (m)."""
    return StaticTorque(**_statics.rigid_static(cart, h))


def climb(cart: CartParams, h: float, torque: float, input: str = "step", *, rate: float | None = None,
          backend: str | Backend = "casadi", t_max: float | None = None) -> ClimbResult:
    """Simulate one climb of a step of height ``h`` (m) from the preload equilibrium.

    ``input="step"``: the torque jumps from the preload T0 to ``torque`` (N m) at the cart's
    t_step (s); ``input="ramp"``: it rises at ``rate`` (N m/s) and is capped at ``torque``.
    ``t_max`` (s) ends an undecided run (default: constant torque + 10 s).  The result's
    ``verdict`` is "climbed", "failed" or "undecided"; its ``events`` give lift-off, touch-down
    and top times (s); ``series()`` gives every quantity over time with units."""
    tin = _thresholds.make_input(cart, input, torque, rate)
    return _backends.get(backend).simulate(cart, h, tin, t_max=t_max)


def min_torque(cart: CartParams, h: float, input: str = "step", *, rate: float | None = None,
               tol: float = _thresholds.DEFAULT_TOL, backend: str | Backend = _backends.THRESHOLD_DEFAULT,
               resolution: float | None = None) -> Threshold:
    """The smallest torque (N m, to ``tol`` N m) that climbs a step of height ``h`` (m) with a
    step input (or a ramp at ``rate`` N m/s), by bisection between simulated verdicts (default
    backend: native, one compiled call per simulation); ``resolution`` (N m) scans the torques first
    (``thresholds.threshold_scan``; None trusts the no-slip model's verdict to be monotone)."""
    b = _backends.get(backend)
    res = _thresholds.min_torque(cart, h, input, rate, tol=tol, backend=b, resolution=resolution)
    return _threshold(res, b.name)


def _motor(motor):
    """A drive.Motor from a Motor, a motor file or a shipped motor's name (None: the ideal source)."""
    from .climb.drive import Motor, load_motor
    return motor if motor is None or isinstance(motor, Motor) else load_motor(motor)


def climb_free(cart: CartParams, h: float, torque: float, input: str = "step", *, rate: float | None = None,
               corner_friction: float = _freesim.MU_NO_SLIP, approach_speed: float = 0.0, wheel: str = "front",
               drive: str = "front", ground_friction: float = 0.0, rolling_resistance: float = 0.0,
               motor=None, inductance: bool = True, t_max: float | None = None,
               backend: str = _backends.DEFAULT) -> FreeResult:
    """One climb with the free-wheel model (docs/free_model.md): Coulomb friction at the corner
    (``corner_friction``, 1), a corner the tyre may leave and hit again, an approach at
    ``approach_speed`` (m/s; the torque input then starts at the impact), the ``wheel`` that meets the
    step (front or rear) and the driven axles (``drive``: front, rear or all), Coulomb friction with
    stick/slip at the floor under the climbing wheel (``ground_friction``, 1; 0: frictionless) and
    rolling resistance at the other axle (``rolling_resistance``, 1; 0: none), on ``backend`` (one of
    ``backends.FREE_BACKENDS``).  The result has the verdict, events, ``series()`` and ``summary()``
    with the slip distance (m) and time (s), the floor's slip (m) and heat (J).  ``motor`` (a
    ``drive.Motor``, or a motor file / shipped name as ``drive.load_motor`` takes it) puts a DC motor,
    gearbox and driver on each driven axle (``torque`` is then the driver's command at the wheel; the
    summary's ``drive`` block has its peaks, energies and losses), its current a state with the motor's
    inductance (``inductance`` False: algebraic); ``input="voltage"`` with a motor: ``torque`` is then
    the motor voltage V (V), a step from the voltage that holds the preload at standstill (or with
    ``rate``, V/s, a ramp); None: the ideal torque source."""
    voltage = input == "voltage"
    opts = FreeOptions(mu=corner_friction, wheel=wheel, drive=drive, approach_speed=approach_speed,
                       ground_friction=ground_friction, rolling_resistance=rolling_resistance, motor=_motor(motor),
                       drive_input="voltage" if voltage else "torque", inductance=inductance)
    if voltage:
        from .climb.drive import voltage_input
        tin = voltage_input(opts.motor, cart.T0, torque, 0.0 if approach_speed > 0 else cart.t_step, rate)
    else:
        tin = (_freesim.approach_input(cart, input, torque, rate) if approach_speed > 0
               else _thresholds.make_input(cart, input, torque, rate))
    return _backends.simulate("free", cart, h, tin, backend, options=opts, t_max=t_max)


def min_torque_free(cart: CartParams, h: float, input: str = "step", *, rate: float | None = None,
                    corner_friction: float = _freesim.MU_NO_SLIP, approach_speed: float = 0.0, wheel: str = "front",
                    drive: str = "front", ground_friction: float = 0.0, rolling_resistance: float = 0.0,
                    motor=None, tol: float = _thresholds.DEFAULT_TOL, resolution: float | None = 0.01,
                    backend: str = _backends.FREE_THRESHOLD_DEFAULT) -> Threshold:
    """The lowest torque (N m per driven axle, to ``tol``) seen to climb with the free-wheel model
    (options as ``climb_free``; searched on ``backend``, native by default), after a scan every
    ``resolution`` N m: with slip the verdict need not be monotone, see ``Threshold.all_above`` and
    ``Threshold.windows``; ``motor`` as in ``climb_free``: the threshold is then the driver's command)."""
    opts = FreeOptions(mu=corner_friction, wheel=wheel, drive=drive, approach_speed=approach_speed,
                       ground_friction=ground_friction, rolling_resistance=rolling_resistance, motor=_motor(motor))
    res = _freesim.min_torque_free(cart, h, opts, input, rate, tol=tol, resolution=resolution,
                                   simulate=_backends.free_simulator(backend))
    return _threshold(res, f"{backend} (free-wheel model)")


def load_robot(path: str | Path) -> Robot:
    """A wheeled robot from a TOML description (body and wheels: fixed, orientable, castor,
    Swedish); lengths in m, angles in degrees in the file."""
    return _robot.load(path)


def mobility(robot: Robot, steering_deg: dict[str, float] | None = None) -> Mobility:
    """Rank of the kinematic matrix, mobility and assignability of a robot, optionally with the
    steering angles (deg) of its orientable and castor wheels set first."""
    if steering_deg:
        robot = robot.with_steering({k: math.radians(v) for k, v in steering_deg.items()})
    return Mobility(**_kinematics.mobility_report(robot))


def read_log(path: str | Path) -> Log:
    """A forklift sensor log (CSV: t [s], phi1_dot, phi2_dot [rad/s], beta3 [rad], optionally the
    true pose x, y [m], theta [rad])."""
    return _logs.read(path)


def read_bag(path: str | Path, robot: str | Path | None = None, *, record_time: bool = False) -> Log:
    """A forklift sensor log from a ROS bag (ROS 2 sqlite3 or MCAP, or ROS 1): JointState wheel
    rates and steering angle, and the ground truth if the bag has one, on the encoder stamps (t in
    s from the first one), in this project's frame and sign conventions; joints, topics and signs
    from the robot file's ``[ros]`` table (default: the example forklift's).  ``record_time``: time
    the messages by the bag's record time instead of their header stamps."""
    from .wmr import forklift, rosbag
    cfg = rosbag.load_config(robot or forklift.DEFAULT_FILE)
    return rosbag.read_bag(path, cfg, record_time=record_time).log


def estimate(log: Log, model: str = "wls", geometry: Geometry | None = None, params: dict | None = None,
             net_rotation: float | None = None) -> PathError:
    """Estimate the forklift's path from a sensor log with one of ESTIMATORS: "wls" (weighted LS
    slip model), "ls", "kf1", "kf2" (Kalman filters) or "dm" (differential-drive odometry).

    ``geometry``: l12, l3, r in m (default: the example forklift); ``net_rotation`` (rad): the
    known rotation of the closed path (default: the nearest whole turn).  The result has the
    poses (x, y in m, theta in rad), the final pose, the distance (m) and angle (rad) travelled and
    the error index J (dimensionless; J_true against the true end pose when the log has truth)."""
    if model not in ESTIMATORS:
        raise InputError(f"unknown estimator {model!r} ({', '.join(ESTIMATORS)})")
    if geometry is None:
        from .wmr import forklift
        geometry = _estimators.geometry_from_forklift(forklift.load())
    return _evaluate.estimate(log, model, geometry, params, net_rotation)
