"""``--backend modelica --motor``: the library's driven carts with a motor file's values as modifiers.

Oracle: the ``native`` backend, whose drive is the CasADi drive model (pysim/climb/drive.py) generated
into C, against the Modelica components of WheelGround.Drives, written separately; the two share
only the motor file and the agreed equations.

The threshold test (issue 22, "thresholds with each example motor agree across the toolchains"):
for each example motor, native's 16 mm step-command threshold bracket [lo, hi] comes from
``pysim min-torque --step-height 0.016 --motor X --json`` (tolerance 1e-3 N m).  Modelica is then run
at the two ends of the widened bracket [lo - MARGIN, hi + MARGIN]: it must prove the failure at the
lower end, or not reach the top 4 x 10 s after the step (the rule of min-torque with a drive, which
counts such a creeping or hanging cart as not climbing), the same verdict as native's there, and
climb at the upper one.  What that proves: Modelica's threshold (the lowest climbing command, where the verdict
changes once in between as in every bisection here) lies in [lo - MARGIN, hi + MARGIN], a bracket of
width (hi - lo) + 2 MARGIN <= 2e-3 N m that contains native's, so the two brackets overlap and the
thresholds differ by less than 2e-3 N m.  It does not prove that they are equal to 1e-3 (the full
Modelica bisection, ``pysim min-torque --backend modelica --motor maxon_353297``, 15 simulations,
72 s, gives native's bracket [4.10956, 4.11007] N m to the last digit; see README).
Measured (rumoca 0.10.2, rtol 1e-8, 2-core machine under load): 6 verdicts, each of 1 to 6 rumoca runs
(short horizons first, then the longer ones), about 2 minutes: marked slow.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import rumoca  # noqa: F401  (pinned: a missing one is a failure, not a skip)

from conftest import ROOT
from pysim import backends
from pysim.climb import drive as D
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.thresholds import make_input, outcome
from pysim.modelica import backend as M

H = 0.016
MOTORS = sorted(p.stem for p in (ROOT / "examples" / "motors").glob("*.toml"))
MARGIN = 5e-4          # N m, on each side of native's bracket


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "pysim", *argv], capture_output=True, text=True, cwd=ROOT,
                          timeout=600)


def _driven(motor: str, backend: str, **kw) -> backends.Backend:
    return backends.with_drive(D.Drive(D.load_motor(motor), **kw), backend)


def test_the_three_example_motors_are_there():
    assert MOTORS == ["faulhaber_3564K024B", "maxon_353297", "pittman_14204S004"]


def test_modifiers_nest_the_dotted_names():
    assert M.modification([("drive.R", "0.3"), ("h", "0.016"), ("drive.gear.eta", "0.8")]) == \
        "drive(R = 0.3, gear(eta = 0.8)), h = 0.016"


@pytest.mark.parametrize("motor", MOTORS)
def test_the_motor_file_reaches_the_compiled_model(motor):
    """Every value of the file (with command-line overrides) is a modifier of the driven cart's
    DriveTrain, an unlimited value as 1e300, the inductance switched off by the drive (structural, in
    the motor too).  That the values act is shown by the runs below against native."""
    d = D.Drive(D.load_motor(motor).with_overrides(gear_ratio=17.0, current_limit=math.inf), inductance=False)
    name, mods = M._drive_model(d)
    params = {p.name: p.value for p in M.load(name, (("groundLaw", f"{M.PACKAGE}.Types.GroundLaw.penetration"),)
                                               + mods).parameters}
    m = d.motor
    for key in M.DRIVE_KEYS["torque"]:
        want = getattr(m, key) if math.isfinite(getattr(m, key)) else D.C_UNLIMITED
        assert params[f"drive.{key}"] == pytest.approx(want, rel=1e-15), key
    assert params["drive.N"] == 17.0 and params["drive.I_max"] == D.C_UNLIMITED
    assert params["drive.useInductance"] == 0 and params["drive.motor.useInductance"] == 0


def test_climb_with_a_motor_agrees_with_native_and_has_the_same_drive_keys():
    """maxon 353297, 5 N m command, inductance neglected.  Measured: top 3.2958427255 s on both, peak
    current 4.5167118 A on both, electrical energy from the step 7.0989803 J on both (2e-9 relative),
    the Modelica energy balance closes to 6e-8 J."""
    tin = make_input(P, "step", 5.0, None)
    nat = _driven("maxon_353297", "native", inductance=False).simulate(P, H, tin)
    mod = _driven("maxon_353297", "modelica", inductance=False).simulate(P, H, tin)
    assert mod.backend == "modelica" and mod.verdict == nat.verdict == "climbed"
    assert mod.t_top == pytest.approx(nat.t_top, abs=1e-6)
    a, b = mod.stats["drive"], nat.stats["drive"]
    assert set(a) == set(b)
    for key in ("peak_current", "peak_motor_speed", "electrical_energy", "copper_loss", "gear_loss", "friction_loss",
                "rotor_kinetic_energy_end"):
        assert a[key] == pytest.approx(b[key], rel=1e-5), key
    assert a["saturated"] is b["saturated"] is False and a["time_saturated"] == 0.0
    assert a["energy_balance_error"] < 1e-6
    s, n = mod.series(), nat.series()
    assert set(D.DRIVE_SERIES_UNITS) <= set(s)
    later = n["t"] > P.t_step + 1e-6          # both grids hold the step instant twice (before, after)
    assert np.max(np.abs(np.interp(n["t"], s["t"], s["current"]) - n["current"])[later]) < 1e-3


def test_voltage_input_climbs_as_native_with_null_energies():
    """The voltage cart (2 V step) integrates no energies: those keys are null, the rest agree.
    Measured: top 4.1825401 s on both, peak current 5.4794521 A on both."""
    m = D.load_motor("maxon_353297")
    V0 = P.T0 * m.R / (m.N * m.eta * m.k)
    from pysim.climb.inputs import TorqueInput
    tin = TorqueInput("step", T0=V0, T1=2.0, t_on=P.t_step)
    nat = _driven("maxon_353297", "native", input="voltage", inductance=False).simulate(P, H, tin)
    mod = _driven("maxon_353297", "modelica", input="voltage", inductance=False).simulate(P, H, tin)
    assert mod.verdict == nat.verdict == "climbed"
    assert mod.t_top == pytest.approx(nat.t_top, abs=1e-6)
    a, b = mod.stats["drive"], nat.stats["drive"]
    assert set(a) == set(b)
    assert a["peak_current"] == pytest.approx(b["peak_current"], rel=1e-6)
    for key in ("electrical_energy", "copper_loss", "gear_loss", "friction_loss", "time_saturated", "energy_balance_error"):
        assert a[key] is None, key


@pytest.mark.parametrize(("argv", "word"), [
    (["--input", "ramp", "--torque", "5", "--rate", "2"], "take a step command, not a ramp"),
    (["--input", "voltage", "--voltage", "2"], "add --neglect-inductance"),
])
def test_what_the_modelica_drive_cannot_run_is_refused_in_one_line(argv, word):
    r = _cli("climb", "--step-height", "0.016", "--motor", "maxon_353297", "--backend", "modelica", *argv)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert word in r.stderr, r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("motor", MOTORS)
def test_16mm_threshold_brackets_overlap_native(motor):
    """See the module docstring for what this proves.  Measured: native's brackets maxon [4.10956,
    4.11007], Pittman [4.07758, 4.07809], FAULHABER [4.08976, 4.09027] N m; at lo - MARGIN Modelica and
    native prove the failure (maxon at 4.115 / 4.1147 s, Pittman 4.243 / 4.2426 s) or, FAULHABER, the
    cart hangs below the top for the 40 s on both; at hi + MARGIN the top at 7.3299848 s on both
    (maxon), 10.797264 / 10.797262 s (Pittman), 39.1002 / 39.1038 s (FAULHABER, a 36 s creep).
    About 2 minutes in all (the FAULHABER runs to 43 s, twice)."""
    r = _cli("min-torque", "--step-height", "0.016", "--motor", motor, "--json")
    assert r.returncode == 0, r.stderr
    nat = json.loads(r.stdout)
    assert nat["backend"].startswith(f"native+{motor}(")
    lo, hi = nat["bracket"]
    assert 0 < hi - lo <= 1e-3
    got = {}
    for backend in ("modelica", "native"):
        be = _driven(motor, backend, inductance=False)        # as min-torque: the current algebraic

        def run(T, **kw):
            return be.simulate(P, H, make_input(P, "step", T, None), **kw)
        got[backend] = {"below": outcome(run, lo - MARGIN, allow_undecided=True),
                        "above": outcome(run, hi + MARGIN, allow_undecided=True)}
    (v_below, below), (v_above, above) = got["modelica"]["below"], got["modelica"]["above"]
    assert above.backend == "modelica" and above.stats["model"] == M.DRIVE_MODELS["torque"]
    assert v_above == "climbed"
    # does not climb, as min-torque counts it: a proven failure, or no top 4 x 10 s after the step
    assert v_below == "failed" and any(e["kind"] == "failure proven" for e in below.events) or \
        v_below == "undecided" and below.t_end >= P.t_step + 40.0 - 1e-9
    assert v_below == got["native"]["below"][0] and v_above == got["native"]["above"][0]
    # the creeping climb at the upper end reaches the top at the same time
    assert above.t_top == pytest.approx(got["native"]["above"][1].t_top, abs=1e-2)
    assert above.stats["drive"]["peak_current"] == pytest.approx(got["native"]["above"][1].stats["drive"]["peak_current"],
                                                                 rel=1e-4)


def test_cli_overrides_and_the_current_limit_agree_with_native():
    """`pysim climb --motor maxon_353297 --gear-ratio 15 --supply-voltage 24 --current-limit 3
    --torque 5`, the inductance kept (the current loop as a state): the driver saturates at 3 A from
    the step to the top.  Measured: top 6.9028680 s native, 6.9028674 s modelica; peak current 3 A
    on both; time saturated 3.90287 s on both; electrical energy 16.88398 / 16.88397 J."""
    out = {}
    for backend in ("native", "modelica"):
        r = _cli("climb", "--step-height", "0.016", "--torque", "5", "--motor", "maxon_353297", "--gear-ratio", "15",
                 "--supply-voltage", "24", "--current-limit", "3", "--backend", backend, "--json")
        assert r.returncode == 0, r.stderr
        out[backend] = json.loads(r.stdout)
    a, b = out["modelica"], out["native"]
    assert a["backend"] == "modelica" and a["motor"]["N"] == 15 and a["motor"]["I_max"] == 3
    assert a["motor"] == b["motor"]
    assert a["verdict"] == b["verdict"] == "climbed"
    assert a["t_top"] == pytest.approx(b["t_top"], abs=1e-5)
    da, db = a["drive"], b["drive"]
    assert da["inductance"] is db["inductance"] is True
    assert da["saturated"] is db["saturated"] is True
    assert da["peak_current"] == pytest.approx(3.0, rel=1e-7) and db["peak_current"] == pytest.approx(3.0, rel=1e-7)
    assert da["time_saturated"] == pytest.approx(db["time_saturated"], abs=1e-5)
    assert da["electrical_energy"] == pytest.approx(db["electrical_energy"], rel=1e-5)
    assert da["energy_balance_error"] < 1e-6
