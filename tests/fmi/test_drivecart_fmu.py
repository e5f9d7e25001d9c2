"""The driven cart FMU (StepClimbingCartDriven, pysim.fmi.drivecart) behind the fmu-cs and fmu-me backends
(pysim.fmi.climbfmu.simulate_cs / simulate_me with drive=, ``backends.with_drive(drive, "fmu-cs")``): fmpy's
validation; its climbs (the FMU's own Dormand-Prince solver with the events located by bisecting the
communication step; fmpy's CVODE on the model-exchange interface) against the IDAS drive model
(pysim.climb.simulate, drive=: an implicit DAE solver on the same equations); and the 16 mm step threshold
with each example drive against the native engine's bracket."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim import backends
from pysim.climb import drive as D
from pysim.climb import inputs
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.simulate import simulate as simulate_idas
from pysim.fmi import drivecart
from pysim.fmi.climbfmu import simulate_cs, simulate_me
from pysim.fmi.run import fmu_file

H = 0.016
ENERGIES = {"E_electric": "electrical_energy", "E_copper": "copper_loss", "E_gear": "gear_loss",
            "E_friction": "friction_loss"}
# (motor, driver input, current a state, final input: N m or V)
CASES = {
    "loop": ("maxon_353297", "torque", True, 4.3),            # the current loop as a state
    "algebraic": ("faulhaber_3564K024B", "torque", False, 4.2),   # algebraic current
    "voltage": ("maxon_353297", "voltage", True, 3.0),        # a voltage step, the current a state
}


@pytest.fixture(scope="module")
def built():
    from pysim.fmi.build import build
    build([drivecart.SPEC], only_if_changed=True)


def _case(key):
    name, inp, ind, u1 = CASES[key]
    m = D.load_motor(name)
    d = D.Drive(m, input=inp, inductance=ind)
    u0 = P.T0 if inp == "torque" else P.T0 * m.R / (m.N * m.eta * m.k)     # the voltage that holds the preload
    return d, inputs.step(u1, T0=u0, t_on=P.t_step)


@pytest.fixture(scope="module")
def idas():
    """The IDAS reference run of each case (computed once)."""
    return {key: simulate_idas(P, H, _case(key)[1], drive=_case(key)[0]) for key in CASES}


@pytest.mark.parametrize("version", ["3", "2"])
def test_driven_fmu_validates_clean(built, version):
    from fmpy.validation import validate_fmu
    assert validate_fmu(fmu_file(drivecart.SPEC, version)) == []


def _same_events(a, b, tol):
    assert [e["kind"] for e in b.events] == [e["kind"] for e in a.events]
    for ea, eb in zip(a.events, b.events):
        assert eb["t"] == pytest.approx(ea["t"], abs=tol), ea["kind"]


@pytest.mark.parametrize("key,version", [("loop", "3"), ("algebraic", "3"), ("voltage", "3"), ("algebraic", "2")])
def test_cosimulation_backend_with_a_drive_agrees_with_idas(built, idas, key, version):
    """The fmu-cs backend's result with a drive: IDAS's verdict and events (located to 1e-10 s; the
    FMU's solver at rtol 1e-8: within 1e-6 s), and the JSON drive block (stats["drive"]) with the
    energies the FMU integrates as states, since the input's step, within 1e-6 of IDAS's."""
    d, tin = _case(key)
    a = idas[key]
    b = simulate_cs(P, H, tin, drive=d, t_max=a.t_end + 0.5, version=version)
    assert a.verdict == b.verdict == "climbed" and b.backend == "fmu-cs"
    _same_events(a, b, 1e-6)
    sa, sb = a.stats["drive"], b.stats["drive"]
    assert set(sb) == set(sa)
    for key_ in ("peak_current", "peak_motor_speed", *ENERGIES.values()):
        assert sb[key_] == pytest.approx(sa[key_], rel=1e-6), key_
    assert sb["saturated"] == sa["saturated"]
    assert sb["energy_balance_error"] < 1e-7 * sb["electrical_energy"]
    # the series of the IDAS drive model's layout (the torque between wheel and cart, the current)
    s = b.series()
    assert np.interp(a.t_top - 0.1, b.t, s["current"]) == pytest.approx(
        np.interp(a.t_top - 0.1, a.t, a.series()["current"]), rel=1e-5)


def test_model_exchange_backend_with_a_drive_agrees_with_idas(built, idas):
    """fmu-me with a drive: fmpy's CVODE sampled at 1 ms (the contact switches are the FMU's event
    indicators, the top is taken from the samples): IDAS's events within a sample, and the energies at
    every sample before the top equal IDAS's interpolated there (IDAS's 1 ms grid: a linear
    interpolation error of about 1e-6 of the energies)."""
    d, tin = _case("algebraic")
    a = idas["algebraic"]
    b = simulate_me(P, H, tin, drive=d)
    assert a.verdict == b.verdict == "climbed" and b.backend == "fmu-me"
    _same_events(a, b, 1e-3)
    sa, sb = a.series(), b.series()
    before = (b.t >= tin.t_on) & (b.t < a.t_top)
    for state in ENERGIES:
        ref = np.interp(b.t[before], a.t, sa[state])
        assert np.max(np.abs(sb[state][before] - ref)) < 1e-5 * sa[state][-1], state
    assert b.stats["drive"]["energy_balance_error"] < 1e-6 * b.stats["drive"]["electrical_energy"]


@pytest.mark.slow       # the FAULHABER cart creeps for 40 s of 1 ms co-simulation steps near its threshold (63 s)
@pytest.mark.parametrize("name", D.motor_names())
def test_step_threshold_brackets_of_fmu_cs_and_native_overlap(built, name):
    """The 16 mm step threshold with each example drive (inductance neglected, as every threshold search):
    on the fmu-cs backend (its own solver, the failure proof on the FMU's output H) the cart climbs at the
    native bracket's upper end and does not at its lower end, each judged as the search judges a run
    (thresholds.outcome: an undecided run repeated with a 4x horizon), so the FMU's bracket overlaps the
    native one.  (A whole search on fmu-cs, 15-20 runs, gives the same bracket: README.)"""
    from pysim.climb.thresholds import make_input, min_torque, outcome
    d = D.Drive(D.load_motor(name), inductance=False)
    lo, hi = min_torque(P, H, "step", tol=1e-3, backend=backends.with_drive(d, "native"))["bracket"]
    fmu = backends.with_drive(d, "fmu-cs")

    def run(T, **kw):
        return fmu.simulate(P, H, make_input(P, "step", T), **kw)

    above, res = outcome(run, hi)
    assert above == "climbed" and res.stats["drive"]["motor"] == name
    assert outcome(run, lo, allow_undecided=True)[0] in ("failed", "undecided")


def test_backends_without_the_drive_are_refused():
    """Every registered backend outside DRIVE_BACKENDS refuses a drive with one line naming it."""
    from pysim.core.errors import InputError
    d = D.Drive(D.load_motor("maxon_353297"))
    assert {"fmu-cs", "fmu-me"} <= set(backends.DRIVE_BACKENDS)
    for name in set(backends.names()) - set(backends.DRIVE_BACKENDS):
        with pytest.raises(InputError, match=f"not {name}: {name} has the ideal torque source only"):
            backends.with_drive(d, name)


def test_cli_climb_with_a_motor_on_fmu_cs(built):
    """``climb --motor --backend fmu-cs``: the run's JSON has the drive block of the native backend's run
    (the same generated equations; events within 1e-6 s, energies within 1e-6)."""
    args = ["climb", "--step-height", "0.016", "--torque", "4.3", "--motor", "pittman_14204S004", "--json"]
    out = {}
    for b in ("fmu-cs", "native"):
        r = subprocess.run([sys.executable, "-m", "pysim", *args, "--backend", b], capture_output=True, text=True,
                           cwd=ROOT, timeout=300)
        assert r.returncode == 0, r.stderr
        out[b] = json.loads(r.stdout)
    a, b = out["native"], out["fmu-cs"]
    assert b["backend"] == "fmu-cs" and b["verdict"] == a["verdict"] == "climbed"
    assert b["t_top"] == pytest.approx(a["t_top"], abs=1e-6)
    for key in ("peak_current", *ENERGIES.values()):
        assert b["drive"][key] == pytest.approx(a["drive"][key], rel=1e-6), key
