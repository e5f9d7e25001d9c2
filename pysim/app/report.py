"""`make run`: the paper's results for a cart (default: the wilhelm2007 preset) into an output folder.

Writes results.json (every number), table2.csv / table2.md (Table II reproduction) and the figures
fig2_static_map.png, fig4_energy.png, fig5_compression.png, fig6_vertical_forces.png,
fig_friction.png and fig7_nondimensional.png; for the forklift slip odometry slip_benchmark.json,
fig_slip_paths_{rectangle,eight,turns3}.png and fig_slip_sensors.png.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..core.version import __version__
from ..core.errors import InputError, SimulationError
from ..core.fileio import write_csv, write_json
from ..core.resources import robots_dir
from ..climb.params import STEP_HEIGHTS_PAPER, CartParams
from ..climb.simulate import simulate
from ..climb.statics import nondimensional_static, quasi_static_threshold, rigid_static
from ..climb.thresholds import make_input, min_torque

__all__ = ["plot_beyond", "RAMP_RATE", "FIG7_K", "FIG7_H_OVER_R", "STIFF", "PUBLISHED", "table2", "fig7", "plot_all",
           "slip_odometry", "slip_bag_path", "run_all"]

RAMP_RATE = 0.5            # N m/s, Table II ramp input
FIG7_K = (50.0, 146.0, 500.0, 2000.0)
FIG7_H_OVER_R = tuple(np.round(np.linspace(0.05, 0.5, 10), 4))
STIFF = 1e6                # N/m, the "rigid" comparison wheel of Figs. 4 and 6

# Published numbers (Wilhelm et al. 2007, Table II and Figs. 5-6): experiment (mean, +-), the
# paper's own simulation, the static torque (mean, +-).
PUBLISHED = {
    "0.00842": {"static": (3.53, 0.29), "step_experiment": (2.67, 0.05), "step_simulation": 2.67,
                "ramp_experiment": (3.23, 0.13), "ramp_simulation": 3.19},
    "0.016": {"static": (4.63, 0.43), "step_experiment": (3.89, 0.06), "step_simulation": 3.91,
              "ramp_experiment": (5.07, 0.17), "ramp_simulation": 4.44,
              "t_liftoff": 3.07, "t_top_elastic": 3.66, "t_top_rigid": 3.86},
}
# Thresholds this project predicted before the paper's values for these cells were available to
# it (recorded 2026-12-15, in the closing note of the step-climbing core): a historical record, shown
# beside today's values.  The 16 mm step threshold is no prediction: k_v is calibrated on it.
BLIND_PREDICTIONS = {("0.00842", "step"): 2.622, ("0.00842", "ramp"): 3.206, ("0.016", "ramp"): 4.453}
CALIBRATED = ("0.016", "step")


def table2_cells(rows: list[dict]) -> list[dict]:
    """Table II cell by cell: published experiment and simulation, this project's threshold (N m),
    the differences in percent, and whether the cell was predicted blind or calibrated."""
    cells = []
    for r in rows:
        key = f"{r['step_height']:g}"
        pub = PUBLISHED.get(key, {})
        for kind in ("step", "ramp"):
            exp, sim, ours = pub.get(f"{kind}_experiment"), pub.get(f"{kind}_simulation"), r[kind]
            cells.append({
                "step_height": r["step_height"], "input": kind, "experiment": exp, "paper_simulation": sim,
                "project": ours, "blind_prediction": BLIND_PREDICTIONS.get((key, kind)),
                "calibrated": (key, kind) == CALIBRATED,
                "project_vs_experiment_percent": 100 * (ours / exp[0] - 1) if exp else None,
                "project_vs_paper_simulation_percent": 100 * (ours / sim - 1) if sim else None,
                "paper_simulation_vs_experiment_percent": 100 * (sim / exp[0] - 1) if exp and sim else None,
            })
    return cells


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _label(ax, xlabel: str, ylabel: str, title: str, legend: dict | None = None, grid_which: str = "major"):
    """Axis labels (with units), title, legend and grid: the same finish for every figure."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(**(legend or {}))
    ax.grid(alpha=0.3, which=grid_which)


def _save(fig, path: Path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    _plt().close(fig)


def _progress(iterable, total, desc):
    try:
        from tqdm import tqdm
        return tqdm(iterable, total=total, desc=desc, file=sys.stderr, disable=not sys.stderr.isatty())
    except ImportError:
        return iterable


def table2(P: CartParams) -> list[dict]:
    """The rows of the paper's Table II computed for a cart: static torques, step and ramp
    thresholds (N m) at both step heights."""
    rows = []
    for h in _progress(STEP_HEIGHTS_PAPER, len(STEP_HEIGHTS_PAPER), "Table II"):
        st = rigid_static(P, h)
        qs = quasi_static_threshold(P, h)
        step = min_torque(P, h, "step")
        ramp = min_torque(P, h, "ramp", RAMP_RATE)
        rows.append({
            "step_height": h, "static": st["torque"], "quasi_static_elastic": qs["torque"],
            "step": step["torque"], "step_bracket": step["bracket"],
            "ramp": ramp["torque"], "ramp_bracket": ramp["bracket"], "ramp_rate": RAMP_RATE,
            "step_vs_static_percent": 100 * (step["torque"] / st["torque"] - 1),
            "published": PUBLISHED.get(f"{h:g}", {}),
        })
    return rows


def fig7(P: CartParams) -> dict:
    """Non-dimensional static and dynamic (step) thresholds over h/r for several K, on the threshold
    backend (native: the same verdicts as IDAS, tests/native)."""
    from .. import backends
    be = backends.get(backends.THRESHOLD_DEFAULT)
    out = {"h_over_r": list(FIG7_H_OVER_R), "static": [], "dynamic": {}, "failed": [], "backend": be.name}
    mgb = P.m * P.g * P.b
    out["static"] = [rigid_static(P, x * P.r)["torque"] / mgb for x in FIG7_H_OVER_R]
    jobs = [(K, x) for K in FIG7_K for x in FIG7_H_OVER_R]
    for K in FIG7_K:
        out["dynamic"][str(K)] = []
    for K, x in _progress(jobs, len(jobs), "Fig. 7 thresholds"):
        cart = P.replace(K=K)
        try:
            T = min_torque(cart, x * P.r, "step", tol=1e-3, backend=be)["torque"] / mgb
        except (SimulationError, InputError) as exc:        # no threshold there: shown as a gap, with the reason
            out["failed"].append({"K": K, "h_over_r": x, "reason": str(exc), **_free_fill(cart, x * P.r, mgb)})
            T = math.nan
        out["dynamic"][str(K)].append(T)
    return out


def _free_fill(cart: CartParams, h: float, mgb: float) -> dict:
    """A gap of Fig. 7 with the free-wheel model: the wheel may leave the corner and hit it again
    (no slip, mu = MU_NO_SLIP, and a massless wheel, J_w = 1e-6 kg m^2, to stay the paper's model
    otherwise); on the free model's threshold backend (native)."""
    from .. import backends
    from ..climb.freesim import FreeOptions, min_torque_free
    try:
        T = min_torque_free(cart.replace(J_w=1e-6), h, FreeOptions(), "step", tol=1e-3, resolution=None,
                            simulate=backends.free_simulator(backends.FREE_THRESHOLD_DEFAULT))["torque"]
        return {"free_model_nd": T / mgb, "free_model_torque": T}
    except (SimulationError, InputError) as exc:
        return {"free_model_nd": None, "free_model_reason": str(exc)}


def plot_all(P: CartParams, outdir: Path, climb, rigid, f7):
    """Draw the paper's figures (2, 4-7) and the friction figure into ``outdir``."""
    plt = _plt()
    # Fig. 2: non-dimensional static torque map (c_x = b/2 as in eq. 3)
    fig, ax = plt.subplots(figsize=(6, 4))
    hr = np.linspace(0.01, 0.9, 90)
    for br in (2, 4, P.b / P.r, 10, 20):
        ax.plot(hr, [nondimensional_static(x, br) for x in hr], label=f"b/r = {br:.3g}")
    _label(ax, "step height / wheel radius h/r [-]", "peak static torque T/(m g b) [-]",
           "Fig. 2: rigid static torque, c_x = b/2 (eq. 3)")
    _save(fig, outdir / "fig2_static_map.png")

    s, sr = climb.series(), rigid.series()
    # Fig. 4: energies
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for key, lab in (("E_kin", "kinetic"), ("E_corner", "radial spring"), ("E_ground", "ground spring"),
                     ("E_gravity", "gravity (rise)"), ("W_torque", "work of the torque"),
                     ("E_dissipated", "dissipated")):
        ax.plot(s["t"], s[key], label=f"elastic: {lab}")
    ax.plot(sr["t"], sr["E_gravity"], "k--", label="stiff wheel: gravity (rise)")
    ax.plot(sr["t"], sr["W_torque"], "k:", label="stiff wheel: work of the torque")
    ax.set_xlim(P.t_step - 0.05, max(s["t"][-1], sr["t"][-1]) + 0.02)
    _label(ax, "time t [s]", "energy [J]",
           f"Fig. 4: energy, 16 mm step, torque step to {climb.torque_input.T1:.3f} N m", legend={"fontsize": 7})
    _save(fig, outdir / "fig4_energy.png")

    # Fig. 5: compression
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(s["t"], 1e3 * s["c"], label="radial compression c at the corner")
    ax.plot(s["t"], 1e3 * np.maximum(s["d"], 0), label="ground penetration max(d, 0)")
    if climb.t_liftoff:
        ax.axvline(climb.t_liftoff, color="gray", ls="--", label=f"lift-off {climb.t_liftoff:.3f} s")
    ax.set_xlim(P.t_step - 0.05, s["t"][-1] + 0.02)
    _label(ax, "time t [s]", "compression [mm]",
           f"Fig. 5: tyre compression, 16 mm step, torque {P.T0} -> {climb.torque_input.T1:.3f} N m at {P.t_step} s")
    _save(fig, outdir / "fig5_compression.png")

    # Fig. 6: vertical forces
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(s["t"], s["F_ground_vert"], label="elastic: ground")
    ax.plot(s["t"], s["F_N_vert"], label="elastic: corner, normal")
    ax.plot(s["t"], s["F_T_vert"], label="elastic: corner, tangential")
    ax.plot(s["t"], s["F_ground_vert"] + s["F_N_vert"] + s["F_T_vert"], "k", label="elastic: total")
    ax.plot(sr["t"], sr["F_ground_vert"] + sr["F_N_vert"] + sr["F_T_vert"], "k--",
            label=f"stiff wheel ({rigid.torque_input.T1:.3f} N m): total")
    ax.set_xlim(P.t_step - 0.05, max(s["t"][-1], sr["t"][-1]) + 0.02)
    _label(ax, "time t [s]", "vertical force on the front wheel [N]",
           "Fig. 6: vertical force components at the front wheel, 16 mm step", legend={"fontsize": 8})
    _save(fig, outdir / "fig6_vertical_forces.png")

    # required friction at the corner
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.semilogy(s["t"], np.where(s["F_N"] > 0, s["mu_c"], np.nan), label="elastic wheel")
    ax.semilogy(sr["t"], np.where(sr["F_N"] > 0, sr["mu_c"], np.nan), "--", label="stiff wheel")
    ax.set_xlim(P.t_step - 0.05, max(s["t"][-1], sr["t"][-1]) + 0.02)
    _label(ax, "time t [s]", "required corner friction mu_c = F_T/F_N [-]",
           "Friction needed at the corner for rolling without slip (eq. 37)", grid_which="both")
    _save(fig, outdir / "fig_friction.png")

    # Fig. 7
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(f7["h_over_r"], f7["static"], "k-", lw=2, label="rigid static")
    for i, (K, vals) in enumerate(f7["dynamic"].items()):
        ax.plot(f7["h_over_r"], vals, "o-", color=f"C{i}", label=f"dynamic, step input, K = {float(K):g}")
        fill = [(g["h_over_r"], g["free_model_nd"]) for g in f7["failed"]
                if g["K"] == float(K) and g.get("free_model_nd") is not None]
        if fill:
            ax.plot(*zip(*fill), "x", color=f"C{i}", ms=9, mew=2,
                    label=f"K = {float(K):g}: the wheel leaves the corner (free-wheel model)")
    _label(ax, "step height / wheel radius h/r [-]", "threshold torque T/(m g b) [-]",
           "Fig. 7: non-dimensional static and dynamic thresholds (K = k_c b/(m g))", legend={"fontsize": 8})
    _save(fig, outdir / "fig7_nondimensional.png")


def plot_beyond(res: dict, outdir: Path):
    """The figures of the report's section 'Beyond the paper' (threshold against mu and against V)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for (key, d), colour in zip(res["vs_mu"].items(), ("C0", "C1")):
        mu = [r["corner_friction"] for r in d["rows"] if r["torque"] is not None]
        T = [r["torque"] for r in d["rows"] if r["torque"] is not None]
        ax.plot(mu, T, "o-", color=colour, label=f"h = {d['step_height'] * 1e3:.2f} mm, corner friction mu")
        ax.axhline(d["no_slip"], color=colour, ls="--", lw=1, label=f"h = {d['step_height'] * 1e3:.2f} mm, no slip (paper's model)")
    ax.set_xscale("log")
    _label(ax, "corner friction coefficient mu [1]", "step threshold [N m]",
           "Threshold against corner friction (step input)", {"fontsize": 8})
    _save(fig, outdir / "fig_beyond_mu.png")
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for (key, d), colour in zip(res["vs_approach"].items(), ("C0", "C1")):
        V = np.array([r["approach_speed"] for r in d["rows"] if r["torque"] is not None])
        T = np.array([r["torque"] for r in d["rows"] if r["torque"] is not None])
        b = np.array([bool(r.get("bounces")) for r in d["rows"] if r["torque"] is not None])
        ax.plot(V, T, "-", color=colour, label=f"h = {d['step_height'] * 1e3:.2f} mm")
        ax.plot(V[~b], T[~b], "o", color=colour)
        if b.any():
            ax.plot(V[b], T[b], "o", mfc="white", color=colour, label=f"h = {d['step_height'] * 1e3:.2f} mm: bounces off the corner")
    _label(ax, "approach speed V [m/s]", "step threshold [N m]", "Threshold against approach speed (no slip)",
           {"fontsize": 8})
    _save(fig, outdir / "fig_beyond_approach.png")


def slip_odometry(outdir: Path, quick: bool = False) -> dict:
    """The slip-odometry benchmark (Gracia & Tornero, Sec. 4) and its figures: estimated paths of
    all estimators against the truth (rectangle, figure eight, three turns; test experiments of
    the saturating scenario, calibrated parameters) and the sensor signals of one run (Fig. 6).
    ``quick``: the slip study on a few runs only (``pysim run --quick``)."""
    from ..wmr import estimators as E, evaluate as V, forklift as F
    plt = _plt()
    bar = _progress(range(30), 30, "slip experiments")
    it = iter(bar)
    res = V.benchmark(("linear", "saturating"), 10, 5, progress=lambda: next(it, None), keep_data=True, workers=2)
    data = res.pop("_data")
    fk = F.load()
    geo = E.geometry_from_forklift(fk)
    res["bag_path"] = slip_bag_path(geo, res, data)
    test = data["saturating"][1]
    cal = res["scenarios"]["saturating"]["estimators"]
    styles = {"wls": "-", "ls": "--", "kf1": ":", "kf2": "-.", "dm": (0, (5, 1, 1, 1))}
    figures = []
    for kind in F.PATHS:
        k = test.paths.index(kind)
        log = test.logs[k]
        fig, ax = plt.subplots(figsize=(7, 5.5))
        ax.plot(log.truth[:, 0], log.truth[:, 1], color="k", lw=2.2, label="truth")
        for m in E.MODELS:
            pe = V.estimate(log, m, geo, cal[m]["params"], test.net_rotations[k])
            ax.plot(pe.poses[:, 0], pe.poses[:, 1], ls=styles[m], lw=1.2, label=f"{m}  J_true {100 * pe.J_true:.1f} %")
        ax.plot(*log.truth[0, :2], "ko")
        ax.set_aspect("equal", adjustable="datalim")
        _label(ax, "x [m]", "y [m]", f"Forklift path, {kind}: estimators (calibrated) against the truth",
               {"fontsize": 8})
        name = f"fig_slip_paths_{kind}.png"
        _save(fig, outdir / name)
        figures.append(name)
    k = test.paths.index("rectangle")
    log = test.logs[k]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    a1.plot(log.t, -geo.r * log.phi1, lw=0.8, label="-r phi1' (right)")
    a1.plot(log.t, -geo.r * log.phi2, lw=0.8, label="-r phi2' (left)")
    _label(a1, "", "wheel speed [m/s]", "Measured sensor signals, rectangle (8290-pulse encoders, 10 ms)")
    a2.step(log.t, np.degrees(log.beta), where="post", lw=0.8, color="C2", label="beta3 (256-count encoder)")
    _label(a2, "time t [s]", "steering angle [deg]", "")
    _save(fig, outdir / "fig_slip_sensors.png")
    figures.append("fig_slip_sensors.png")
    from ..wmr import study, studyreport
    sbar = _progress(range(10 ** 6), None, "slip study runs")
    sit = iter(sbar)
    # quick: a few runs only (a check that the page builds; the study's content is test_slip_study's)
    small = dict(budget_train=1, budget_test=1, rank_train=3, rank_test=2, n_lines=1, approx_linear_runs=0,
                 budget_sources=("radius_mismatch",), reps=200) if quick else {}
    # no disk cache: every run of the study is simulated in this run (a compiled closed loop, cheaper
    # than writing and reading the runs)
    res["study"] = study.run_study(progress=lambda: next(sit, None), **small)
    figures += studyreport.figures(res["study"], outdir)
    res["figures"] = figures
    write_json(outdir / "slip_benchmark.json", res, indent=2)
    return res


def _build_fmus() -> dict:
    """Build (if missing or out of date) the FMUs the report runs: the cart's and the free-wheel cart's."""
    from ..fmi.build import build
    from ..fmi.models import MODELS
    return build([MODELS["cart"], MODELS["freecart"]], only_if_changed=True)


def _timed_drive(P: CartParams, outdir: Path) -> tuple[dict, float]:
    """The "Choosing a drive" section's numbers and figure (drivereport.run) and its wall time (s), for
    a worker process."""
    from . import drivereport
    t0 = time.perf_counter()
    res = drivereport.run(P, outdir)
    return res, time.perf_counter() - t0


def _timed_slip_odometry(outdir: Path, quick: bool = False) -> tuple[dict, float]:
    """slip_odometry and its wall time (s), for a worker process."""
    t0 = time.perf_counter()
    res = slip_odometry(outdir, quick)
    return res, time.perf_counter() - t0


def slip_bag_path(geo, res: dict, data: dict, storage: str = "mcap") -> dict:
    """The held-out runs of every scenario through the ROS bag path: each written as a ROS 2 bag
    (JointState, the truth as Odometry), read back, and every calibrated estimator's J on the
    test set computed again from the bags; the largest difference from the table's J."""
    import tempfile
    from ..wmr import evaluate as V, rosbag
    out = {"storage": storage, "runs": 0, "messages": 0, "max_abs_J_difference": 0.0, "per_scenario": {}}
    with tempfile.TemporaryDirectory(prefix="slip_bags_") as tmp:
        for sc, (_, test) in data.items():
            bag_logs = []
            for k, log in enumerate(test.logs):
                path = Path(tmp) / f"{sc}_{k}"
                w = rosbag.write_sensor_bag(path, log, storage=storage)
                out["messages"] += sum(w["messages"].values())
                bag_logs.append(rosbag.read_bag(path).log)
            diffs = {}
            for m, e in res["scenarios"][sc]["estimators"].items():
                J_bag = V.J_of(m, geo, bag_logs, test.net_rotations, e["params"], True)
                diffs[m] = abs(J_bag - e["J_test"])
            out["per_scenario"][sc] = {"runs": len(bag_logs), "max_abs_J_difference": max(diffs.values())}
            out["runs"] += len(bag_logs)
            out["max_abs_J_difference"] = max(out["max_abs_J_difference"], max(diffs.values()))
    return out


class _Clock:
    """Wall time of each section of the run (s), and of the whole run."""

    def __init__(self):
        self.t0 = self.t = time.perf_counter()
        self.sections: dict[str, float] = {}

    def lap(self, name: str):
        now = time.perf_counter()
        self.sections[name] = self.sections.get(name, 0.0) + now - self.t
        self.t = now

    def summary(self) -> dict:
        return {"total_s": time.perf_counter() - self.t0, "sections_s": dict(self.sections), "cores": os.cpu_count(),
                "load_average_1min": os.getloadavg()[0]}


def run_all(P: CartParams, out: str, quick: bool = False) -> dict:
    """Everything ``make run`` writes into ``out``: results.json, Table II, figures, report.html.
    ``quick`` (``pysim run --quick``): every section, but the slip study on a few runs and the
    animations with at most beyondreport.QUICK_FRAMES frames; the report says so at its top."""
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    clock = _Clock()
    # the slip-odometry section (the forklift: nothing of the cart) in a second process from the
    # start, while this one computes the cart's sections: the machine's second core; beside it the
    # build of the FMUs that sections 2 and 5 run (else built on their first use)
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    slip_pool = ProcessPoolExecutor(max_workers=2, mp_context=mp.get_context("fork"))
    slip_future = slip_pool.submit(_timed_slip_odometry, outdir, quick)
    fmu_future = slip_pool.submit(_build_fmus)
    drive_future = slip_pool.submit(_timed_drive, P, outdir)     # runs once the FMU build frees its worker
    rows = table2(P)
    clock.lap("Table II")
    row16 = next(r for r in rows if abs(r["step_height"] - 0.016) < 1e-12)
    T_fig = row16["step"] + 0.01
    climb = simulate(P, 0.016, make_input(P, "step", T_fig))
    stiff = P.replace(k_c=STIFF, k_v=STIFF)
    T_rigid = rigid_static(P, 0.016)["torque"] + 0.01
    rigid = simulate(stiff, 0.016, make_input(stiff, "step", T_rigid))
    climb_392 = simulate(P, 0.016, make_input(P, "step", 3.92))
    clock.lap("paper's climbs")
    f7 = fig7(P)
    clock.lap("Fig. 7")
    plot_all(P, outdir, climb, rigid, f7)
    clock.lap("paper's figures")

    cells = table2_cells(rows)
    write_csv(outdir / "table2.csv",
              ["step_height_m", "input", "experiment_Nm", "experiment_pm_Nm", "paper_simulation_Nm", "project_Nm",
               "blind_prediction_Nm", "calibrated", "project_vs_experiment_percent", "project_vs_paper_simulation_percent"],
              [[c["step_height"], c["input"], c["experiment"][0], c["experiment"][1], c["paper_simulation"],
                round(c["project"], 4), c["blind_prediction"] if c["blind_prediction"] is not None else "",
                int(c["calibrated"]), round(c["project_vs_experiment_percent"], 2),
                round(c["project_vs_paper_simulation_percent"], 2)] for c in cells], fmt="{}")
    md = ["| step height (mm) | input | experiment (N m) | paper's simulation (N m) | this project (N m) "
          "| vs experiment | vs paper's simulation | note |", "|---|---|---|---|---|---|---|---|"]
    for c in cells:
        note = ("calibration target (k_v)" if c["calibrated"] else
                f"predicted blind: {c['blind_prediction']:.3f}" if c["blind_prediction"] is not None else "")
        md.append(f"| {c['step_height'] * 1e3:.2f} | {c['input']} | {c['experiment'][0]} ± {c['experiment'][1]} | "
                  f"{c['paper_simulation']} | {c['project']:.3f} | {c['project_vs_experiment_percent']:+.1f} % | "
                  f"{c['project_vs_paper_simulation_percent']:+.1f} % | {note} |")
    (outdir / "table2.md").write_text("\n".join(md) + "\n")

    results = {
        "pysim_version": __version__,
        "quick": quick,
        "params": P.to_dict(),
        "param_sources": P.sources,
        "table2": rows,
        "table2_cells": cells,
        "climb_16mm_3.92": climb_392.summary(),
        "climb_16mm_figure": {"torque": T_fig, **climb.summary()},
        "stiff_wheel_16mm_figure": {"torque": T_rigid, "k_c": STIFF, "k_v": STIFF, **rigid.summary()},
        "fig7": f7,
        "figures": sorted(p.name for p in outdir.glob("fig*.png")),
    }
    write_json(outdir / "results.json", results, indent=2)
    s = climb_392.summary()
    lines = []
    for r in rows:
        lines.append(f"h = {r['step_height'] * 1e3:.2f} mm: static {r['static']:.3f} N m, step threshold {r['step']:.3f} N m, "
                     f"ramp ({RAMP_RATE} N m/s) threshold {r['ramp']:.3f} N m")
    lines.append(f"16 mm climb at 3.92 N m: lift-off {s['t_liftoff']:.3f} s, top {s['t_top']:.3f} s, "
                 f"c_max {s['c_max'] * 1e3:.3f} mm")
    fmu_future.result()
    clock.lap("waiting for the FMU build")
    from . import beyondreport
    results["beyond"] = beyondreport.run(P, outdir, quick)
    plot_beyond(results["beyond"], outdir)
    clock.lap("beyond the paper")
    from . import bench, htmlreport
    results["equivalence"] = htmlreport.equivalence(P)
    results["mobility"] = htmlreport.mobility_table(robots_dir())
    clock.lap("toolchains and mobility")
    results["drive"], drive_seconds = drive_future.result()
    clock.lap("waiting for the drive section")
    clock.sections["choosing a drive (worker process)"] = drive_seconds
    slip, slip_seconds = slip_future.result()
    slip_pool.shutdown()
    results["slip_odometry"] = slip
    clock.lap("waiting for the slip odometry")
    clock.sections["slip odometry (second process, from the start)"] = slip_seconds
    results["bench"] = bench.report_bench(results["equivalence"],
                                          {"points": len(FIG7_K) * len(FIG7_H_OVER_R), "backend": "native",
                                           "wall_s": clock.sections["Fig. 7"]})
    clock.lap("benchmark")
    results["figures"] = sorted(p.name for p in outdir.glob("fig*.png"))
    results["run_time"] = clock.summary()         # the report states its own wall time
    write_json(outdir / "results.json", results, indent=2)
    results["report"] = str(htmlreport.write(outdir, results))
    for sc, d in slip["scenarios"].items():
        best = d["ranking_test"]
        lines.append(f"slip odometry, {sc}: J_test " + ", ".join(
            f"{m} {100 * d['estimators'][m]['J_test']:.2f} %" for m in best))
    st = slip.get("study")
    if st:
        for key in ("nominal_geometry", "calibrated_geometry"):
            d = st["ranking"][key]
            lines.append(f"slip study, default scenario, {key.replace('_', ' ')}: " + ", ".join(
                f"{m} {100 * d['bootstrap']['J'][m]:.2f} %" for m in d["order"]) +
                f"; paper's ranking {'holds' if d['paper_claim']['holds'] else 'does not hold'}")
    lines.append(f"report: {results['report']}")
    results["summary_lines"] = lines
    return results
