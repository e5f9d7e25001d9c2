"""The report's section "Beyond the paper" (corner slip, approach speed, rear and non-powered
wheels): its numbers (``studies.beyond``), animations and findings; ``report.plot_beyond`` draws its
figures and ``htmlreport`` writes it."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np


from ..climb.freesim import FreeOptions, approach_input, simulate_free
from ..climb.inputs import step
from ..climb.params import CartParams
from ..climb.scene import scene_from_free, scene_from_result
from ..climb.simulate import simulate
from ..studies import beyond

__all__ = ["FIGURES", "ANIMATIONS", "QUICK_FRAMES", "BOUNCE_CASE", "EQUIVALENCE_CASES", "equivalence", "run", "findings", "cell", "scan_note", "scan_findings"]

FIGURES = {
    "fig_beyond_mu.png": "Step-input threshold against the corner friction coefficient for both steps (free-wheel "
                         "model), with the no-slip thresholds (the paper's model; the free model at mu = 100 with the "
                         "wheel's spin inertia). Below the left end of each curve the corner cannot hold the cart "
                         "at rest under the preload.",
    "fig_beyond_approach.png": "Step-input threshold against the speed at which the cart meets the step (no slip), "
                               "both steps; open markers: the climbing run at the threshold loses the corner after "
                               "the impact (bounces) before it climbs.",
}
ANIMATIONS = {
    "anim_climb_16mm.gif": "The paper's 16 mm climb (torque step 0.73 to 3.92 N m at 3 s), to scale, a quarter of "
                           "real time: cart, both wheels, tyre compression (red, exaggerated as the legend says) "
                           "and the corner contact (green: sticking).",
    "anim_bounce.gif": "Approach at 0.2 m/s with a 4 N m torque from the impact (16 mm step): the wheel hits the "
                       "corner, slips, leaves it (off the corner), hits it again and climbs; a tenth of real time.",
}
BOUNCE_CASE = {"h": 0.016, "torque": 4.0, "approach_speed": 0.2}


QUICK_FRAMES = 40     # frames of each animation of a quick run (pysim run --quick); else animate's default


def _animations(P: CartParams, outdir: Path, quick: bool = False) -> dict:
    from .animate import DEFAULT_MAX_FRAMES, write_gif
    frames = QUICK_FRAMES if quick else DEFAULT_MAX_FRAMES
    paper = simulate(P, 0.016, step(3.92, T0=P.T0, t_on=P.t_step))
    write_gif(scene_from_result(paper), outdir / "anim_climb_16mm.gif", speed=0.25, dpi=80, max_frames=frames)
    c = BOUNCE_CASE
    run = simulate_free(P, c["h"], approach_input(P, "step", c["torque"]), FreeOptions(approach_speed=c["approach_speed"]))
    write_gif(scene_from_free(run), outdir / "anim_bounce.gif", speed=0.1, dpi=80, max_frames=frames)
    return {"anim_climb_16mm.gif": paper.summary(), "anim_bounce.gif": {**c, **run.summary()}}


EQUIVALENCE_CASES = {
    "slip (mu 1.2, step to 3.92 N m at 3 s)": {"h": 0.016, "torque": 3.92, "options": FreeOptions(mu=1.2)},
    "bounce (approach 0.2 m/s, 4 N m)": {"h": 0.016, "torque": 4.0, "options": FreeOptions(approach_speed=0.2)},
    "rear wheel (step to 4.4 N m at 3 s)": {"h": 0.016, "torque": 4.4, "options": FreeOptions(wheel="rear")},
}


def equivalence(P: CartParams) -> list[dict]:
    """The free-wheel model's cases on every toolchain: IDAS, the FreeWheelCart FMU (co-simulation
    and model exchange) and the Modelica FreeWheelCart compiled by rumoca (where it is installed)."""
    import time
    from .. import backends
    rows = []
    for name, c in EQUIVALENCE_CASES.items():
        o = c["options"]
        tin = approach_input(P, "step", c["torque"]) if o.approach_speed > 0 else step(c["torque"], T0=P.T0, t_on=P.t_step)
        for backend in backends.FREE_BACKENDS:
            t0 = time.perf_counter()
            try:
                r = backends.free_simulator(backend)(P, c["h"], tin, o)
            except Exception as exc:            # noqa: BLE001 - a toolchain that is missing is reported, not fatal
                rows.append({"case": name, "backend": backend, "verdict": f"not run: {exc}"})
                continue
            s = r.summary()
            rows.append({"case": name, "backend": backend, "verdict": r.verdict, "t_top": r.t_top,
                         "slip_distance": s["slip_distance"], "corner_releases": s["corner_releases"],
                         "events": len(r.events), "wall_s": time.perf_counter() - t0})
        t0 = time.perf_counter()
        try:
            from ..modelica import free as mfree
            m = mfree.simulate_free(P, c["h"], tin, mu=o.mu, V=o.approach_speed, wheel=o.wheel, drive=o.drive)
            slip = m["v_s"]
            moving = (np.abs(m["mode"]) == 1) & (m["corner_contact"] > 0.5)
            rows.append({"case": name, "backend": "modelica (rumoca)", "verdict": m.verdict, "t_top": m.t_top,
                         "slip_distance": float(np.trapezoid(np.abs(slip) * moving, m.t)),
                         "corner_releases": int(np.count_nonzero(np.diff((m["corner_contact"] > 0.5).astype(int)) < 0)),
                         "events": None, "wall_s": time.perf_counter() - t0})
        except Exception as exc:                # noqa: BLE001
            rows.append({"case": name, "backend": "modelica (rumoca)", "verdict": f"not run: {exc}"})
    return rows


def run(P: CartParams, outdir: Path, quick: bool = False) -> dict:
    """Compute the section's numbers (with a progress bar on a terminal), draw its figures and
    animations into outdir (``quick``: at most QUICK_FRAMES frames each); returns the results."""
    res = beyond.run(P, _progress_bar(2 * (len(beyond.MU_GRID) + 1) + 2 * len(beyond.V_GRID) + 2 * len(beyond.CASES)))
    res["animations"] = _animations(P, outdir, quick)
    res["equivalence"] = equivalence(P)
    return res


def scan_note(d: dict) -> str:
    """What a threshold scan (``thresholds.threshold_scan``) found besides the lowest climbing torque:
    each climbing window below the torque above which every scanned torque climbs (``all_above``), and
    the runs left undecided (counted as not climbing).  Torques in N m; empty for a monotone verdict."""
    parts = [f"climbs in {w['from'][1]:.3f}&ndash;{w['to'][0]:.3f}, not at {w['to'][1]:.3f}" for w in d.get("windows") or []]
    if d.get("all_above") is None:
        if d.get("scanned_to") is not None:
            parts.append(f"the highest torque scanned, {d['scanned_to']:.3f}, does not climb")
    elif d["windows"] or d["all_above"] > d["torque"]:
        parts.append(f"every scanned torque from {d['all_above']:.3f} up to {d['scanned_to']:.3f} climbs")
    undecided = d.get("undecided") or []
    if undecided:
        parts.append(f"{len(undecided)} undecided run{'s' if len(undecided) > 1 else ''} at "
                     + ", ".join(f"{T:.3f}" for T in undecided[:3]) + (", ..." if len(undecided) > 3 else "")
                     + " (counted as not climbing)")
    return "; ".join(parts)


def cell(d: dict) -> str:
    """A threshold cell of the case table: the lowest torque seen to climb (N m) with what the scan
    found above it (``scan_note``), or why there is none."""
    if d["torque"] is None:
        return "no threshold"
    notes = ["bounces"] if d.get("bounces") else []
    if scan_note(d):
        notes.append(scan_note(d))
    return f"{d['torque']:.3f}" + (f" ({'; '.join(notes)})" if notes else "")


def scan_findings(res: dict) -> str:
    """A sentence for every threshold of the friction sweep whose verdict is not monotone in the torque
    (a climbing window below ``all_above``) or that has undecided runs."""
    out = []
    for h in beyond.HEIGHTS:
        for r in res["vs_mu"][f"{h:g}"]["rows"]:
            if r["torque"] is not None and scan_note(r) and (r.get("windows") or r.get("undecided")):
                out.append(f"at {h * 1e3:.2f} mm and mu = {r['corner_friction']:g} the lowest climbing torque is "
                           f"{r['torque']:.3f} N m, but {scan_note(r)} (N m)")
    if not out:
        return ""
    return ("Where slip makes the verdict non-monotone in the torque the lowest climbing torque is no threshold "
            "above which the cart always climbs: " + "; ".join(out) + ".")


def findings(res: dict) -> str:
    """What the runs show, in sentences drawn from the numbers (nothing here is fixed text about results)."""
    H = beyond.HEIGHTS
    out = []
    for h in H:
        d = res["vs_mu"][f"{h:g}"]
        held = [r for r in d["rows"] if r["torque"] is not None]
        lost = [r["corner_friction"] for r in d["rows"] if r["torque"] is None]
        ref = d["no_slip_free"]           # the same model and wheel inertia, never slipping
        below = [r for r in held if r["torque"] < ref - 1e-3]
        txt = f"At {h * 1e3:.2f} mm"
        if lost:
            txt += (f" the corner cannot hold the cart at rest for mu &le; {max(lost):g} (with a frictionless lower "
                    "ground and a free rear axle the corner's force must be vertical, which needs mu &ge; |cot th| at "
                    "the contact angle)")
        if below:
            lo = min(below, key=lambda r: r["torque"])
            txt += (f"{',' if lost else ''} slip lowers the step threshold below the no-slip {ref:.3f} N m for "
                    f"{len(below)} of the {len(held)} coefficients that hold (lowest {lo['torque']:.3f} N m at "
                    f"mu = {lo['corner_friction']:g}). In that run the ideal torque source (the paper's drive, "
                    f"without a speed limit) spins the slipping wheel up to {lo['spin_max']:.0f} rad/s, where "
                    f"rolling needs at most {lo['rolling_max']:.1f} rad/s, and the spinning tyre, wedged into the "
                    f"corner, pulls the cart up with a friction moment of up to {lo['friction_moment_ratio']:.1f} "
                    "times the torque: energy the motor pumped into the spin, which a real, speed-limited drive "
                    "could not deliver. The lower thresholds are that model's answer, not a design margin")
        elif held:
            txt += f"{',' if lost else ''} slip never lowers the step threshold below the no-slip {ref:.3f} N m"
        out.append(txt + ".")
    for h in H:
        rows = [r for r in res["vs_approach"][f"{h:g}"]["rows"] if r["torque"] is not None]
        T = [r["torque"] for r in rows]
        falls = all(b <= a + 1e-3 for a, b in zip(T, T[1:]))
        bounce = [r["approach_speed"] for r in rows if r.get("bounces")]
        out.append(f"Approaching the {h * 1e3:.2f} mm step at {rows[-1]['approach_speed']:g} m/s "
                   f"{'lowers' if T[-1] < T[0] else 'raises'} the threshold from {T[0]:.3f} to {T[-1]:.3f} N m"
                   f"{' steadily' if falls else ' (not monotonically)'}"
                   + (f"; at {', '.join(f'{v:g}' for v in bounce)} m/s the climbing run bounces off the corner first."
                      if bounce else "; no climbing run at the threshold bounces off the corner."))
    cases = {r["case"]: r for r in res["cases"]}
    front = cases["no slip (the paper's model + wheel inertia)"]
    for name in ("rear wheel climbs (front drive)", "front wheel not powered (rear drive)", "both axles driven"):
        r = cases[name]
        t0, t1 = front[f"step_{H[1]:g}"]["torque"], r[f"step_{H[1]:g}"]["torque"]
        if t0 is not None and t1 is not None:
            out.append(f"{name[0].upper() + name[1:]}: {t1:.3f} N m at {H[1] * 1e3:.2f} mm, "
                       f"{100 * (t1 / t0 - 1):+.0f} % against the front-wheel climb.")
    whole = cases["whole cart (front, then rear wheel; front drive)"][f"step_{H[1]:g}"]
    if whole["torque"] is not None:
        out.append(f"The whole cart climbs the {H[1] * 1e3:.2f} mm step with {whole['torque']:.3f} N m: its "
                   f"{whole['deciding_wheel']} wheel decides.")
    if scan_findings(res):
        out.append(scan_findings(res))
    return "<p>What the runs show. " + " ".join(out) + "</p>"


def _progress_bar(total: int):
    try:
        from tqdm import tqdm
        bar = tqdm(total=total, desc="beyond the paper", file=sys.stderr, disable=not sys.stderr.isatty())
        return lambda: bar.update(1)
    except ImportError:
        return None
