"""The FMUs of the cart: build, validation, binaries, agreement with IDAS, thresholds, parameters,
API misuse under AddressSanitizer (and valgrind), the closed-loop co-simulation example."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

import fmpy  # noqa: E402  (pinned: a missing one is a failure, not a skip)

from pysim import backends                                           # noqa: E402
from pysim.app import cosim                                          # noqa: E402
from pysim.climb import inputs, simulate as S                        # noqa: E402
from pysim.fmi import build as fmubuild, cart as fmucart, climbfmu, models as fmumodels  # noqa: E402
from pysim.climb.result import ClimbResult                           # noqa: E402
from pysim.climb.thresholds import min_torque                        # noqa: E402
from pysim.core.resources import fmu_build_dir                       # noqa: E402

VERSIONS = ("3", "2")


@pytest.fixture(scope="module")
def fmus():
    return fmumodels.build_all(only_if_changed=True)["fmus"]


def test_every_fmu_validates_clean(fmus):
    from fmpy.validation import validate_fmu
    assert set(fmus) == {"fmi3", "fmi2", "drivecart_fmi3", "drivecart_fmi2", "forklift_fmi3", "forklift_fmi2",
                         "freecart_fmi3", "freecart_fmi2",
                         "liftoff_controller_fmi2"}
    for key, path in fmus.items():
        assert validate_fmu(path) == [], key


def test_interfaces_and_variables(fmus):
    md3 = fmpy.read_model_description(fmus["fmi3"])
    md2 = fmpy.read_model_description(fmus["fmi2"])
    assert md3.fmiVersion == "3.0" and md2.fmiVersion == "2.0"
    for md in (md3, md2):
        assert md.modelExchange is not None and md.coSimulation is not None
        names = {v.name: v for v in md.modelVariables}
        for out in ("th", "al", "c", "F_ground", "F_N", "mu_c", "x_F", "y_F"):
            assert names[out].causality == "output", out
        assert names["T"].causality == "input"
        for p in ("m", "I", "b", "r", "c_x", "c_y", "k_c", "k_v", "k_d", "k_dv", "g", "h"):
            assert names[p].causality == "parameter", p
        for v in md.modelVariables:
            if v.type in ("Real", "Float64") and v.causality != "independent":
                assert v.unit, v.name
    assert len(md3.eventIndicators) == 1 and md2.numberOfEventIndicators == 1


def test_binaries_need_only_libc_and_libm(fmus, tmp_path):
    import zipfile
    if shutil.which("readelf") is None:
        pytest.skip("readelf is not installed")
    for key, platform in (("fmi3", fmubuild.PLATFORM3), ("fmi2", fmubuild.PLATFORM2),
                          ("forklift_fmi3", fmubuild.PLATFORM3), ("forklift_fmi2", fmubuild.PLATFORM2)):
        ident = fmpy.read_model_description(fmus[key]).coSimulation.modelIdentifier
        with zipfile.ZipFile(fmus[key]) as z:
            so = z.extract(f"binaries/{platform}/{ident}.so", tmp_path / key)
        dyn = subprocess.run(["readelf", "-d", so], capture_output=True, text=True, check=True).stdout
        needed = {line.split("[")[1].split("]")[0] for line in dyn.splitlines() if "(NEEDED)" in line}
        assert needed <= {"libc.so.6", "libm.so.6"}, (key, needed)


def _compare(a: ClimbResult, b: ClimbResult, th_deg=0.1, event_s=2e-3):
    assert a.verdict == b.verdict
    t1 = min(a.t_end, b.t_end)
    sel = (b.t >= b.torque_input.t_start) & (b.t <= t1)
    assert sel.sum() > 10
    assert np.degrees(np.max(np.abs(np.interp(b.t[sel], a.t, a.x[0]) - b.x[0, sel]))) < th_deg
    for kind in ("lift-off", "top"):
        ta, tb = a.event_time(kind), b.event_time(kind)
        assert (ta is None) == (tb is None), kind
        if ta is not None:
            assert abs(ta - tb) < event_s, kind


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("T", [3.92, 3.85])
def test_fmu_trajectories_match_idas(cart, fmus, version, interface, T):
    tin = inputs.step(T, cart.T0, cart.t_step)
    fn = climbfmu.simulate_cs if interface == "cs" else climbfmu.simulate_me
    kw = {} if T > 3.91 else {"t_max": tin.t_const + 2.0, "stop_at_failure": False}
    res = fn(cart, 0.016, tin, version=version, **kw)
    ref = S.simulate(cart, 0.016, tin, **kw)
    # co-simulation locates every event (1e-10 s); model exchange samples fmpy's CVODE at 1 ms
    _compare(res, ref, **({"th_deg": 1e-3, "event_s": 1e-6} if interface == "cs" else {}))
    assert res.summary()["c_max"] == pytest.approx(ref.summary()["c_max"], rel=0.01)
    assert res.summary()["F_N_min"] == pytest.approx(ref.summary()["F_N_min"], rel=0.01)


def test_fmu_ramp_matches_idas(cart, fmus):
    tin = inputs.ramp(4.6, 0.5, cart.T0, cart.t_step)
    # the co-simulation master holds the ramp at its mid-step value over each 1 ms step: 6e-7 s at the top
    _compare(climbfmu.simulate_cs(cart, 0.016, tin), S.simulate(cart, 0.016, tin), th_deg=1e-3, event_s=1e-6)


@pytest.mark.parametrize("h,kind,rate", [(0.016, "step", None), (0.00842, "step", None), (0.016, "ramp", 0.5)])
def test_thresholds_through_the_cosimulation_fmu(cart, fmus, h, kind, rate):
    a = min_torque(cart, h, kind, rate, backend=backends.get("fmu-cs"))
    b = min_torque(cart, h, kind, rate)
    assert abs(a["torque"] - b["torque"]) < 0.005


def test_a_parameter_set_through_the_fmu_acts_as_in_idas(cart, fmus):
    tin = inputs.step(3.92, cart.T0, cart.t_step)
    changed = cart.replace(k_v=2 * cart.k_v, m=22.0)
    kw = {"t_max": 5.0, "stop_at_failure": False}      # whole trajectories, whatever the verdict
    base = climbfmu.simulate_cs(cart, 0.016, tin, **kw)
    a = climbfmu.simulate_cs(changed, 0.016, tin, **kw)
    b = S.simulate(changed, 0.016, tin, **kw)
    _compare(a, b, th_deg=1e-3, event_s=1e-6)
    assert a.verdict != base.verdict                   # heavier cart, stiffer tyre: 3.92 N m fails now


def test_fmu_starts_in_the_equilibrium_pysim_finds(cart, fmus):
    """The FMU's C Newton and pysim's Python Newton on the same static residual."""
    for h in (0.016, 0.00842, 0.03):
        q0, contact = S.equilibrium(cart, h, 1.1)
        with fmucart.CoSimCart(cart, h, 1.1) as fmu:
            out = fmu.outputs()
        assert out["th"] == pytest.approx(q0[0], abs=1e-10)
        assert out["c"] == pytest.approx(q0[1], abs=1e-12)
        assert out["contact"] == contact


def _misuse_binary(tmp_path, sanitize: bool):
    gen = fmu_build_dir() / "src" / "cart"
    exe = tmp_path / ("misuse_asan" if sanitize else "misuse")
    flags = ["-fsanitize=address,undefined", "-fno-omit-frame-pointer", "-O1"] if sanitize else ["-O0"]
    srcs = [ROOT / "fmu" / "tests" / "misuse.c"] + [fmubuild.SRC / s for s in fmubuild.C_SOURCES] + \
           [fmubuild.SRC / fmucart.SPEC.c_source, fmubuild.SRC / "fmi3.c", fmubuild.SRC / "fmi2.c", gen / "cart_casadi.c",
            gen / f"{fmubuild.JAC_NAME}.c"]
    cmd = ["gcc", "-g", "-std=c99", *flags, f"-I{fmubuild.SRC}", f"-I{gen}", f"-I{fmubuild.fmi_headers()}",
           *map(str, srcs), "-lm", "-o", str(exe)]
    subprocess.run(cmd, check=True, capture_output=True)
    return exe


def test_api_misuse_returns_errors_under_address_sanitizer(fmus, tmp_path):
    try:
        exe = _misuse_binary(tmp_path, sanitize=True)
    except subprocess.CalledProcessError as exc:
        pytest.skip(f"gcc cannot build with AddressSanitizer here: {exc.stderr[-200:]}")
    p = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120,
                       env={"ASAN_OPTIONS": "detect_leaks=1:halt_on_error=1", "UBSAN_OPTIONS": "halt_on_error=1"})
    assert "AddressSanitizer" not in p.stderr and "runtime error" not in p.stderr, p.stderr[-2000:]
    assert p.returncode == 0, p.stdout[-3000:]
    assert p.stdout.count("ok  ") >= 50 and "0 failed expectations" in p.stdout


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_api_misuse_is_clean_under_valgrind(fmus, tmp_path):
    exe = _misuse_binary(tmp_path, sanitize=False)
    p = subprocess.run(["valgrind", "-q", "--error-exitcode=99", "--leak-check=full", str(exe)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]


def test_cosimulation_with_an_online_controller_matches_idas(cart, fmus):
    results = {}
    for name, fn in (("fmu", cosim.run_fmu), ("idas", cosim.run_idas)):
        ctl = cosim.LiftOffController(cart.T0, rate=2.0, t_on=cart.t_step, margin=0.1)
        results[name] = fn(cart, 0.016, ctl, dt=1e-3, t_end=8.0)
    a, b = results["fmu"], results["idas"]
    assert a["climbed"] and b["climbed"]
    assert a["t_liftoff_seen"] == pytest.approx(b["t_liftoff_seen"], abs=1.5e-3)
    assert a["torque_held"] == pytest.approx(b["torque_held"], abs=2.0 * 1e-3 * 1.1 + 1e-12)
    assert abs(a["t_top"] - b["t_top"]) < 2e-3
    assert abs(a["t_liftoff"] - b["t_liftoff"]) < 2e-3
    # the controller acted: the torque stopped rising when the tyre left the ground
    T = a["series"]["T"]
    assert np.max(T) == pytest.approx(a["torque_held"]) and np.max(T) < 10.0


@pytest.mark.slow          # an FMU built from scratch and two climbs, each a process of its own
def test_cli_fmu_build_and_cs_backend(tmp_path):
    """`pysim fmu build --model cart` into an empty folder of its own (PYSIM_FMU_DIR), not the shared
    fmu/build that the other tests read while this one would write it; the CS backend then runs those
    FMUs as they were written (nothing rebuilt) and agrees with IDAS.  One model is enough for the
    command's path: every model goes through the same ``build`` (folder, sources, gcc and mingw-w64),
    ``--model`` only shortens its list.  Every model's build from scratch is ``make fmu``'s, the step
    before the suite (and the ``fmus`` fixture's when sources change); that ``pysim fmu build`` lists
    every model's FMUs is in test_fmu_rebuild, on a copy of the build."""
    import os
    folder = tmp_path / "fmu"
    env = {**os.environ, "PYSIM_FMU_DIR": str(folder)}
    p = subprocess.run([sys.executable, "-m", "pysim", "fmu", "build", "--model", "cart", "--json"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600, env=env)
    assert p.returncode == 0, p.stderr
    res = json.loads(p.stdout)
    assert res["rebuilt"] == ["cart"]
    assert res["fmus"] == {f"fmi{v}": str(fmubuild.fmu_path(fmucart.SPEC, v, folder)) for v in ("3", "2")}
    written = {f.name: f.stat().st_mtime_ns for f in folder.glob("*.fmu")}
    assert sorted(written) == sorted(f"{fmucart.MODEL_ID}_fmi{v}.fmu" for v in ("3", "2"))
    runs = {}
    for backend in ("fmu-cs", "casadi"):
        q = subprocess.run([sys.executable, "-m", "pysim", "climb", "--backend", backend, "--step-height", "0.016",
                            "--torque", "3.92", "--json"], cwd=ROOT, capture_output=True, text=True, timeout=600,
                           env=env)
        assert q.returncode == 0, q.stderr
        runs[backend] = json.loads(q.stdout)
    assert {f.name: f.stat().st_mtime_ns for f in folder.glob("*.fmu")} == written      # run as built
    a, b = runs["fmu-cs"], runs["casadi"]
    assert a["verdict"] == b["verdict"] == "climbed"
    assert abs(a["t_liftoff"] - b["t_liftoff"]) < 2e-3 and abs(a["t_top"] - b["t_top"]) < 2e-3
    assert math.isclose(a["c_max"], b["c_max"], rel_tol=0.01)


def test_readme_documents_every_fmu_variable():
    text = (ROOT / "fmu" / "README.md").read_text()
    missing = [v.name for v in fmucart.variables() if f"`{v.name}`" not in text]
    assert not missing
