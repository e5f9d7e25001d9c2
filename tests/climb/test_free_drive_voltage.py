"""The free-wheel model's drive with a voltage input and the inductive current (issue 22).

Oracles: the native engine (generated C, its own Dormand-Prince integrator and event location)
against IDAS; closed forms of the armature circuit (a voltage step on a standing rotor gives the
locked-rotor current V/R at once when the current is algebraic, and the first-order rise
V/R + (i0 - V/R) exp(-t R/L) when it is a state); the limit L -> 0, in which the inductive run
tends to the algebraic one at first order in L; and the energy balance: the electrical work equals
the cart's energy change (rotor and gearbox included) plus the inductor's stored energy L i^2 / 2
plus the dissipation at the contacts plus the copper, gear and friction losses."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim.climb import drive as D
from pysim.climb.domain import DomainError
from pysim.climb.freesim import FreeOptions, min_torque_free, simulate_free
from pysim.climb.inputs import TorqueInput
from pysim.climb.params import WILHELM2007 as P
from pysim.core.errors import InputError
from pysim.native.free import simulate_free_native

H16 = 0.016
MAXON = D.load_motor("maxon_353297")
FAULHABER = D.load_motor("faulhaber_3564K024B")


def volts(motor, V, rate=None, t_on=P.t_step):
    """The CLI's voltage input: from the voltage that holds the preload at standstill, a step to V or a ramp."""
    return TorqueInput("ramp" if rate else "step", T0=motor.rest_voltage(P.T0), T1=V, t_on=t_on, rate=rate or 0.0)


def run(motor, u, sim=simulate_free, inp="voltage", mu=1.2, **kw):
    opts = FreeOptions(mu=mu, motor=motor, drive_input=inp, **kw)
    tin = volts(motor, u) if inp == "voltage" else TorqueInput("step", T0=P.T0, T1=u, t_on=P.t_step)
    return simulate_free(P, H16, tin, opts) if sim is simulate_free else sim(P, H16, tin, opts)


CASES = {   # motor, input value (V or N m), input, options
    "voltage step, inductive": (MAXON, 1.6, "voltage", {}),
    "voltage step, algebraic": (MAXON, 1.6, "voltage", {"inductance": False}),
    "torque command, inductive, current limit": (MAXON.with_overrides(current_limit=3.3), 3.92, "torque", {}),
    "voltage step, both axles, floor": (FAULHABER, 7.0, "voltage", {"drive": "all", "ground_friction": 0.5,
                                                                    "rolling_resistance": 0.02}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_native_agrees_with_idas(case):
    """The peak current is read from the samples: the native engine's output grid is 0.1 ms here (its
    default 1 ms misses the inductive current's peak 0.8 ms after the voltage step by 0.3 %)."""
    motor, u, inp, kw = CASES[case]
    a = run(motor, u, inp=inp, **kw)
    b = run(motor, u, sim=lambda *x: simulate_free_native(*x, dt_out=1e-4), inp=inp, **kw)
    assert a.verdict == b.verdict == "climbed"
    assert [e["kind"] for e in a.events] == [e["kind"] for e in b.events]
    for ea, eb in zip(a.events, b.events):
        assert eb["t"] == pytest.approx(ea["t"], abs=1e-6)
    sa, sb = a.summary(), b.summary()
    assert sb["slip_distance"] == pytest.approx(sa["slip_distance"], rel=1e-6)
    assert sb["drive"]["peak_current"] == pytest.approx(sa["drive"]["peak_current"], rel=1e-3)
    assert sa["drive"]["input"] == inp and sa["drive"]["inductance"] == kw.get("inductance", True)
    assert a.x.shape[0] == b.x.shape[0] == (8 if kw.get("inductance", True) else 6)


def test_voltage_step_gives_the_locked_rotor_current():
    """Algebraic current: at the step the rotor stands, so i = V / R exactly (the peak)."""
    r = run(MAXON, 1.6, inductance=False)
    assert r.summary()["drive"]["peak_current"] == pytest.approx(1.6 / MAXON.R, rel=1e-12)


def test_inductive_current_rises_with_the_time_constant_L_over_R():
    """A rotor so heavy (J_m = 10 kg m^2, 1440 kg m^2 at the wheel) that its back-EMF stays below 1e-6 V
    in the first 2 ms: the current follows L di/dt = V - R i from the preload's current i0 = V0 / R."""
    big = dataclasses.replace(MAXON, J_m=10.0)
    r = run(big, 1.6)
    t, i = r.t, r.series()["i_c"]
    sel = (t > P.t_step) & (t < P.t_step + 2e-3)
    assert sel.sum() > 50
    i0, iV = big.rest_voltage(P.T0) / big.R, 1.6 / big.R
    exact = iV + (i0 - iV) * np.exp(-(t[sel] - P.t_step) * big.R / big.L)
    assert np.max(np.abs(i[sel] - exact)) < 2e-6 * iV          # measured 8.6e-7
    assert r.x[6, 0] == pytest.approx(i0, rel=1e-12)           # the start: the preload's settled current


def test_small_inductance_tends_to_the_algebraic_current():
    """The inductive run's deviation from the algebraic one is first order in L: a tenth of L, a tenth of
    the deviation (measured: top time 2.1 s/H x L, slip distance -19 /H x L relative), and at L/R = 0.44 us
    the events are within 2e-6 s of the algebraic run's."""
    alg = run(MAXON, 1.6, inductance=False)
    dev = {}
    for L in (1.6e-6, 1.6e-7):
        m = dataclasses.replace(MAXON, L=L)
        r = run(m, 1.6)
        assert r.x.shape[0] == 8 and [e["kind"] for e in r.events] == [e["kind"] for e in alg.events]
        dev[L] = (r.t_top - alg.t_top, r.slip_distance[-1] / alg.slip_distance[-1] - 1,
                  max(abs(a["t"] - b["t"]) for a, b in zip(r.events, alg.events)))
    for k in range(2):
        assert dev[1.6e-6][k] / dev[1.6e-7][k] == pytest.approx(10.0, rel=0.05)
    assert dev[1.6e-7][2] < 2e-6


@pytest.mark.parametrize("case", ["voltage step, inductive", "torque command, inductive, current limit",
                                  "voltage step, both axles, floor"])
def test_energy_balance_with_the_inductors_energy(case):
    motor, u, inp, kw = CASES[case]
    r = run(motor, u, inp=inp, **kw)
    d = r.summary()["drive"]
    s = r.series()
    assert len(r.events) >= 3 and d["inductance"]
    if "current limit" in case:
        assert d["saturated"] and d["time_saturated"] > 0.1
    # the inductor's energy matters at this tolerance: leaving it out would break the balance
    assert np.max(np.abs(s["E_magnetic"] - s["E_magnetic"][0])) > 1e-5 * d["electrical_energy"]
    assert d["energy_balance_error"] <= 1e-7 * d["electrical_energy"]


def test_bad_drive_options_are_refused_with_the_rule():
    with pytest.raises(InputError, match="unknown driver input 'volts'"):
        FreeOptions(mu=1.2, motor=MAXON, drive_input="volts")
    with pytest.raises(InputError, match="a voltage input needs a motor"):
        FreeOptions(mu=1.2, drive_input="voltage")
    with pytest.raises(InputError, match="inductance must be True or False"):
        FreeOptions(mu=1.2, motor=MAXON, inductance=1)
    with pytest.raises(InputError, match="threshold search .* not a voltage input"):
        min_torque_free(P, H16, FreeOptions(mu=1.2, motor=MAXON, drive_input="voltage"))
    # a voltage is checked as the wheel torque it holds at standstill
    strong = MAXON.with_overrides(supply_voltage=1000.0, current_limit=1000.0)      # N eta k V / R = 909.86 N m
    with pytest.raises(DomainError, match=r"voltage = 300 V \(a wheel torque of 909.9 N m at standstill\) is "
                                          "beyond the plausible range"):
        run(strong, 300.0)
    with pytest.raises(DomainError, match=r"preload T0 = .* V .* is not below the rigid static torque"):
        simulate_free(P, H16, TorqueInput("step", T0=2.0, T1=2.5, t_on=P.t_step),
                      FreeOptions(mu=1.2, motor=MAXON, drive_input="voltage"))


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], capture_output=True, text=True, cwd=ROOT)


FREE = ("climb", "--step-height", "0.016", "--corner-friction", "1.2", "--motor", "maxon_353297")


@pytest.mark.parametrize("extra, rule", [
    (("--input", "voltage"), "--input voltage takes --voltage V"),
    (("--input", "voltage", "--voltage", "1.6", "--torque", "3"), "--input voltage takes --voltage V"),
    (("--torque", "3.92", "--voltage", "1.6"), "--voltage goes with --input voltage"),
    (("--input", "voltage", "--voltage", "300", "--supply-voltage", "1000", "--current-limit", "1000"),
     "is beyond the plausible range"),
])
def test_cli_refuses_malformed_voltage_inputs(extra, rule):
    r = _cli(*FREE, *extra)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert rule in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_cli_voltage_input_without_a_motor_is_refused():
    r = _cli("climb", "--step-height", "0.016", "--corner-friction", "1.2", "--input", "voltage", "--voltage", "2")
    assert r.returncode == 2 and "--input voltage needs --motor FILE.toml" in r.stderr


@pytest.mark.parametrize("neglect", [False, True])
def test_cli_climbs_on_a_voltage_step_as_the_api(neglect):
    r = _cli(*FREE, "--input", "voltage", "--voltage", "1.6", "--json", *(["--neglect-inductance"] if neglect else []))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["drive"]["input"] == "voltage" and out["drive"]["inductance"] is (not neglect)
    ref = run(MAXON, 1.6, inductance=not neglect).summary()
    assert out["t_top"] == pytest.approx(ref["t_top"], abs=1e-9)
    assert out["drive"]["peak_current"] == pytest.approx(ref["drive"]["peak_current"], rel=1e-12)


def test_api_takes_the_voltage_input_and_the_inductance():
    import pysim
    r = pysim.climb_free(P, H16, 1.6, "voltage", corner_friction=1.2, motor="maxon_353297", backend="casadi")
    assert r.t_top == run(MAXON, 1.6).t_top and r.x.shape[0] == 8
    a = pysim.climb_free(P, H16, 1.6, "voltage", corner_friction=1.2, motor="maxon_353297", inductance=False,
                         backend="casadi")
    assert a.t_top == run(MAXON, 1.6, inductance=False).t_top and a.x.shape[0] == 6
    with pytest.raises(InputError, match="a voltage input needs a motor"):
        pysim.climb_free(P, H16, 1.6, "voltage", corner_friction=1.2)
