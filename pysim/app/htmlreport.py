"""`make run`'s one page: out/report.html with its figures beside it in out/.

Sections: step climbing (Table II with the published values, Figs. 2 and 4-7, the required corner
friction), toolchain equivalence (CasADi/IDAS, FMU ME and CS, Modelica/rumoca), kinematics (the
mobility of the example robots), slip odometry (J per estimator and scenario, the paths), and the
benchmark with the machine it ran on.  Every figure has a caption.
"""

from __future__ import annotations

import html
import math
import platform
import time
from pathlib import Path

import numpy as np

from ..core.version import __version__

__all__ = ["FIGURES", "EQUIVALENCE_BRACKET", "equivalence", "mobility_table", "write", "beyond_section", "referenced_images"]


def _fmt(v, nd=4):
    if v is None:
        return "&ndash;"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "&ndash;"
        return f"{v:.{nd}g}"
    return html.escape(str(v))


def _table(head: list[str], rows: list[list], caption: str = "") -> str:
    out = ["<table>"]
    if caption:
        out.append(f"<caption>{caption}</caption>")
    out.append("<tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{c if isinstance(c, str) else _fmt(c)}</td>" for c in r) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def _figure(name: str, caption: str) -> str:
    return (f'<figure><img src="{html.escape(name)}" alt="{html.escape(caption)}">'
            f"<figcaption>{caption}</figcaption></figure>")


FIGURES = {
    "fig2_static_map.png": "Fig. 2: rigid static torque needed at the base of the step, non-dimensional, over h/r "
                           "(general c_x; eq. (1) holds for c_x = b/2 only).",
    "fig4_energy.png": "Fig. 4: energies of the 16 mm climb after the torque step (elastic tyre), and of a stiff tyre "
                       "at its static torque: the tyre stores energy and returns it while climbing.",
    "fig5_compression.png": "Fig. 5: radial tyre compression at the corner and ground penetration over time, 16 mm step; "
                            "lift-off where the penetration changes sign.",
    "fig6_vertical_forces.png": "Fig. 6: vertical forces on the wheel (ground, corner normal, corner tangential), 16 mm step.",
    "fig_friction.png": "Required corner friction coefficient mu_c = F_T / F_N over time: large right after the torque step, "
                        "before the normal force has built up.",
    "fig7_nondimensional.png": "Fig. 7: non-dimensional static and dynamic (step) thresholds over h/r for K = 50, 146, 500, 2000.",
    "fig_slip_paths_rectangle.png": "Forklift, rectangle (held-out run, saturating traction): the paths of the five calibrated "
                                    "estimators against the true path.",
    "fig_slip_paths_eight.png": "Forklift, figure eight (held-out run, saturating traction): estimated and true paths.",
    "fig_slip_paths_turns3.png": "Forklift, three full turns (held-out run, saturating traction): estimated and true paths.",
    "fig_slip_sensors.png": "Measured sensor signals of the rectangle run (like the paper's Fig. 6): drive-wheel speeds "
                            "-r phi' from the 8290-pulse encoders and the 256-count steering angle.",
}


EQUIVALENCE_BRACKET = 0.01      # N m: half-width of the first bracket of the other toolchains' threshold searches


def equivalence(P, h: float = 0.016, T: float = 3.92) -> dict:
    """The 16 mm climb and step threshold with every backend, against CasADi/IDAS: IDAS's threshold
    by a cold search, the other toolchains' from a first bracket of +-EQUIVALENCE_BRACKET N m about
    it whose ends each toolchain verifies by its own runs (``continuation.near_threshold``: widened
    until they are), then bisected to the same 1e-3 N m."""
    from .. import backends as B
    from ..climb.thresholds import make_input, min_torque
    from ..studies.continuation import near_threshold
    tin = make_input(P, "step", T)
    ref = B.get("casadi").simulate(P, h, tin)
    out = {}
    for name in ("casadi", "fmu-me", "fmu-cs", "modelica"):
        backend = B.get(name)
        backend.simulate(P, h, tin)                    # warm up: compile, build, extract
        t0 = time.perf_counter()
        res = backend.simulate(P, h, tin)
        wall_climb = time.perf_counter() - t0
        sel = (ref.t >= tin.t_start) & (ref.t <= min(res.t_end, ref.t_end))
        dth = float(np.degrees(np.max(np.abs(np.interp(ref.t[sel], res.t, res.x[0]) - ref.x[0, sel]))))
        t0 = time.perf_counter()
        if name == "casadi":
            search = min_torque(P, h, "step", backend=backend)
        else:
            search = near_threshold(P, h, "step", None, out["casadi"]["threshold"], EQUIVALENCE_BRACKET, backend=backend)
        wall_thr = time.perf_counter() - t0
        out[name] = {"verdict": res.verdict, "t_liftoff": res.t_liftoff, "t_top": res.t_top,
                     "max_dtheta_deg": dth, "threshold": search["torque"], "simulations": search["simulations"],
                     "search": "cold" if name == "casadi" else f"from IDAS's +-{EQUIVALENCE_BRACKET:g} N m",
                     "wall_climb_s": wall_climb, "wall_threshold_s": wall_thr}
    return out


def mobility_table(root: Path) -> list[dict]:
    """Mobility of every example robot in ``root`` (one row per TOML file)."""
    from ..wmr import kinematics, robot
    rows = []
    for f in sorted(root.glob("*.toml")):
        r = robot.load(f)
        rep = kinematics.mobility_report(r)
        rows.append({"file": f.name, "wheels": ", ".join(f"{w.type}" for w in r.wheels), "k": rep["k"],
                     "rank": rep["rank"], "mobility": rep["mobility"], "singular": rep["singular"],
                     "sensed_determine": (rep["assignable"]["sensed"] or {}).get("determines_motion")})
    return rows


def fig7_points(results: dict) -> list:
    """The (K, h/r) points of the report's Fig. 7."""
    f7 = results["fig7"]
    return [(K, x) for K in f7["dynamic"] for x in f7["h_over_r"]]


def _run_time(rt: dict | None) -> str:
    """The run's own wall time, whole and by section (results["run_time"])."""
    if not rt:
        return ""
    secs = ", ".join(f"{html.escape(k)} {v:.1f} s" for k, v in rt["sections_s"].items())
    load = f", load average {rt['load_average_1min']:.1f} at its end" if rt.get("load_average_1min") is not None else ""
    return (f"<p>This run took {rt['total_s']:.1f} s of wall time on {rt['cores']} cores{load} (before writing this "
            f"page): {secs}. The slip odometry ran in a second process beside the other sections.</p>")


def write(outdir: Path, results: dict) -> Path:
    """Write ``outdir/report.html`` from the results of ``make run``; returns its path."""
    t2 = results["table2"]
    static_rows = [[f"{r['step_height'] * 1e3:.2f}", r["static"],
                    "{} &plusmn; {}".format(*r["published"]["static"]) if "static" in r["published"] else "",
                    r["quasi_static_elastic"]] for r in t2]
    rows = []
    for c in results.get("table2_cells", []):
        note = ("calibration target: k_v is fitted to it" if c["calibrated"] else
                f"&#9733; predicted blind ({c['blind_prediction']:.3f} N m recorded before the paper's value was "
                "available to the project)" if c["blind_prediction"] is not None else "")
        rows.append([f"{c['step_height'] * 1e3:.2f}", c["input"],
                     f"{c['experiment'][0]} &plusmn; {c['experiment'][1]}", c["paper_simulation"], c["project"],
                     f"{c['project_vs_experiment_percent']:+.1f} %", f"{c['project_vs_paper_simulation_percent']:+.1f} %",
                     f"{c['paper_simulation_vs_experiment_percent']:+.1f} %", note])
    miss = next((c for c in results.get("table2_cells", [])
                 if c["input"] == "ramp" and abs(c["step_height"] - 0.016) < 1e-9), None)
    c = results["climb_16mm_3.92"]
    parts = [f"<h1>pysim {__version__}: wheel&ndash;ground interaction report</h1>",
             f"<p>Generated {time.strftime('%Y-%m-%d %H:%M:%S')} on {html.escape(platform.node())} "
             f"({html.escape(platform.machine())}, Python {platform.python_version()}). All quantities SI.</p>",
             _run_time(results.get("run_time")),
             ("<p><b>A quick run</b> (<code>pysim run --quick</code>): the slip study on a few runs and the "
              "animations with few frames; run <code>make run</code> for the report's numbers.</p>"
              if results.get("quick") else ""),
             "<h2>1. Step climbing with an elastic wheel (Wilhelm et al. 2007)</h2>",
             _table(["step height [mm]", "rigid static [N m]", "published static [N m]", "quasi-static elastic [N m]"],
                    static_rows, "Table II, static column: the rigid-wheel torque at the base of the step (virtual "
                    "work with the real c_x), the paper's value, and this project's quasi-static elastic threshold."),
             _table(["step height [mm]", "input", "experiment [N m]", "paper's simulation [N m]", "this project [N m]",
                     "project vs experiment", "project vs paper's simulation", "paper's simulation vs experiment",
                     "note"], rows,
                    "Table II, dynamic thresholds (step input; ramp 0.5 N m/s): the published experiment and "
                    "simulation beside this project's values. k_v was calibrated on the 16 mm step threshold; the "
                    "three cells marked &#9733; were predicted blind."),
             "" if miss is None else
             f"<p>The paper's own model misses the 16 mm ramp experiment (it needs less torque than measured) by "
             f"{abs(miss['paper_simulation_vs_experiment_percent']):.0f} % ({miss['paper_simulation']} against "
             f"{miss['experiment'][0]} &plusmn; {miss['experiment'][1]} N m); this project's model, with the same "
             f"assumptions, misses it by {abs(miss['project_vs_experiment_percent']):.0f} %, while it agrees with the "
             f"paper's simulation to {abs(miss['project_vs_paper_simulation_percent']):.1f} %. A model that leaves out "
             "what the slower ramp brings in (for instance friction losses and slip at the corner, which a slow "
             "climb accumulates) cannot close that gap by calibration.</p>",
             f"<p>16 mm climb, torque step 0.73 &rarr; 3.92 N m at 3 s: lift-off at {c['t_liftoff']:.3f} s "
             f"(paper 3.07 s), top at {c['t_top']:.3f} s (paper 3.66 s), peak compression {c['c_max'] * 1e3:.3f} mm, "
             f"largest required corner friction {c['mu_max']:.3g}.</p>"]
    if results.get("fig7", {}).get("failed"):
        parts.append(f"<p>Fig. 7: {len(results['fig7']['failed'])} of {len(fig7_points(results))} points have no "
                     "threshold because the runs leave the model's domain (the wheel is thrown off the corner, or "
                     "the tyre is compressed by the whole step); they are gaps in the figure, not guesses: "
                     + "; ".join(f"K = {f['K']:g}, h/r = {f['h_over_r']:g}" for f in results["fig7"]["failed"])
                     + ". The free-wheel model (section 5), whose tyre may leave the corner and hit it again, gives "
                     + f"{sum(f.get('free_model_nd') is not None for f in results['fig7']['failed'])} of them a "
                     "threshold (crosses in the figure; no slip, massless wheel as in the paper's model).</p>")
    for name in ("fig2_static_map.png", "fig4_energy.png", "fig5_compression.png", "fig6_vertical_forces.png",
                 "fig_friction.png", "fig7_nondimensional.png"):
        if (outdir / name).exists():
            parts.append(_figure(name, FIGURES[name]))
    eq = results.get("equivalence")
    if eq:
        parts.append("<h2>2. Three toolchains, one answer</h2>")
        parts.append(_table(["backend", "verdict", "lift-off [s]", "top [s]", "max |&Delta;th| vs CasADi [deg]",
                             "16 mm step threshold [N m]", "climb wall [s]", "threshold wall [s]"],
                            [[k, v["verdict"], v["t_liftoff"], v["t_top"], v["max_dtheta_deg"], v["threshold"],
                              v["wall_climb_s"], v["wall_threshold_s"]] for k, v in eq.items()],
                            "The 16 mm climb at 3.92 N m and the step threshold with CasADi/IDAS, the FMI 3.0 FMU "
                            "(model exchange with fmpy's CVODE; co-simulation with the FMU's own solver at 1 ms steps) "
                            "and the Modelica library compiled and simulated by rumoca. IDAS's threshold is a cold "
                            f"search; each other toolchain starts from a bracket of &plusmn;{EQUIVALENCE_BRACKET:g} N m "
                            "about it, verifies both ends with its own runs (widening until they hold) and bisects "
                            "to the same 1e-3 N m."))
        from ..modelica import diagram as modelica_diagram     # the Modelica cart beside its results
        parts.append(_figure(*modelica_diagram.report_figure(outdir)))
    mob = results.get("mobility")
    if mob:
        parts.append("<h2>3. Kinematics of wheeled mobile robots (Gracia &amp; Tornero 2007)</h2>")
        parts.append(_table(["robot file", "wheels", "k", "rank A", "mobility m", "singular here",
                             "sensed set determines the motion"],
                            [[m["file"], m["wheels"], m["k"], m["rank"], m["mobility"], str(m["singular"]),
                              str(m["sensed_determine"])] for m in mob],
                            "Mobility m = k - rank A (eq. 10) of the example robots."))
    slip = results.get("slip_odometry")
    if slip:
        parts.append("<h2>4. Forklift slip odometry</h2>")
        srows = []
        for sc, d in slip["scenarios"].items():
            for m, e in d["estimators"].items():
                srows.append([sc, m, 100 * e["J_train"], 100 * e["J_test"], 100 * e["J_start_test"],
                              ", ".join(f"{k} = {v:.3g}" for k, v in e["params"].items()) or "&ndash;"])
        parts.append(_table(["scenario", "estimator", "J train [%]", "J test [%]", "J test vs start pose [%]",
                             "calibrated parameters"], srows,
                            "J (eq. 82) against the true final pose, calibrated on 10 runs, tested on 5 held-out runs; "
                            "also the paper-style J against the start pose."))
        bp = slip.get("bag_path")
        if bp:
            parts.append(f"<p>The same numbers come through the ROS bag path: the {bp['runs']} held-out runs were written "
                         f"as ROS 2 bags ({bp['storage']}, {bp['messages']} JointState and ground-truth Odometry messages), "
                         f"read back with <code>pysim.wmr.rosbag</code> (what <code>pysim estimate --bag</code> does) "
                         f"and every calibrated estimator's test J computed again from them: the largest difference "
                         f"from the table is {bp['max_abs_J_difference']:.1e} (J is a fraction; the table shows "
                         f"percent to two decimals).</p>")
        for name in ("fig_slip_paths_rectangle.png", "fig_slip_paths_eight.png", "fig_slip_paths_turns3.png",
                     "fig_slip_sensors.png"):
            if (outdir / name).exists():
                parts.append(_figure(name, FIGURES[name]))
        if slip.get("study"):
            from ..wmr import studyreport
            parts.append(studyreport.html_section(slip["study"], outdir))
    if results.get("beyond"):
        parts.append(beyond_section(results["beyond"], outdir))
    if results.get("drive"):
        from . import drivereport
        parts.append(drivereport.section(results["drive"], _table, _figure))
    b = results.get("bench")
    if b:
        parts.append("<h2>7. Benchmark</h2>")
        per = b.get("backends", {})
        brows = [[name, v["climb_s"], v["climb_speedup_vs_scipy"], v.get("threshold_s"),
                  v.get("threshold_speedup_vs_scipy"), v.get("simulations_per_threshold"), v.get("search", "cold")]
                 for name, v in per.items()]
        parts.append(_table(["backend", "one 16 mm climb [s]", "x scipy", "16 mm step threshold [s]", "x scipy",
                             "simulations", "threshold search"], brows,
                            f"Measured in this run ({html.escape(b.get('case', ''))}) on "
                            f"{html.escape(str(b['machine']))}; the CasADi, FMU and Modelica rows are the timings "
                            f"of section 2; x scipy: speed-up against the scipy solve_ivp baseline on the same "
                            f"equations. Targets (native): climb {b['target_climb_s'] * 1e3:g} ms, threshold "
                            f"{b['target_threshold_s'] * 1e3:g} ms."))
        if b.get("fig7_report"):
            s = b["fig7_report"]
            parts.append(f"<p>Fig. 7 of this report: {s['points']} step thresholds on the {s['backend']} backend in "
                         f"one process, {s['wall_s']:.2f} s (section 1 above, free-wheel fills of its gaps "
                         f"included). <code>make bench</code> times the 120-point Fig. 7 sweep on two processes.</p>")
        if b.get("fig7_sweep"):
            s = b["fig7_sweep"]
            parts.append(f"<p>Fig. 7 sweep: {s['points']} step thresholds on {s['workers']} processes, native "
                         f"backend, in {s['wall_s']:.2f} s with bracket continuation "
                         f"({s['simulations_per_threshold']:.1f} simulations per threshold; cold: "
                         f"{s['cold_wall_s']:.2f} s, {s['cold_simulations_per_threshold']:.1f}); target "
                         f"{s['target_s']:.0f} s.</p>")
        est = b.get("estimator_cost_per_sample", {})
        parts.append(_table(["estimator", "streaming [&micro;s/sample]", "whole log [&micro;s/sample]",
                             "paper Table 4 [&micro;s]"],
                            [[m, v["streaming_us"], v["whole_log_us"], v["paper_table4_us"]] for m, v in est.items()],
                            "Cost per sample; the paper prints its Table 4 in ns, read here as &micro;s."))
    style = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
             "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:.25em .5em;"
             "text-align:right}th{background:#eee}caption{text-align:left;font-style:italic;padding:.3em 0}"
             "figure{margin:1.5em 0}img{max-width:100%}figcaption{font-style:italic}")
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>pysim report</title><style>{style}</style>"
            f"</head><body>{''.join(parts)}</body></html>")
    path = outdir / "report.html"
    tmp = path.with_suffix(".tmp")
    tmp.write_text(page)
    tmp.replace(path)
    return path


def _resolution(res: dict) -> str:
    """The scan resolution (N m) of the case table's thresholds, as the runs recorded it."""
    found = {d.get("scan_resolution") for r in res["cases"] for k, d in r.items()
             if k.startswith("step_") and isinstance(d, dict) and d.get("torque") is not None}
    return "/".join("?" if v is None else f"{v:g}" for v in sorted(found, key=lambda v: v or 0)) or "?"


def beyond_section(res: dict, outdir: Path) -> str:
    """The report's section 'Beyond the paper' as HTML."""
    from . import beyondreport
    from ..studies import beyond
    H = beyond.HEIGHTS
    rows = [[r["case"], r[f"static_{H[0]:g}"], beyondreport.cell(r[f"step_{H[0]:g}"]), r[f"static_{H[1]:g}"], beyondreport.cell(r[f"step_{H[1]:g}"])]
            for r in res["cases"]]
    parts = ["<h2>5. Beyond the paper: corner slip, approach speed, rear and non-powered wheels</h2>",
             "<p>The free-wheel model frees the climbing wheel from the corner: the wheel centre moves in the plane, "
             "the wheel has its own spin (inertia J_w = " + f"{res['J_w']:g}" + " kg m<sup>2</sup>, an assumption: the "
             "paper's wheel is massless), the corner pushes only while it is pressed (the tyre can leave it and hit it "
             "again) and carries Coulomb friction with a stick/slip switch. The lower ground carries no friction, as "
             "in the paper. With a coefficient the climb never needs, the model is the paper's (tests: same events to "
             "1e-6 s, same threshold to 1e-3 N m with a massless wheel). The thresholds of this section are searched "
             "on the " + res.get("backend", "casadi") + " backend (native: the same verdicts and events as IDAS "
             "within 1e-6 s on the tests' grid of cases).</p>",
             _table(["case", f"rigid static {H[0] * 1e3:.2f} mm [N m]", f"step threshold {H[0] * 1e3:.2f} mm [N m]",
                     f"rigid static {H[1] * 1e3:.2f} mm [N m]", f"step threshold {H[1] * 1e3:.2f} mm [N m]"], rows,
                    "Each effect on the paper's cart (step input 0.73 N m to T at 3 s; with an approach the torque "
                    "acts from the impact). Torques per driven axle. No threshold: the corner cannot hold the cart "
                    "at rest under the preload (its friction would have to exceed the coefficient). Each threshold "
                    "is the lowest torque seen to climb in a scan of the torques (every " + _resolution(res) +
                    " N m, then bisected); in brackets, where the verdict is not "
                    "monotone, the climbing windows below the torque from which every scanned torque climbs, and "
                    "runs that stayed undecided (N m)."),
             beyondreport.findings(res)]
    if res.get("equivalence"):
        parts.append(_table(["case", "toolchain", "verdict", "top [s]", "slip at the corner [m]", "corner let go",
                             "wall [s]"],
                            [[e["case"], e["backend"], e["verdict"],
                              "&ndash;" if e.get("t_top") is None else f"{e['t_top']:.7f}",
                              "&ndash;" if e.get("slip_distance") is None else f"{e['slip_distance']:.6g}",
                              e.get("corner_releases"), e.get("wall_s")] for e in res["equivalence"]],
                            "The free-wheel model on four toolchains: IDAS, the native engine (the FMU's C code and "
                            "solver in one compiled call), the FreeWheelCart FMU (co-simulation with "
                            "its own solver; model exchange with fmpy's CVODE) and the Modelica FreeWheelCart "
                            "(Tyres.FrictionCorner, Parts.FreeWheel) compiled and simulated by rumoca; the Modelica "
                            "slip distance is integrated from its output grid."))
    for name, cap in beyondreport.FIGURES.items():
        if (outdir / name).exists():
            parts.append(_figure(name, cap))
    for name, cap in beyondreport.ANIMATIONS.items():
        if (outdir / name).exists():
            parts.append(_figure(name, html.escape(cap)))
    return "\n".join(parts)


def referenced_images(path: Path) -> list[str]:
    """The image files a written report refers to (for the test that all exist)."""
    import re
    return re.findall(r'<img src="([^"]+)"', path.read_text())
