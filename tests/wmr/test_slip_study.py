"""The slip-odometry study: geometry calibration on a plant of known geometry, identifiability,
the geometry-aware estimators, the paired bootstrap, the quasi-static forward models, the CLI."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim.wmr import approx, estimators as E, forklift as F, geometry as G, study as S
from pysim.wmr.logs import from_array

R_TRUE, L12_TRUE = 0.23, 0.45


@pytest.fixture(scope="module")
def known():
    """A plant whose effective geometry is known: rigid rolling radius (no load dependence), no
    left/right mismatch, stiff tyres, no steering offset or wander, driven at 1 m/s; three closed
    paths and two straight runs.  The estimators are given a wrong nominal geometry."""
    fk = F.load()
    pl = dict(fk.plant, tyre_radial_stiffness=1e15, radius_mismatch=0.0, steering_offset_deg=0.0,
              linear_c=[20.0, 25.0])
    fk2 = dataclasses.replace(fk, plant=pl)
    assert fk2.r == R_TRUE and fk2.l12 == L12_TRUE
    sc = F.Scenario("known", "linear", radius_errors=True, variation=False, wander=False)
    exps = [F.Experiment("rectangle", 1.0, 1.0, 1), F.Experiment("eight", 1.0, 1.0, 2),
            F.Experiment("turns3", 1.0, 1.0, 3), F.Experiment("line", 1.0, 1.0, 4), F.Experiment("line", 0.8, 1.0, 5)]
    logs = [from_array(F.simulate(fk2, sc, e)["log"]) for e in exps]
    wrong = G.FullGeometry(r1=0.232, r2=0.232, r3=0.19, l12=0.46, l3=1.25)
    return logs, [e.path == "line" for e in exps], wrong


def test_geometry_calibration_recovers_the_known_radii(known):
    logs, open_runs, wrong = known
    cal = G.calibrate("dm", wrong, logs, open_runs=open_runs)
    g = cal["geometry"]
    assert abs(g["r1"] / R_TRUE - 1) < 5e-4 and abs(g["r2"] / R_TRUE - 1) < 5e-4, g     # better than 0.05 %
    assert abs(g["l12"] / L12_TRUE - 1) < 1e-3, g
    assert set(cal["free"]) == {"r1", "r2", "l12"}
    assert "beta0" in cal["fixed"] and "r3" in cal["fixed"]                             # dm reads no steering
    nominal_J = float(np.mean(G.J_runs("dm", wrong, {}, logs, open_runs)))
    assert cal["J"] < 0.1 * nominal_J


def test_closed_paths_alone_leave_the_scale_undetermined(known):
    logs, open_runs, wrong = known
    closed = [lg for lg, o in zip(logs, open_runs) if not o]
    cal = G.calibrate("dm", wrong, closed)
    undetermined = [k for k, v in cal["fixed"].items() if v.startswith("not determined")]
    assert len(undetermined) == 1 and undetermined[0] in ("r1", "r2", "l12"), cal["fixed"]
    first = cal["history"][0]
    assert min(first["singular_values"]) ** 2 < G.UNDETERMINED * first["J"]


def test_geometry_estimators_equal_the_estimators_at_the_nominal_geometry(known):
    logs, _, _ = known
    fk = F.load()
    log = logs[0]
    for m in E.MODELS:
        a = E.Estimator(m, E.geometry_from_forklift(fk)).run(log.phi1, log.phi2, log.beta)
        b = G.velocities(m, G.nominal(fk), {}, log)
        assert b == pytest.approx(a, rel=1e-9, abs=1e-12), m
    # a steering offset is a shift of the reading; a radius a scale of the rates
    g = dataclasses.replace(G.nominal(fk), r1=0.231, beta0=0.01)
    shifted = dataclasses.replace(log, phi1=log.phi1 * 0.231 / 0.23, beta=log.beta - 0.01)
    assert G.velocities("kf2", g, {}, log) == pytest.approx(
        E.Estimator("kf2", E.geometry_from_forklift(fk)).run(shifted.phi1, shifted.phi2, shifted.beta), rel=1e-9, abs=1e-12)


def test_paired_bootstrap():
    rng = np.random.default_rng(3)
    base = rng.uniform(0.02, 0.05, 12)
    bs = S.bootstrap({"a": base, "b": base + 0.01 + rng.normal(0, 1e-3, 12), "c": base + rng.normal(0, 1e-3, 12)}, 1000)
    assert bs["differences"]["a-b"]["verdict"] == "a better"
    lo, hi = bs["differences"]["a-b"]["ci95"]
    assert lo < -0.01 * 0.8 and hi < 0 and lo < bs["differences"]["a-b"]["mean"] < hi
    assert bs["differences"]["a-c"]["verdict"] == "not resolved"
    assert bs["J_ci95"]["a"][0] < bs["J"]["a"] < bs["J_ci95"]["a"][1]


@pytest.mark.parametrize("law", ["linear", "magic"])
def test_qs66_is_the_plants_steady_turn_and_qs67_is_not(law):
    fk = F.load()
    sc = F.Scenario("steady", law, radius_errors=True, variation=False, wander=False)
    beta, speed = 0.35, 2.0
    st = F.steady_turn(fk, sc, beta, speed)
    x = st["x"]
    z = np.array([[x[6]], [x[7]], [beta]])
    q0 = np.array([[0.0], [speed], [-math.tan(beta) * speed / fk.l3]])
    q66, info = approx.solve("qs66", law, st["params"], z[0], z[1], z[2], q0)
    assert info["unconverged"] == 0
    assert q66[:, 0] == pytest.approx(x[3:6], rel=1e-5, abs=1e-7)
    q67, _ = approx.solve("qs67", law, st["params"], z[0], z[1], z[2], q0)
    assert np.max(np.abs(q67[:, 0] - x[3:6])) > 1e-4


def run_cli(*a):
    return subprocess.run([sys.executable, "-m", "pysim", *a], cwd=ROOT, capture_output=True, text=True, timeout=900)


@pytest.mark.slow          # the whole slip-benchmark study through the command line
def test_cli_study_keys_and_bad_input(tmp_path):
    p = run_cli("slip-benchmark", "--scenario", "linear", "--train", "1", "--test", "1", "--rank-train", "3",
                "--rank-test", "2", "--lines", "1", "--budget-train", "1", "--budget-test", "1",
                "--sources", "radius_mismatch", "--approx-linear", "0", "--bootstrap", "200",
                "--cache", str(tmp_path / "cache"), "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    for key in ("error_budget", "geometry_calibration", "ranking", "approximation_levels"):
        assert key in d
    rows = d["error_budget"]["rows"]
    assert [r["source"] for r in rows] == ["none", "radius_mismatch", "radius_mismatch", "radius_mismatch", "all"]
    assert set(rows[0]["J_test"]) == set(E.MODELS)
    ci = d["ranking"]["nominal_geometry"]["bootstrap"]["differences"]["wls-kf2"]["ci95"]
    assert ci[0] <= ci[1]
    assert set(d["geometry_calibration"]["estimators"]) == set(E.MODELS)
    assert set(d["approximation_levels"]["magic"]["levels"]) == {"qs66", "qs67", "wls70"}
    assert len(list((tmp_path / "cache").glob("*.npz"))) > 0
    for args, word in ((["--sources", "bogus"], "bogus"), (["--rank-test", "1"], "--rank-test")):
        q = run_cli("slip-benchmark", "--scenario", "linear", "--train", "1", "--test", "1", *args, "--json")
        assert q.returncode == 2 and q.stderr.count("\n") == 1 and word in q.stderr, q.stderr
