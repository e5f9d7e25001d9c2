"""`make run`'s report: it builds, every image it references exists, every section is there."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT
from pysim.app import htmlreport


@pytest.mark.slow
def test_make_run_writes_the_report(tmp_path):
    """`pysim run --quick`, end to end: every section of make run's report, with the slip study on a few
    runs (its content is test_slip_study's) and short animations (frames: test_animate)."""
    p = subprocess.run([sys.executable, "-m", "pysim", "run", "--quick", "--out", str(tmp_path), "--json"], cwd=ROOT,
                       capture_output=True, text=True, timeout=1800, env=dict(os.environ))
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    report = tmp_path / "report.html"
    assert out["report"] == str(report) and report.exists()
    assert json.loads((tmp_path / "results.json").read_text())["quick"] is True
    assert "A quick run" in report.read_text()              # a quick report says so
    images = htmlreport.referenced_images(report)
    assert len(images) >= 10
    assert "diagram_StepClimbingCartStep.svg" in images       # the Modelica cart's diagram
    for name in images:
        assert (tmp_path / name).stat().st_size > 1000, name
    text = report.read_text()
    for section in ("Step climbing", "Three toolchains", "Kinematics", "slip odometry", "Beyond the paper", "Benchmark",
                    "fig_beyond_mu.png", "fig_beyond_approach.png", "anim_climb_16mm.gif", "anim_bounce.gif",
                    "The paper's claim put to a test", "fig_slip_error_budget.png", "Joint calibration",
                    "Choosing a drive", "fig_drive_gear_ratio.png", "recomputed with a real drive"):
        assert section in text, section
    assert text.count("<figcaption>") == len(images)
    res = json.loads((tmp_path / "results.json").read_text())
    bp = res["slip_odometry"]["bag_path"]                     # the slip table's J again through ROS 2 bags
    assert "The same numbers come through the ROS bag path" in text
    assert bp["runs"] == 10 and bp["max_abs_J_difference"] < 1e-9
    eq = res["equivalence"]
    assert set(eq) == {"casadi", "fmu-me", "fmu-cs", "modelica"}
    for name, v in eq.items():
        assert abs(v["threshold"] - eq["casadi"]["threshold"]) < 0.01, name
        assert v["max_dtheta_deg"] < 0.1, name
    assert {m["file"]: m["mobility"] for m in res["mobility"]}["mecanum4_x.toml"] == 3
    # the drive section: every shipped motor ranked at both steps; a real drive needs more command
    # than the ideal source's no-slip threshold (its friction and losses), and the ideal source's slip
    # threshold is below its no-slip one (the runaway wheel), the README's free-wheel finding
    sel = res["drive"]["select"]
    assert len(sel["ranking"]) == 3 and len(sel["rows"]) == 6
    find = {r["drive"]: r for r in res["drive"]["findings"]}
    ideal = find["ideal torque source"]
    assert ideal["slip"] < ideal["no_slip"]
    for name, r in find.items():
        if name.startswith(("maxon", "faulhaber", "pittman")):
            assert r["no_slip"] > ideal["no_slip"], name
    # the free-wheel model on every toolchain: same verdicts, tops within 1e-5 s, slip within 3 %
    # (Modelica's slip distance is integrated from its 1 ms output grid)
    by_case = {}
    for e in res["beyond"]["equivalence"]:
        by_case.setdefault(e["case"], []).append(e)
    assert len(by_case) == 3
    for case, rows in by_case.items():
        assert len(rows) == 5 and len({e["verdict"] for e in rows}) == 1, rows      # FREE_BACKENDS + Modelica
        ref = rows[0]
        for e in rows[1:]:
            assert abs(e["t_top"] - ref["t_top"]) < 1e-5, (case, e["backend"])
            assert abs(e["slip_distance"] - ref["slip_distance"]) <= 0.03 * ref["slip_distance"] + 1e-12, (case, e)


def test_the_report_shows_the_climbing_windows_of_a_threshold_scan():
    """A verdict that climbs in a narrow window (1.88-1.93 N m) and again from 2.449 N m on, as the
    8.42 mm step with mu = 1.2 does: the report's cell and sentence name the window, the torque from
    which every scanned torque climbs and the undecided runs, not only the lowest climbing torque."""
    from pysim.app import beyondreport
    from pysim.climb.thresholds import threshold_result, threshold_scan
    from pysim.studies import beyond
    climbs = lambda T: 1.88 <= T <= 1.93 or T >= 2.449
    scan = threshold_result(threshold_scan(climbs, 0.73, 3.0, resolution=0.01, tol=1e-4))
    d = {**scan, "undecided": [2.1]}
    text = beyondreport.cell(d)
    assert text.startswith(f"{d['torque']:.3f}") and abs(d["torque"] - 1.88) < 2e-4
    assert "climbs in 1.880&ndash;1.930, not at 1.94" in text, text
    assert "every scanned torque from 2.449 up to 3.000 climbs" in text, text
    assert "1 undecided run at 2.100 (counted as not climbing)" in text, text
    monotone = threshold_result(threshold_scan(lambda T: T >= 2.0, 0.73, 3.0, resolution=0.01, tol=1e-4))
    assert beyondreport.cell(monotone) == f"{monotone['torque']:.3f}"           # nothing to add
    res = {"vs_mu": {f"{h:g}": {"rows": [{**d, "corner_friction": 1.2}]} for h in beyond.HEIGHTS}}
    sentence = beyondreport.scan_findings(res)
    assert "mu = 1.2 the lowest climbing torque is 1.880 N m" in sentence and "climbs in 1.880" in sentence
