"""The Modelica library (modelica/WheelGround) compiled and simulated by rumoca.

Checks: every class compiles without error diagnostics, every example is balanced and documented,
every variable has a unit; the component examples against closed-form answers; the cart at rest
in the preload equilibrium, its energy balance; the cart examples against the CasADi/IDAS model
and against the stored reference trajectories; the threshold of the Modelica backend.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from scipy.special import ellipk

from conftest import ROOT

import rumoca  # noqa: E402  (pinned: a missing one is a failure, not a skip)

from pysim import backends                                    # noqa: E402
from pysim.climb import inputs, simulate as S                 # noqa: E402
from pysim.modelica import backend as M                      # noqa: E402
from pysim.climb.params import CartParams, WILHELM2007                 # noqa: E402
from pysim.climb.result import ClimbResult                    # noqa: E402
from pysim.climb.thresholds import min_torque                 # noqa: E402

# the cart with the ideal torque source (the drive examples are in test_modelica_drives.py)
CART_EXAMPLES = [c for c in M.examples() if c.name.rsplit(".", 1)[-1].startswith("StepClimbing")
                 and not any(w in c.name for w in ("Drive", "Voltage"))]


def _param(model, name):
    return float(model.parameters[name].value)


def _example_case(cls):
    """(CartParams, h, TorqueInput) of a cart example, read from the compiled Modelica model."""
    model = M.load(cls.name)
    values = {k: _param(model, k) for k in ("m", "I", "b", "r", "c_x", "c_y", "g", "k_v", "k_d", "k_dv", "T0")}
    K = _param(model, "K")
    params = CartParams(**values, k_c=K * values["m"] * values["g"] / values["b"],
                        t_step=_param(model, "t_on"))
    h = _param(model, "h")
    if "T1" in model.parameters:
        tin = inputs.step(_param(model, "T1"), T0=params.T0, t_on=params.t_step)
    else:
        tin = inputs.ramp(_param(model, "T_max"), rate=_param(model, "rate"), T0=params.T0, t_on=params.t_step)
    return params, h, tin


@pytest.fixture(scope="module")
def library_report():
    return M.check_library()


# --- the library as Modelica source ----------------------------------------------------------
@pytest.mark.slow          # rumoca compiles every class of the library, simulates every example
def test_every_class_compiles_without_errors(library_report):
    bad = [(c["class"], c["errors"]) for c in library_report["classes"] if c["errors"]]
    assert not bad
    names = {c["class"] for c in library_report["classes"]}
    for required in ("WheelGround.Interfaces.Frame", "WheelGround.Parts.Body", "WheelGround.Joints.Revolute",
                     "WheelGround.Joints.Prismatic", "WheelGround.Tyres.CornerCrank",
                     "WheelGround.Tyres.GroundContact", "WheelGround.Sources.TorqueStep",
                     "WheelGround.Sources.TorqueRamp"):
        assert required in names


@pytest.mark.slow          # rumoca compiles every class of the library, simulates every example
def test_every_example_is_balanced(library_report):
    by_name = {c["class"]: c for c in library_report["classes"]}
    assert len(M.examples()) >= 6
    for cls in M.examples():
        entry = by_name[cls.name]
        assert entry["balanced"], cls.name
        assert entry["equations"] == entry["unknowns"]


@pytest.mark.slow          # rumoca compiles every class of the library, simulates every example
def test_examples_match_their_reference_trajectories(library_report):
    for ex in library_report["examples"]:
        assert ex["ok"], ex


def test_package_order_lists_every_class_of_its_folder():
    for folder in [p.parent for p in (M.LIBRARY_ROOT / M.PACKAGE).rglob("package.mo")]:
        listed = (folder / "package.order").read_text().split()
        present = sorted([p.stem for p in folder.glob("*.mo") if p.stem != "package"] +
                         [d.name for d in folder.iterdir() if (d / "package.mo").exists()])
        assert sorted(listed) == present, folder


def test_every_class_is_documented_and_every_example_has_an_experiment():
    for cls in M.library_classes():
        assert "Documentation(info" in cls.path.read_text().replace(" ", ""), cls.name
    for cls in M.examples():
        ex = M.experiment(cls)
        assert ex["StopTime"] > 0 and ex["Tolerance"] <= 1e-6, cls.name
        assert M.reference_path(cls).exists(), cls.name


def test_every_variable_has_a_unit():
    for cls in M.examples():
        model = M.load(cls.name)
        # Boolean, Integer and enumeration variables (switches, law selectors) have no unit in Modelica
        booleans = set(re.findall(r"(?:Boolean|Integer|WheelGround\.Types\.\w+)\s+(\w+)",
                                  "".join(c.path.read_text() for c in M.library_classes())))
        for view in (model.states, model.algebraics, model.parameters, model.outputs):
            missing = [v.name for v in view if not v.unit and v.name.rsplit(".", 1)[-1] not in booleans]
            assert not missing, (cls.name, missing)


def test_library_uses_no_other_library():
    """No class refers to the Modelica Standard Library (or any other) outside strings and comments."""
    for cls in M.library_classes():
        code = re.sub(r'"(?:[^"\\]|\\.)*"', '""', cls.path.read_text())
        code = re.sub(r"//[^\n]*", "", code)
        used = set(re.findall(r"(?<![\w.])([A-Z]\w*)\.\w", code))      # first name of each dotted reference
        # besides its own names only the enumerations the language itself defines (MLS 18.6, 8.3.7)
        builtin = {"StateSelect", "AssertionLevel", "FillPattern", "LinePattern", "BorderPattern", "Arrow",
                   "Smooth", "TextStyle", "TextAlignment"}
        assert used <= {"WheelGround", "SI"} | builtin, (cls.name, used)


def test_cart_defaults_are_the_wilhelm2007_preset():
    model = M.load("WheelGround.Vehicles.StepClimbingCartStep")
    P = WILHELM2007
    for name in ("m", "I", "b", "r", "c_x", "c_y", "g", "k_v", "k_d", "k_dv", "T0"):
        assert _param(model, name) == pytest.approx(getattr(P, name), rel=1e-12), name
    assert _param(model, "K") == pytest.approx(P.K, rel=1e-12)
    assert _param(model, "t_on") == P.t_step


# --- component examples against closed-form answers -----------------------------------------
def test_pendulum_period_and_energy():
    cls = next(c for c in M.examples() if c.name.endswith(".Pendulum"))
    model = M.load(cls.name)
    L, g, phi0 = _param(model, "L"), _param(model, "g"), _param(model, "phi0")
    res = M.run(cls.name, 3.0, dt=1e-3)
    t, w, E = res.time, np.asarray(res["joint.w"]), np.asarray(res["E"])
    t = np.asarray(t)
    # the angular velocity vanishes at the turning points, every half period
    k = np.nonzero(np.sign(w[1:-1]) != np.sign(w[2:]))[0] + 1
    turns = t[k] - w[k] * (t[k + 1] - t[k]) / (w[k + 1] - w[k])
    assert turns.size >= 3
    amplitude = phi0 + math.pi / 2
    period = 4 * math.sqrt(L / g) * ellipk(math.sin(amplitude / 2) ** 2)
    assert turns[0] == pytest.approx(period / 2, rel=1e-5)
    assert np.diff(turns) == pytest.approx(np.full(turns.size - 1, period / 2), rel=1e-5)
    # and the small-angle formula would be visibly wrong at this amplitude
    assert abs(period / (2 * math.pi * math.sqrt(L / g)) - 1) > 0.05
    assert np.ptp(E) < 1e-6 * abs(E[0])


def test_slider_crank_kinematics_and_energy():
    cls = next(c for c in M.examples() if c.name.endswith(".SliderCrank"))
    model = M.load(cls.name)
    R, L = _param(model, "R"), _param(model, "L")
    res = M.run(cls.name, 2.0, dt=1e-3)
    phi, x, E = (np.asarray(res[k]) for k in ("crank.phi", "guide.s", "E"))
    assert np.ptp(phi) > 4 * math.pi                       # the crank turns over several times
    x_exact = R * np.cos(phi) + np.sqrt(L ** 2 - (R * np.sin(phi)) ** 2)
    assert np.max(np.abs(x - x_exact)) < 1e-9 * L
    assert np.ptp(E) < 1e-5 * abs(E[0])
    w = np.asarray(res["crank.w"])
    assert np.ptp(w) > 0.05 * abs(w[0])                   # the loop really loads the crank


# --- the step-climbing cart ------------------------------------------------------------------
@pytest.mark.parametrize("cls", CART_EXAMPLES, ids=lambda c: c.name.rsplit(".", 1)[-1])
def test_cart_example_starts_in_equilibrium_and_stays_at_rest(cls):
    params, h, tin = _example_case(cls)
    model = M.load(cls.name)
    q0, _ = S.equilibrium(params, h, tin.T0)
    assert _param(model, "th_start") == pytest.approx(q0[0], abs=1e-10)
    assert _param(model, "c_start") == pytest.approx(q0[1], abs=1e-13)
    res = M.run(cls.name, tin.t_on, dt=1e-2)
    th, c = np.asarray(res["th"]), np.asarray(res["c"])
    assert np.max(np.abs(th - q0[0])) < 1e-9
    assert np.max(np.abs(c - q0[1])) < 1e-11


@pytest.mark.parametrize("cls", CART_EXAMPLES, ids=lambda c: c.name.rsplit(".", 1)[-1])
def test_cart_energy_balance(cls):
    # to the experiment's stop time on a 1 ms output grid (a climbing cart terminates at the top, as
    # its example does: running the example first only to learn that end time simulated it twice)
    res = M.run(cls.name, M.experiment(cls)["StopTime"], dt=1e-3)
    E = sum(np.asarray(res[k]) for k in ("body.E_kin", "body.E_pot", "tyre.E_spring", "ground.E_spring"))
    W, D = np.asarray(res["W_torque"]), np.asarray(res["E_dissipated"])
    assert np.max(W) > 0.1 and np.max(D) > 1e-4          # the check is not vacuous
    assert np.max(np.abs(E - E[0] - (W - D))) < 1e-6 * np.max(W)


def _compare(mo: ClimbResult, ca: ClimbResult):
    assert mo.verdict == ca.verdict
    t0 = ca.torque_input.t_start
    t1 = min(mo.t_end, ca.t_end)
    sel = (ca.t >= t0) & (ca.t <= t1)
    if not np.any(sel[1:]):              # a failure proven at once: nothing to compare here
        return
    th_mo = np.interp(ca.t[sel], mo.t, mo.x[0])
    c_mo = np.interp(ca.t[sel], mo.t, mo.x[1])
    assert np.degrees(np.max(np.abs(th_mo - ca.x[0, sel]))) < 0.1
    assert np.max(np.abs(c_mo - ca.x[1, sel])) < 0.02 * np.max(ca.x[1])
    for kind in ("lift-off", "top"):
        a, b = mo.event_time(kind), ca.event_time(kind)
        assert (a is None) == (b is None), kind
        if a is not None:
            assert abs(a - b) < 2e-3, kind


@pytest.mark.parametrize("h,kind,T,rate", [(0.016, "step", 3.92, None), (0.016, "step", 3.85, None),
                                           (0.00842, "step", 2.7, None), (0.00842, "step", 2.55, None),
                                           (0.016, "ramp", 4.6, 0.5)])
def test_modelica_matches_casadi(cart, h, kind, T, rate):
    tin = inputs.step(T, cart.T0, cart.t_step) if kind == "step" else inputs.ramp(T, rate, cart.T0, cart.t_step)
    mo = M.simulate(cart, h, tin)
    ca = S.simulate(cart, h, tin)
    assert mo.verdict in ("climbed", "failed")
    _compare(mo, ca)
    if mo.verdict == "failed":          # compare the stalled trajectories too, 2 s after the step
        t_max = tin.t_const + 2.0
        _compare(M.simulate(cart, h, tin, t_max=t_max, stop_at_failure=False),
                 S.simulate(cart, h, tin, t_max=t_max, stop_at_failure=False))
    # the summaries the CLI prints agree as well
    a, b = mo.summary(), ca.summary()
    assert a["backend"] == "modelica" and b["backend"] == "casadi"
    assert a["c_max"] == pytest.approx(b["c_max"], rel=0.02)
    assert a["F_N_min"] == pytest.approx(b["F_N_min"], rel=0.02)


@pytest.mark.parametrize("cls", CART_EXAMPLES, ids=lambda c: c.name.rsplit(".", 1)[-1])
def test_casadi_matches_the_stored_modelica_reference(cls):
    """The stored trajectories are a fixed point for both toolchains."""
    params, h, tin = _example_case(cls)
    ca = S.simulate(params, h, tin)
    t_ref, ref = M.read_reference(cls)
    stop = M.experiment(cls)["StopTime"]
    if t_ref[-1] < stop - 1e-9:                 # the Modelica run terminated at the top
        assert ca.verdict == "climbed" and abs(ca.t_top - t_ref[-1]) < 2e-3
    else:
        assert ca.t_end >= stop or ca.verdict == "failed"
    sel = (t_ref >= tin.t_on) & (t_ref <= ca.t_end)
    assert np.degrees(np.max(np.abs(np.interp(t_ref[sel], ca.t, ca.x[0]) - ref["th"][sel]))) < 0.1
    assert np.max(np.abs(np.interp(t_ref[sel], ca.t, ca.x[1]) - ref["c"][sel])) < 0.02 * np.max(ref["c"])


def test_threshold_with_the_modelica_backend(cart):
    mo = min_torque(cart, 0.016, "step", backend=backends.get("modelica"))
    ca = min_torque(cart, 0.016, "step")
    assert abs(mo["torque"] - ca["torque"]) < 0.01
    assert mo["bracket"][0] < mo["torque"] <= mo["bracket"][1]


def test_modelica_backend_rejects_what_it_cannot_model(cart):
    from pysim.core.errors import InputError
    with pytest.raises(InputError, match="step and ramp"):
        M.simulate(cart, 0.016, inputs.from_callable(lambda t: 0.73 + 0 * t, T0=0.73))
    with pytest.raises(InputError, match="not below the preload"):
        M.simulate(cart, 0.016, inputs.ramp(0.5, 0.5, T0=0.73, t_on=3.0))


def test_forklift_steady_turn_equals_the_casadi_plant():
    """The Modelica forklift (SlipWheel, load transfer, PI drives) settles where the CasADi slip
    plant of pysim.wmr.forklift does: the quasi-static state of eq. (66)."""
    from pysim.wmr import forklift as F
    fk = F.load()
    st = F.steady_turn(fk, F.Scenario("steady", "linear", radius_errors=True, variation=False, wander=False), 0.35, 2.0)
    res = M.run("WheelGround.Examples.ForkliftSteadyTurn", 40.0, dt=0.01)
    mo = [float(np.asarray(res[f"forklift.{k}"])[-1]) for k in ("v_R[1]", "v_R[2]", "omega", "right.phi_dot", "left.phi_dot")]
    assert mo == pytest.approx(list(st["x"][3:8]), rel=1e-6, abs=1e-8)
    assert float(np.asarray(res["forklift.F_N[1]"])[-1]) == pytest.approx(st["loads"][0], rel=1e-6)
    assert float(np.asarray(res["forklift.F_N[3]"])[-1]) == pytest.approx(st["loads"][2], rel=1e-6)


# --- command line -----------------------------------------------------------------------------
def _cli(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)


def test_cli_climb_backends_agree():
    runs = {}
    for backend in ("modelica", "casadi"):
        p = _cli("climb", "--backend", backend, "--step-height", "0.016", "--torque", "3.92", "--json")
        assert p.returncode == 0, p.stderr
        runs[backend] = json.loads(p.stdout)
    a, b = runs["modelica"], runs["casadi"]
    assert a["backend"] == "modelica" and b["backend"] == "casadi"
    assert a["verdict"] == b["verdict"] == "climbed"
    assert abs(a["t_liftoff"] - b["t_liftoff"]) < 2e-3
    assert abs(a["t_top"] - b["t_top"]) < 2e-3
    assert a["c_max"] == pytest.approx(b["c_max"], rel=0.02)


def test_cli_modelica_list_and_bad_input():
    p = _cli("modelica", "list", "--json")
    assert p.returncode == 0, p.stderr
    names = {c["class"] for c in json.loads(p.stdout)["classes"]}
    assert "WheelGround.Examples.StepClimbing16mm" in names
    p = _cli("climb", "--backend", "modelica", "--step-height", "0.016", "--torque", "0.5",
             "--input", "ramp", "--rate", "0.5")
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    p = _cli("climb", "--backend", "dymola", "--step-height", "0.016", "--torque", "3.92")
    assert p.returncode == 2 and "Traceback" not in p.stderr


# --- OpenModelica, where present ------------------------------------------------------------
@pytest.mark.skipif(shutil.which("omc") is None,
                    reason="OpenModelica (omc) is not on PATH; it cannot be installed from the registries here")
def test_openmodelica_fmu_matches_casadi(tmp_path, cart):
    import fmpy
    lib = (M.LIBRARY_ROOT / M.PACKAGE / "package.mo").as_posix()
    script = tmp_path / "export.mos"
    script.write_text(f'loadFile("{lib}"); getErrorString();\n'
                      'buildModelFMU(WheelGround.Examples.StepClimbing16mm, version="2.0", fmuType="me", '
                      'fileNamePrefix="StepClimbing16mm"); getErrorString();\n')
    p = subprocess.run(["omc", script.name], cwd=tmp_path, capture_output=True, text=True, timeout=1200)
    fmu = tmp_path / "StepClimbing16mm.fmu"
    assert fmu.exists(), p.stdout + p.stderr
    out = fmpy.simulate_fmu(str(fmu), stop_time=5.0, output_interval=1e-3, relative_tolerance=1e-8,
                            output=["th", "c"])
    ca = S.simulate(cart, 0.016, inputs.step(3.92, cart.T0, cart.t_step))
    t = out["time"]
    sel = (ca.t >= 3.0) & (ca.t <= min(t[-1], ca.t_end))
    assert np.degrees(np.max(np.abs(np.interp(ca.t[sel], t, out["th"]) - ca.x[0, sel]))) < 0.1
    assert np.max(np.abs(np.interp(ca.t[sel], t, out["c"]) - ca.x[1, sel])) < 0.02 * np.max(ca.x[1])
