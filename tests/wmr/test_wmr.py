"""Kinematics of wheeled mobile robots with and without slip (Gracia & Tornero 2007, Secs. 2-3)."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from pysim.core.errors import InputError
from pysim.wmr import kinematics as K, robot as R, slip, traction as T
from pysim.wmr.wheels import Wheel

ROBOTS = ROOT / "examples" / "robots"
MOBILITY = {"differential_drive": 2, "tricycle_forklift": 1, "omni3_swedish": 3, "mecanum4_x": 3,
            "car_ackermann": 1, "castor3": 3}


def load(name: str) -> R.Robot:
    return R.load(ROBOTS / f"{name}.toml")


def random_steering(robot, rng):
    return robot.with_steering({w.name: rng.uniform(-math.pi, math.pi) for w in robot.wheels if w.steerable})


# --- wheel equations -----------------------------------------------------------------------
def _contact_slip_fd(w: Wheel, q_body, q_wheel, h=1e-6):
    """Sliding velocity of a wheel by finite differences of its contact point's position (an
    independent route to eqs. 1-3): move the body by q_body dt (and the steering by beta_dot dt),
    differentiate the contact point, resolve it in the wheel frame, add the spin terms."""
    vx, vy, om = q_body
    names = w.velocities
    qw = dict(zip(names, q_wheel))
    bd = qw.get("beta_dot", 0.0)

    def point(t):
        th = om * t
        c, s = math.cos(th), math.sin(th)
        p_local = w.with_beta(w.beta + bd * t).contact_position
        return np.array([vx * t, vy * t]) + np.array([c * p_local[0] - s * p_local[1], s * p_local[0] + c * p_local[1]])

    v = (point(h) - point(-h)) / (2 * h)
    a = w.frame_angle
    ex, ey = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    out = np.array([v @ ex, v @ ey])
    spin_dir = np.array([0.0, 1.0]) if w.type != "swedish" else np.array([math.sin(w.gamma), math.cos(w.gamma)])
    out = out + w.r * qw.get("phi", 0.0) * spin_dir
    if w.type == "swedish":
        out = out + np.array([0.0, w.r_roller * qw["phi_r"]])
    return out


@pytest.mark.parametrize("wtype", ["fixed", "orientable", "castor", "swedish"])
def test_wheel_equations_against_the_contact_point_velocity(wtype):
    rng = np.random.default_rng(1)
    for _ in range(20):
        kw = dict(name="w", type=wtype, l=rng.uniform(0, 1), alpha=rng.uniform(-3, 3), beta=rng.uniform(-3, 3),
                  r=rng.uniform(0.05, 0.3))
        if wtype == "castor":
            kw.update(d=rng.uniform(0.01, 0.1), delta=rng.uniform(-1, 1))
        if wtype == "swedish":
            kw.update(gamma=rng.uniform(-1.5, 1.5), r_roller=rng.uniform(0.005, 0.02))
        w = Wheel(**kw)
        Ap, Aw = w.matrices()
        qb, qw = rng.normal(size=3), rng.normal(size=len(w.velocities))
        assert Ap @ qb + Aw @ qw == pytest.approx(_contact_slip_fd(w, qb, qw), abs=1e-7)


def test_tricycle_matrix_is_the_papers_eq_64():
    robot = load("tricycle_forklift").with_steering({"steer": 0.3})
    kin = K.Kinematics(robot)
    l12, l3, r, r3, b = 0.45, 1.25, robot.wheel("right").r, robot.wheel("steer").r, 0.3
    c, s = math.cos(b), math.sin(b)
    expected = np.array([[1, 0, 0, 0, 0, 0], [0, 1, l12, r, 0, 0],
                         [1, 0, 0, 0, 0, 0], [0, 1, -l12, 0, r, 0],
                         [c, s, l3 * c, 0, 0, 0], [-s, c, -l3 * s, 0, 0, r3]])
    assert kin.A == pytest.approx(expected, abs=1e-12)


def test_global_form_eq_7():
    rng = np.random.default_rng(2)
    kin = K.Kinematics(load("castor3"))
    for _ in range(10):
        th = rng.uniform(-3, 3)
        q = rng.normal(size=kin.k)
        qg = q.copy()
        qg[:3] = K.rot_z(th) @ q[:3]
        assert kin.global_matrix(th) @ qg == pytest.approx(kin.A @ q, abs=1e-12)


# --- mobility and assignability --------------------------------------------------------------
@pytest.mark.parametrize("name,m", sorted(MOBILITY.items()))
def test_mobility_of_the_example_robots(name, m):
    rep = K.mobility_report(load(name))
    assert rep["mobility"] == m
    assert rep["k"] - rep["rank"] == m
    assert not rep["singular"]
    for key in ("actuated", "sensed"):
        assert rep["assignable"][key]["determines_motion"], (name, key)


def test_mecanum_with_rollers_of_one_hand_cannot_use_its_wheel_rates():
    robot = load("mecanum4_x")
    same = R.Robot(robot.name, robot.body, tuple(Wheel(**{**w.__dict__, "gamma": math.radians(45)})
                                                  for w in robot.wheels), robot.source)
    kin, ok = K.Kinematics(same), K.Kinematics(robot)
    assert kin.mobility == 3                          # it can still move in the plane ...
    rates = [f"{w.name}.phi" for w in robot.wheels]
    for triple in itertools.combinations(rates, 3):   # ... but no three wheel rates can be assigned
        bad, good = kin.assignability(list(triple)), ok.assignability(list(triple))
        assert bad["det_test"] is False and bad["rank_test"] is False
        assert good["det_test"] is True and good["rank_test"] is True
    assert not kin.assignability(rates)["determines_motion"]


def test_car_with_inconsistent_steering_cannot_move():
    robot = load("car_ackermann")
    parallel = robot.with_steering({"front_left": math.radians(30), "front_right": math.radians(30)})
    assert K.Kinematics(parallel).mobility == 0
    assert K.Kinematics(robot).mobility == 1


def test_eq_12_and_eq_14_agree_on_every_velocity_set():
    rng = np.random.default_rng(3)
    for name in MOBILITY:
        for trial in range(3):
            robot = load(name) if trial == 0 else random_steering(load(name), rng)
            kin = K.Kinematics(robot)
            if kin.mobility == 0:
                continue
            for subset in itertools.combinations(kin.names, kin.mobility):
                a = kin.assignability(list(subset))
                assert a["det_test"] == a["rank_test"], (name, subset)
                assert a["det_test"] == a["assignable"]


def test_singular_configuration_of_three_castors_is_reported():
    robot = load("castor3").with_steering({"c1": math.pi, "c2": math.radians(60), "c3": math.radians(-60)})
    rep = K.mobility_report(robot)
    assert rep["singular"] and "actuated" in rep["singular_sets"]


# --- solutions ---------------------------------------------------------------------------------
def test_every_forward_solution_satisfies_the_no_slip_constraints():
    rng = np.random.default_rng(4)
    for name in MOBILITY:
        kin = K.Kinematics(load(name))
        sets = [kin.wheel_set("actuated"), kin.wheel_set("sensed"), list(K.BODY_VELOCITIES)]
        for names in sets:
            if not names or not kin.assignability(names)["determines_motion"]:
                continue
            q_true = kin.B @ rng.normal(size=kin.mobility)        # consistent values of the set
            given = {n: q_true[kin.names.index(n)] for n in names}
            q = kin.solve(given)
            assert np.max(np.abs(kin.A @ q)) < 1e-10, (name, names)
            assert q == pytest.approx(q_true, abs=1e-9)


def test_inconsistent_redundant_measurements_are_refused_by_the_exact_solution():
    kin = K.Kinematics(load("tricycle_forklift").with_steering({"steer": 0.2}))
    with pytest.raises(InputError, match="contradict"):
        kin.solve({"right.phi": -10.0, "left.phi": -9.0})


def test_differential_drive_forward_solution_is_eq_81():
    robot = load("differential_drive")
    kin = K.Kinematics(robot)
    r, l12 = robot.wheel("right").r, robot.wheel("right").l
    for p1, p2 in [(-10.0, -10.0), (-10.0, -8.0), (3.0, -5.0)]:
        q = kin.as_dict(kin.solve({"right.phi": p1, "left.phi": p2}))
        assert q["vx"] == pytest.approx(0.0, abs=1e-12)
        assert q["vy"] == pytest.approx(-r * (p1 + p2) / 2)
        assert q["omega"] == pytest.approx(r * (p2 - p1) / (2 * l12))


# --- slip models -------------------------------------------------------------------------------
def _sensed(kin):
    return [n for n in kin.wheel_set("sensed")]


def test_wls_is_exact_when_the_measurements_are_consistent():
    rng = np.random.default_rng(5)
    for name in ("tricycle_forklift", "mecanum4_x", "car_ackermann", "castor3"):
        kin = K.Kinematics(load(name))
        q_true = kin.B @ rng.normal(size=kin.mobility)
        given = {n: q_true[kin.names.index(n)] for n in _sensed(kin)}
        mu = {w.name: tuple(rng.uniform(0.1, 10, size=2)) for w in kin.robot.wheels}
        assert slip.wls(kin, given, mu)["q"] == pytest.approx(q_true, abs=1e-9)


def test_equal_weights_give_the_plain_ls():
    kin = K.Kinematics(load("tricycle_forklift").with_steering({"steer": 0.4}))
    given = {"right.phi": -10.0, "left.phi": -9.0}
    a = slip.ls(kin, given)["q"]
    b = slip.wls(kin, given, {w.name: (7.0, 7.0) for w in kin.robot.wheels})["q"]
    na = [j for j, n in enumerate(kin.names) if n not in given]
    A_na, A_a = kin.A[:, na], kin.A[:, [kin.names.index(n) for n in given]]
    eq15 = -np.linalg.solve(A_na.T @ A_na, A_na.T @ A_a @ np.array(list(given.values())))
    assert a == pytest.approx(b, abs=1e-12)
    assert a[na] == pytest.approx(eq15, abs=1e-12)
    c = slip.wls(kin, given, {"right": (1.0, 0.01), "left": (1.0, 0.01), "steer": (20.0, 1.0)})["q"]
    assert np.max(np.abs(c - a)) > 1e-3                # unequal weights really change it


def test_wls_equals_the_slip_model_with_linear_friction_over_random_configurations():
    rng = np.random.default_rng(6)
    for name in ("tricycle_forklift", "differential_drive", "mecanum4_x", "car_ackermann", "castor3", "omni3_swedish"):
        for _ in range(5):
            robot = random_steering(load(name), rng)
            kin = K.Kinematics(robot)
            given = {n: rng.normal(scale=5.0) for n in _sensed(kin)}
            c = {w.name: tuple(rng.uniform(0.05, 5.0, size=2)) for w in robot.wheels}
            mu = slip.linear_friction_equivalent(kin, given, c)
            w = slip.wls(kin, given, mu)["q"]
            laws = {n: T.Linear(*c[n]) for n in c}
            qs = slip.quasi_static(kin, given, laws, x0=np.zeros(kin.k - len(given)))
            assert qs["q"] == pytest.approx(w, abs=1e-9 * max(1.0, np.max(np.abs(w)))), name


def test_three_row_wheel_equations_break_the_rigid_body_in_least_squares():
    robot = load("tricycle_forklift").with_steering({"steer": 0.35})
    inconsistent = slip.three_row_ls(robot, {"right.phi": -10.0, "left.phi": -9.0})
    assert inconsistent["angular_row_violation"] > 1e-2          # omega_E != omega: not a rigid body
    kin = K.Kinematics(robot)
    q = kin.solve({"vy": 2.0})                                   # consistent wheel rates
    consistent = slip.three_row_ls(robot, {"right.phi": q[3], "left.phi": q[4]})
    assert consistent["angular_row_violation"] < 1e-10


@pytest.mark.parametrize("law", [T.Viscous(0.8), T.Coulomb(0.7, v_eps=0.05), T.Stribeck(0.6, 0.7, 0.5, 2.0, v_eps=0.01),
                                 T.MagicFormula()], ids=lambda l: type(l).__name__)
def test_quasi_static_model_balances_forces_and_moments(law):
    robot = load("tricycle_forklift").with_steering({"steer": 0.35})
    kin = K.Kinematics(robot)
    given = {"right.phi": -10.0, "left.phi": -9.0}
    for centripetal in (False, True):
        sol = slip.quasi_static(kin, given, law, centripetal=centripetal)
        F = sol["F_fric"].reshape(-1, 2)
        total, moment = np.zeros(2), 0.0
        cm = np.array(robot.body.cm)
        for i, w in enumerate(robot.wheels):
            a = w.frame_angle
            Fw = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]) @ F[i]
            total += Fw
            arm = w.contact_position - cm
            moment += arm[0] * Fw[1] - arm[1] * Fw[0]
        vx, vy, om = sol["q"][:3]
        v_mc = np.array([vx - om * cm[1], vy + om * cm[0]])
        need = robot.body.mass * om * np.array([-v_mc[1], v_mc[0]]) if centripetal else np.zeros(2)
        scale = np.max(sol["loads"])
        assert total == pytest.approx(need, abs=1e-8 * scale)          # eq. (45)
        assert moment == pytest.approx(0.0, abs=1e-8 * scale)          # eq. (46)
        assert abs(F[2, 1]) < 1e-8 * scale                             # eq. (52): the steered wheel rolls freely
    straight = slip.quasi_static(kin.__class__(robot.with_steering({"steer": 0.0})), {"right.phi": -10.0,
                                 "left.phi": -10.0}, law, centripetal=True)
    assert straight["q"][2] == pytest.approx(0.0, abs=1e-9)


def test_traction_laws_and_eq_39():
    v = np.array([0.3, -0.4])
    assert np.hypot(*T.Coulomb(0.8, v_eps=1e-9)(v, 100.0)) == pytest.approx(80.0, rel=1e-9)
    assert T.Linear(2.0, 3.0)(v, 10.0) == pytest.approx([-6.0, 12.0])
    assert T.Viscous(2.0)(v, 10.0) == pytest.approx([-6.0, 8.0])
    mf = T.MagicFormula(B=10, C=1.9, D=0.9, E=0.97)
    x = 1e-6
    assert T.magic_formula(x, 10, 1.9, 0.9, 0.97) / x == pytest.approx(10 * 1.9 * 0.9, rel=1e-6)
    assert abs(T.magic_formula(5.0, 10, 1.9, 0.9, 0.97)) <= 0.9
    assert mf(np.array([0.0, 0.0]), 100.0, 1.0) == pytest.approx([0.0, 0.0], abs=1e-12)
    st = T.Stribeck(0.5, 0.8, 0.1, 0.0)
    assert st.mu(0.0) == pytest.approx(0.8) and st.mu(10.0) == pytest.approx(0.5)
    assert T.slip_ratio(0.2, rim_speed=1.2, v_wheel=1.0) == pytest.approx(0.2 / 1.2)
    assert T.slip_angle(0.1, 1.0) == pytest.approx(math.atan(0.1))
    with pytest.raises(InputError):
        T.Coulomb(-1.0)


def test_dissipation_minimum_is_not_the_quasi_static_motion():
    """Eqs. (19)-(23): the two agree for a power law of the sliding speed, not for 0.2 + |s|."""
    power = slip.two_wheel_counterexample(lambda s: s ** 2, 1.0, 1.5, 0.0, 1.0)
    assert power["v_quasi_static"] == pytest.approx(math.sqrt(1.5) / (1 + math.sqrt(1.5)), abs=1e-9)
    assert abs(power["difference"]) < 1e-8
    affine = slip.two_wheel_counterexample(lambda s: 0.2 + s, 1.0, 1.5, 0.0, 1.0)
    assert affine["v_quasi_static"] == pytest.approx(0.64, abs=1e-9)       # 0.2 + v = 1.5 (1.2 - v)
    assert affine["v_min_dissipation"] == pytest.approx(0.62, abs=1e-7)    # 0.2 + 2v = 1.5 (2.2 - 2v)


# --- robot files and the CLI ------------------------------------------------------------------
def test_the_step_climbing_cart_file_feeds_the_step_climbing_model(cart):
    from pysim.climb.params import load_toml
    p = load_toml(ROBOTS / "step_climbing_cart.toml")
    for k, v in cart.values().items():
        assert getattr(p, k) == pytest.approx(v, rel=1e-12), k
    assert K.mobility_report(load("step_climbing_cart"))["mobility"] == 1


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("name,m", sorted(MOBILITY.items()))
def test_cli_mobility(name, m):
    p = _cli("mobility", "--robot", str(ROBOTS / f"{name}.toml"), "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["mobility"] == m and isinstance(d["k"], int) and isinstance(d["rank"], int)
    assert isinstance(d["singular"], bool) and set(d["assignable"]) >= {"actuated", "sensed", "body"}


def test_cli_kinematics_forward_and_wls():
    p = _cli("kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "right.phi=-10",
             "--given", "left.phi=-8", "--json")
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["velocities"]["vy"] == pytest.approx(0.9) and d["velocities"]["omega"] == pytest.approx(0.4)
    assert d["units"]["vy"] == "m/s" and d["max_slip"] < 1e-12
    p = _cli("kinematics", "--robot", str(ROBOTS / "tricycle_forklift.toml"), "--given", "right.phi=-10",
             "--given", "left.phi=-9", "--steer", "steer=20", "--method", "wls", "--mu", "right=1,0.0032",
             "--mu", "left=1,0.0032", "--mu", "steer=19.2,1", "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["max_slip"] > 0


BAD = {
    "unknown wheel type": ('[body]\nmass = 1\n[[wheels]]\nname = "a"\ntype = "tank"\nposition = [0, 0]\nradius = 0.1\n',
                           "wheels[0] (a).type"),
    "missing field": ('[body]\nmass = 1\n[[wheels]]\nname = "a"\ntype = "fixed"\nposition = [0, 0]\n',
                      "wheels[0] (a).radius"),
    "non-numeric field": ('[body]\nmass = "heavy"\n[[wheels]]\nname = "a"\ntype = "fixed"\nposition = [0, 0]\nradius = 0.1\n',
                          "body.mass"),
    "duplicate name": ('[body]\nmass = 1\n[[wheels]]\nname = "a"\ntype = "fixed"\nposition = [0, 0]\nradius = 0.1\n'
                       '[[wheels]]\nname = "a"\ntype = "fixed"\nposition = [1, 0]\nradius = 0.1\n', "wheels[1].name"),
    "castor without offset": ('[body]\nmass = 1\n[[wheels]]\nname = "c"\ntype = "castor"\nposition = [0, 0]\nradius = 0.1\n',
                              "wheels[0] (c).d"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_robot_descriptions_give_one_line_naming_file_and_field(tmp_path, case):
    text, field = BAD[case]
    f = tmp_path / "bad.toml"
    f.write_text(text)
    p = _cli("mobility", "--robot", str(f), "--json")
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and "Traceback" not in p.stderr
    assert str(f) in p.stderr and field in p.stderr, p.stderr
