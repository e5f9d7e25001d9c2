"""The drive train in the free-wheel model (free.py: a motor + gearbox + driver on each driven axle).

Oracles: the ideal torque source's free-wheel results (the model without a motor, whose branch
does not evaluate the drive at all: 16 mm, corner friction 1.2, a 3.92 N m step climbs at
3.32258 s after 1.54260 m of slip; the no-slip threshold 3.907 N m, README "Beyond the paper") as
the limit of an unbounded, lossless, inertia-free drive; the native engine (generated C, its own
Dormand-Prince integrator and event location) against IDAS; and the energy balance: the electrical
work equals the cart's energy change (the rotor's and gearbox's kinetic energy included) plus the
dissipation at the contacts plus the drive's copper, gear and friction losses, across the stick/slip
and contact switches."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys

import pytest

from conftest import ROOT
from pysim.climb import drive as D
from pysim.climb.freesim import FreeOptions, min_torque_free, simulate_free
from pysim.climb.params import WILHELM2007 as P
from pysim.climb.thresholds import make_input
from pysim.native.free import simulate_free_native

H16 = 0.016
UNBOUNDED = D.Motor(R=1.0, L=0.0, k=0.1, J_m=0.0, I0=0.0, N=10.0, eta=1.0, J_g=0.0, V_s=math.inf,
                    I_max=math.inf, name="unbounded")


def _run(T, motor, mu=1.2, sim=simulate_free, **kw):
    return sim(P, H16, make_input(P, "step", T), FreeOptions(mu=mu, motor=motor, **kw))


def test_unbounded_lossless_motor_reproduces_the_ideal_source():
    ideal, motor = _run(3.92, None).summary(), _run(3.92, UNBOUNDED).summary()
    assert ideal["verdict"] == motor["verdict"] == "climbed"
    assert ideal["t_top"] == pytest.approx(3.32258, abs=1e-5)          # README: 3.32258 s, 1.54260 m
    assert ideal["slip_distance"] == pytest.approx(1.54260, abs=1e-5)
    assert motor["t_top"] == pytest.approx(ideal["t_top"], abs=1e-8)
    assert motor["slip_distance"] == pytest.approx(ideal["slip_distance"], rel=1e-7)
    assert motor["drive"]["gear_loss"] == pytest.approx(0.0, abs=1e-9) and motor["drive"]["friction_loss"] == 0.0


def test_unbounded_motor_no_slip_threshold_on_native():
    ideal = min_torque_free(P, H16, FreeOptions(mu=100), resolution=None, simulate=simulate_free_native)
    motor = min_torque_free(P, H16, FreeOptions(mu=100, motor=UNBOUNDED), resolution=None,
                            simulate=simulate_free_native)
    assert ideal["torque"] == pytest.approx(3.907, abs=1e-3)
    assert motor["torque"] == pytest.approx(ideal["torque"], abs=1e-3)


DRIVE_ENERGIES = ("electrical_energy", "copper_loss", "gear_loss", "friction_loss")


@pytest.mark.parametrize("name", D.motor_names())
@pytest.mark.parametrize("T", [3.0, 3.92])
def test_native_agrees_with_idas_with_a_motor(name, T):
    """The same verdict and events; the drive's energies, which the native engine integrates as states of
    the generated code (the FreeWheelCart FMU's E_electric ... t_saturated) and IDAS as quadratures of the
    same integrands, within 1e-7 of each other."""
    motor = D.load_motor(name)
    a, b = _run(T, motor), _run(T, motor, sim=simulate_free_native)
    assert a.verdict == b.verdict
    ka, kb = [e["kind"] for e in a.events], [e["kind"] for e in b.events]
    assert ka == kb
    for ea, eb in zip(a.events, b.events):
        assert eb["t"] == pytest.approx(ea["t"], abs=1e-6)
    sa, sb = a.summary(), b.summary()
    assert sb["slip_distance"] == pytest.approx(sa["slip_distance"], rel=1e-6)
    assert sb["drive"]["peak_current"] == pytest.approx(sa["drive"]["peak_current"], rel=1e-3)
    for key in DRIVE_ENERGIES:
        assert sb["drive"][key] > 0 and sb["drive"][key] == pytest.approx(sa["drive"][key], rel=1e-7), key
    assert sb["drive"]["time_saturated"] == pytest.approx(sa["drive"]["time_saturated"], abs=1e-7)


@pytest.mark.parametrize("case", ["maxon_353297", "current_limited", "both_axles_floor"])
def test_energy_balance_with_drive_losses_across_switches(case):
    motor = D.load_motor("maxon_353297")
    kw = {}
    if case == "current_limited":          # the driver saturates: the current limit below the command's
        motor = motor.with_overrides(current_limit=0.8 * 3.92 / (motor.N * motor.eta * motor.k))
    if case == "both_axles_floor":
        kw = dict(drive="all", ground_friction=0.5, rolling_resistance=0.02)
    res = _run(3.92, motor, **kw)
    s = res.summary()
    d = s["drive"]
    assert len(res.events) >= 3                                # switches: slip, lift-off, stick, ...
    assert d["copper_loss"] > 0 and d["gear_loss"] > 0 and d["friction_loss"] > 0
    if case == "current_limited":
        assert d["saturated"] and d["time_saturated"] > 0.1
    assert d["energy_balance_error"] <= 1e-7 * d["electrical_energy"]


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], capture_output=True, text=True, cwd=ROOT)


def test_cli_climb_with_a_motor_and_corner_friction():
    r = _cli("climb", "--step-height", "0.016", "--torque", "3.92", "--corner-friction", "1.2", "--motor",
             "maxon_353297", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["corner_friction"] == 1.2 and out["motor"]["name"] == "maxon_353297"
    assert out["drive"]["peak_current"] > 0 and out["drive"]["electrical_energy"] > 0
    ref = _run(3.92, D.load_motor("maxon_353297")).summary()
    assert out["t_top"] == pytest.approx(ref["t_top"], abs=1e-9)


def test_no_motor_is_the_ideal_source_bit_for_bit():
    """Without a motor the parameter vector's motor part is unused: changing it changes nothing."""
    from pysim.climb import free, freesim
    p = freesim.free_vector(P, H16, FreeOptions(mu=1.2))
    q = [p[free.PARAM_NAMES.index(n)] for n in free.MOTOR_PARAMS]
    assert p[free.PARAM_NAMES.index("motor")] == 0.0 and len(q) == len(D.MOTOR_NAMES)
    import numpy as np
    f = free.functions()["accel"]
    x, xd = [-0.03, 0.0, 0.1], [0.1, 0.05, 3.0]
    mode = [1, 1, 0, 1, 0, 0, 0, 0]
    other = list(p)
    for n in free.MOTOR_PARAMS:
        other[free.PARAM_NAMES.index(n)] *= 3.0
    a = np.array(f(x, xd, p, mode, 3.0, [0, 0])).ravel()
    b = np.array(f(x, xd, other, mode, 3.0, [0, 0])).ravel()
    assert np.array_equal(a, b)
    with_motor = dataclasses.replace(FreeOptions(mu=1.2), motor=D.load_motor("maxon_353297"))
    c = np.array(f(x, xd, freesim.free_vector(P, H16, with_motor), mode, 3.0, [0, 0])).ravel()
    assert not np.allclose(a, c)                  # and a motor does change the accelerations


def test_api_takes_a_motor_by_name_and_refuses_anything_else():
    import pysim
    from pysim.core.errors import InputError
    r = pysim.climb_free(P, H16, 3.92, corner_friction=1.2, motor="maxon_353297")
    ref = _run(3.92, D.load_motor("maxon_353297"))
    assert r.summary()["drive"]["motor"] == "maxon_353297" and r.t_top == ref.t_top
    with pytest.raises(InputError, match="motor must be a drive.Motor"):
        FreeOptions(mu=1.2, motor={"R": 1.0})
