"""Sweeps on a real dask.distributed cluster: a scheduler and a worker started as separate
processes with the ``dask scheduler`` / ``dask worker`` commands on loopback, in an environment
where pysim was installed from its wheel, and the same with a scheduler that lacks pysim."""

from __future__ import annotations

import json
import subprocess
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from conftest import clean_env

import distributed  # noqa: E402,F401  (pinned)


@contextmanager
def cluster(tmp_path: Path, scheduler_python: Path, worker_python: Path, workers: int = 1):
    """Start ``dask scheduler`` and ``dask worker`` processes on 127.0.0.1; yield the address;
    stop them (terminate, then kill) whatever happens."""
    file = tmp_path / "scheduler.json"
    procs = []
    log = open(tmp_path / "cluster.log", "w")
    try:
        procs.append(subprocess.Popen([str(scheduler_python), "-m", "dask", "scheduler", "--host", "127.0.0.1",
                                       "--port", "0", "--no-dashboard", "--scheduler-file", str(file)],
                                      cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT, env=clean_env()))
        deadline = time.monotonic() + 60
        while not file.exists() or not file.read_text().strip():
            if time.monotonic() > deadline or procs[0].poll() is not None:
                pytest.fail(f"the dask scheduler did not start: {(tmp_path / 'cluster.log').read_text()[-2000:]}")
            time.sleep(0.2)
        address = json.loads(file.read_text())["address"]
        for _ in range(workers):
            procs.append(subprocess.Popen([str(worker_python), "-m", "dask", "worker", address, "--nworkers", "1",
                                           "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                          cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT, env=clean_env()))
        yield address
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        log.close()


def _wait_for_workers(tmp_path: Path, n: int):
    """Until n workers say in the cluster's log that they registered with the scheduler (dask's
    worker logs ``Registered to: ADDRESS`` once the scheduler accepted it): reading the log costs
    nothing, where a Client started to ask the scheduler paid a Python start and dask's import."""
    log = tmp_path / "cluster.log"
    deadline = time.monotonic() + 120
    while log.read_text().count("Registered to:") < n:
        if time.monotonic() > deadline:
            pytest.fail(f"{n} dask worker(s) did not register: {log.read_text()[-2000:]}")
        time.sleep(0.2)


def _sweep(python: Path, cwd: Path, *args, **env):
    return subprocess.run([str(python.parent / "pysim"), "sweep", "--param", "K=146,500", "--step-height", "0.016",
                           "--quantities", "static,step", "--json", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=600, env=clean_env(**env))


@pytest.mark.slow          # pysim installed from its wheel, dask scheduler and worker processes
def test_a_cluster_of_dask_processes_gives_the_local_results(tmp_path, installed_python):
    local = _sweep(installed_python, tmp_path, "--out", str(tmp_path / "local"), "--workers", "1")
    assert local.returncode == 0, local.stderr
    with cluster(tmp_path, installed_python, installed_python) as address:
        _wait_for_workers(tmp_path, 1)
        remote = _sweep(installed_python, tmp_path, "--out", str(tmp_path / "remote"), "--scheduler", address)
    assert remote.returncode == 0, remote.stderr
    rows = lambda r: {row["key"]: (row["static"], row["step"]) for row in json.loads(r.stdout)["rows"]}
    assert rows(remote) == rows(local) and len(rows(local)) == 2


@pytest.mark.slow          # pysim installed from its wheel, dask scheduler and worker processes
def test_a_scheduler_without_pysim_is_one_clear_error(tmp_path, installed_python, bare_python):
    with cluster(tmp_path, bare_python, installed_python) as address:
        _wait_for_workers(tmp_path, 1)
        r = _sweep(installed_python, tmp_path, "--out", str(tmp_path / "out"), "--scheduler", address)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert "the scheduler on host" in lines[0] and "cannot import pysim" in lines[0], lines[0]
    assert not (tmp_path / "out" / "sweep.csv").exists()


@pytest.mark.slow          # pysim installed from its wheel
def test_a_scheduler_that_is_not_there_is_one_clear_error(tmp_path, installed_python):
    # dask keeps trying for PYSIM_SCHEDULER_TIMEOUT s (default 20 s): 2 s give the same answer sooner
    r = _sweep(installed_python, tmp_path, "--out", str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:9",
               PYSIM_SCHEDULER_TIMEOUT="2")
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "cannot reach the dask scheduler" in r.stderr
    assert not (tmp_path / "out" / "sweep.csv").exists()


@pytest.mark.parametrize("value", ["0", "-3", "nan", "inf", "soon"])
def test_a_scheduler_timeout_that_is_not_a_positive_number_of_seconds_is_refused(monkeypatch, value):
    from pysim.core.errors import InputError
    from pysim.studies import parallel
    monkeypatch.setenv("PYSIM_SCHEDULER_TIMEOUT", value)
    with pytest.raises(InputError, match="PYSIM_SCHEDULER_TIMEOUT=.* is not a positive number of seconds"):
        parallel.connect("tcp://127.0.0.1:9")
    monkeypatch.setenv("PYSIM_SCHEDULER_TIMEOUT", "2.5")
    assert parallel.scheduler_timeout() == 2.5
    monkeypatch.delenv("PYSIM_SCHEDULER_TIMEOUT")
    assert parallel.scheduler_timeout() == parallel.DEFAULT_TIMEOUT == 20.0
