"""pip install of the package: the wheel carries the Modelica library, the example robots and the
FMU sources, and the installed ``pysim`` runs from any directory with the same answers."""

from __future__ import annotations

import json
import subprocess
import zipfile

import pytest

from conftest import ROOT, clean_env

from pysim import WILHELM2007, min_torque


def test_the_wheel_carries_the_package_data_and_the_console_script(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in ("pysim/__init__.py", "pysim/app/cli.py", "pysim/_data/modelica/WheelGround/package.mo",
                   "pysim/_data/robots/tricycle_forklift.toml", "pysim/_data/robots/differential_drive.toml",
                   "pysim/_data/fmu_src/models/cart/cart.c", "pysim/_data/fmu_src/fmi3.c",
                   "pysim/wmr/forklift_loop.c"):                  # the forklift's compiled closed loop
        assert needed in names, needed
    # everything an FMU build reads from the package data: the C sources of every model and the
    # FMI layer, and the motor files the driven cart's FMU takes its start values from
    for folder, inside in ((ROOT / "fmu" / "src", "pysim/_data/fmu_src"), (ROOT / "examples" / "motors", "pysim/_data/motors")):
        shipped = {f"{inside}/{f.relative_to(folder).as_posix()}" for f in folder.rglob("*") if f.is_file()}
        assert shipped and shipped <= names, sorted(shipped - names)
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "pysim = pysim.app.cli:main" in zipfile.ZipFile(wheel).read(entry).decode()


def _pysim(python, *args, cwd, **env):
    script = python.parent / "pysim"
    return subprocess.run([str(script), *args], cwd=cwd, capture_output=True, text=True, timeout=600,
                          env=clean_env(**env))


@pytest.mark.slow          # pysim installed from its wheel into a new environment
def test_the_installed_console_script_answers_from_another_directory(installed_python, tmp_path):
    r = _pysim(installed_python, "min-torque", "--step-height", "0.016", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    here = min_torque(WILHELM2007, 0.016)
    assert json.loads(r.stdout)["torque"] == here.torque
    # the installed package finds its own data: robots, the Modelica library
    r = _pysim(installed_python, "--version", cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.startswith("pysim ")
    r = _pysim(installed_python, "modelica", "list", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert any(c["class"] == "WheelGround.Vehicles.StepClimbingCartStep" for c in json.loads(r.stdout)["classes"])
    probe = subprocess.run([str(installed_python), "-c", "import pysim.core.resources as R; "
                            "print(R.installed(), R.robot_file('tricycle_forklift.toml').is_file())"],
                           cwd=tmp_path, capture_output=True, text=True, env=clean_env())
    assert probe.stdout.split() == ["True", "True"], probe.stderr


def test_the_installed_package_builds_its_fmus_into_the_user_cache(installed_python, tmp_path):
    """The cart's FMUs, compiled from the installed sources into $XDG_CACHE_HOME/pysim/fmu.  One model
    is enough: the build folder (resources.fmu_build_dir) and the source folder (resources.fmu_sources)
    are chosen once for every model, and the package data each model's build reads is checked to be
    in the wheel above; every model's compilation is make fmu's, before the suite."""
    cache = tmp_path / "cache" / "pysim" / "fmu"
    r = _pysim(installed_python, "fmu", "build", "--model", "cart", "--json", cwd=tmp_path,
               XDG_CACHE_HOME=str(tmp_path / "cache"))
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert res["rebuilt"] == ["cart"]
    assert res["fmus"] == {f"fmi{v}": str(cache / f"StepClimbingCart_fmi{v}.fmu") for v in ("3", "2")}
    for path in res["fmus"].values():
        with zipfile.ZipFile(path) as z:
            assert z.testzip() is None and "modelDescription.xml" in z.namelist(), path
