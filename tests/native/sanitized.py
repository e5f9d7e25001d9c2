"""Build a native engine's C test driver with AddressSanitizer and UBSan and run it (shared by the
paper model's and the free-wheel model's engine tests)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT


def run_check(tmp_path: Path, which: str, driver: str) -> str:
    """Compile fmu/tests/<driver>.c with the sources of the native library ``which`` (paper | free)
    under the sanitizers, run it and return its stdout once it ran clean (skip where gcc lacks them).
    The hand-written C (the engine, the solver, the model layer, the driver) is instrumented; the
    CasADi-generated equations (straight-line arithmetic on the arrays the engine passes) are compiled
    apart without instrumentation at -O0: instrumenting the free-wheel model's 50 000 generated lines
    cost 20 s of compiling and checks nothing the engine's instrumented calls do not."""
    from pysim.core.resources import fmu_sources
    from pysim.native import build
    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    gen = tmp_path / "gen"
    gen.mkdir()
    generated = build.generate_sources(gen, which)
    c_files = build.FREE_C_FILES if which == "free" else build.C_FILES
    src = fmu_sources()
    exe = tmp_path / driver
    flags = [*build.library_flags(which), "-g", "-std=c99", f"-I{src}", f"-I{gen}"]
    objects = []
    for f in generated:
        obj = gen / f"{Path(f).stem}.o"
        proc = subprocess.run(["gcc", *flags, "-O0", "-c", str(gen / f), "-o", str(obj)], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr[-2000:]
        objects.append(str(obj))
    cmd = ["gcc", *flags, "-O1", "-fsanitize=address,undefined", "-fno-omit-frame-pointer",
           str(ROOT / "fmu" / "tests" / f"{driver}.c"), *(str(src / f) for f in c_files), *objects, "-lm", "-o", str(exe)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"gcc cannot build with the sanitizers here: {proc.stderr[-200:]}")
    p = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300,
                       env={"ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1", "UBSAN_OPTIONS": "halt_on_error=1"})
    assert "AddressSanitizer" not in p.stderr and "runtime error" not in p.stderr, p.stderr[-2000:]
    assert p.returncode == 0 and "0 failed checks" in p.stdout, p.stdout
    return p.stdout
