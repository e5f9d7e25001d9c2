"""Command line: ``pysim COMMAND ...`` (or ``python -m pysim``; ``--help`` on any command).

Every command prints one JSON object with ``--json``.  Bad input: one line on stderr, exit 2.
A simulation or solver that does not converge: one line on stderr, exit 3, and no verdict.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

from .. import backends
from ..climb import keys
from ..core.errors import InputError, SimulationError
from ..core.fileio import check_distinct, check_output_dir, check_output_file
from ..core.jsonutil import jsonable
from ..core.version import __version__
from ..fmi import MODEL_NAMES as FMU_MODEL_NAMES

__all__ = ["build_parser", "main", "emit", "write_csv_atomic", "COMMANDS"]


EXIT_STATUSES = ("exit status: 0 success; 1 a check found a problem (modelica check, fmu validate); 2 bad input or "
                 "a case outside the model's domain (one line on stderr, no output file); 3 a simulation or solver "
                 "did not converge (no verdict); 130 interrupted; 141 the reader of the output went away (a closed pipe)")


SCAN_RESOLUTION = 0.01     # N m: min-torque's default scan where the verdict need not be monotone


class _Help(argparse.HelpFormatter):
    """Shows each option's default unless its help already states it."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or action.default in (None, False, [], argparse.SUPPRESS) or not action.option_strings:
            return text
        return text + " (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    # '-1e6' or '-.5e-3' is a negative number, not an option (argparse's own pattern misses exponents)
    _negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^-(inf|infinity|nan)$", re.I)

    def __init__(self, *args, **kw):
        kw.setdefault("formatter_class", _Help)
        kw.setdefault("epilog", EXIT_STATUSES)
        super().__init__(*args, **kw)
        self._negative_number_matcher = _Parser._negative_number_matcher

    def error(self, message):          # one line, exit 2 (argparse prints usage + message)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if not 0 <= value < 2 ** 32:
        raise argparse.ArgumentTypeError(f"a seed must be from 0 to 2**32 - 1, got {value}")
    return value


def _address(text: str) -> str:
    from ..studies.parallel import check_address
    try:
        return check_address(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _common(p: argparse.ArgumentParser, height: bool = True):
    p.add_argument("--robot", metavar="FILE.toml", help="cart parameters (default: the wilhelm2007 preset)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override one parameter (SI units; repeatable), e.g. --param k_v=8e4 --param K=500")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    if height:
        p.add_argument("--step-height", type=_finite_float, required=True, metavar="H",
                       help="step height h in metres (0 < h < r)")


def _backend_arg(p: argparse.ArgumentParser, default: str):
    p.add_argument("--backend", choices=backends.names(), default=default,
                   help="; ".join(f"{b.name}: {b.summary}" for b in backends.BACKENDS.values())
                        + f" (default {default})")


def _input_args(p: argparse.ArgumentParser, default_backend: str = backends.DEFAULT, voltage: bool = False):
    p.add_argument("--input", choices=["step", "ramp"] + (["voltage"] if voltage else []), default="step",
                   help="torque input: step from T0 at t_step, or capped ramp from T0 at t_step (default step)"
                        + ("; voltage: the motor's voltage (--motor, --voltage; a ramp with --rate in V/s)" if voltage else ""))
    p.add_argument("--rate", type=_finite_float, default=None, metavar="R",
                   help="ramp rate in N m/s (required for --input ramp)")
    _backend_arg(p, default_backend)


SWEEP_QUANTITIES = "static,quasi_static,step,ramp"


def _beyond_args(p, dynamic: bool = True, whole: bool = True, study: bool = False):
    """Options of the free-wheel model (docs/free_model.md); with none of them a run is the paper's model
    (``study``: also the threshold scan of the sweep, uncertainty and design studies)."""
    g = p.add_argument_group("beyond the paper (free-wheel model, docs/free_model.md; any of these off its default selects it)")
    g.add_argument("--wheel", choices=["front", "rear"], default="front",
                   help="the wheel that meets the step: front, or rear with the front wheel on the upper level")
    g.add_argument("--drive", choices=["front", "rear", "all"], default="front",
                   help="the driven axle(s), the same torque on each: a non-driven climbing wheel is pushed by the other axle")
    if dynamic:
        g.add_argument("--corner-friction", type=_finite_float, default=None, metavar="MU",
                       help="Coulomb friction coefficient at the corner: the wheel may slip (default: no slip). "
                            "JSON of climb: " + keys.MU_NEEDED_DOC + "; " + keys.ENERGY_BALANCE_DOC
                            + "; the other keys' units under 'units'")
        g.add_argument("--ground-friction", type=_finite_float, default=0.0, metavar="MU",
                       help="Coulomb friction coefficient (1, >= 0) of the floor under the climbing wheel, with "
                            "stick/slip (default 0: the paper's frictionless floor); a standing start then needs "
                            "floor and corner together to hold the cart. JSON of climb: floor_slip_distance (m), "
                            "floor_dissipation (J, part of the dissipated energy)")
        g.add_argument("--rolling-resistance", type=_finite_float, default=0.0, metavar="C_RR",
                       help="rolling resistance coefficient (1, 0 to 1: force over the axle's vertical load) of the "
                            "other axle, against its rolling and holding it at rest (default 0: none). JSON of climb: "
                            "rolling_dissipation (J, part of the dissipated energy)")
        g.add_argument("--approach-speed", type=_finite_float, default=0.0, metavar="V",
                       help="roll towards the step at V m/s; the tyre meets the corner at t = 0 and the torque "
                            "input starts there (default 0: standing start against the corner)")
        if whole:
            g.add_argument("--whole", action="store_true",
                           help="the whole cart: the front wheel's climb, then the rear wheel's (the harder decides)")
    if study:
        g.add_argument("--scan", type=_finite_float, default=0.01, metavar="DT",
                       help="free-wheel model: its threshold searches scan the torque every DT N m before they bisect "
                            "(the verdict need not be monotone with slip; default 0.01). The free model's runs go to "
                            "the free model's backend (--backend: native by default, or casadi, fmu-cs, fmu-me)")


def _free_given(args) -> bool:
    """True when a free-wheel option is given (the free-wheel model runs, else the paper's)."""
    return not (getattr(args, "corner_friction", None) is None and not getattr(args, "approach_speed", 0.0)
                and not getattr(args, "ground_friction", 0.0) and not getattr(args, "rolling_resistance", 0.0)
                and getattr(args, "wheel", "front") == "front" and getattr(args, "drive", "front") == "front"
                and not getattr(args, "whole", False))


def _free_options(args, drive=None):
    """FreeOptions when a free-wheel option is given, else None (the paper's model); ``drive`` (of
    --motor, ``_drive``) puts its motor on every driven axle."""
    from ..climb.freesim import MU_NO_SLIP, FreeOptions
    if not _free_given(args):
        return None
    mu = getattr(args, "corner_friction", None)
    return FreeOptions(mu=MU_NO_SLIP if mu is None else mu, wheel=args.wheel, drive=args.drive,
                       approach_speed=getattr(args, "approach_speed", 0.0),
                       ground_friction=getattr(args, "ground_friction", 0.0),
                       rolling_resistance=getattr(args, "rolling_resistance", 0.0),
                       **({} if drive is None else dict(motor=drive.motor, drive_input=drive.input,
                                                        inductance=drive.inductance)))


def _free_backend(args):
    """The free-wheel model's simulate function of the chosen backend (--backend; its default: casadi for
    a climb, native for a threshold)."""
    return backends.free_simulator(args.backend)


def _drive_args(p, voltage: bool = False):
    """A real drive instead of the ideal torque source (pysim.climb.drive; the paper's model on the backends of
    backends.DRIVE_BACKENDS, modelica with a step command)."""
    g = p.add_argument_group("drive (a DC motor, gearbox and current-controlled driver instead of the ideal torque "
                             f"source; the paper's model, on the {', '.join(backends.DRIVE_BACKENDS)} backends "
                             "(modelica with a step command); without --motor nothing changes)")
    g.add_argument("--motor", metavar="FILE.toml",
                   help="motor + gearbox + driver file (schema in pysim.climb.drive, examples/motors/*.toml; a "
                        "shipped example by name, e.g. maxon_353297); the torque input becomes the driver's wheel "
                        "torque command, delivered only inside the motor's torque-speed envelope. JSON 'drive': "
                        "peak_current (A), peak_motor_speed (rad/s), electrical_energy, copper_loss, gear_loss, "
                        "friction_loss (J), saturated (bool: a current or voltage limit was active), time_saturated (s), "
                        "input (torque or voltage), inductance (bool: the current a state) "
                        "(the energies null on modelica with --input voltage: its cart integrates none). "
                        "With the free-wheel options (any backend of the free model) one such drive on each driven "
                        "axle, the same input (torque command or voltage) to each")
    g.add_argument("--gear-ratio", type=_finite_float, default=None, metavar="N",
                   help="gear ratio N = motor speed / wheel speed (overrides the motor file)")
    g.add_argument("--supply-voltage", type=_finite_float, default=None, metavar="V",
                   help="driver supply voltage in V (overrides the motor file)")
    g.add_argument("--current-limit", type=_finite_float, default=None, metavar="A",
                   help="driver current limit in A (overrides the motor file)")
    g.add_argument("--neglect-inductance", action="store_true",
                   help="take the current as algebraic (L = 0); threshold searches always do (the failure proof "
                        "needs it; L/R is below a millisecond for the examples)")
    if voltage:
        g.add_argument("--voltage", type=_finite_float, default=None, metavar="V",
                       help="with --input voltage: the motor voltage in V after t_step (a step from the voltage that "
                            "holds the preload T0 at standstill, or a ramp at --rate V/s), clipped to the supply")


def _drive(args, threshold: bool = False):
    """The Drive of --motor (None without it); refuses the options that need --motor or do not go with it."""
    given = [o for o, v in (("--gear-ratio", args.gear_ratio), ("--supply-voltage", args.supply_voltage),
                            ("--current-limit", args.current_limit)) if v is not None]
    voltage = getattr(args, "input", None) == "voltage"
    if args.motor is None:
        if given or args.neglect_inductance or voltage:
            raise InputError(f"{(given or ['--neglect-inductance' if args.neglect_inductance else '--input voltage'])[0]} "
                             "needs --motor FILE.toml (a motor, gearbox and driver)")
        return None
    from ..climb.drive import Drive, load_motor
    motor = load_motor(args.motor).with_overrides(args.gear_ratio, args.supply_voltage, args.current_limit)
    return Drive(motor, input="voltage" if voltage else "torque",
                 inductance=not (args.neglect_inductance or threshold))


def _voltage_input(P, motor, args, t_on: float):
    """--input voltage: a step at t_on (s) from the voltage that holds the preload T0 at standstill to
    --voltage V, or a ramp from it at --rate V/s, capped at --voltage."""
    from ..climb.drive import voltage_input
    return voltage_input(motor, P.T0, args.voltage, t_on, args.rate)


def _drive_backend(args, drive, ramps: bool = False):
    """The backend of a run with a drive: the chosen one (--backend) driven, refused where it has only the
    ideal torque source (backends.DRIVE_BACKENDS); ``ramps``: the runs include ramp inputs, which the
    Modelica driven carts do not take (refused before any work)."""
    if drive is None:
        return backends.get(args.backend)
    be = backends.with_drive(drive, args.backend)
    if ramps and be.name.startswith("modelica+"):
        raise InputError("the modelica backend's driven cart takes a step command, not a ramp: leave the ramp out "
                         "(--quantities without ramp) or run it on native or casadi")
    return be


def _drive_lines(summary: dict) -> list[str]:
    how = (f" ({summary['input']} input, current {'a state (inductance)' if summary['inductance'] else 'algebraic'})"
           if "input" in summary else "")
    peaks = (f"drive {summary['motor']}{how}: peak current {summary['peak_current']:.3g} A, peak motor speed "
             f"{summary['peak_motor_speed']:.4g} rad/s, ")
    if summary["electrical_energy"] is None:      # a backend that does not integrate the drive's energies
        return [peaks + ("saturated" if summary["saturated"] else "never saturated")
                + " (this backend does not integrate the drive's energies)"]
    return [peaks + f"electrical energy {summary['electrical_energy']:.4g} J "
            f"(copper {summary['copper_loss']:.3g} J, gear {summary['gear_loss']:.3g} J, friction "
            f"{summary['friction_loss']:.3g} J), " + (f"saturated for {summary['time_saturated']:.3g} s"
                                                    if summary["saturated"] else "never saturated")]


def _parallel_args(p):
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", type=_address,
                   help="run on a dask.distributed cluster, e.g. tcp://host:8786 (every host needs the same pysim)")


def _steer_arg(p):
    p.add_argument("--steer", action="append", default=[], metavar="WHEEL=DEG",
                   help="steering angle of an orientable or castor wheel in degrees (repeatable)")


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"{what} expects NAME=VALUE, got {item!r}")
        key, _, val = item.partition("=")
        if key.strip() in out:
            raise InputError(f"{what} {key.strip()} given twice: give each one once")
        out[key.strip()] = val.strip()
    return out


def _number(text: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{what}: {text!r} is not a finite number")
    return v


def _robot(args):
    from ..wmr.robot import load
    robot = load(args.robot)
    steer = {k: math.radians(_number(v, f"--steer {k}")) for k, v in _pairs(args.steer, "--steer").items()}
    return robot.with_steering(steer) if steer else robot


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command (``pysim --help``)."""
    ap = _Parser(prog="pysim",
                 description="Wheel-ground interaction of wheeled mobile robots. Step climbing with an elastic "
                             "driven wheel (after Wilhelm et al. 2007): rigid statics, dynamic simulation "
                             "(CasADi/IDAS, Modelica/rumoca, FMUs), torque thresholds, sweeps. Kinematics with "
                             "slip and forklift slip odometry (after Gracia & Tornero 2007). SI units.",
                 epilog=EXIT_STATUSES)
    ap.add_argument("--version", action="version", version=f"pysim {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("static", help="rigid static torque to hold the cart at the base of the step")
    _common(p)
    _beyond_args(p, dynamic=False)
    _drive_args(p)

    p = sub.add_parser("climb", help="simulate one climb from the preload equilibrium")
    _common(p)
    p.add_argument("--torque", type=_finite_float, default=None, metavar="T",
                   help="final torque in N m: the step target, or the ramp cap (required, except with --input voltage)")
    _input_args(p, voltage=True)
    p.add_argument("--t-max", type=_finite_float, default=None, metavar="S",
                   help="give up (verdict undecided) at this time in s (default: constant torque + 10 s)")
    p.add_argument("--csv", metavar="FILE", help="write the time series (SI units) to a CSV file")
    p.add_argument("--animate", metavar="FILE.gif", help="write an animated GIF of the climb, drawn to scale")
    p.add_argument("--animate-speed", type=_finite_float, default=1.0, metavar="F",
                   help="playback speed of the GIF: 1 real time, 0.25 four times slower")
    _beyond_args(p)
    _drive_args(p, voltage=True)

    p = sub.add_parser("min-torque", help="minimum torque that climbs (bisection on a verified bracket)")
    _common(p)
    _input_args(p, backends.THRESHOLD_DEFAULT)
    p.add_argument("--tol", type=_finite_float, default=1e-3, metavar="DT", help="bracket width in N m (default 1e-3)")
    p.add_argument("--resolution", type=_finite_float, default=None, metavar="DT",
                   help="scan the torques from the preload to 1.05 x the rigid static peak every DT N m before "
                        "bisecting (with slip or an approach speed the verdict need not be monotone): JSON torque is "
                        "the lowest torque seen to climb, all_above the torque above which every scanned torque "
                        "climbs (each with its bracket [fails, climbs]), windows the climbing stretches below "
                        f"all_above; a window narrower than DT can be missed (default {SCAN_RESOLUTION:g} N m with "
                        "--corner-friction or --approach-speed, else no scan: the no-slip verdict is monotone)")
    _beyond_args(p)
    _drive_args(p)

    p = sub.add_parser("modelica", help="check the Modelica library with rumoca, or rewrite its reference trajectories")
    p.add_argument("action", choices=["check", "references", "list"],
                   help="check: compile every class, check balance, compare each example with its reference "
                        "CSV (exit 1 on a finding); references: re-simulate the examples and rewrite "
                        "Resources/Reference/WheelGround/Examples/<Example>/reference.csv; list: the library's classes")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("fmu", help="build the FMUs of the cart and the forklift plant (FMI 3.0 and 2.0, ME+CS) into fmu/build/")
    p.add_argument("action", choices=["build", "validate"],
                   help="build: generate, compile and pack the FMUs whose sources changed (fingerprint) or whose "
                        "file is missing or not a zip archive; validate: bring them up to date, then fmpy's "
                        "validator on each (exit 1 on a finding)")
    p.add_argument("--force", action="store_true", help="build: rebuild every FMU, up to date or not")
    p.add_argument("--model", action="append", metavar="NAME",
                   help="only this model's FMUs (both FMI versions; repeatable): " + ", ".join(FMU_MODEL_NAMES) +
                        " (default: every model; freecart takes most of a full build's compile time)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("cosim", help="closed-loop co-simulation: raise the torque until lift-off is seen, "
                                     "then hold; FMU (fmpy) and IDAS side by side")
    _common(p)
    p.add_argument("--rate", type=_finite_float, default=2.0, metavar="R", help="torque ramp in N m/s (default 2)")
    p.add_argument("--margin", type=_finite_float, default=0.1, metavar="F",
                   help="relative torque added when lift-off is seen (default 0.1)")
    p.add_argument("--dt", type=_finite_float, default=1e-3, metavar="S", help="communication step in s (default 1e-3)")
    p.add_argument("--t-end", type=_finite_float, default=8.0, metavar="S", help="stop time in s (default 8)")
    p.add_argument("--fmi", choices=["3", "2"], default="3", help="FMI version of the FMU (default 3)")

    p = sub.add_parser("mobility", help="wheeled mobile robot: rank of A, mobility, assignability, singularity")
    p.add_argument("--robot", required=True, metavar="FILE.toml", help="robot description (examples/robots/)")
    _steer_arg(p)
    p.add_argument("--set", dest="vel_set", action="append", default=[], metavar="V1,V2,...",
                   help="also test this velocity set for assignability (repeatable), e.g. right.phi,left.phi")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("kinematics", help="forward / inverse / mixed kinematics, exact or with slip (LS, WLS)")
    p.add_argument("--robot", required=True, metavar="FILE.toml", help="robot description (examples/robots/)")
    _steer_arg(p)
    p.add_argument("--given", action="append", default=[], metavar="NAME=VALUE", required=True,
                   help="an assigned velocity (repeatable): vx, vy (m/s), omega (rad/s), or WHEEL.phi, "
                        "WHEEL.beta_dot, WHEEL.phi_r (rad/s)")
    p.add_argument("--method", choices=["exact", "ls", "wls"], default="exact",
                   help="exact: no slip (the given set must determine the motion and be consistent); "
                        "ls: least squares (15); wls: weighted least squares (56) with --mu")
    p.add_argument("--mu", action="append", default=[], metavar="WHEEL=MUX,MUY",
                   help="WLS weights of a wheel, lateral and longitudinal (default 1,1)")
    p.add_argument("--heading", type=_finite_float, default=0.0, metavar="DEG",
                   help="robot heading in the global frame, for the global velocity (eqs. 4, 7)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("estimate", help="forklift odometry: estimate the path from a sensor log (CSV) or a ROS bag")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--log", metavar="FILE.csv", help="sensor log: t,phi1_dot,phi2_dot,beta3[,x,y,theta]")
    src.add_argument("--bag", metavar="BAG",
                     help="ROS bag: a ROS 2 bag folder (sqlite3 or MCAP) or its file, or a ROS 1 .bag file")
    p.add_argument("--model", choices=["wls", "ls", "kf1", "kf2", "dm"], default="wls",
                   help="wls: weighted LS slip model (70); ls: plain LS (15); kf1/kf2: Kalman filters (73)/(74); "
                        "dm: differential-drive odometry (81) (default wls)")
    p.add_argument("--robot", metavar="FILE.toml", help="forklift description, with its [ros] table "
                                                        "(default examples/robots/tricycle_forklift.toml)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override l12, l3, r (m) or an estimator parameter k11, k12, k14, k15, k16, k17, k18")
    p.add_argument("--net-rotation", type=_finite_float, default=None, metavar="DEG",
                   help="known net rotation of the closed path in degrees (default: the nearest whole turn)")
    p.add_argument("--csv", metavar="OUT.csv", help="write the estimated path t,x,y,theta")
    p.add_argument("--out-bag", metavar="OUT",
                   help="write the estimate as a ROS 2 bag folder: nav_msgs/Odometry on /odom (pose, twist, the "
                        "Kalman filters' twist covariance) and tf2_msgs/TFMessage odom -> base_link on /tf")
    g = p.add_argument_group("ROS bags")
    from . import bagcli
    bagcli.add_read_arguments(g)
    bagcli.add_write_arguments(g)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("simulate-forklift", help="drive the slipping forklift plant on a closed path; write a sensor log "
                                                 "(CSV) and/or a ROS 2 bag")
    p.add_argument("--path", choices=["rectangle", "eight", "turns3"], default="rectangle", help="closed path (default rectangle)")
    p.add_argument("--scenario", choices=["linear", "saturating", "ideal"], default="saturating",
                   help="traction and error sources (default saturating)")
    p.add_argument("--size", type=_finite_float, default=1.0, help="path scale (default 1)")
    p.add_argument("--speed", type=_finite_float, default=2.0, metavar="V", help="driving speed in m/s (default 2)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed of tyre variation and steering wander")
    p.add_argument("--robot", metavar="FILE.toml", help="forklift description (default examples/robots/tricycle_forklift.toml)")
    p.add_argument("--csv", metavar="OUT.csv", help="sensor log with truth columns")
    p.add_argument("--out-bag", metavar="OUT",
                   help="the same run as a ROS 2 bag folder: JointState on /joint_states, the true yaw rate as Imu on "
                        "/imu/data, the true pose and body velocity as nav_msgs/Odometry on /ground_truth "
                        "(topics and joints: the robot file's [ros] table)")
    bagcli.add_write_arguments(p.add_argument_group("ROS bags"))
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("slip-benchmark", help="calibrate all five estimators on synthetic experiments; J on train and test")
    p.add_argument("--scenario", action="append", choices=["linear", "saturating", "ideal"], default=None,
                   help="scenario (repeatable; default linear and saturating)")
    p.add_argument("--train", type=int, default=10, help="training experiments (default 10)")
    p.add_argument("--test", type=int, default=5, help="held-out experiments (default 5)")
    g = p.add_argument_group("recorded runs instead of synthetic ones (ROS bags with a ground truth)")
    g.add_argument("--bag", action="append", default=[], metavar="BAG",
                   help="a training run (repeatable): the estimators are calibrated on these bags")
    g.add_argument("--test-bag", action="append", default=[], metavar="BAG",
                   help="a held-out run (repeatable)")
    g.add_argument("--robot", metavar="FILE.toml", help="forklift description with its [ros] table (default "
                                                        "examples/robots/tricycle_forklift.toml)")
    bagcli.add_read_arguments(g)
    from ..wmr import studycli
    studycli.add_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("sweep", help="thresholds over a grid of cart parameters and step heights (local processes or Dask)")
    p.add_argument("--robot", metavar="FILE.toml", help="base cart (default: the wilhelm2007 preset)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=LIST",
                   help="a swept parameter: NAME=a,b,c or NAME=start:stop:count (repeatable), e.g. K=50,146,500,2000")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--step-height", metavar="LIST", help="step heights in m: a,b,c or start:stop:count")
    g.add_argument("--h-over-r", metavar="LIST", help="step heights as h/r: a,b,c or start:stop:count")
    p.add_argument("--quantities", default=SWEEP_QUANTITIES,
                   help="any of static, quasi_static, step, ramp (default all; with free-wheel options all but "
                        "quasi_static, which is the paper's model's)")
    p.add_argument("--rate", type=_finite_float, default=0.5, metavar="R", help="ramp rate in N m/s (default 0.5)")
    p.add_argument("--tol", type=_finite_float, default=1e-3, metavar="DT", help="bisection tolerance of the thresholds in N m (default 1e-3)")
    p.add_argument("--out", default="out/sweep", metavar="DIR",
                   help="output folder: sweep.csv (resumable with the same configuration), sweep.json, sweep.png, "
                        "sweep_config.json")
    p.add_argument("--restart", action="store_true",
                   help="discard the results already in --out (needed when they were computed with another "
                        "configuration: base cart, quantities, rate, tolerance, backend or pysim version)")
    _parallel_args(p)
    _backend_arg(p, backends.THRESHOLD_DEFAULT)
    _drive_args(p)
    _beyond_args(p, whole=False, study=True)
    p.add_argument("--no-continuation", action="store_true",
                   help="start every threshold search cold (default: from the neighbouring points' thresholds)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("uncertainty", help="Monte Carlo of the static torque and the step / ramp thresholds "
                                           "from parameter tolerances (local processes or Dask)")
    _common(p)
    p.add_argument("--tol", action="append", default=[], metavar="NAME=SIGMA|NAME=LO:HI",
                   help="a parameter tolerance in SI units (repeatable): NAME=SIGMA normal about the cart's value, "
                        "NAME=LO:HI uniform; e.g. --tol m=0.5 --tol c_y=0.24:0.26 --tol K=130:160")
    p.add_argument("--samples", type=int, default=1000, metavar="N", help="Monte Carlo samples (default 1000)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument("--quantities", default="static,step,ramp", help="any of static, step, ramp (default all)")
    p.add_argument("--rate", type=_finite_float, default=0.5, metavar="R", help="ramp rate in N m/s (default 0.5)")
    p.add_argument("--threshold-tol", type=_finite_float, default=1e-3, metavar="DT",
                   help="bracket width of each threshold in N m (default 1e-3)")
    p.add_argument("--out", default="out/uncertainty", metavar="DIR", help="output folder: uncertainty.json, uncertainty.png")
    _parallel_args(p)
    _backend_arg(p, backends.THRESHOLD_DEFAULT)
    _drive_args(p)
    _beyond_args(p, whole=False, study=True)

    p = sub.add_parser("design", help="minimise the step threshold (or threshold / rigid static) over cart "
                                      "parameters within bounds, with a corner-friction constraint")
    _common(p)
    p.add_argument("--vary", action="append", default=[], metavar="NAME=LO:HI",
                   help="a design parameter and its bounds in SI units (repeatable), e.g. --vary c_x=0.1:0.3 --vary K=50:2000")
    p.add_argument("--objective", choices=["step", "ratio"], default="step",
                   help="step: the step threshold in N m; ratio: step threshold / rigid static torque (default step)")
    p.add_argument("--max-mu", type=_finite_float, default=None, metavar="MU",
                   help="constraint: the largest corner friction coefficient F_T/F_N the climb at the threshold needs, "
                        "mu_max <= MU (dimensionless)")
    p.add_argument("--maxiter", type=int, default=15, help="generations of differential evolution (default 15)")
    p.add_argument("--popsize", type=int, default=8, help="population per varied parameter (default 8)")
    p.add_argument("--seed", type=_seed, default=0, help="random seed (default 0)")
    p.add_argument("--threshold-tol", type=_finite_float, default=1e-3, metavar="DT",
                   help="bracket width of each threshold in N m (default 1e-3)")
    p.add_argument("--out", default="out/design", metavar="DIR", help="output folder: design.json, design.png")
    _parallel_args(p)
    _backend_arg(p, backends.THRESHOLD_DEFAULT)
    _drive_args(p)
    _beyond_args(p, whole=False, study=True)

    p = sub.add_parser("motor-select", help="which motor climbs this step? rank motor + gearbox + driver files "
                                            "by their margin at each step height (the paper's model with the drive)")
    p.add_argument("--robot", metavar="FILE.toml", help="cart parameters (default: the wilhelm2007 preset)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override one cart parameter (SI units; repeatable)")
    p.add_argument("--step-height", type=_finite_float, action="append", required=True, metavar="H",
                   help="a step height in m (repeatable)")
    p.add_argument("--motors", nargs="+", required=True, metavar="FILE.toml",
                   help="motor + gearbox + driver files (examples/motors/*.toml or shipped names)")
    p.add_argument("--gear-ratio", metavar="LO:HI", default=None,
                   help="gear ratios searched for the smallest workable one and plotted (default 0.25 to 4 times "
                        "each file's ratio)")
    p.add_argument("--points", type=int, default=4, help="gear ratios on each motor's threshold curve (default 4)")
    p.add_argument("--tol", type=_finite_float, default=0.01, metavar="DT",
                   help="bracket width of each threshold in N m (default 0.01)")
    p.add_argument("--plot", metavar="FILE.png", default=None, help="write the threshold against the gear ratio")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: ranking (climbs_all, worst_margin = available / needed torque, "
                        "energy_per_climb J, smallest_gear_ratio per height) and rows; units under 'units'")

    p = sub.add_parser("calibrate-kv", help="vertical tyre stiffness k_v that reproduces a threshold")
    _common(p)
    p.add_argument("--target", type=_finite_float, required=True, metavar="T",
                   help="target step-input threshold in N m (the paper: 3.91 at 0.016 m)")
    _backend_arg(p, backends.THRESHOLD_DEFAULT)

    p = sub.add_parser("run", help="the paper's results: Table II, Figs. 2 and 4-7, out/results.json")
    _common(p, height=False)
    p.add_argument("--out", default="out", metavar="DIR", help="output folder (default out)")
    p.add_argument("--quick", action="store_true",
                   help="every section, but the slip study on a few runs (its ranking is then not the "
                        "study's) and each animation with a few frames: a check that the report "
                        "builds; the report says it is a quick run")

    p = sub.add_parser("bench", help="timings of a climb and a threshold search against a scipy baseline")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--repeat", type=int, default=5, help="repetitions per figure (median is reported)")
    p.add_argument("--table", metavar="BENCH.json", help="print the README's markdown table of a saved result, measure nothing")
    p = sub.add_parser("explore", help="the design explorer: a local web page (sliders, live thresholds, plots, animation)")
    p.add_argument("--port", type=int, default=8050, help="TCP port (0: a free one, printed)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (not loopback: a warning is printed)")
    p.add_argument("--open", action="store_true", help="open the page in the default web browser")
    for action in sub._choices_actions:                      # each subcommand's one-line description
        sub.choices[action.dest].description = action.help[0].upper() + action.help[1:] + "."
    return ap


def _params(args):
    from ..climb.params import load_toml, parse_overrides, preset, with_overrides
    base = load_toml(args.robot) if args.robot else preset("wilhelm2007")
    changes = parse_overrides(args.param)
    return with_overrides(base, changes, source="--param") if changes else base


def emit(args, data: dict, text_lines: list[str]):
    """Print ``data`` as one JSON object with ``--json``, else the text lines."""
    if getattr(args, "json", False):
        print(json.dumps(jsonable(data)))
    else:
        print("\n".join(text_lines))


def write_csv_atomic(path: str, columns: dict[str, np.ndarray], units: dict[str, str]):
    """Write columns (SI values) as a CSV whose header names each column with its unit."""
    from ..core.fileio import write_csv
    keys = list(columns)
    write_csv(path, [f"{k} [{units.get(k, '')}]" for k in keys], zip(*(columns[k] for k in keys)), fmt="{:.12g}")


# --- commands --------------------------------------------------------------------------------
def cmd_static(args):
    from ..climb.statics import rigid_static
    P = _params(args)
    drive = _drive(args)
    opts = _free_options(args, drive)
    if opts is not None:
        from ..climb.freesim import rigid_static_free
        res = rigid_static_free(P, args.step_height, opts)
        res.pop("curve")
        res["params"] = P.to_dict()
        lines = [f"rigid static torque ({opts.wheel} wheel climbs, {opts.drive} drive, per driven axle) at the base "
                 f"of a {args.step_height * 1e3:.2f} mm step: {res['torque']:.4f} N m",
                 f"peak along the climb: {res['torque_peak']:.4f} N m at th = {res['theta_peak_deg']:.3f} deg"]
        emit(args, res, lines + _static_drive(res, drive))
        return
    res = rigid_static(P, args.step_height)
    res["params"] = P.to_dict()
    lines = [
        f"rigid static torque at the base of a {args.step_height * 1e3:.2f} mm step: {res['torque']:.4f} N m",
        f"peak along the climb: {res['torque_peak']:.4f} N m at th = {res['theta_peak_deg']:.3f} deg",
        f"initial contact angle th_init = {res['theta_init_deg']:.3f} deg, T/(m g b) = {res['torque_nd']:.5f}",
    ]
    emit(args, res, lines + _static_drive(res, drive))


def _static_drive(res: dict, drive) -> list[str]:
    """The drive's standstill torque and its margins over the static torques (into res["drive"]); its text."""
    if drive is None:
        return []
    stall = drive.motor.stall_wheel_torque()
    res["drive"] = {"motor": drive.motor.to_dict(), "stall_wheel_torque": stall,
                    "margin_static": stall / res["torque"], "margin_peak": stall / res["torque_peak"],
                    "units": {"stall_wheel_torque": "N m", "margin_static": "1", "margin_peak": "1"}}
    return [f"{drive.motor.name}: {stall:.4f} N m at the wheel at standstill (N eta k min(I_max, V_s/R)), "
            f"margin {stall / res['torque']:.3f} over the static torque, {stall / res['torque_peak']:.3f} over its peak"]


def _free_climb(args, P, opts):
    from ..climb.freesim import approach_input
    from ..climb.thresholds import make_input
    import dataclasses
    sim = _free_backend(args)
    wheels = ("front", "rear") if args.whole else (opts.wheel,)
    runs = {}
    for wheel in wheels:
        o = dataclasses.replace(opts, wheel=wheel)
        if o.voltage_input:               # from the impact (t = 0) on with an approach, as a torque input
            tin = _voltage_input(P, o.motor, args, 0.0 if o.approach_speed > 0 else P.t_step)
        else:
            tin = (approach_input(P, args.input, args.torque, args.rate) if o.approach_speed > 0
                   else make_input(P, args.input, args.torque, args.rate))
        runs[wheel] = sim(P, args.step_height, tin, o, t_max=args.t_max)
    return runs


def _free_lines(res, out: dict) -> list[str]:
    o = res.options
    lines = [f"free-wheel model: {o.wheel} wheel climbs, {o.drive} drive, corner friction {o.mu:g}, "
             f"floor friction {o.ground_friction:g}, rolling resistance {o.rolling_resistance:g}, "
             f"approach {o.approach_speed:g} m/s, J_w = {res.params.J_w:g} kg m^2",
             f"verdict: {res.verdict}" + (f" ({res.invalid_reason})" if res.invalid_reason else "")]
    if res.t_liftoff is not None:
        lines.append(f"ground lift-off at {res.t_liftoff:.4f} s")
    if res.t_top is not None:
        lines.append(f"top of the step at {res.t_top:.4f} s")
    lines.append(f"slip at the corner: {out['slip_distance'] * 1e3:.4g} mm in {out['time_slipping']:.4g} s; "
                 f"the corner let go {out['corner_releases']} time(s)")
    if o.ground_friction > 0:
        lines.append(f"slip on the floor: {out['floor_slip_distance'] * 1e3:.4g} mm, "
                     f"{out['floor_dissipation']:.4g} J dissipated there")
    if o.rolling_resistance > 0:
        lines.append(f"rolling resistance of the other axle: {out['rolling_dissipation']:.4g} J dissipated")
    lines.append(f"peak radial compression c_max = {out['c_max'] * 1e3:.3f} mm, peak corner force {out['F_N_max']:.4g} N")
    return lines


def cmd_climb(args):
    from ..climb.result import SERIES_UNITS
    from ..climb.thresholds import make_input
    if args.csv is not None:
        check_output_file(args.csv, "--csv")
    if args.animate is not None:
        from .animate import SPEED_RANGE, check_gif_path
        check_gif_path(args.animate, "--animate")
        lo, hi = SPEED_RANGE
        if not lo <= args.animate_speed <= hi:
            raise InputError(f"--animate-speed must be between {lo:g} and {hi:g}, got {args.animate_speed:g}")
    check_distinct({"--csv": args.csv, "--animate": args.animate})
    if args.whole and args.wheel != "front":
        raise InputError("--whole climbs both wheels, one after the other: leave out --wheel")
    if args.whole and (args.csv is not None or args.animate is not None):
        raise InputError("--whole makes two runs: --csv and --animate take one (use --wheel front or rear)")
    P = _params(args)
    drive = _drive(args)
    if drive is None and args.torque is None:
        raise InputError("climb needs --torque T (N m)")
    if drive is not None and drive.input == "voltage" and (args.voltage is None or args.torque is not None):
        raise InputError("--input voltage takes --voltage V (the motor voltage), not --torque")
    if drive is not None and drive.input == "torque" and (args.torque is None or args.voltage is not None):
        raise InputError("climb needs --torque T (N m); --voltage goes with --input voltage")
    opts = _free_options(args, drive)
    if opts is not None:
        runs = _free_climb(args, P, opts)
        outs = {w: r.summary() for w, r in runs.items()}
        lines = [line for w, r in runs.items() for line in _free_lines(r, outs[w])]
        if args.whole:
            verdicts = [r.verdict for r in runs.values()]
            whole = ("climbed" if all(v == "climbed" for v in verdicts) else
                     next(v for v in ("invalid", "undecided", "failed") if v in verdicts))
            out = {"verdict": whole, "front": outs["front"], "rear": outs["rear"], "whole": True}
            lines.append(f"whole cart: {whole}")
        else:
            out = outs[opts.wheel]
        if drive is not None:
            out["motor"] = drive.motor.to_dict()
            lines += [line for o in outs.values() for line in _drive_lines(o["drive"])]
        if args.csv is not None:
            from ..climb.freesim import FREE_SERIES_UNITS
            first = next(iter(runs.values()))
            write_csv_atomic(args.csv, {k: first.series()[k] for k in FREE_SERIES_UNITS}, FREE_SERIES_UNITS)
            out["csv"] = args.csv
        if args.animate is not None:
            from ..climb.scene import scene_from_free
            from .animate import write_gif
            out["animation"] = str(write_gif(scene_from_free(next(iter(runs.values()))), args.animate,
                                                 speed=args.animate_speed))
            lines.append(f"wrote {args.animate}")
        emit(args, out, lines)
        return
    if drive is not None and drive.input == "voltage":
        tin = _voltage_input(P, drive.motor, args, P.t_step)
    else:
        tin = make_input(P, args.input, args.torque, args.rate)
    be = _drive_backend(args, drive)
    res = be.simulate(P, args.step_height, tin, t_max=args.t_max)
    out = res.summary()
    if args.csv is not None:
        from ..climb.drive import DRIVE_SERIES_UNITS
        write_csv_atomic(args.csv, res.series(), {**SERIES_UNITS, **DRIVE_SERIES_UNITS})
        out["csv"] = args.csv
    if args.animate is not None:
        from ..climb.scene import scene_from_result
        from .animate import write_gif
        out["animation"] = str(write_gif(scene_from_result(res), args.animate, speed=args.animate_speed))
    lines = [f"verdict: {res.verdict}" + (f" ({res.invalid_reason})" if res.invalid_reason else "")]
    if res.t_liftoff is not None:
        lines.append(f"ground lift-off at {res.t_liftoff:.4f} s")
    if res.t_top is not None:
        lines.append(f"top of the step at {res.t_top:.4f} s")
    lines.append(f"peak radial compression c_max = {out['c_max'] * 1e3:.3f} mm")
    if out["mu_max"] is not None:
        lines.append(f"largest required corner friction mu_c = {out['mu_max']:.3g} (F_N min {out['F_N_min']:.3g} N)")
    if drive is not None:
        out["drive"] = res.stats["drive"]
        out["motor"] = drive.motor.to_dict()
        lines += _drive_lines(out["drive"])
    if "animation" in out:
        lines.append(f"wrote {out['animation']}")
    emit(args, out, lines)


def cmd_min_torque(args):
    from ..climb.thresholds import make_input, min_torque
    P = _params(args)
    drive = _drive(args, threshold=True)
    opts = _free_options(args, drive)
    if opts is not None:
        import dataclasses
        from ..climb.freesim import min_torque_free
        sim = _free_backend(args)
        if args.whole and args.wheel != "front":
            raise InputError("--whole climbs both wheels, one after the other: leave out --wheel")
        wheels = ("front", "rear") if args.whole else (opts.wheel,)
        resolution = args.resolution
        if resolution is None and (args.corner_friction is not None or opts.approach_speed > 0
                                   or opts.ground_friction > 0 or opts.rolling_resistance > 0):
            resolution = SCAN_RESOLUTION
        res = {w: min_torque_free(P, args.step_height, dataclasses.replace(opts, wheel=w), args.input, args.rate,
                                  tol=args.tol, simulate=sim, resolution=resolution) for w in wheels}
        lines = [f"minimum {args.input} torque ({w} wheel climbs, {opts.drive} drive, corner friction {opts.mu:g}, "
                 f"floor friction {opts.ground_friction:g}, rolling resistance {opts.rolling_resistance:g}, approach {opts.approach_speed:g} m/s) for {args.step_height * 1e3:.2f} mm: {r['torque']:.4f} N m "
                 f"per driven axle ({r['simulations']} simulations)" + _window_text(r) for w, r in res.items()]
        if args.whole:
            worst = max(res, key=lambda w: res[w]["torque"])
            out = {"torque": res[worst]["torque"], "deciding_wheel": worst, "front": res["front"], "rear": res["rear"],
                   "whole": True, "backend": args.backend}
            lines.append(f"whole cart: {out['torque']:.4f} N m (the {worst} wheel decides)")
        else:
            out = {**res[opts.wheel], "backend": args.backend, "model": "free-wheel"}
        if drive is not None:           # the climb at the threshold: what the drive had to deliver
            from ..climb.freesim import approach_input
            for w, r in res.items():
                o = dataclasses.replace(opts, wheel=w)
                tin = (approach_input(P, args.input, r["torque"], args.rate) if o.approach_speed > 0
                       else make_input(P, args.input, r["torque"], args.rate))
                r["drive"] = sim(P, args.step_height, tin, o).summary()["drive"]
                lines += _drive_lines(r["drive"])
            if not args.whole:
                out["drive"] = res[opts.wheel]["drive"]
            out["motor"] = drive.motor.to_dict()
        emit(args, out, lines)
        return
    be = _drive_backend(args, drive)
    res = min_torque(P, args.step_height, args.input, args.rate, tol=args.tol, backend=be, resolution=args.resolution)
    res["backend"] = be.name
    lines = [f"minimum {args.input} torque to climb {args.step_height * 1e3:.2f} mm: "
             f"{res['torque']:.4f} N m (bracket {res['bracket'][0]:.4f} .. {res['bracket'][1]:.4f} N m, "
             f"{res['simulations']} simulations)" + _window_text(res)]
    if drive is not None:           # the climb at the threshold: what the drive had to deliver
        run = be.simulate(P, args.step_height, make_input(P, args.input, res["torque"], args.rate))
        res["drive"] = run.stats["drive"]
        res["motor"] = drive.motor.to_dict()
        res["undecided_doc"] = ("undecided: torques (N m) whose run had not reached the top 4 x 10 s after the torque "
                                "became constant (a creeping climb); they count as not climbing")
        lines += _drive_lines(res["drive"])
    emit(args, res, lines)


def _window_text(res: dict) -> str:
    """The non-monotone part of a threshold search's result, for the text output."""
    if "windows" not in res or (not res["windows"] and res["all_above"] == res["torque"]):
        return ""
    above = ("no torque above which it always climbs" if res["all_above"] is None
             else f"climbs at every scanned torque above {res['all_above']:.4f} N m")
    wins = ", ".join(f"{w['from'][1]:.4f}..{w['to'][0]:.4f}" for w in res["windows"])
    return (f"; not monotone at the scan resolution {res['scan_resolution']:g} N m: {above}; "
            f"climbing windows below it {wins} N m")


def cmd_calibrate(args):
    from ..climb.thresholds import calibrate_kv
    P = _params(args)
    res = calibrate_kv(P, args.step_height, args.target, backend=backends.get(args.backend))
    res["backend"] = args.backend
    emit(args, res, [f"k_v = {res['k_v']:.6g} N/m gives a step threshold of {res['threshold']:.5f} N m "
                     f"at h = {args.step_height} m ({len(res['trials'])} threshold searches)"])


def cmd_modelica(args):
    from ..modelica import backend as modelica
    if args.action == "list":
        classes = modelica.library_classes()
        emit(args, {"classes": [{"class": c.name, "kind": c.kind, "partial": c.partial,
                                 "example": c.has_experiment} for c in classes]},
             [f"{c.kind:9s} {c.name}{' (partial)' if c.partial else ''}" for c in classes])
        return 0
    if args.action == "references":
        paths = [str(modelica.write_reference(c)) for c in modelica.examples()]
        emit(args, {"written": paths}, [f"wrote {p}" for p in paths])
        return 0
    rep = modelica.check_library()
    lines = [f"rumoca {rep['rumoca']}: {len(rep['classes'])} classes"]
    for c in rep["classes"]:
        if c["errors"] or not c.get("balanced", True):
            lines.append(f"  FAIL {c['class']}: {'; '.join(c['errors']) or 'not balanced'}")
    for e in rep["examples"]:
        worst = max(e["deviation"].values(), default=math.nan)
        lines.append(f"  {'ok  ' if e['ok'] else 'FAIL'} {e['example']}: t_end {e['t_end']:.6f} s "
                     f"(reference {e['t_end_ref']:.6f} s), largest deviation {worst:.2e} of range")
    lines.append("all checks passed" if rep["ok"] else "some checks FAILED")
    emit(args, rep, lines)
    return 0 if rep["ok"] else 1


def _fmu_model(name: str) -> str:
    """The model key of an entry of ``build_all()["fmus"]`` (``fmi3`` is the cart's, ``forklift_fmi2``
    the forklift's, ``liftoff_controller_fmi2`` the controller's)."""
    key = name.rsplit("fmi", 1)[0].rstrip("_")
    return key or "cart"


def cmd_fmu(args):
    from ..fmi.models import build_all
    if args.action == "build":
        res = build_all(only_if_changed=not args.force, models=args.model)
        emit(args, res, [f"{'wrote' if _fmu_model(name) in res['rebuilt'] else 'up to date:'} {path}"
                         for name, path in res["fmus"].items()])
        return 0
    from fmpy.validation import validate_fmu
    findings = {Path(p).name: validate_fmu(p) for p in build_all(only_if_changed=True, models=args.model)["fmus"].values()}
    emit(args, {"findings": findings, "ok": not any(findings.values())},
         [f"{name}: {len(f)} findings" + "".join(f"\n  {x}" for x in f) for name, f in findings.items()])
    return 0 if not any(findings.values()) else 1


def cmd_cosim(args):
    from .cosim import LiftOffController, run_fmu, run_idas
    P = _params(args)
    if not (0 < args.dt <= 0.1):
        raise InputError(f"--dt must be in (0, 0.1] s, got {args.dt}")
    if args.t_end <= P.t_step:
        raise InputError(f"--t-end must be after t_step = {P.t_step} s, got {args.t_end}")
    runs = {}
    for name, fn, extra in (("fmu", run_fmu, {"version": args.fmi}), ("idas", run_idas, {})):
        ctl = LiftOffController(P.T0, rate=args.rate, t_on=P.t_step, margin=args.margin)
        res = fn(P, args.step_height, ctl, dt=args.dt, t_end=args.t_end, **extra)
        res.pop("series")
        runs[name] = res
    lines = []
    for name, r in runs.items():
        lines.append(f"{r['plant']}: lift-off seen at {r['t_liftoff_seen']} s, torque held at "
                     f"{r['torque_held']} N m, climbed: {r['climbed']} (top at {r['t_top']} s), {r['wall_s']:.2f} s wall")
    emit(args, {"step_height": args.step_height, "rate": args.rate, "margin": args.margin, "dt": args.dt, **runs}, lines)
    return 0


def cmd_mobility(args):
    from ..wmr.kinematics import Kinematics, mobility_report
    robot = _robot(args)
    rep = mobility_report(robot)
    kin = Kinematics(robot)
    for i, item in enumerate(args.vel_set):
        names = [n.strip() for n in item.split(",") if n.strip()]
        rep["assignable"][f"set{i + 1}"] = kin.assignability(names)
    lines = [f"{robot.name}: k = {rep['k']} velocities, rank A = {rep['rank']}, mobility m = {rep['mobility']}"]
    for key, a in rep["assignable"].items():
        if a is None:
            continue
        tests = "" if a["det_test"] is None else f" (eq. 12: {a['det_test']}, eq. 14: {a['rank_test']})"
        lines.append(f"  {key}: {', '.join(a['velocities'])} -> determines the motion: {a['determines_motion']}, "
                     f"free: {a['free']}{tests}")
    lines.append(f"  singular configuration: {rep['singular']}" + (f" ({', '.join(rep['singular_sets'])})"
                                                                  if rep["singular_sets"] else ""))
    emit(args, rep, lines)


def cmd_kinematics(args):
    from ..wmr import kinematics, slip
    robot = _robot(args)
    kin = kinematics.Kinematics(robot)
    given = {k: _number(v, f"--given {k}") for k, v in _pairs(args.given, "--given").items()}
    kin.index(list(given))
    mu = {}
    for k, v in _pairs(args.mu, "--mu").items():
        parts = v.split(",")
        if len(parts) != 2:
            raise InputError(f"--mu {k}: expected MUX,MUY, got {v!r}")
        mu[k] = (_number(parts[0], f"--mu {k}"), _number(parts[1], f"--mu {k}"))
    if mu and args.method != "wls":
        raise InputError("--mu needs --method wls")
    if args.method == "exact":
        q = kin.solve(given)
        extra = {}
    else:
        sol = slip.wls(kin, given, mu if args.method == "wls" else None)
        q, extra = sol["q"], {"J": sol["J"]}
    v = kin.slip(q)
    units = {**kinematics.BODY_UNITS, **{n: "rad/s" for n in kin.names[3:]}}
    heading = math.radians(args.heading)
    glob = kinematics.rot_z(heading) @ q[:3]
    out = {"robot": robot.name, "method": args.method, "given": given,
           "velocities": kin.as_dict(q), "units": units,
           "global_body_velocity": {"vx": float(glob[0]), "vy": float(glob[1]), "omega": float(glob[2]),
                                    "heading_deg": args.heading},
           "v_slip": {r: float(x) for r, x in zip(kin.rows, v)}, "max_slip": float(np.max(np.abs(v))), **extra}
    lines = [f"{n} = {x:.6g} {units[n]}" for n, x in out["velocities"].items()]
    lines.append(f"largest sliding velocity: {out['max_slip']:.3g} m/s")
    emit(args, out, lines)


def _forklift(args):
    from ..wmr import forklift
    return forklift.load(args.robot) if getattr(args, "robot", None) else forklift.load()


def _estimator_args(args, fk):
    """Geometry (m) and estimator parameters of ``estimate``: the robot file's, then --param."""
    geo = dict(l12=fk.l12, l3=fk.l3, r=fk.r)
    est_params = {}
    for k, v in _pairs(args.param, "--param").items():
        val = _number(v, f"--param {k}")
        if k in geo:
            geo[k] = val
        else:
            est_params[k] = val
    return geo, est_params


def cmd_estimate(args):
    from ..wmr import estimators as E, evaluate as V, logs
    from . import bagcli
    source = args.log if args.bag is None else args.bag
    if args.csv is not None:
        check_output_file(args.csv, "--csv", not_same_as=source)
    cfg = None
    if args.bag is not None:
        from ..wmr import rosbag
        cfg = bagcli.config(args)
        if args.out_bag is not None:
            rosbag.check_output_bag(args.out_bag, "--out-bag", not_same_as=args.bag)
    elif args.out_bag is not None:
        raise InputError("--out-bag writes the odometry of a bag: give the input with --bag")
    fk = _forklift(args)
    geo, est_params = _estimator_args(args, fk)
    est = E.Estimator(args.model, E.Geometry(**geo), est_params)
    br = bagcli.read(args, args.bag, cfg) if args.bag is not None else None
    log = logs.read(args.log) if br is None else br.log
    rot = None if args.net_rotation is None else math.radians(args.net_rotation)
    if args.out_bag is not None:
        vel, cov = est.run_with_covariance(log.phi1, log.phi2, log.beta)
    else:
        vel, cov = est.run(log.phi1, log.phi2, log.beta), None
    res = V.path_error(log, vel, rot)
    undefined = not (math.isfinite(res.J) and res.distance > 0 and res.angle > 0)
    why = (f"J is undefined for this log: the estimated path travels {res.distance:.3g} m and turns "
           f"{res.angle:.3g} rad (J divides by both; it is meant for closed paths)")
    if undefined and br is None:
        raise InputError(f"{source}: {why}")
    if undefined:                          # a recorded drive still gets its odometry, without J
        res.J = res.J_true = None
    out = {"model": args.model, "log": source, "final_pose": [float(v) for v in res.final_pose],
           "distance": res.distance, "angle": res.angle, "J": res.J, "J_true": res.J_true,
           "samples": int(log.t.size), "geometry": geo, "params": est.params,
           "units": {"final_pose": ["m", "m", "rad"], "distance": "m", "angle": "rad", "J": "1"}}
    lines = [why] if undefined else []
    if undefined:
        out["J_note"] = why
    if br is not None:
        out["bag"] = br.info
        if br.imu_yaw_rate is not None:
            d = vel[2] - br.imu_yaw_rate
            out["imu"] = {"topic": br.info["imu_topic"], "yaw_rate_rms_difference": float(np.sqrt(np.mean(d * d))),
                          "units": "rad/s"}
            lines.append(f"IMU yaw rate against the estimate: rms difference {out['imu']['yaw_rate_rms_difference']:.3g} rad/s")
    if args.csv is not None:
        write_csv_atomic(args.csv, {"t": log.t, "x": res.poses[:, 0], "y": res.poses[:, 1], "theta": res.poses[:, 2]},
                         {"t": "s", "x": "m", "y": "m", "theta": "rad"})
        out["csv"] = args.csv
    if args.out_bag is not None:
        from ..wmr import rosbag
        t_ns = br.t0_ns + np.round(log.t * 1e9).astype(np.int64)
        with bagcli.progress_bar(args, f"writing {args.out_bag}", 2 * log.t.size) as bar:
            out["out_bag"] = rosbag.write_odometry_bag(args.out_bag, t_ns, res.poses, vel, cov, cfg,
                                                       storage=args.bag_storage, progress=bar.update)
        lines.append(f"wrote {args.out_bag}: nav_msgs/Odometry on {cfg.odom_topic}, tf {cfg.odom_frame} -> "
                     f"{cfg.base_frame} on {cfg.tf_topic} ({args.bag_storage})")
    emit(args, out, [f"{args.model}: final pose x = {res.final_pose[0]:.3f} m, y = {res.final_pose[1]:.3f} m, "
                     f"theta = {math.degrees(res.final_pose[2]):.2f} deg after {res.distance:.1f} m"] +
         ([] if undefined else [f"J = {100 * res.J:.2f} %" +
                                ("" if res.J_true is None else f", J_true = {100 * res.J_true:.2f} %")]) + lines)


def cmd_simulate_forklift(args):
    from ..wmr import forklift as F, logs
    if args.csv is None and args.out_bag is None:
        raise InputError("simulate-forklift writes --csv FILE and/or --out-bag FOLDER: give at least one")
    if args.csv is not None:
        check_output_file(args.csv, "--csv")
    cfg = None
    if args.out_bag is not None:
        from ..wmr import rosbag
        from . import bagcli
        rosbag.check_output_bag(args.out_bag, "--out-bag")
        cfg = bagcli.config(args)
    if not 0.2 <= args.size <= 5:
        raise InputError(f"--size must be in [0.2, 5], got {args.size}")
    if not 0.2 <= args.speed <= 4:
        raise InputError(f"--speed must be in [0.2, 4] m/s, got {args.speed}")
    fk = _forklift(args)
    res = F.simulate(fk, F.SCENARIOS[args.scenario], F.Experiment(args.path, args.size, args.speed, args.seed))
    log = logs.from_array(res["log"])
    out = {"path": args.path, "scenario": args.scenario, "samples": int(log.t.size),
           "duration": float(log.t[-1]), "final_truth_pose": [float(v) for v in log.truth[-1]],
           "net_rotation": res["net_rotation"]}
    lines = []
    if args.csv is not None:
        logs.write(args.csv, log)
        out["csv"] = args.csv
        lines.append(f"wrote {args.csv}: {log.t.size} samples, {log.t[-1]:.1f} s ({args.path}, {args.scenario})")
    if args.out_bag is not None:
        st = res["states"]
        with bagcli.progress_bar(args, f"writing {args.out_bag}", 3 * log.t.size) as bar:
            out["out_bag"] = rosbag.write_sensor_bag(args.out_bag, log, cfg, storage=args.bag_storage,
                                                     yaw_rate=st[:, 5], body_velocity=st[:, 3:6].T, progress=bar.update)
        lines.append(f"wrote {args.out_bag}: {log.t.size} samples on {cfg.joint_topic}, {cfg.imu_topic} and "
                     f"{cfg.truth_topic} ({args.bag_storage}; {args.path}, {args.scenario})")
    emit(args, out, lines)


def cmd_slip_benchmark(args):
    from ..wmr import evaluate as V
    if args.bag or args.test_bag:
        return _slip_benchmark_bags(args)
    if not (1 <= args.train <= 500 and 1 <= args.test <= 500):
        raise InputError(f"--train and --test must be between 1 and 500, got {args.train} and {args.test}")
    if not args.no_study:
        from ..wmr import studycli
        studycli.check(args)
        if args.cache:
            check_output_dir(args.cache, "--cache")
    scen = tuple(args.scenario or ("linear", "saturating"))
    total = len(scen) * (args.train + args.test)
    from tqdm import tqdm
    with tqdm(total=total, desc="simulating experiments", unit="run", disable=args.json or not sys.stderr.isatty()) as bar:
        res = V.benchmark(scen, args.train, args.test, progress=bar.update)
    from ..wmr import studycli
    study_lines = studycli.run(args, res)
    lines = []
    for sc, d in res["scenarios"].items():
        lines.append(f"{sc} ({d['description']}): ranking on the test set {', '.join(d['ranking_test'])}")
        lines += _estimator_lines(d["estimators"])
    emit(args, res, lines + study_lines)


def _estimator_lines(est: dict) -> list[str]:
    return [f"  {m:4s} J train {100 * e['J_train']:.2f} %  " +
            ("" if e.get("J_test") is None else f"test {100 * e['J_test']:.2f} %  ") +
            " ".join(f"{k}={v:.3g}" for k, v in e["params"].items()) for m, e in est.items()]


def _slip_benchmark_bags(args):
    """slip-benchmark on recorded runs: every estimator calibrated on the --bag runs (J against
    their ground truth), J on the --test-bag runs."""
    from ..wmr import estimators as E, evaluate as V
    from . import bagcli
    if not args.bag:
        raise InputError("--test-bag needs training runs: give them with --bag")
    cfg = bagcli.config(args)
    geo = E.geometry_from_forklift(_forklift(args))
    sets = []
    for paths in (args.bag, args.test_bag):
        runs = []
        for path in paths:
            br = bagcli.read(args, path, cfg)
            if not br.log.has_truth:
                raise InputError(f"{path}: no ground truth on {cfg.truth_topic!r}: slip-benchmark calibrates against "
                                 f"the true final pose (give the topic with --truth-topic)")
            runs.append(br.log)
        sets.append(runs)
    res = V.benchmark_logs(geo, sets[0], sets[1] or None)
    res["bags"] = {"train": list(args.bag), "test": list(args.test_bag)}
    lines = [f"{len(args.bag)} training bags, {len(args.test_bag)} held-out bags: ranking on the "
             f"{'test' if args.test_bag else 'training'} set {', '.join(res['ranking'])}"] + _estimator_lines(res["estimators"])
    emit(args, res, lines)


def cmd_sweep(args):
    from ..studies import sweep
    from ..climb.params import check_exclusive, load_toml, preset
    base = load_toml(args.robot) if args.robot else preset("wilhelm2007")
    params = {}
    for item in args.param:
        if "=" not in item:
            raise InputError(f"--param expects NAME=LIST, got {item!r}")
        k, _, v = item.partition("=")
        if k.strip() in params:
            raise InputError(f"--param {k.strip()} given twice: give each parameter once")
        params[k.strip()] = sweep.parse_values(v, f"--param {k.strip()}")
    check_exclusive(params, "--param")
    qs = [q.strip() for q in args.quantities.split(",") if q.strip()]
    if _free_options(args) is not None and args.quantities == SWEEP_QUANTITIES:
        qs.remove("quasi_static")               # the paper's model's; the free model has none (the default list)
    bad = [q for q in qs if q not in sweep.QUANTITIES]
    if bad or not qs:
        raise InputError(f"--quantities: unknown {bad[0] if bad else '(none)'!r} (static, quasi_static, step, ramp)")
    if args.workers is not None and not 1 <= args.workers <= 256:
        raise InputError(f"--workers must be between 1 and 256, got {args.workers}")
    if not (args.tol > 0 and args.rate > 0):
        raise InputError(f"--tol and --rate must be > 0, got {args.tol} and {args.rate}")
    heights = sweep.parse_values(args.step_height, "--step-height") if args.step_height else None
    ratios = sweep.parse_values(args.h_over_r, "--h-over-r") if args.h_over_r else None
    points = sweep.grid(base, params, heights, ratios)
    res = sweep.run(points, args.out, quantities=qs, rate=args.rate, tol=args.tol,
                    backend=_drive_backend(args, _drive(args, threshold=True), ramps="ramp" in qs),
                    workers=args.workers, scheduler=args.scheduler, progress=not args.json, restart=args.restart,
                    continuation=not args.no_continuation, free=_free_options(args), scan=args.scan)
    failed = [r for r in res["rows"] if r["error"]]
    emit(args, {k: v for k, v in res.items() if k != "rows" or args.json},
         [f"{res['points']} points ({res['resumed']} resumed, {res['computed_now']} computed), "
          f"{len(failed)} without a verdict", f"wrote {res['csv']}, {res['json']}, {res['plot']}"])


def _positive_tol(value: float) -> float:
    if not value > 0:
        raise InputError(f"--threshold-tol must be > 0 N m, got {value}")
    return value


def _workers(args):
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers must be >= 1")
    return args.workers


def cmd_uncertainty(args):
    from ..climb.domain import check_step_height
    from ..studies import uncertainty as U
    P = _params(args)
    h = check_step_height(P, args.step_height)
    tols = [U.parse_tolerance(t) for t in args.tol]
    qs = [q.strip() for q in args.quantities.split(",") if q.strip()]
    res = U.run(P, h, tols, samples=args.samples, seed=args.seed, quantities=qs, rate=args.rate,
                tol=_positive_tol(args.threshold_tol),
                backend=_drive_backend(args, _drive(args, threshold=True), ramps="ramp" in qs), workers=_workers(args),
                scheduler=args.scheduler, progress=not args.json, out=args.out, free=_free_options(args),
                scan=args.scan)
    lines = [f"{res['samples']} samples at h = {h} m ({res['errors']} without an answer), {res['wall_s']:.1f} s"]
    for q in res["quantities"]:
        st = res["statistics"][q]
        if st["n"]:
            qq = st["quantiles"]
            lines.append(f"  {q}: mean {st['mean']:.4f} N m, std {st['std']:.4f} N m, 5 / 50 / 95 % "
                         f"{qq['0.05']:.4f} / {qq['0.5']:.4f} / {qq['0.95']:.4f} N m; most influential: "
                         f"{res['most_influential'][q]} (rank correlation "
                         f"{res['rank_correlation'][q][res['most_influential'][q]]:+.2f})")
    fo = res["static_first_order"]
    if fo["mc_std"] is not None:
        lines.append(f"  static torque std: Monte Carlo {fo['mc_std']:.4f} N m, first order {fo['std']:.4f} N m")
    lines.append(f"wrote {res['json']}, {res['plot']}")
    emit(args, {k: v for k, v in res.items() if k != "rows" or args.json}, lines)


def cmd_design(args):
    from ..climb.domain import check_step_height
    from ..studies import design as D
    P = _params(args)
    h = check_step_height(P, args.step_height)
    vary = [D.parse_bounds(v) for v in args.vary]
    res = D.run(P, h, vary, objective=args.objective, max_mu=args.max_mu, tol=_positive_tol(args.threshold_tol),
                backend=_drive_backend(args, _drive(args, threshold=True)), maxiter=args.maxiter, popsize=args.popsize, seed=args.seed,
                workers=_workers(args), scheduler=args.scheduler, progress=not args.json, out=args.out,
                free=_free_options(args), scan=args.scan)
    o = res["optimum"]
    emit(args, res, [
        "optimum: " + ", ".join(f"{k} = {v:.6g}" for k, v in o["params"].items()),
        f"  {res['objective_meaning']}: {o['objective']:.5g} (threshold {o['threshold']:.4f} N m, rigid static "
        f"{o['static']:.4f} N m, mu_max {o['mu_max']:.3g}, feasible: {o['feasible']})",
        f"{res['evaluations']} evaluations in {res['generations']} generations, {res['wall_s']:.1f} s; "
        f"wrote {res['json']}, {res['plot']}"])


def cmd_motor_select(args):
    from ..climb.domain import check_step_height
    from ..studies import motorselect as M
    P = _params(args)
    heights = [check_step_height(P, h) for h in args.step_height]
    res = M.run(P, heights, args.motors, ratios=M.parse_ratio_range(args.gear_ratio), tol=args.tol,
                points=args.points, plot=args.plot, progress=not args.json)
    lines = []
    for i, e in enumerate(res["ranking"], 1):
        ratios = ", ".join(f"{float(h) * 1e3:g} mm: {'none' if N is None else f'{N:.3g}'}"
                           for h, N in e["smallest_gear_ratio"].items())
        worst = "no threshold" if e["worst_margin"] is None else f"worst margin {e['worst_margin']:.3f}"
        lines.append(f"{i}. {e['motor']}: {'climbs every step' if e['climbs_all'] else 'does not climb every step'}, "
                     f"{worst}; smallest workable gear ratio {ratios}")
    for r in res["rows"]:
        if r["threshold"] is not None:
            lines.append(f"   {r['motor']} at {r['step_height'] * 1e3:g} mm: needs {r['threshold']:.3f} N m of "
                         f"{r['available']:.3f} N m, peak current {r['peak_current']:.3g} A (limit {r['current_limit']:g} A), "
                         f"{r['energy_per_climb']:.3g} J per climb")
    if args.plot:
        lines.append(f"wrote {args.plot}")
    emit(args, res, lines)


def cmd_run(args):
    from .report import run_all
    check_output_dir(args.out, "--out")
    P = _params(args)
    res = run_all(P, args.out, quick=args.quick)
    emit(args, {"out": args.out, "results": str(Path(args.out) / "results.json"), "report": res["report"]},
         res["summary_lines"] + [f"wrote {args.out}/ (report.html, results.json, table2.csv, fig*.png)"])


def cmd_bench(args):
    from .bench import markdown_table, run_bench
    if args.table:
        try:
            saved = json.loads(Path(args.table).read_text())
            print(markdown_table(saved))
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise InputError(f"--table: not a bench result ({type(exc).__name__}: {exc})") from None
        return 0
    if not 1 <= args.repeat <= 100:
        raise InputError(f"--repeat must be between 1 and 100, got {args.repeat}")
    res = run_bench(repeat=args.repeat)
    emit(args, res, [f"{k}: {v}" for k, v in res.items()])


def cmd_explore(args):
    from .explore.server import serve
    serve(args.host, args.port, args.open)


COMMANDS = {"static": cmd_static, "climb": cmd_climb, "min-torque": cmd_min_torque, "motor-select": cmd_motor_select,
            "calibrate-kv": cmd_calibrate, "modelica": cmd_modelica,
            "fmu": cmd_fmu, "cosim": cmd_cosim, "mobility": cmd_mobility, "kinematics": cmd_kinematics,
            "estimate": cmd_estimate, "sweep": cmd_sweep, "uncertainty": cmd_uncertainty, "design": cmd_design, "simulate-forklift": cmd_simulate_forklift, "slip-benchmark": cmd_slip_benchmark, "run": cmd_run, "bench": cmd_bench}
COMMANDS["explore"] = cmd_explore


def main(argv=None) -> int:
    """Run one command; returns the exit status (0 ok, 1 a check found a problem, 2 bad input,
    3 no convergence, 130 interrupted)."""
    parser = build_parser()
    raw = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(raw)
    try:
        status = COMMANDS[args.command](args)
    except InputError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    except SimulationError as exc:
        sys.stderr.write(f"simulation failed: {exc}\n")
        return 3
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return 130
    except BrokenPipeError:             # the reader of our output went away (e.g. `| head`): not an error of ours
        _silence_stdout()
        return 141
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        return 141
    return status or 0


def _silence_stdout():
    """Point stdout at /dev/null so that the interpreter's final flush does not report the closed pipe."""
    import os
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
