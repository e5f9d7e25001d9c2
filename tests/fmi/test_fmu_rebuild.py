"""`pysim fmu build` (the first step of make test and make fmu) brings the FMUs up to date: it
rebuilds what changed or is damaged, and nothing else.  Run on a copy of the shared fmu/build (the
other tests read that one), in a folder of its own (PYSIM_FMU_DIR)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT, clean_env
from pysim.fmi import cart as fmucart, controller
from pysim.fmi.build import fmu_path


def _copy_of_the_build(dest):
    """The FMUs and their fingerprints, built once for the session (make fmu / ensure_built)."""
    from pysim.fmi.models import build_all
    src = fmu_path(fmucart.SPEC).parent
    build_all(only_if_changed=True)
    dest.mkdir()
    for f in [*src.glob("*.fmu"), *src.glob("*.fingerprint")]:
        shutil.copy2(f, dest / f.name)
    return dest


def _fmu_build(folder, *extra):
    return subprocess.run([sys.executable, "-m", "pysim", "fmu", "build", *extra], cwd=ROOT, capture_output=True,
                          text=True, timeout=600, env=clean_env(PYSIM_FMU_DIR=str(folder)))


@pytest.mark.slow          # an FMU built from scratch
def test_a_damaged_fmu_is_rebuilt_and_the_up_to_date_ones_are_left(tmp_path):
    folder = _copy_of_the_build(tmp_path / "fmu")
    damaged = fmu_path(fmucart.SPEC, "3", folder)
    damaged.write_bytes(b"not a zip archive\n" * 10)          # the fingerprint still matches
    ctl = controller.fmu_path(folder)
    ctl.write_bytes(b"")                                       # truncated to nothing
    before = {f.name: f.stat().st_mtime_ns for f in folder.glob("*.fmu")}
    p = _fmu_build(folder, "--json")
    assert p.returncode == 0, p.stderr
    res = json.loads(p.stdout)
    assert sorted(res["rebuilt"]) == ["cart", "liftoff_controller"], res["rebuilt"]
    for f in (damaged, ctl):
        assert zipfile.is_zipfile(f)
        with zipfile.ZipFile(f) as z:
            assert z.testzip() is None and "modelDescription.xml" in z.namelist()
    after = {f.name: f.stat().st_mtime_ns for f in folder.glob("*.fmu")}
    rewritten = {name for name in before if after[name] != before[name]}
    # the cart's two FMUs are one model (rebuilt together); the forklift's and the free-wheel cart's are untouched
    assert rewritten == {damaged.name, fmu_path(fmucart.SPEC, "2", folder).name, ctl.name}, rewritten
    again = _fmu_build(folder, "--json")                       # now everything is up to date
    assert again.returncode == 0 and json.loads(again.stdout)["rebuilt"] == []
    lines = _fmu_build(folder).stdout.splitlines()
    # one line per FMU of the build: every file the first build made
    assert len(lines) == len(before) and all(line.startswith("up to date: ") for line in lines), lines
    assert {line.rsplit("/", 1)[-1] for line in lines} == set(before)


def test_a_folder_where_an_fmu_goes_is_refused_in_one_line(tmp_path):
    folder = tmp_path / "fmu"
    blocker = fmu_path(fmucart.SPEC, "2", folder)
    blocker.mkdir(parents=True)
    p = _fmu_build(folder)
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, p.stderr
    assert f"FMU {blocker} is a folder, not an FMU file" in p.stderr
    assert sorted(f.name for f in folder.iterdir()) == [blocker.name]      # refused before any work
