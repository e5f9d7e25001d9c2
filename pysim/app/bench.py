"""Benchmark: CasADi/IDAS against a baseline of scipy's solve_ivp on the same model, in one run.

The baseline integrates the same equations (the CasADi function of the model's accelerations,
evaluated from Python) with ``solve_ivp`` (LSODA, same tolerances), the same contact and top
events (terminal, located by scipy) and the same energy-barrier failure test, so that both sides
answer the same question.  Every figure is the median of ``repeat`` runs.
"""

from __future__ import annotations

import platform
import statistics
import time

import numpy as np

from ..climb import model
from ..climb.backend import FunctionBackend
from ..core.jit import jit_enabled
from ..climb.params import WILHELM2007
from ..climb.domain import HALF_PI
from ..climb.simulate import DEFAULT_ATOL, DEFAULT_RTOL, energy_barrier, equilibrium, simulate
from ..climb.thresholds import make_input, min_torque

__all__ = ["H", "T_CLIMB", "baseline_simulate", "PAPER_TABLE4_US", "estimator_cost", "fig7_sweep_time",
           "run_bench"]

H = 0.016
T_CLIMB = 3.92


def baseline_simulate(params, h, tin, t_max=None):
    """solve_ivp version of `simulate` for step inputs; returns an object with .verdict."""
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
        return type("R", (), {"verdict": "failed"})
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
    return type("R", (), {"verdict": verdict})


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
    """Wall time of the Fig. 7 sweep: 4 K values x n_h step heights, step thresholds, local processes."""
    import tempfile
    from ..studies import sweep
    pts = sweep.grid(WILHELM2007, {"K": [50.0, 146.0, 500.0, 2000.0]}, None,
                     [float(v) for v in np.round(np.linspace(0.05, 0.5, n_h), 6)])
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        t0 = time.perf_counter()
        res = sweep.run(pts, tmp, quantities=("step",), workers=workers, progress=False)
        wall = time.perf_counter() - t0
    return {"points": len(pts), "workers": workers, "wall_s": wall, "target_s": 20.0,
            "undecided": sum(1 for r in res["rows"] if r["error"])}


def run_bench(repeat: int = 5, sweep: bool = True) -> dict:
    """The benchmark of ``make bench``: median wall times (s) of one climb and one threshold search per
    backend beside the scipy baseline of the same run, the Fig. 7 sweep and the estimator cost."""
    from .. import backends as B
    fmu_cs, mo = B.get("fmu-cs"), B.get("modelica")
    baseline = FunctionBackend("scipy", "solve_ivp baseline", lambda: lambda pp, hh, ti, **kw: baseline_simulate(pp, hh, ti))
    P = WILHELM2007
    tin = make_input(P, "step", T_CLIMB)
    simulate(P, H, tin)                      # compile / warm up
    assert baseline_simulate(P, H, tin).verdict == "climbed"
    climb = _median_time(lambda: simulate(P, H, tin), repeat)
    base_climb = _median_time(lambda: baseline_simulate(P, H, tin), repeat)
    thr = _median_time(lambda: min_torque(P, H, "step"), repeat)
    base_thr = _median_time(lambda: min_torque(P, H, "step", backend=baseline), max(1, repeat // 2))
    fmu_cs.simulate(P, H, tin)               # build / extract the FMU
    fmu_climb = _median_time(lambda: fmu_cs.simulate(P, H, tin), repeat)
    fmu_thr = _median_time(lambda: min_torque(P, H, "step", backend=fmu_cs), max(1, repeat // 2))
    mo.simulate(P, H, tin)                   # compile once
    mo_climb = _median_time(lambda: mo.simulate(P, H, tin), max(1, repeat // 2))
    mo_thr = _median_time(lambda: min_torque(P, H, "step", backend=mo), 1)
    return {
        "climb_s": climb, "threshold_s": thr,
        "baseline_climb_s": base_climb, "baseline_threshold_s": base_thr,
        "speedup_climb": base_climb / climb, "speedup_threshold": base_thr / thr,
        "fmu_cs_climb_s": fmu_climb, "fmu_cs_threshold_s": fmu_thr,
        "ratio_fmu_cs_climb": fmu_climb / climb, "ratio_fmu_cs_threshold": fmu_thr / thr,
        "modelica_climb_s": mo_climb, "modelica_threshold_s": mo_thr,
        "ratio_modelica_climb": mo_climb / climb, "ratio_modelica_threshold": mo_thr / thr,
        "target_climb_s": 0.005, "target_threshold_s": 0.1,
        "fig7_sweep": fig7_sweep_time() if sweep else None,
        "repeat": repeat, "case": f"h = {H} m, step {P.T0} -> {T_CLIMB} N m at t_step, until the top",
        "estimator_cost_per_sample": estimator_cost(repeat),
        "jit": jit_enabled(),
        "machine": {"cpu": platform.processor() or platform.machine(), "python": platform.python_version(),
                    "cores": __import__("os").cpu_count()},
    }
