"""The drive on the native backend (the drive's CasADi equations generated into C, pysim.fmi.drivecart,
run by the C solver and event engine) against the IDAS drive model (pysim.climb.simulate with drive=):
two integrators of different kinds (an implicit DAE solver, an explicit Dormand-Prince 5(4) on the
generated ODE) on the same equations.  Oracles besides: the energy balance of the native run (electrical
work = stored energy + losses, integrated by the C engine as separate states) and the ideal torque
source's published threshold (3.910 N m at 16 mm) as the limit of an unbounded lossless drive."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from conftest import ROOT
from pysim import backends
from pysim.climb import drive as D
from pysim.climb import inputs
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.simulate import simulate as simulate_idas
from pysim.climb.thresholds import min_torque
from pysim.native.engine import simulate as simulate_native

H = 0.016
QUANTITIES = ("peak_current", "peak_motor_speed", "electrical_energy", "copper_loss", "gear_loss", "friction_loss")


def _v0(m: D.Motor) -> float:
    """The voltage that holds the preload at standstill (as the CLI's voltage input)."""
    return P.T0 * m.R / (m.N * m.eta * m.k)


# (motor, driver input, inductance, input kind, final value N m or V)
RUNS = [
    ("maxon_353297", "torque", True, "step", 4.3),          # climbs, current loop as a state
    ("maxon_353297", "torque", False, "step", 3.5),         # failure proven at the step
    ("faulhaber_3564K024B", "torque", False, "step", 4.2),  # climbs
    ("faulhaber_3564K024B", "voltage", True, "step", 20.0),  # leaves the domain after the lift-off
    ("pittman_14204S004", "torque", False, "ramp", 4.5),    # a ramp at 2 N m/s
    ("pittman_14204S004", "voltage", False, "ramp", 24.0),  # a voltage ramp
]


@pytest.mark.parametrize("name,inp,ind,kind,u1", RUNS)
def test_native_drive_run_agrees_with_idas(name, inp, ind, kind, u1):
    m = D.load_motor(name)
    d = D.Drive(m, input=inp, inductance=ind)
    u0 = P.T0 if inp == "torque" else _v0(m)
    rate = (2.0 if inp == "torque" else 20.0) if kind == "ramp" else 0.0
    tin = inputs.TorqueInput(kind, T0=u0, T1=u1, t_on=P.t_step, rate=rate)
    a = simulate_idas(P, H, tin, drive=d)
    b = simulate_native(P, H, tin, drive=d)
    assert b.verdict == a.verdict
    assert [e["kind"] for e in b.events] == [e["kind"] for e in a.events]
    for ea, eb in zip(a.events, b.events):
        assert eb["t"] == pytest.approx(ea["t"], abs=1e-6)
    sa, sb = a.stats["drive"], b.stats["drive"]
    for key in QUANTITIES:
        assert sb[key] == pytest.approx(sa[key], rel=1e-6, abs=1e-12), key
    assert sb["time_saturated"] == pytest.approx(sa["time_saturated"], abs=1e-6)
    assert sb["saturated"] == sa["saturated"]
    # the C engine's own energy states balance: electrical work = stored + copper + gear + friction + tyre
    assert sb["energy_balance_error"] < 1e-6 * max(sb["electrical_energy"], 1.0)


@pytest.mark.parametrize("name", D.motor_names())
def test_thresholds_with_each_example_motor_agree(name):
    """min-torque's threshold with each example drive (inductance neglected, as every threshold search):
    the IDAS and native brackets overlap."""
    d = D.Drive(D.load_motor(name), inductance=False)
    got = {b: min_torque(P, H, "step", tol=1e-3, backend=backends.with_drive(d, b)) for b in ("casadi", "native")}
    (lo_a, hi_a), (lo_b, hi_b) = got["casadi"]["bracket"], got["native"]["bracket"]
    assert lo_a <= hi_b and lo_b <= hi_a, got


def test_unbounded_lossless_drive_on_native_gives_the_ideal_threshold():
    """inf current and voltage limits reach C as 1e300 (clipping identically); no losses, no inertia:
    the ideal source's 16 mm threshold, 3.910 N m."""
    ideal = D.Motor(R=1.0, L=0.0, k=0.1, J_m=0.0, I0=0.0, N=10.0, eta=1.0, J_g=0.0, V_s=math.inf, I_max=math.inf,
                    name="ideal")
    thr = min_torque(P, H, "step", tol=1e-4, backend=backends.with_drive(D.Drive(ideal), "native"))
    assert thr["torque"] == pytest.approx(3.910, abs=1e-3)


def test_failure_proof_with_a_drive_on_native():
    """A 6 N m command on the Pittman drive limited to 4 A holds 2.94 N m at standstill: the energy proof
    with that torque and the rotor's energy in H rules the climb out at the step, as on IDAS."""
    m = D.load_motor("pittman_14204S004").with_overrides(current_limit=4.0)
    res = simulate_native(P, H, inputs.step(6.0, T0=P.T0, t_on=P.t_step), drive=D.Drive(m, inductance=False))
    assert res.verdict == "failed" and res.events[-1] == {"t": 3.0, "kind": "failure proven"}
    assert res.stats["drive"]["peak_current"] == pytest.approx(4.0, rel=1e-9)


def test_an_inductive_current_has_no_failure_proof_on_native():
    """With the current a state the driver's loop stores energy: no proof, the stalled run stays undecided
    (Drive.barrier_torque is None), on native as on IDAS."""
    d = D.Drive(D.load_motor("maxon_353297"), inductance=True)
    tin = inputs.step(3.5, T0=P.T0, t_on=P.t_step)
    assert simulate_native(P, H, tin, drive=d, t_max=4.0).verdict == "undecided"


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "pysim", *argv], capture_output=True, text=True, cwd=ROOT,
                          timeout=300)


def test_min_torque_with_a_motor_runs_on_native_by_default():
    r = _cli("min-torque", "--step-height", "0.016", "--motor", "maxon_353297", "--tol", "0.01", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["backend"].startswith("native+maxon_353297(")
