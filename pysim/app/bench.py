"""Benchmark: every climb backend (native, CasADi/IDAS, the FMUs, Modelica) against a baseline of
scipy's solve_ivp on the same model, in one run; the free-wheel model's climb and threshold on the
native backend and on IDAS, in the same run; the climb and threshold with an example drive on native and
on IDAS; the Fig. 7 sweep and a Monte Carlo study on the native
backend.

The baseline integrates the same equations (the CasADi function of the model's accelerations,
evaluated from Python) with ``solve_ivp`` (LSODA, same tolerances), the same contact and top
events (terminal, located by scipy) and the same energy-barrier failure test, so that both sides
answer the same question.  Every figure is the median of ``repeat`` runs.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from ..climb import model
from ..climb.backend import FunctionBackend
from ..core.jit import jit_enabled
from ..climb.params import WILHELM2007
from ..climb.domain import HALF_PI
from ..climb.simulate import DEFAULT_ATOL, DEFAULT_RTOL, energy_barrier, equilibrium
from ..climb.thresholds import make_input, min_torque

__all__ = ["H", "T_CLIMB", "PAPER_TABLE4_US", "UNCERTAINTY_TOLS", "BENCH_BACKENDS", "baseline_simulate", "estimator_cost",
           "fig7_sweep_time", "uncertainty_time", "BAG_HOURS", "BAG_TARGET_MSG_PER_S", "bag_throughput", "backend_times",
           "FREE_BENCH_BACKENDS", "free_backend_times", "DRIVE_BENCH_BACKENDS", "DRIVE_MOTOR", "T_DRIVE",
           "drive_backend_times", "run_bench", "report_bench", "machine", "markdown_table"]

H = 0.016
T_CLIMB = 3.92


def baseline_simulate(params, h, tin, t_max=None):
    """solve_ivp version of `simulate` for step inputs; returns an object with .verdict (and
    .t_end for the threshold search's retry of an undecided run)."""
    from scipy.integrate import solve_ivp

    p = params.vector() + [h]
    accel = model.compiled("accel")
    mon = model.compiled("monitor")
    q0, contact = equilibrium(params, h, tin.T0)
    T = tin.T1
    barrier = energy_barrier(params, h, T, float(q0[0]))
    t, y = tin.t_on, np.array([q0[0], q0[1], 0.0, 0.0])
    t_max = t_max or tin.t_on + 10.0

    def rhs(_t, yy, contact):
        return np.concatenate([yy[2:], np.array(accel(yy[:2], yy[2:], p, contact, T)).ravel()])

    def ev_contact(_t, yy, contact):
        return float(mon(yy[:2], yy[2:], p, T)[0])

    def ev_top(_t, yy, contact):
        return yy[0] - HALF_PI

    def ev_fail(_t, yy, contact):
        Hn = float(mon(yy[:2], yy[2:], p, T)[2])
        return -1.0 if barrier.proves_failure(np.array([yy[0]]), np.array([Hn]))[0] else 1.0

    for ev in (ev_contact, ev_top, ev_fail):
        ev.terminal = True
    ev_top.direction = -1
    ev_fail.direction = -1
    ev_contact.direction = -1 if contact else 1
    verdict = "undecided"
    if ev_fail(t, y, contact) < 0:
        return type("R", (), {"verdict": "failed", "t_end": t, "torque_input": tin})
    while t < t_max:
        sol = solve_ivp(rhs, (t, t_max), y, method="LSODA", rtol=DEFAULT_RTOL, atol=DEFAULT_ATOL,
                        events=(ev_contact, ev_top, ev_fail), args=(contact,))
        if sol.status == -1:
            raise RuntimeError(sol.message)
        t, y = sol.t[-1], sol.y[:, -1]
        if sol.status == 0:
            break
        if sol.t_events[1].size:
            verdict = "climbed"
            break
        if sol.t_events[2].size:
            verdict = "failed"
            break
        contact = 1 - contact
        ev_contact.direction = -1 if contact else 1        # lift-off: d falls; touch-down: d rises
        y = sol.y_events[0][0]
        t = sol.t_events[0][0]
    return type("R", (), {"verdict": verdict, "t_end": t, "torque_input": tin})


def _median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


# Gracia & Tornero (2007), Table 4: computing time per sample (printed "ns"; for Matlab in 2007 the
# figures are far more plausibly microseconds, see docs/model.md)
PAPER_TABLE4_US = {"wls": 46.0, "kf2": 55.0, "dm": 0.8, "kf1": 51.0}


def estimator_cost(repeat: int = 5, n: int = 4000) -> dict:
    """Per-sample time of every estimator, streaming (one step() call a sample, the baseline) and
    over a whole log (run()), beside the paper's Table 4."""
    from ..wmr import estimators as E, forklift as F
    geo = E.geometry_from_forklift(F.load())
    rng = np.random.default_rng(0)
    p1, p2, b = rng.normal(-9, 1, n), rng.normal(-9, 1, n), rng.uniform(-1, 1, n)
    out = {}
    for m in E.MODELS:
        est = E.Estimator(m, geo)
        est.run(p1, p2, b)                                       # warm up (compile)
        whole = _median_time(lambda: est.run(p1, p2, b), repeat) / n
        st = E.Estimator(m, geo, compiled=False)
        k = min(n, 1000)

        def stream():
            st.reset()
            for i in range(k):
                st.step(p1[i], p2[i], b[i])
        per = _median_time(stream, repeat) / k
        out[m] = {"streaming_us": per * 1e6, "whole_log_us": whole * 1e6, "ratio_streaming_to_whole": per / whole,
                  "paper_table4_us": PAPER_TABLE4_US.get(m),
                  "below_paper": (whole * 1e6 < PAPER_TABLE4_US[m]) if m in PAPER_TABLE4_US else None}
    return out


def fig7_sweep_time(workers: int = 2, n_h: int = 30) -> dict:
    """Wall time of the Fig. 7 sweep: 4 K values x n_h step heights, step thresholds on the native
    backend, local processes; simulations per threshold with and without bracket continuation.
    The time is the whole ``sweep.run`` (CSV, JSON and the plot included); matplotlib is imported
    before (about 1 s once per process, not part of a sweep)."""
    import tempfile
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401
    from ..studies import sweep
    pts = sweep.grid(WILHELM2007, {"K": [50.0, 146.0, 500.0, 2000.0]}, None,
                     [float(v) for v in np.round(np.linspace(0.05, 0.5, n_h), 6)])
    out = {"points": len(pts), "workers": workers, "backend": "native", "target_s": 2.0, "runs": 2,
           "timing": "best of 2 runs of each, alternating (the first sweep of a process pays for loading "
                     "plotting and process-pool machinery)"}
    for rep in range(2):
        for key, cont in (("", True), ("cold_", False)):
            with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
                t0 = time.perf_counter()
                res = sweep.run(pts, tmp, quantities=("step",), workers=workers, progress=False, continuation=cont)
                wall = time.perf_counter() - t0
            out[f"{key}wall_s"] = min(wall, out.get(f"{key}wall_s", math.inf))
            out[f"{key}simulations_per_threshold"] = res["simulations_per_threshold"].get("step")
            out[f"{key}without_threshold"] = sum(1 for r in res["rows"] if r["error"])
    out["without_threshold_reasons"] = {
        "tyre compression reaches h": sum(1 for r in res["rows"] if "compression" in r["error"]),
        "the wheel leaves the corner": sum(1 for r in res["rows"] if "leaves the corner" in r["error"]),
        "other": sum(1 for r in res["rows"] if r["error"] and "compression" not in r["error"]
                     and "leaves the corner" not in r["error"])}
    return out


BAG_HOURS = 1.0
BAG_TARGET_MSG_PER_S = 200_000


def bag_throughput(hours: float = BAG_HOURS, storages=("sqlite3", "mcap")) -> dict:
    """Reading a long ROS 2 bag (100 Hz JointState of both drive wheels and the steering, 100 Hz Imu:
    360 000 + 360 000 messages an hour) into a log and running the WLS on it, per storage format:
    messages per second of the whole (read + WLS + pose), the time of every estimator on the log,
    and the peak memory of read + WLS (tracemalloc: Python and numpy allocations, in a run of its
    own since tracing slows it down); beside it the library's reader alone on the same bag (every
    message fetched, none decoded), the floor of any reader built on it.  Wall and CPU time (the process's, which a shared machine's
    other load inflates less) are both reported."""
    import tempfile
    import tracemalloc
    from ..wmr import estimators as E, forklift as F, logs, rosbag
    n = int(round(hours * 3600 * 100))
    t = np.arange(n) * 0.01
    beta = 0.4 * np.sin(2 * math.pi * t / 60.0)                  # a slow slalom, 2 m/s
    geo = E.geometry_from_forklift(F.load())
    w = -np.tan(beta) * 2.0 / geo.l3
    log = logs.Log(t, -(2.0 + geo.l12 * w) / geo.r, -(2.0 - geo.l12 * w) / geo.r, beta, None)
    out = {"hours": hours, "samples": n, "messages": 2 * n, "target_messages_per_s": BAG_TARGET_MSG_PER_S,
           "what": "read_bag (JointState + Imu) + WLS velocities + pose integration", "storages": {}}
    with tempfile.TemporaryDirectory(prefix="bench_bag_") as tmp:
        for storage in storages:
            path = f"{tmp}/hour_{storage}"
            t0 = time.perf_counter()
            rosbag.write_sensor_bag(path, log, storage=storage, yaw_rate=w)
            write_s = time.perf_counter() - t0

            def read_wls():
                br = rosbag.read_bag(path)
                vel = E.Estimator("wls", geo).run(br.log.phi1, br.log.phi2, br.log.beta)
                return br, E.integrate(br.log.t, vel)
            best = best_cpu = math.inf
            for _ in range(2):
                t0, c0 = time.perf_counter(), time.process_time()
                br, poses = read_wls()
                best = min(best, time.perf_counter() - t0)
                best_cpu = min(best_cpu, time.process_time() - c0)
            # the library's reader alone on the same bag (every message fetched, nothing decoded)
            from rosbags.highlevel import AnyReader
            t0, c0 = time.perf_counter(), time.process_time()
            with AnyReader([Path(path)]) as rd:
                for c in rd.connections:
                    for _ in c.owner.messages(connections=[c]):
                        pass
            lib_wall, lib_cpu = time.perf_counter() - t0, time.process_time() - c0
            est = {}
            for m in E.MODELS:
                t0 = time.perf_counter()
                E.Estimator(m, geo).run(br.log.phi1, br.log.phi2, br.log.beta)
                est[m] = time.perf_counter() - t0
            del br, poses
            tracemalloc.start()
            read_wls()
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            out["storages"][storage] = {"write_s": write_s, "read_wls_s": best, "messages_per_s": 2 * n / best,
                                        "read_wls_cpu_s": best_cpu, "messages_per_cpu_s": 2 * n / best_cpu,
                                        "library_read_only_messages_per_s": 2 * n / lib_wall,
                                        "library_read_only_messages_per_cpu_s": 2 * n / lib_cpu,
                                        "estimators_s": est, "peak_memory_MB": peak / 2 ** 20,
                                        "peak_bytes_per_sample": peak / n}
    first = out["storages"][storages[0]]
    out.update(storage=storages[0], messages_per_s=first["messages_per_s"], peak_memory_MB=first["peak_memory_MB"],
               messages_per_cpu_s=first["messages_per_cpu_s"], load_average_1min=os.getloadavg()[0],
               meets_target=first["messages_per_s"] >= BAG_TARGET_MSG_PER_S)
    return out


UNCERTAINTY_TOLS = ("m=0.5", "c_y=0.24:0.26", "K=130:160", "k_v=60000:67000")


def uncertainty_time(samples: int = 1000, workers: int = 2) -> dict:
    """Wall time of a Monte Carlo of the 16 mm step threshold (and static torque) on the native
    backend, local processes."""
    from ..studies import uncertainty as U
    t0 = time.perf_counter()
    res = U.run(WILHELM2007, H, [U.parse_tolerance(t) for t in UNCERTAINTY_TOLS], samples=samples,
                quantities=("static", "step"), workers=workers, progress=False)
    st = res["statistics"]["step"]
    return {"wall_s": time.perf_counter() - t0, "samples": samples, "workers": workers, "target_s": 15.0,
            "tolerances": list(UNCERTAINTY_TOLS), "simulations_per_threshold": res["simulations_per_threshold"]["step"],
            "step_mean": st.get("mean"), "step_std": st.get("std"), "step_q05": st["quantiles"]["0.05"],
            "step_q95": st["quantiles"]["0.95"], "errors": res["errors"],
            "static_std_mc": res["static_first_order"]["mc_std"], "static_std_first_order": res["static_first_order"]["std"]}


BENCH_BACKENDS = ("native", "casadi", "fmu-cs", "fmu-me", "modelica", "scipy")
# repetitions per backend relative to ``repeat``: (climbs, threshold searches); the fast ones more
# often (their times are sub-millisecond and a loaded machine is noisy), the slow ones less
_REPS = {"native": (40, 4), "casadi": (1, 1), "fmu-cs": (1, 0.5), "fmu-me": (0.5, 0.2), "modelica": (0.5, 0.2),
         "scipy": (1, 0.5)}


def backend_times(name: str, repeat: int, threshold: bool = True) -> dict:
    """Median wall time of the 16 mm climb and (``threshold``) of the 16 mm step-threshold search on
    one backend."""
    from .. import backends as B
    P = WILHELM2007
    tin = make_input(P, "step", T_CLIMB)
    if name == "scipy":
        be = FunctionBackend("scipy", "solve_ivp baseline",
                             lambda: lambda pp, hh, ti, **kw: baseline_simulate(pp, hh, ti, kw.get("t_max")))
    else:
        be = B.get(name)
    first = be.simulate(P, H, tin)            # warm up: compile, build or extract, both verdicts
    be.simulate(P, H, make_input(P, "step", 3.5))
    rc, rt = (max(1, int(round(f * repeat))) for f in _REPS[name])
    climb = _median_time(lambda: be.simulate(P, H, tin), rc)
    if not threshold:
        return {"climb_s": climb, "verdict": first.verdict, "repeats": [rc, 0]}
    thr = {}

    def search():
        thr.update(min_torque(P, H, "step", backend=be))
    wall = _median_time(search, rt)
    return {"climb_s": climb, "threshold_s": wall, "simulations_per_threshold": thr["simulations"],
            "threshold": thr["torque"], "verdict": first.verdict, "repeats": [rc, rt]}


FREE_BENCH_BACKENDS = ("native", "casadi")
FREE_MU = 1.2
FREE_SCAN = 0.5          # N m: the bench's free-wheel threshold scan (8 points over the 16 mm range, then bisection)
# repetitions of the free-wheel climb and threshold per backend, relative to ``repeat``
_FREE_REPS = {"native": (40, 4), "casadi": (1, 0.2)}


def free_backend_times(name: str, repeat: int) -> dict:
    """Median wall time of the free-wheel model's 16 mm climb (step to T_CLIMB, corner friction
    FREE_MU: it slips, then climbs) and of its 16 mm step-threshold search (1e-3 N m) on one backend: the
    search as the issue that set the targets measured it, a bracket scan of FREE_SCAN N m (coarse) and
    bisection; min-torque's default scan (0.01 N m, some 300 runs) costs correspondingly more."""
    from .. import backends as B
    from ..climb.freesim import FreeOptions, min_torque_free
    P = WILHELM2007
    sim = B.free_simulator(name)
    opts = FreeOptions(mu=FREE_MU)
    tin = make_input(P, "step", T_CLIMB)
    first = sim(P, H, tin, opts)              # warm up: compile or build, both verdicts
    sim(P, H, make_input(P, "step", 2.9), opts)
    rc, rt = (max(1, int(round(f * repeat))) for f in _FREE_REPS[name])
    climb = _median_time(lambda: sim(P, H, tin, opts), rc)
    thr = {}

    def search():
        thr.update(min_torque_free(P, H, opts, "step", simulate=sim, resolution=FREE_SCAN))
    threshold = _median_time(search, rt)
    return {"free_climb_s": climb, "free_threshold_s": threshold, "free_simulations_per_threshold": thr["simulations"],
            "free_threshold": thr["torque"], "free_verdict": first.verdict, "free_t_top": first.t_top,
            "free_slip_distance": float(first.slip_distance[-1]), "free_repeats": [rc, rt]}


DRIVE_BENCH_BACKENDS = ("native", "casadi", "fmu-cs", "modelica")
DRIVE_MOTOR = "maxon_353297"     # the driven case: this example drive, current algebraic (as every threshold search)
T_DRIVE = 4.3                    # N m: the driven climb's step command (its threshold is 4.110 N m)
_DRIVE_REPS = {"native": (20, 2), "casadi": (1, 0.2), "fmu-cs": (0.2, 0.2), "modelica": (0.2, 0.2)}   # one of each


def drive_backend_times(name: str, repeat: int) -> dict:
    """Median wall time of the 16 mm climb with the DRIVE_MOTOR drive (step command T_DRIVE) and of its
    16 mm step-threshold search (1e-3 N m) on one backend (backends.with_drive)."""
    from .. import backends as B
    from ..climb.drive import Drive, load_motor
    P = WILHELM2007
    be = B.with_drive(Drive(load_motor(DRIVE_MOTOR), inductance=False), name)
    tin = make_input(P, "step", T_DRIVE)
    first = be.simulate(P, H, tin)            # warm up: compile or build, both verdicts
    be.simulate(P, H, make_input(P, "step", 3.5))
    rc, rt = (max(1, int(round(f * repeat))) for f in _DRIVE_REPS[name])
    climb = _median_time(lambda: be.simulate(P, H, tin), rc)
    thr = {}

    def search():
        thr.update(min_torque(P, H, "step", backend=be))
    threshold = _median_time(search, rt)
    return {"driven_climb_s": climb, "driven_threshold_s": threshold,
            "driven_simulations_per_threshold": thr["simulations"], "driven_threshold": thr["torque"],
            "driven_verdict": first.verdict, "driven_t_top": first.t_top,
            "driven_peak_current": first.stats["drive"]["peak_current"], "driven_repeats": [rc, rt]}


def run_bench(repeat: int = 5, sweep: bool = True, uncertainty: bool = True, bag: bool = True) -> dict:
    """The benchmark of ``make bench``: per backend the median wall times (s) of one climb and one
    threshold search, measured in the same run, with their speed-ups against the scipy baseline;
    the Fig. 7 sweep on 2 workers; a 1000-sample uncertainty run; the estimator cost per sample;
    reading a one-hour ROS 2 bag with the WLS (``bag.messages_per_s``, ``bag.peak_memory_MB``)."""
    from .. import backends as B
    per = {name: backend_times(name, repeat) for name in BENCH_BACKENDS}
    for name in FREE_BENCH_BACKENDS:
        per[name].update(free_backend_times(name, repeat))
    for name in DRIVE_BENCH_BACKENDS:
        per[name].update(drive_backend_times(name, repeat))
    base = per["scipy"]
    for name, v in per.items():
        v["climb_speedup_vs_scipy"] = base["climb_s"] / v["climb_s"]
        v["threshold_speedup_vs_scipy"] = base["threshold_s"] / v["threshold_s"]
    nat, ida = per["native"], per["casadi"]
    nat["free_climb_speedup_vs_casadi"] = ida["free_climb_s"] / nat["free_climb_s"]
    nat["free_threshold_speedup_vs_casadi"] = ida["free_threshold_s"] / nat["free_threshold_s"]
    nat["driven_climb_speedup_vs_casadi"] = ida["driven_climb_s"] / nat["driven_climb_s"]
    nat["driven_threshold_speedup_vs_casadi"] = ida["driven_threshold_s"] / nat["driven_threshold_s"]
    climb_default, thr_default = B.DEFAULT, B.THRESHOLD_DEFAULT
    climb, thr = per[climb_default]["climb_s"], per[thr_default]["threshold_s"]
    return {
        "backends": per,
        "default_backends": {"climb": climb_default, "threshold": thr_default},
        "climb_s": climb, "threshold_s": thr,
        "baseline_climb_s": base["climb_s"], "baseline_threshold_s": base["threshold_s"],
        "speedup_climb": base["climb_s"] / climb, "speedup_threshold": base["threshold_s"] / thr,
        "fmu_cs_climb_s": per["fmu-cs"]["climb_s"], "fmu_cs_threshold_s": per["fmu-cs"]["threshold_s"],
        "ratio_fmu_cs_climb": per["fmu-cs"]["climb_s"] / climb, "ratio_fmu_cs_threshold": per["fmu-cs"]["threshold_s"] / thr,
        "modelica_climb_s": per["modelica"]["climb_s"], "modelica_threshold_s": per["modelica"]["threshold_s"],
        "ratio_modelica_climb": per["modelica"]["climb_s"] / climb,
        "ratio_modelica_threshold": per["modelica"]["threshold_s"] / thr,
        "targets": {"native_climb_s": 0.0005, "native_climb_speedup_vs_scipy": 200.0, "native_threshold_s": 0.01,
                    "native_threshold_speedup_vs_scipy": 100.0, "fig7_sweep_wall_s": 2.0, "uncertainty_wall_s": 15.0,
                    "native_free_climb_s": 0.003, "native_free_climb_speedup_vs_casadi": 100.0,
                    "native_free_threshold_s": 0.06},
        "target_climb_s": 0.0005, "target_threshold_s": 0.01,
        "fig7_sweep": fig7_sweep_time() if sweep else None,
        "uncertainty": uncertainty_time() if uncertainty else None,
        "repeat": repeat, "case": f"h = {H} m, step {WILHELM2007.T0} -> {T_CLIMB} N m at t_step, until the top; "
                                  f"threshold: 16 mm step input to 1e-3 N m; free-wheel model (backends.*.free_*): "
                                  f"the same climb and threshold with corner friction {FREE_MU:g}; driven "
                                  f"(backends.*.driven_*): the {DRIVE_MOTOR} drive (current algebraic), climb with "
                                  f"a {T_DRIVE} N m step command and its step threshold",
        "estimator_cost_per_sample": estimator_cost(repeat),
        "bag": bag_throughput() if bag else None,
        "jit": jit_enabled(),
        "machine": machine(),
    }


def report_bench(equivalence: dict, fig7: dict | None = None) -> dict:
    """The benchmark section of ``make run``'s report without a second full benchmark: the native
    backend (climb and cold threshold search) and the scipy baseline's climb timed here (one
    repetition each); CasADi/IDAS, the FMUs and Modelica from the climbs and threshold searches the
    report's toolchain section already timed (``equivalence``: wall_climb_s, wall_threshold_s,
    simulations and how the search started, of the same 16 mm case); the Fig. 7 timing of the same
    run (``fig7``) and the estimators' cost per sample.  ``make bench`` times every threshold
    search cold, the scipy baseline's too, with medians of several repetitions."""
    per = {"native": backend_times("native", 1), "scipy": backend_times("scipy", 1, threshold=False)}
    for name, e in equivalence.items():
        per[name] = {"climb_s": e["wall_climb_s"], "threshold_s": e["wall_threshold_s"],
                     "simulations_per_threshold": e["simulations"], "threshold": e["threshold"],
                     "search": e["search"], "verdict": e["verdict"], "repeats": [1, 1],
                     "source": "the report's toolchain section"}
    base = per["scipy"]
    for v in per.values():
        v["climb_speedup_vs_scipy"] = base["climb_s"] / v["climb_s"]
    per = {name: per[name] for name in BENCH_BACKENDS if name in per}
    return {"backends": per, "repeat": 1, "target_climb_s": 0.0005, "target_threshold_s": 0.01,
            "fig7_report": fig7, "estimator_cost_per_sample": estimator_cost(1), "jit": jit_enabled(),
            "machine": machine(),
            "case": f"h = {H} m, step {WILHELM2007.T0} -> {T_CLIMB} N m at t_step, until the top; threshold: 16 mm "
                    f"step input to 1e-3 N m; one repetition each (make bench: medians of several, every threshold "
                    f"search cold, the scipy baseline's too)"}


def machine() -> dict:
    """The machine the benchmark ran on: CPU, cores, load, Python."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "python": platform.python_version(), "cores": os.cpu_count(), "system": platform.system(),
            "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None}


def markdown_table(res: dict) -> str:
    """The README's benchmark table from a ``make bench`` result (``pysim bench --table FILE``)."""
    be = res["backends"]
    rows = ["| backend | one 16 mm climb | x scipy | 16 mm step threshold (1e-3 N m) | x scipy | simulations |",
            "|---|---|---|---|---|---|"]
    for name in BENCH_BACKENDS:
        v = be[name]
        rows.append(f"| {name} | {_ms(v['climb_s'])} | {v['climb_speedup_vs_scipy']:.3g} | {_ms(v['threshold_s'])} | "
                    f"{v['threshold_speedup_vs_scipy']:.3g} | {v['simulations_per_threshold']} |")
    f7, un, m = res.get("fig7_sweep"), res.get("uncertainty"), res["machine"]
    lines = ["\n".join(rows), ""]
    nat, ida = be["native"], be["casadi"]
    if "free_climb_s" in nat and "free_climb_s" in ida:
        lines.append(f"Free-wheel model (16 mm, corner friction {FREE_MU:g}): one climb {_ms(nat['free_climb_s'])} native, "
                     f"{_ms(ida['free_climb_s'])} IDAS (x{nat['free_climb_speedup_vs_casadi']:.0f}); the step threshold "
                     f"{_ms(nat['free_threshold_s'])} native, {_ms(ida['free_threshold_s'])} IDAS "
                     f"({nat['free_simulations_per_threshold']} simulations).")
    if "driven_climb_s" in nat and "driven_climb_s" in ida:
        lines.append(f"With the {DRIVE_MOTOR} drive (16 mm, {T_DRIVE} N m command): one climb "
                     f"{_ms(nat['driven_climb_s'])} native, {_ms(ida['driven_climb_s'])} IDAS "
                     f"(x{nat['driven_climb_speedup_vs_casadi']:.0f}); the step threshold {_ms(nat['driven_threshold_s'])} "
                     f"native, {_ms(ida['driven_threshold_s'])} IDAS ({nat['driven_simulations_per_threshold']} "
                     f"simulations)" + (f"; Modelica (rumoca) {_ms(be['modelica']['driven_climb_s'])} and "
                                        f"{_ms(be['modelica']['driven_threshold_s'])}"
                                        if "driven_climb_s" in be.get("modelica", {}) else "") + ".")
    if f7:
        lines.append(f"Fig. 7 sweep (120 step thresholds, native, {f7['workers']} processes): {f7['wall_s']:.2f} s with "
                     f"bracket continuation ({f7['simulations_per_threshold']:.1f} simulations per threshold), "
                     f"{f7['cold_wall_s']:.2f} s cold ({f7['cold_simulations_per_threshold']:.1f}); "
                     f"{f7['without_threshold']} points have no threshold in the model's domain.")
    if un:
        lines.append(f"Monte Carlo of the 16 mm step threshold ({un['samples']} samples, {un['workers']} processes, "
                     f"tolerances {', '.join(un['tolerances'])}): {un['wall_s']:.1f} s, "
                     f"{un['simulations_per_threshold']:.1f} simulations per threshold.")
    bg = res.get("bag")
    if bg:
        lines.append(f"ROS 2 bag, one hour at 100 Hz ({bg['messages']} JointState and Imu messages), read + WLS: " +
                     ", ".join(f"{k} {v['messages_per_s'] / 1e3:.0f} k messages/s ({v['read_wls_s']:.2f} s; "
                               f"{v['messages_per_cpu_s'] / 1e3:.0f} k per CPU second, the library's reader alone "
                               f"{v['library_read_only_messages_per_cpu_s'] / 1e3:.0f} k; peak "
                               f"{v['peak_memory_MB']:.0f} MB)" for k, v in bg["storages"].items()) +
                     f" (target {bg['target_messages_per_s'] / 1e3:.0f} k messages/s).")
    lines.append(f"Machine: {m['cpu']}, {m['cores']} cores, Python {m['python']}, load average "
                 f"{m['load_average_1min']:.1f} during the run (the machine was shared).")
    return "\n".join(lines)


def _ms(s: float) -> str:
    return f"{s * 1e3:.3g} ms" if s < 1 else f"{s:.3g} s"
