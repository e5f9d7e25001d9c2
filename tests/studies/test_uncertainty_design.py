"""Design studies on the native backend: Monte Carlo uncertainty (checked against first-order
propagation and against cold threshold searches) and the design optimiser (checked against a
grid), with their command-line errors."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim import backends
from pysim.climb.params import WILHELM2007
from pysim.climb.thresholds import min_torque
from pysim.climb.params import with_overrides
from pysim.core.errors import InputError
from pysim.studies import design, uncertainty as U

P = WILHELM2007
NATIVE = backends.get("native")


def test_static_torque_spread_matches_first_order_propagation():
    tols = [U.parse_tolerance("m=0.2"), U.parse_tolerance("c_x=0.213:0.217"), U.parse_tolerance("b=0.002")]
    res = U.run(P, 0.016, tols, samples=2000, quantities=("static",), workers=1, progress=False)
    fo = res["static_first_order"]
    assert fo["std"] > 0
    # small tolerances: the torque is linear in them; the sample std carries ~1.6 % statistical error
    assert abs(res["statistics"]["static"]["std"] / fo["std"] - 1) < 0.06
    assert abs(res["statistics"]["static"]["mean"] - fo["mean"]) < 4 * fo["std"] / math.sqrt(2000)
    q = res["statistics"]["static"]["quantiles"]
    assert q["0.01"] < q["0.05"] < q["0.5"] < q["0.95"] < q["0.99"]
    # the rank correlations follow the gradient's contributions
    contrib = {n: abs(fo["gradient"][n]) * t.std() for n, t in zip(["m", "c_x", "b"], tols)}
    assert res["most_influential"]["static"] == max(contrib, key=contrib.get)


def test_sampled_thresholds_are_the_cold_thresholds(tmp_path):
    tols = [U.parse_tolerance("m=0.5"), U.parse_tolerance("K=130:160")]
    res = U.run(P, 0.016, tols, samples=12, quantities=("static", "step"), workers=1, progress=False, out=tmp_path)
    assert (tmp_path / "uncertainty.png").exists()
    js = json.loads((tmp_path / "uncertainty.json").read_text())
    assert js["samples"] == 12 and len(js["rows"]) == 12 and js["errors"] == 0
    for row in res["rows"][:4]:
        cart = with_overrides(P, {"m": row["m"], "K": row["K"]}, "check")
        cold = min_torque(cart, 0.016, "step", backend=NATIVE)
        assert abs(row["step"] - cold["torque"]) <= 1e-3
    assert res["simulations_per_threshold"]["step"] < 15
    assert res["rank_correlation"]["step"]["m"] > 0.5        # heavier carts need more torque


@pytest.mark.parametrize("text", ["m", "m=0", "m=-1", "m=nan", "m=2:1", "m=1:2:3", "zz=1", "m=a"])
def test_bad_tolerances_are_input_errors(text):
    with pytest.raises(InputError):
        U.parse_tolerance(text)


def test_design_optimum_is_at_least_as_good_as_a_grid():
    res = design.run(P, 0.016, [design.parse_bounds("c_x=0.1:0.3")], maxiter=6, popsize=5, workers=1,
                     progress=False)
    o = res["optimum"]
    assert o["feasible"] and 0.1 <= o["params"]["c_x"] <= 0.3
    xs = np.linspace(0.1, 0.3, 5)
    grid = [min_torque(with_overrides(P, {"c_x": c}, "g"), 0.016, "step", backend=NATIVE)["torque"] for c in xs]
    # in the best grid cell, and as good as the best grid point up to the slope there (~13 N m/m)
    # times the optimiser's resolution (a few 1e-4 m)
    assert abs(o["params"]["c_x"] - xs[int(np.argmin(grid))]) <= xs[1] - xs[0]
    assert o["threshold"] <= min(grid) + 5e-3
    assert len(res["history"]) == res["evaluations"] and res["history"][0]["evaluation"] == 1


def test_design_respects_the_friction_constraint():
    # a higher centre of mass needs more torque but less corner friction: the constraint binds
    free = design.run(P, 0.016, [design.parse_bounds("c_y=0.15:0.35")], maxiter=4, popsize=5, workers=1,
                      progress=False)
    assert free["optimum"]["mu_max"] > 7.0
    res = design.run(P, 0.016, [design.parse_bounds("c_y=0.15:0.35")], max_mu=7.0, maxiter=6, popsize=5,
                     workers=1, progress=False)
    o = res["optimum"]
    assert o["feasible"] and o["mu_max"] <= 7.0
    assert o["threshold"] > free["optimum"]["threshold"] + 0.01 and o["params"]["c_y"] > 0.2


@pytest.mark.parametrize("args, msg", [
    (["uncertainty", "--step-height", "0.016"], "at least one tolerance"),
    (["uncertainty", "--step-height", "0.016", "--tol", "m=1", "--samples", "1"], "--samples"),
    (["uncertainty", "--step-height", "0.016", "--tol", "m=1", "--quantities", "foo"], "--quantities"),
    (["design", "--step-height", "0.016"], "--vary"),
    (["design", "--step-height", "0.016", "--vary", "c_x=0.1:0.3", "--max-mu", "-1"], "--max-mu"),
    (["design", "--step-height", "0.016", "--vary", "c_x=0.1"], "--vary"),
    (["design", "--step-height", "0.2", "--vary", "c_x=0.1:0.3"], "step height"),
])
def test_cli_bad_input_is_one_line_and_exit_2(args, msg, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pysim", *args, "--out", str(tmp_path / "o")], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and msg in proc.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow          # a dask LocalCluster of worker processes
def test_uncertainty_on_a_dask_cluster_gives_exactly_the_local_results(monkeypatch):
    import os
    import distributed
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    tols = [U.parse_tolerance("m=0.5"), U.parse_tolerance("c_x=0.21:0.22")]
    kw = dict(samples=60, quantities=("static", "step"), progress=False)
    local = U.run(P, 0.016, tols, workers=1, **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        remote = U.run(P, 0.016, tols, scheduler=cluster.scheduler_address, **kw)
    assert [r["step"] for r in remote["rows"]] == [r["step"] for r in local["rows"]]
    assert remote["statistics"] == local["statistics"]


def test_uncertainty_of_the_step_threshold_alone():
    """--quantities step (without the static torque) used to end in KeyError 'static' after every
    sample had been computed: the static Monte Carlo std is then absent (None)."""
    res = U.run(P, 0.016, [U.parse_tolerance("m=0.5")], samples=2, quantities=("step",), workers=1, progress=False)
    assert res["quantities"] == ["step"] and res["static_first_order"]["mc_std"] is None
    assert res["statistics"]["step"]["n"] + res["statistics"]["step"]["failed"] == 2
