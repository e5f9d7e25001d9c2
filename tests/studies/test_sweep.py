"""Design sweeps: local processes, a real Dask cluster on loopback, CSV = JSON, resume."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT
from pysim.studies import sweep
from pysim.climb.params import WILHELM2007

QUANT = ("static", "quasi_static", "step")


def _points():
    # (K = 500 at h/r = 0.2 has no threshold in the model's domain: its climbing steps throw the wheel off the corner)
    return sweep.grid(WILHELM2007, {"K": [146.0, 500.0]}, None, [0.1, 0.25])


def _same(a, b):
    assert [r["key"] for r in a] == [r["key"] for r in b]
    for ra, rb in zip(a, b):
        for q in QUANT:
            assert (math.isnan(ra[q]) and math.isnan(rb[q])) or ra[q] == rb[q], (ra["key"], q)


def test_local_sweep_csv_and_json_agree(tmp_path):
    res = sweep.run(_points(), tmp_path, quantities=QUANT, workers=2, progress=False)
    assert res["points"] == 4 and res["computed_now"] == 4
    with open(tmp_path / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    js = json.loads((tmp_path / "sweep.json").read_text())["rows"]
    assert len(rows) == len(js) == 4
    for r, j in zip(sorted(rows, key=lambda r: r["key"]), sorted(js, key=lambda r: r["key"])):
        for q in QUANT:
            assert float(r[q]) == pytest.approx(j[q], rel=1e-15)
    assert (tmp_path / "sweep.png").exists()
    # physics: the static torque exceeds the dynamic step threshold; stiffer tyres need more
    for row in res["rows"]:
        assert row["static"] > row["step"] > 0
    k146 = [r for r in res["rows"] if r["param_K"] == 146.0]
    k500 = [r for r in res["rows"] if r["param_K"] == 500.0]
    for a, b in zip(k146, k500):
        assert b["step"] > a["step"]


@pytest.mark.slow          # a dask LocalCluster of worker processes
def test_dask_cluster_gives_exactly_the_local_results(tmp_path, monkeypatch):
    import distributed
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    local = sweep.run(_points(), tmp_path / "local", quantities=QUANT, workers=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        assert len(cluster.workers) == 2
        remote = sweep.run(_points(), tmp_path / "dask", quantities=QUANT, scheduler=cluster.scheduler_address,
                           progress=False)
    assert remote["computed_now"] == 4
    _same(local["rows"], remote["rows"])


@pytest.mark.slow          # a 36-point sweep command interrupted and resumed
def test_an_interrupted_sweep_keeps_its_points_and_resumes(tmp_path):
    out = tmp_path / "sw"
    cmd = [sys.executable, "-m", "pysim", "sweep", "--param", "K=100,146,300,500,1000,2000", "--h-over-r", "0.1:0.35:6",
           "--quantities", "static,step", "--workers", "1", "--out", str(out), "--json"]
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv_path = out / "sweep.csv"
    t0 = time.time()
    while time.time() - t0 < 120:
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 3:     # header + 2 points
            break
        time.sleep(0.2)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    first = sweep.read_rows(csv_path)
    assert 2 <= len(first) < 36
    q = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert q.returncode == 0, q.stderr
    d = json.loads(q.stdout)
    assert d["points"] == 36 and d["resumed"] == len(first) and d["computed_now"] == 36 - len(first)
    final = sweep.read_rows(csv_path)
    assert len(final) == 36 and len({r["key"] for r in final}) == 36
    norm = lambda rows: [{k: ("nan" if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
                         for r in rows]
    assert norm(final[:len(first)]) == norm(first)                         # kept as they were


def test_sweep_bad_input(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "pysim", "sweep", *a, "--out", str(tmp_path)],
                                    cwd=ROOT, capture_output=True, text=True, timeout=60)
    for args in (["--param", "Q=1,2", "--h-over-r", "0.1"], ["--param", "K=1:2:x", "--h-over-r", "0.1"],
                 ["--h-over-r", "1.5"], ["--h-over-r", "0.1", "--quantities", "speed"]):
        p = run(*args)
        assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, (args, p.stderr)


def _cli_sweep(out, *extra):
    return subprocess.run([sys.executable, "-m", "pysim", "sweep", "--param", "K=146", "--step-height", "0.016",
                           "--quantities", "static,ramp", "--rate", "0.5", "--out", str(out), "--json", *extra],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("change, what", [
    (["--rate", "2.0"], "ramp_rate"),
    (["--quantities", "static,step"], "quantities"),
    (["--tol", "0.01"], "tol"),
    (["--backend", "fmu-cs"], "backend"),
    (["--robot", "heavier.toml"], "base cart differs in m"),
])
def test_a_sweep_folder_of_another_configuration_is_refused(tmp_path, change, what):
    """Defect: rows were keyed by the swept parameters and h only, so a re-run with another rate,
    cart, quantity set, tolerance or backend reused them (0.5 N m/s thresholds labelled 2 N m/s)."""
    (tmp_path / "heavier.toml").write_text('preset = "wilhelm2007"\nm = 25.0\n')
    change = [str(tmp_path / c) if c.endswith(".toml") else c for c in change]
    out = tmp_path / "sweep"
    first = _cli_sweep(out)
    assert first.returncode == 0, first.stderr
    before = (out / "sweep.csv").read_text()
    again = _cli_sweep(out, *change)                     # the later option wins
    assert again.returncode == 2, again.stderr
    assert again.stderr.count("\n") == 1 and what in again.stderr and "--restart" in again.stderr, again.stderr
    assert (out / "sweep.csv").read_text() == before            # nothing mixed in


def test_restart_discards_the_old_configuration_and_same_configuration_resumes(tmp_path):
    assert _cli_sweep(tmp_path).returncode == 0
    same = _cli_sweep(tmp_path)
    assert same.returncode == 0 and json.loads(same.stdout)["resumed"] == 1
    fast = _cli_sweep(tmp_path, "--rate", "2.0", "--restart")
    assert fast.returncode == 0, fast.stderr
    d = json.loads(fast.stdout)
    assert d["resumed"] == 0 and d["computed_now"] == 1 and d["ramp_rate"] == 2.0
    slow = json.loads(same.stdout)["rows"][0]["ramp"]
    assert d["rows"][0]["ramp"] != slow                                 # really recomputed
    cfg = json.loads((tmp_path / "sweep_config.json").read_text())
    assert cfg["config"]["ramp_rate"] == 2.0 and all(r["config"] == cfg["config_hash"] for r in d["rows"])
