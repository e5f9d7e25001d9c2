"""Command line: ``python -m pysim COMMAND ...`` (``--help`` on any command).

Every command prints one JSON object with ``--json``.  Bad input: one line on stderr, exit 2.
A simulation or solver that does not converge: one line on stderr, exit 3, and no verdict.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from .errors import InputError, SimulationError


class _Parser(argparse.ArgumentParser):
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


def _common(p: argparse.ArgumentParser, height: bool = True):
    p.add_argument("--robot", metavar="FILE.toml", help="cart parameters (default: the wilhelm2007 preset)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override one parameter (SI units; repeatable), e.g. --param k_v=8e4 --param K=500")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    if height:
        p.add_argument("--step-height", type=_finite_float, required=True, metavar="H",
                       help="step height h in metres (0 < h < r)")


def _input_args(p: argparse.ArgumentParser):
    p.add_argument("--input", choices=["step", "ramp"], default="step",
                   help="torque input: step from T0 at t_step, or capped ramp from T0 at t_step (default step)")
    p.add_argument("--rate", type=_finite_float, default=None, metavar="R",
                   help="ramp rate in N m/s (required for --input ramp)")
    p.add_argument("--backend", choices=BACKENDS, default="casadi",
                   help="casadi: the CasADi model integrated by IDAS (default); modelica: the Modelica "
                        "library modelica/WheelGround compiled and simulated by rumoca; fmu-cs / fmu-me: "
                        "the FMI 3.0 FMU (built on first use) through fmpy, co-simulation stepped at 1 ms "
                        "or model exchange with fmpy's CVODE")


BACKENDS = ["casadi", "modelica", "fmu-cs", "fmu-me"]


def _steer_arg(p):
    p.add_argument("--steer", action="append", default=[], metavar="WHEEL=DEG",
                   help="steering angle of an orientable or castor wheel in degrees (repeatable)")


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"{what} expects NAME=VALUE, got {item!r}")
        key, _, val = item.partition("=")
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
    from .wmr.robot import load
    robot = load(args.robot)
    steer = {k: math.radians(_number(v, f"--steer {k}")) for k, v in _pairs(args.steer, "--steer").items()}
    return robot.with_steering(steer) if steer else robot


def _simulate_fn(backend: str):
    if backend == "modelica":
        from .modelica import simulate as simulate_modelica
        return simulate_modelica
    if backend == "fmu-cs":
        from .fmusim import simulate_cs
        return simulate_cs
    if backend == "fmu-me":
        from .fmusim import simulate_me
        return simulate_me
    from .simulate import simulate
    return simulate


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="python -m pysim",
                 description="Step climbing of a cart with an elastic driven wheel (Wilhelm et al. 2007): "
                             "rigid statics, dynamic simulation with CasADi/IDAS, torque thresholds. SI units.")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("static", help="rigid static torque to hold the cart at the base of the step")
    _common(p)

    p = sub.add_parser("climb", help="simulate one climb from the preload equilibrium")
    _common(p)
    p.add_argument("--torque", type=_finite_float, required=True, metavar="T",
                   help="final torque in N m: the step target, or the ramp cap")
    _input_args(p)
    p.add_argument("--t-max", type=_finite_float, default=None, metavar="S",
                   help="give up (verdict undecided) at this time in s (default: constant torque + 10 s)")
    p.add_argument("--csv", metavar="FILE", help="write the time series (SI units) to a CSV file")

    p = sub.add_parser("min-torque", help="minimum torque that climbs (bisection on a verified bracket)")
    _common(p)
    _input_args(p)
    p.add_argument("--tol", type=_finite_float, default=1e-3, metavar="DT", help="bracket width in N m (default 1e-3)")

    p = sub.add_parser("modelica", help="check the Modelica library with rumoca, or rewrite its reference trajectories")
    p.add_argument("action", choices=["check", "references", "list"],
                   help="check: compile every class, check balance, compare each example with its reference "
                        "CSV (exit 1 on a finding); references: re-simulate the examples and rewrite "
                        "Examples/<Example>_ref.csv; list: the library's classes")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("fmu", help="build the FMUs of the cart and the forklift plant (FMI 3.0 and 2.0, ME+CS) into fmu/build/")
    p.add_argument("action", choices=["build", "validate"],
                   help="build: generate, compile and pack both FMUs; validate: fmpy's validator on both "
                        "(exit 1 on a finding)")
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

    p = sub.add_parser("estimate", help="forklift odometry: estimate the path from a sensor log (CSV)")
    p.add_argument("--log", required=True, metavar="FILE.csv", help="sensor log: t,phi1_dot,phi2_dot,beta3[,x,y,theta]")
    p.add_argument("--model", choices=["wls", "ls", "kf1", "kf2", "dm"], default="wls",
                   help="wls: weighted LS slip model (70); ls: plain LS (15); kf1/kf2: Kalman filters (73)/(74); "
                        "dm: differential-drive odometry (81) (default wls)")
    p.add_argument("--robot", metavar="FILE.toml", help="forklift description (default examples/robots/tricycle_forklift.toml)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override l12, l3, r (m) or an estimator parameter k11, k12, k14, k15, k16, k17, k18")
    p.add_argument("--net-rotation", type=_finite_float, default=None, metavar="DEG",
                   help="known net rotation of the closed path in degrees (default: the nearest whole turn)")
    p.add_argument("--csv", metavar="OUT.csv", help="write the estimated path t,x,y,theta")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("simulate-forklift", help="drive the slipping forklift plant on a closed path; write a sensor log")
    p.add_argument("--path", choices=["rectangle", "eight", "turns3"], default="rectangle", help="closed path (default rectangle)")
    p.add_argument("--scenario", choices=["linear", "saturating", "ideal"], default="saturating",
                   help="traction and error sources (default saturating)")
    p.add_argument("--size", type=_finite_float, default=1.0, help="path scale (default 1)")
    p.add_argument("--speed", type=_finite_float, default=2.0, metavar="V", help="driving speed in m/s (default 2)")
    p.add_argument("--seed", type=int, default=0, help="random seed of tyre variation and steering wander")
    p.add_argument("--robot", metavar="FILE.toml", help="forklift description (default examples/robots/tricycle_forklift.toml)")
    p.add_argument("--csv", required=True, metavar="OUT.csv", help="sensor log with truth columns")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("slip-benchmark", help="calibrate all five estimators on synthetic experiments; J on train and test")
    p.add_argument("--scenario", action="append", choices=["linear", "saturating", "ideal"], default=None,
                   help="scenario (repeatable; default linear and saturating)")
    p.add_argument("--train", type=int, default=10, help="training experiments (default 10)")
    p.add_argument("--test", type=int, default=5, help="held-out experiments (default 5)")
    from .wmr import studycli
    studycli.add_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("sweep", help="thresholds over a grid of cart parameters and step heights (local processes or Dask)")
    p.add_argument("--robot", metavar="FILE.toml", help="base cart (default: the wilhelm2007 preset)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=LIST",
                   help="a swept parameter: NAME=a,b,c or NAME=start:stop:count (repeatable), e.g. K=50,146,500,2000")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--step-height", metavar="LIST", help="step heights in m: a,b,c or start:stop:count")
    g.add_argument("--h-over-r", metavar="LIST", help="step heights as h/r: a,b,c or start:stop:count")
    p.add_argument("--quantities", default="static,quasi_static,step,ramp",
                   help="any of static, quasi_static, step, ramp (default all)")
    p.add_argument("--rate", type=_finite_float, default=0.5, metavar="R", help="ramp rate in N m/s (default 0.5)")
    p.add_argument("--out", default="out/sweep", metavar="DIR", help="output folder: sweep.csv (resumable), sweep.json, sweep.png")
    p.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on a dask.distributed cluster, e.g. tcp://host:8786")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("calibrate-kv", help="vertical tyre stiffness k_v that reproduces a threshold")
    _common(p)
    p.add_argument("--target", type=_finite_float, required=True, metavar="T",
                   help="target step-input threshold in N m (the paper: 3.91 at 0.016 m)")

    p = sub.add_parser("run", help="the paper's results: Table II, Figs. 2 and 4-7, out/results.json")
    _common(p, height=False)
    p.add_argument("--out", default="out", metavar="DIR", help="output folder (default out)")

    p = sub.add_parser("bench", help="timings of a climb and a threshold search against a scipy baseline")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--repeat", type=int, default=5, help="repetitions per figure (median is reported)")
    return ap


def _params(args):
    from .params import load_toml, parse_overrides, preset, with_overrides
    base = load_toml(args.robot) if args.robot else preset("wilhelm2007")
    changes = parse_overrides(args.param)
    return with_overrides(base, changes, source="--param") if changes else base


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    return obj


def emit(args, data: dict, text_lines: list[str]):
    if getattr(args, "json", False):
        print(json.dumps(_jsonable(data)))
    else:
        print("\n".join(text_lines))


def write_csv_atomic(path: str, columns: dict[str, np.ndarray], units: dict[str, str]):
    from .fileio import write_csv
    keys = list(columns)
    write_csv(path, [f"{k} [{units.get(k, '')}]" for k in keys], zip(*(columns[k] for k in keys)), fmt="{:.12g}")


# --- commands --------------------------------------------------------------------------------
def cmd_static(args):
    from .statics import rigid_static
    P = _params(args)
    res = rigid_static(P, args.step_height)
    res["params"] = P.to_dict()
    emit(args, res, [
        f"rigid static torque at the base of a {args.step_height * 1e3:.2f} mm step: {res['torque']:.4f} N m",
        f"peak along the climb: {res['torque_peak']:.4f} N m at th = {res['theta_peak_deg']:.3f} deg",
        f"initial contact angle th_init = {res['theta_init_deg']:.3f} deg, T/(m g b) = {res['torque_nd']:.5f}",
    ])


def cmd_climb(args):
    from .simulate import SERIES_UNITS
    from .thresholds import make_input
    P = _params(args)
    tin = make_input(P, args.input, args.torque, args.rate)
    res = _simulate_fn(args.backend)(P, args.step_height, tin, t_max=args.t_max)
    out = res.summary()
    if args.csv:
        write_csv_atomic(args.csv, res.series(), SERIES_UNITS)
        out["csv"] = args.csv
    lines = [f"verdict: {res.verdict}"]
    if res.t_liftoff is not None:
        lines.append(f"ground lift-off at {res.t_liftoff:.4f} s")
    if res.t_top is not None:
        lines.append(f"top of the step at {res.t_top:.4f} s")
    lines += [f"peak radial compression c_max = {out['c_max'] * 1e3:.3f} mm",
              f"largest required corner friction mu_c = {out['mu_max']:.3g} (F_N min {out['F_N_min']:.3g} N)"]
    emit(args, out, lines)


def cmd_min_torque(args):
    from .thresholds import min_torque
    P = _params(args)
    res = min_torque(P, args.step_height, args.input, args.rate, tol=args.tol,
                     simulate_fn=_simulate_fn(args.backend))
    res["backend"] = args.backend
    emit(args, res, [f"minimum {args.input} torque to climb {args.step_height * 1e3:.2f} mm: "
                     f"{res['torque']:.4f} N m (bracket {res['bracket'][0]:.4f} .. {res['bracket'][1]:.4f} N m, "
                     f"{res['simulations']} simulations)"])


def cmd_calibrate(args):
    from .thresholds import calibrate_kv
    P = _params(args)
    res = calibrate_kv(P, args.step_height, args.target)
    emit(args, res, [f"k_v = {res['k_v']:.6g} N/m gives a step threshold of {res['threshold']:.5f} N m "
                     f"at h = {args.step_height} m ({len(res['trials'])} threshold searches)"])


def cmd_modelica(args):
    from . import modelica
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


def cmd_fmu(args):
    from . import fmubuild
    if args.action == "build":
        res = fmubuild.build()
        emit(args, res, [f"wrote {path}" for path in res["fmus"].values()])
        return 0
    from fmpy.validation import validate_fmu
    fmubuild.ensure_built()
    findings = {Path(p).name: validate_fmu(p) for p in fmubuild.ensure_built()["fmus"].values()}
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
    from .wmr.kinematics import Kinematics, mobility_report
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
    from .wmr import kinematics, slip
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
    from .wmr import forklift
    return forklift.load(args.robot) if getattr(args, "robot", None) else forklift.load()


def cmd_estimate(args):
    from .wmr import estimators as E, evaluate as V, logs
    fk = _forklift(args)
    geo = dict(l12=fk.l12, l3=fk.l3, r=fk.r)
    est_params = {}
    for k, v in _pairs(args.param, "--param").items():
        val = _number(v, f"--param {k}")
        if k in geo:
            geo[k] = val
        else:
            est_params[k] = val
    log = logs.read(args.log)
    rot = None if args.net_rotation is None else math.radians(args.net_rotation)
    res = V.estimate(log, args.model, E.Geometry(**geo), est_params, rot)
    out = {"model": args.model, "log": args.log, "final_pose": [float(v) for v in res.final_pose],
           "distance": res.distance, "angle": res.angle, "J": res.J, "J_true": res.J_true,
           "samples": int(log.t.size), "geometry": geo,
           "params": E.Estimator(args.model, E.Geometry(**geo), est_params).params,
           "units": {"final_pose": ["m", "m", "rad"], "distance": "m", "angle": "rad", "J": "1"}}
    if args.csv:
        write_csv_atomic(args.csv, {"t": log.t, "x": res.poses[:, 0], "y": res.poses[:, 1], "theta": res.poses[:, 2]},
                         {"t": "s", "x": "m", "y": "m", "theta": "rad"})
        out["csv"] = args.csv
    emit(args, out, [f"{args.model}: final pose x = {res.final_pose[0]:.3f} m, y = {res.final_pose[1]:.3f} m, "
                     f"theta = {math.degrees(res.final_pose[2]):.2f} deg after {res.distance:.1f} m",
                     f"J = {100 * res.J:.2f} %" + ("" if res.J_true is None else f", J_true = {100 * res.J_true:.2f} %")])


def cmd_simulate_forklift(args):
    from .wmr import forklift as F, logs
    if not 0.2 <= args.size <= 5:
        raise InputError(f"--size must be in [0.2, 5], got {args.size}")
    if not 0.2 <= args.speed <= 4:
        raise InputError(f"--speed must be in [0.2, 4] m/s, got {args.speed}")
    fk = _forklift(args)
    res = F.simulate(fk, F.SCENARIOS[args.scenario], F.Experiment(args.path, args.size, args.speed, args.seed))
    log = logs.from_array(res["log"])
    logs.write(args.csv, log)
    out = {"csv": args.csv, "path": args.path, "scenario": args.scenario, "samples": int(log.t.size),
           "duration": float(log.t[-1]), "final_truth_pose": [float(v) for v in log.truth[-1]],
           "net_rotation": res["net_rotation"]}
    emit(args, out, [f"wrote {args.csv}: {log.t.size} samples, {log.t[-1]:.1f} s ({args.path}, {args.scenario})"])


def cmd_slip_benchmark(args):
    from .wmr import evaluate as V
    if args.train < 1 or args.test < 1:
        raise InputError("--train and --test must be >= 1")
    scen = tuple(args.scenario or ("linear", "saturating"))
    total = len(scen) * (args.train + args.test)
    from tqdm import tqdm
    with tqdm(total=total, desc="simulating experiments", unit="run", disable=args.json or not sys.stderr.isatty()) as bar:
        res = V.benchmark(scen, args.train, args.test, progress=bar.update)
    from .wmr import studycli
    study_lines = studycli.run(args, res)
    lines = []
    for sc, d in res["scenarios"].items():
        lines.append(f"{sc} ({d['description']}): ranking on the test set {', '.join(d['ranking_test'])}")
        for m, e in d["estimators"].items():
            lines.append(f"  {m:4s} J train {100 * e['J_train']:.2f} %  test {100 * e['J_test']:.2f} %  "
                         f"{' '.join(f'{k}={v:.3g}' for k, v in e['params'].items())}")
    emit(args, res, lines + study_lines)


def cmd_sweep(args):
    from . import sweep
    from .params import load_toml, preset
    base = load_toml(args.robot) if args.robot else preset("wilhelm2007")
    params = {}
    for item in args.param:
        if "=" not in item:
            raise InputError(f"--param expects NAME=LIST, got {item!r}")
        k, _, v = item.partition("=")
        params[k.strip()] = sweep.parse_values(v, f"--param {k.strip()}")
    qs = [q.strip() for q in args.quantities.split(",") if q.strip()]
    bad = [q for q in qs if q not in sweep.QUANTITIES]
    if bad or not qs:
        raise InputError(f"--quantities: unknown {bad[0] if bad else '(none)'!r} (static, quasi_static, step, ramp)")
    if args.workers is not None and args.workers < 1:
        raise InputError("--workers must be >= 1")
    heights = sweep.parse_values(args.step_height, "--step-height") if args.step_height else None
    ratios = sweep.parse_values(args.h_over_r, "--h-over-r") if args.h_over_r else None
    points = sweep.grid(base, params, heights, ratios)
    res = sweep.run(points, args.out, quantities=qs, rate=args.rate, workers=args.workers, scheduler=args.scheduler,
                    progress=not args.json)
    failed = [r for r in res["rows"] if r["error"]]
    emit(args, {k: v for k, v in res.items() if k != "rows" or args.json},
         [f"{res['points']} points ({res['resumed']} resumed, {res['computed_now']} computed), "
          f"{len(failed)} without a verdict", f"wrote {res['csv']}, {res['json']}, {res['plot']}"])


def cmd_run(args):
    from .report import run_all
    P = _params(args)
    res = run_all(P, args.out)
    emit(args, {"out": args.out, "results": str(Path(args.out) / "results.json"), "report": res["report"]},
         res["summary_lines"] + [f"wrote {args.out}/ (report.html, results.json, table2.csv, fig*.png)"])


def cmd_bench(args):
    from .bench import run_bench
    res = run_bench(repeat=args.repeat)
    emit(args, res, [f"{k}: {v}" for k, v in res.items()])


COMMANDS = {"static": cmd_static, "climb": cmd_climb, "min-torque": cmd_min_torque,
            "calibrate-kv": cmd_calibrate, "modelica": cmd_modelica,
            "fmu": cmd_fmu, "cosim": cmd_cosim, "mobility": cmd_mobility, "kinematics": cmd_kinematics,
            "estimate": cmd_estimate, "sweep": cmd_sweep, "simulate-forklift": cmd_simulate_forklift, "slip-benchmark": cmd_slip_benchmark, "run": cmd_run, "bench": cmd_bench}


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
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
    return status or 0
