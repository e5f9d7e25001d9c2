"""The cache of JIT-compiled CasADi objects (pysim/core/jitcc.sh, pysim.core.jit): a process that
finds the objects of an earlier one compiles nothing and computes exactly what the uncached gcc
build computes; an integrator's object, named after CasADi's random temporary file, is reused
under the new name; an unusable cache folder compiles as plain gcc does."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, clean_env

SCRIPT = ROOT / "pysim" / "core" / "jitcc.sh"

# the step threshold and one simulation: the model's functions and its IDAS integrator are compiled
_RUN = """
import json
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.thresholds import min_torque
from pysim.climb.simulate import simulate
from pysim.climb import inputs
t = min_torque(P, 0.016, "step")
r = simulate(P, 0.016, inputs.step(3.92, P.T0, P.t_step))
print(json.dumps({"torque": t["torque"], "th_end": float(r.x[0, -1]), "n": int(r.x.shape[1])}))
"""


def _run(cache) -> dict:
    p = subprocess.run([sys.executable, "-c", _RUN], cwd=ROOT, capture_output=True, text=True, timeout=600,
                       env=clean_env(PYSIM_JIT="1", PYSIM_JIT_CACHE=str(cache)))
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout)


@pytest.mark.skipif(shutil.which("gcc") is None or shutil.which("sha256sum") is None,
                    reason="the JIT needs gcc, its cache sha256sum (GNU coreutils)")
def test_a_warm_cache_compiles_nothing_and_changes_no_bit(tmp_path):
    cache = tmp_path / "jit"
    plain = _run("0")                                  # CasADi's own gcc call, no cache
    cold = _run(cache)
    objects = {p.name: p.stat().st_mtime_ns for p in cache.glob("*.o")}
    renamed = [n for n in objects if "-jit_tmp" in n]
    assert len(objects) >= 5 and renamed, sorted(objects)   # the functions, and the integrator under its name
    warm = _run(cache)
    assert {p.name: p.stat().st_mtime_ns for p in cache.glob("*.o")} == objects   # nothing compiled or rewritten
    assert cold == plain and warm == plain                                   # bit for bit
    assert abs(plain["torque"] - 3.91) < 0.005


def test_an_unusable_cache_folder_compiles_as_gcc_does(tmp_path):
    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    src = tmp_path / "f.c"
    src.write_text("double f(double x) { return 2 * x; }\n")
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    for cache in (blocker, blocker / "below"):         # a file, a folder below a file
        obj = tmp_path / "f.o"
        subprocess.run(["sh", str(SCRIPT), str(cache), "gcc", "-O2", "-fPIC", "-c", str(src), "-o", str(obj)],
                       check=True, capture_output=True, text=True)
        assert obj.stat().st_size > 0
        obj.unlink()
    assert blocker.read_text() == ""
