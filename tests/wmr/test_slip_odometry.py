"""Forklift slip odometry (Gracia & Tornero 2007, Sec. 4): plant, sensors, estimators, J, calibration."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim.wmr import estimators as E, evaluate as V, forklift as F, kinematics as K, logs, slip, traction as T
from pysim.wmr.robot import Robot
from pysim.wmr.wheels import Wheel


@pytest.fixture(scope="module")
def fk():
    return F.load()


@pytest.fixture(scope="module")
def geo(fk):
    return E.geometry_from_forklift(fk)


def random_samples(n=200, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(-9, 2, n), rng.normal(-9, 2, n), rng.uniform(-1.2, 1.2, n)


# --- estimator algebra ----------------------------------------------------------------------------
def test_the_forms_of_the_wls_agree(fk, geo):
    """Closed form (Sherman-Morrison), the normal equations of (69)-(70), and the general WLS of the
    kinematics module on the forklift's compound matrix with mu = (1, k11), (1, k11), (k12, any)."""
    p1, p2, b = random_samples(50)
    k11, k12 = 3.2e-3, 19.2
    closed = E.wls_velocity(geo, p1, p2, b, k11, k12)
    for i in range(50):
        ref = E.wls_velocity_normal_equations(geo, p1[i], p2[i], b[i], k11, k12)
        kin = K.Kinematics(fk.robot.with_steering({"steer": b[i]}))
        gen = slip.wls(kin, {"right.phi": p1[i], "left.phi": p2[i]},
                       {"right": (1.0, k11), "left": (1.0, k11), "steer": (k12, 0.7)})["q"][:3]
        assert closed[:, i] == pytest.approx(ref, rel=1e-10, abs=1e-12)
        assert closed[:, i] == pytest.approx(gen, rel=1e-9, abs=1e-12)


def test_ls_is_the_wls_with_equal_weights(geo):
    p1, p2, b = random_samples(30, 1)
    a = E.Estimator("ls", geo).run(p1, p2, b)
    assert a == pytest.approx(E.wls_velocity(geo, p1, p2, b, 1.0, 1.0))


def test_dm_is_eq_81(geo):
    v = E.dm_velocity(geo, np.array([-10.0]), np.array([-8.0]))[:, 0]
    assert v == pytest.approx([0.0, -geo.r * (-18.0) / 2, geo.r * 2.0 / (2 * geo.l12)])


def test_kf1_with_q_much_larger_than_r_follows_the_measurements(geo):
    p1, p2, b = random_samples(40, 2)
    est = E.Estimator("kf1", geo, {"k14": 1e-5, "k15": 1e-5}).run(p1, p2, b)
    for i in range(40):
        C, y, _ = E.kf_matrices(geo, "kf1", p1[i], p2[i], b[i], {"k14": 1, "k15": 1})
        assert est[:, i] == pytest.approx(np.linalg.solve(C, y), rel=1e-6, abs=1e-8)


def test_kf2_with_q_much_larger_than_r_is_the_wls(geo):
    p1, p2, b = random_samples(40, 3)
    s = 1e-3                          # R/Q ~ 1e-7: the limit up to O(s^2), still well conditioned
    k16, k17, k18 = 0.3 * s, 2.0 * s, 0.5 * s
    # the per-sample filter (the compiled recursion agrees with it at ordinary noise levels, see
    # test_streaming_equals_whole_log; this deep limit needs the numerically careful solve)
    est = E.Estimator("kf2", geo, {"k16": k16, "k17": k17, "k18": k18}, compiled=False).run(p1, p2, b)
    wls = E.wls_velocity(geo, p1, p2, b, 2 * k16 ** 2 / k17 ** 2, 2 * k16 ** 2 / k18 ** 2)
    assert est == pytest.approx(wls, rel=1e-4, abs=1e-4)
    far = E.Estimator("kf2", geo, {"k16": 0.3, "k17": 2.0, "k18": 0.5}).run(p1, p2, b)
    assert np.max(np.abs(far - wls)) > 1e-2            # away from the limit it is a different estimator


@pytest.mark.parametrize("model", E.MODELS)
def test_streaming_equals_whole_log(geo, model):
    p1, p2, b = random_samples(700, 4)
    batch = E.Estimator(model, geo).run(p1, p2, b)
    est = E.Estimator(model, geo, compiled=False)
    stream = np.stack([est.step(x, y, z) for x, y, z in zip(p1, p2, b)], axis=1)
    assert stream == pytest.approx(batch, rel=1e-10, abs=1e-12)


def test_se2_integration_is_exact_on_an_arc():
    t = np.linspace(0, 10, 11)                      # 1 s steps: coarse, yet exact
    vel = np.tile(np.array([[0.0], [2.0], [0.3]]), (1, t.size))
    poses = E.integrate(t, vel)
    R = 2.0 / 0.3
    th = 0.3 * t
    # forward is +y_R, rotation counter-clockwise: the centre is at (-R, 0)
    assert poses[:, 0] == pytest.approx(-R + R * np.cos(th), abs=1e-12)
    assert poses[:, 1] == pytest.approx(R * np.sin(th), abs=1e-12)
    step = E.se2_step(np.zeros(3), np.array([0.0, 2.0, 0.3]), 10.0)
    assert step == pytest.approx(poses[-1])


def test_J_of_a_known_path():
    """A full circle whose estimate ends 0.5 m and 0.1 rad off: J = (0.5/D + 0.1/A)/2."""
    t = np.linspace(0, 2 * math.pi / 0.25, 2001)
    w = np.full(t.size, 0.25 * (1 + 0.1 / (2 * math.pi)))
    vel = np.vstack([np.zeros(t.size), np.full(t.size, 1.0), w])
    log = logs.Log(t, np.zeros(t.size), np.zeros(t.size), np.zeros(t.size), None)
    pe = V.path_error(log, vel, net_rotation=2 * math.pi)
    D, A = pe.distance, pe.angle
    e_pos = math.hypot(*pe.final_pose[:2])
    assert A == pytest.approx(2 * math.pi + 0.1, rel=1e-9)
    assert pe.J == pytest.approx(0.5 * (e_pos / D + 0.1 / A), rel=1e-9)
    assert V.path_error(log, vel).J == pytest.approx(pe.J)        # nearest whole turn = 2 pi


# --- plant, sensors, estimators on it ----------------------------------------------------------
def _noslip_log(fk, seed=0, T=0.01, duration=40.0):
    """A kinematically exact log: no slip, exact radii; quantised like the real sensors."""
    rng = np.random.default_rng(seed)
    t = np.arange(0, duration + 1e-9, T)
    beta = 0.4 * np.sin(2 * math.pi * t / 13 + rng.uniform(0, 6)) + 0.2 * np.sin(2 * math.pi * t / 5)
    v = np.minimum(2.0, 0.8 * t)
    fine = 20
    pose, ph = np.zeros(3), np.zeros(2)
    truth, phis = [pose.copy()], [ph.copy()]
    for k in range(1, t.size):
        for j in range(fine):
            tt = t[k - 1] + (j + 0.5) * T / fine
            b = float(np.interp(tt, t, beta))
            vv = float(np.interp(tt, t, v))
            om = -math.tan(b) * vv / fk.l3
            pose = E.se2_step(pose, np.array([0.0, vv, om]), T / fine)
            ph = ph + T / fine * np.array([-(vv + fk.l12 * om) / fk.r, -(vv - fk.l12 * om) / fk.r])
        truth.append(pose.copy())
        phis.append(ph.copy())
    truth, phis = np.array(truth), np.array(phis)
    enc = 2 * math.pi / 8290
    counts = np.floor(phis / enc)
    rates = np.vstack([np.zeros((1, 2)), np.diff(counts, axis=0) * enc / T])
    st = 2 * math.pi / 256
    return logs.Log(t, rates[:, 0], rates[:, 1], st * np.round(beta / st), truth)


def test_dm_is_exact_without_slip_and_radius_errors(fk, geo):
    log = _noslip_log(fk)
    dm = V.estimate(log, "dm", geo, net_rotation=None)
    err = np.hypot(*(dm.final_pose[:2] - log.truth[-1, :2]))
    assert err < 2e-3 and abs(dm.final_pose[2] - log.truth[-1, 2]) < 2e-3    # encoder quantisation only
    assert dm.J_true < 1e-4


def test_plant_steady_turn_is_the_quasi_static_model_66(fk):
    sc = F.Scenario("steady", "linear", radius_errors=True, variation=False, wander=False)
    beta, speed = 0.35, 2.0
    st = F.steady_turn(fk, sc, beta, speed)
    assert np.max(np.abs(st["xdot"][3:8])) < 1e-6                 # steady: no accelerations
    P = dict(zip(F.PLANT_PARAMS, st["params"]))
    r1, r2 = st["radii"]
    base = fk.robot
    wheels = []
    for w in base.wheels:
        if w.name == "right":
            w = Wheel(**{**w.__dict__, "r": float(r1)})
        elif w.name == "left":
            w = Wheel(**{**w.__dict__, "r": float(r2)})
        elif w.name == "steer":
            w = w.with_beta(beta)
        wheels.append(w)
    kin = K.Kinematics(Robot(base.name, base.body, tuple(wheels), base.source))
    laws = {n: T.Linear(P["c_x"], P["c_y"]) for n in ("right", "left", "steer")}
    qs = slip.quasi_static(kin, {"right.phi": st["x"][6], "left.phi": st["x"][7]}, laws, loads=st["loads"],
                           centripetal=True)
    assert qs["q"][:3] == pytest.approx(st["x"][3:6], rel=1e-5, abs=1e-7)
    no_cent = slip.quasi_static(kin, {"right.phi": st["x"][6], "left.phi": st["x"][7]}, laws, loads=st["loads"])
    assert np.max(np.abs(no_cent["q"][:3] - st["x"][3:6])) > 1e-4  # the centripetal term matters here


def test_load_transfer_is_consistent(fk):
    """Static loads from the plant at rest = the moment balance about the wheel contacts."""
    sc = F.SCENARIOS["ideal"]
    step, rhs = F.plant_functions("linear")
    P = F.plant_parameters(fk, sc)
    x = np.zeros(len(F.STATE))
    extra = np.array(rhs(x, [0, 0, 0], P)[1]).ravel()
    N = extra[:3]
    assert N.sum() == pytest.approx(fk.M * 9.81)
    assert N[2] * fk.l3 == pytest.approx(fk.M * 9.81 * fk.l_MC)
    assert N == pytest.approx(slip.normal_loads(fk.robot))


def test_simulated_log_has_the_sensor_properties(fk, tmp_path):
    out = F.simulate(fk, F.SCENARIOS["saturating"], F.Experiment("rectangle", 0.8, 2.0, 3))
    log = logs.from_array(out["log"])
    assert np.all(np.diff(log.t) > 0) and log.phi1[0] == 0 and log.phi2[0] == 0
    enc = 2 * math.pi / 8290 / 0.01
    assert np.allclose(log.phi1 / enc, np.round(log.phi1 / enc), atol=1e-6)      # whole counts per period
    st = 2 * math.pi / 256
    assert np.allclose(log.beta / st, np.round(log.beta / st), atol=1e-9)
    assert np.median(log.phi1[100:]) < 0                                          # forward: negative rates
    assert np.hypot(*(log.truth[-1, :2] - log.truth[0, :2])) < 0.5               # a closed path
    f = tmp_path / "log.csv"
    logs.write(f, log)
    back = logs.read(f)
    assert back.t == pytest.approx(log.t)
    assert back.truth == pytest.approx(log.truth, rel=1e-9, abs=1e-12)      # 10 significant digits


def test_compiled_loop_against_the_states_and_the_jit_step(fk):
    """The C closed loop (forklift_loop.c) checked piece by piece from its own outputs: the sensor
    columns recomputed from the true states (counts over each period, the quantised steering with its
    offset), plant steps against the JIT-compiled CasADi step (a separate build of the same
    equations) with the logged commands, and the commands within the torque and steering limits."""
    exp = F.Experiment("eight", 0.8, 2.0, 5)
    sc = F.SCENARIOS["saturating"]
    out = F.simulate(fk, sc, exp)
    log, X, U, P = out["log"], out["states"], out["commands"], out["params"]
    pl, T = fk.plant, fk.plant["sample_time"]
    enc = 2 * math.pi / pl["encoder_ppr"]
    counts = np.floor(X[:, 8:10] / enc)
    assert log[1:, 1:3] == pytest.approx(np.diff(counts, axis=0) * enc / T, abs=1e-9)
    st = 2 * math.pi / pl["steering_counts"]
    assert log[:, 3] == pytest.approx(st * np.round((X[:, 10] + math.radians(pl["steering_offset_deg"])) / st), abs=1e-12)
    assert np.array_equal(log[:, 4:7], X[:, :3]) and np.allclose(np.diff(log[:, 0]), T)
    assert len(U) == len(X) - 1                           # ended at rest: no command after the last sample
    step, _ = F.plant_functions(sc.law)
    for k in range(0, len(U), 97):
        assert np.array(step(X[k], U[k], P, T)).ravel() == pytest.approx(X[k + 1], rel=1e-12, abs=1e-12), k
    assert np.all(np.abs(U[:, :2]) <= pl["torque_limit"] + 1e-12)
    assert np.max(np.abs(U[:, 2])) <= math.radians(pl["steer_limit_deg"]) + 1e-12


@pytest.mark.parametrize("content,where", [
    ("t,phi1_dot,beta3\n0,0,0\n", "missing column 'phi2_dot'"),
    ("t,phi1_dot,phi2_dot,beta3\n0,0,0,0\n0.01,1,1,0\n0.01,1,1,0\n", ":4: time"),
    ("t,phi1_dot,phi2_dot,beta3\n0,0,0,0\n0.01,1,nan,0\n", ":3: phi2_dot"),
    ("t,phi1_dot,phi2_dot,beta3\n0,0,0,0\n0.01,1,x,0\n", ":3: phi2_dot = 'x' is not a number"),
])
def test_malformed_logs_name_the_line(tmp_path, content, where):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    p = subprocess.run([sys.executable, "-m", "pysim", "estimate", "--log", str(f)], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and where in p.stderr, p.stderr


def test_calibration_fits_and_holds_out(fk, geo):
    train = V.make_dataset("linear", 3, seed0=0, fk=fk)
    test = V.make_dataset("linear", 2, seed0=100, fk=fk)
    for model in ("wls", "kf2"):
        start = V.J_of(model, geo, train.logs, train.net_rotations, E.DEFAULTS[model])
        cal = V.calibrate(model, geo, train.logs, train.net_rotations)
        assert cal["J"] <= start + 1e-12
        assert set(cal["params"]) == set(V.FIT_PARAMS[model])
        j_test = V.J_of(model, geo, test.logs, test.net_rotations, cal["params"])
        assert 0 < j_test < 0.2
        # the residuals' squares are J
        r = V._residuals(model, geo, train.logs, train.net_rotations, cal["params"], True)
        assert np.sum(r ** 2) == pytest.approx(cal["J"])


@pytest.mark.slow          # the simulate, estimate and benchmark commands end to end
def test_cli_simulate_estimate_and_benchmark(tmp_path):
    f = tmp_path / "rect.csv"
    run = lambda *a: subprocess.run([sys.executable, "-m", "pysim", *a], cwd=ROOT, capture_output=True, text=True,
                                    timeout=900)
    p = run("simulate-forklift", "--path", "rectangle", "--size", "0.6", "--csv", str(f), "--json")
    assert p.returncode == 0, p.stderr
    for model in E.MODELS:
        q = run("estimate", "--log", str(f), "--model", model, "--param", "l12=0.45", "--json")
        assert q.returncode == 0, q.stderr
        d = json.loads(q.stdout)
        assert len(d["final_pose"]) == 3 and d["distance"] > 10 and 0 < d["J"] < 0.5 and d["J_true"] is not None
    q = run("estimate", "--log", str(f), "--model", "wls", "--param", "k99=1")
    assert q.returncode == 2 and "k99" in q.stderr
    q = run("slip-benchmark", "--scenario", "linear", "--train", "2", "--test", "1", "--no-study", "--json")
    assert q.returncode == 0, q.stderr
    d = json.loads(q.stdout)["scenarios"]["linear"]["estimators"]
    assert set(d) == set(E.MODELS) and all(0 < e["J_test"] < 0.5 for e in d.values())


def test_estimators_on_the_fmu_cosimulation_equal_those_on_the_casadi_plant(fk, geo):
    """The same driver and sensors stepped online against the ForkliftSlipPlant FMU (fmpy, its own
    Dormand-Prince solver) and against the CasADi plant (RK4): the same logs and estimates."""
    from pysim.fmi.forklift import ForkliftPlantFMU
    exp = F.Experiment("eight", 0.6, 2.0, 7)
    a = F.simulate(fk, F.SCENARIOS["saturating"], exp)
    b = F.simulate(fk, F.SCENARIOS["saturating"], exp, plant=ForkliftPlantFMU)
    n = min(len(a["states"]), len(b["states"]))
    assert abs(len(a["states"]) - len(b["states"])) <= 1
    assert np.max(np.abs(a["states"][:n, :3] - b["states"][:n, :3])) < 1e-5
    for model in E.MODELS:
        ea = V.estimate(logs.from_array(a["log"]), model, geo, net_rotation=a["net_rotation"])
        eb = V.estimate(logs.from_array(b["log"]), model, geo, net_rotation=b["net_rotation"])
        assert ea.final_pose == pytest.approx(eb.final_pose, abs=1e-3), model
        assert ea.J_true == pytest.approx(eb.J_true, abs=1e-4), model
