"""The FMUs in two independent co-simulation engines from PyPI, DNV's libcosim (libcosimpy, FMI
2.0 only) and Vico's ecos (ecospy, FMI 2.0 and 3.0): the cart with the paper's torque step and the
forklift with torques and a steering step, against CasADi/IDAS (events within the communication
step, states to the solvers' tolerances); and the two-FMU closed loop (cart + LiftOffController)
of fmu/systems/cart_liftoff/OspSystemStructure.xml in libcosim against the Python co-simulation."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from conftest import ROOT

import fmpy  # noqa: E402  (pinned)

from pysim.app import cosim                                         # noqa: E402
from pysim.climb import inputs, simulate as S                       # noqa: E402
from pysim.fmi import cart as fmucart, models as fmumodels          # noqa: E402
from pysim.wmr import forklift as F                                 # noqa: E402

DT = 1e-3
NS = 1_000_000_000
HALF_PI = 0.5 * math.pi
FORK_NAMES = list(F.STATE)


def _fork_inputs(t: float) -> dict:
    return {"tau1": -60.0, "tau2": -45.0, "beta_cmd": 0.3 if t >= 0.5 - 1e-12 else 0.0}


FORK_STOP = 1.5


@pytest.fixture(scope="module")
def fmus():
    return fmumodels.build_all(only_if_changed=True)["fmus"]


def _libcosim():
    try:
        from libcosimpy.CosimExecution import CosimExecution   # noqa: F401
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    except (ImportError, OSError) as exc:
        pytest.skip(f"libcosimpy cannot be loaded here: {exc}")
    log_output_level(CosimLogLevel.ERROR)
    import libcosimpy
    return libcosimpy


def _ecospy():
    try:
        import ecospy
    except (ImportError, OSError) as exc:       # its native library needs libtbb.so.12 (Debian: libtbb12)
        pytest.skip(f"ecospy cannot be loaded here: {exc} (`make system-packages` installs libtbb12 as root)")
    return ecospy


# ---------------------------------------------------------------------------------------------
# references: CasADi/IDAS
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def cart_ref(cart):
    return S.simulate(cart, 0.016, inputs.step(3.92, cart.T0, cart.t_step))


@pytest.fixture(scope="module")
def fork_ref():
    """The forklift plant integrated by IDAS over each 1 ms step with the inputs held."""
    f = F.rhs_function("switch")
    x = ca.SX.sym("x", len(F.STATE))
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", len(F.PLANT_PARAMS))
    P = F.plant_parameters(F.load(), F.SCENARIOS["saturating"])
    integ = ca.integrator("fork", "idas", {"x": x, "p": ca.vertcat(u, p), "ode": f(x, u, p)[0]}, 0.0, DT,
                          {"reltol": 1e-11, "abstol": 1e-13})
    xk = np.zeros(len(F.STATE))
    rows = []
    for k in range(int(round(FORK_STOP / DT))):
        uk = _fork_inputs(k * DT)
        xk = np.array(integ(x0=xk, p=np.concatenate([[uk["tau1"], uk["tau2"], uk["beta_cmd"]], P]))["xf"]).ravel()
        rows.append(xk)
    return np.array(rows)


def _check_cart(name: str, th: np.ndarray, contact: np.ndarray, t: np.ndarray, ref):
    """Events within the communication step in which they happen, th to the solvers' tolerances."""
    lift = t[np.argmax(~contact)]
    top = t[np.argmax(th <= HALF_PI)]
    assert (~contact).any() and (th <= HALF_PI).any(), name
    assert lift - DT < ref.t_liftoff <= lift, (name, lift, ref.t_liftoff)
    assert top - DT < ref.t_top <= top, (name, top, ref.t_top)
    sel = t <= min(top, ref.t[-1])          # IDAS stops at the top
    err = np.max(np.abs(th[sel] - np.interp(t[sel], ref.t, ref.x[0])))
    print(f"{name}: lift-off in the step ending {lift:.3f} s (IDAS {ref.t_liftoff:.5f}), top {top:.3f} s "
          f"(IDAS {ref.t_top:.5f}), largest |th - th_IDAS| {err:.2e} rad")
    assert err < 1e-5, name           # both integrators at rtol 1e-8; measured 1.2e-6 rad


def _check_fork(name: str, X: np.ndarray, ref: np.ndarray):
    assert X.shape == ref.shape
    scale = np.maximum(np.max(np.abs(ref), axis=0), 1e-3)
    err = np.max(np.abs(X - ref) / scale)
    print(f"{name}: largest state difference to IDAS {err:.2e} (relative to each state's range)")
    assert err < 1e-6, name
    assert ref[-1, FORK_NAMES.index("vy")] != 0 and abs(ref[-1, FORK_NAMES.index("theta")]) > 1e-3   # it moved, turned


# ---------------------------------------------------------------------------------------------
# libcosim (DNV, Open Simulation Platform)
# ---------------------------------------------------------------------------------------------
def _lc_execution(lc, path: str, name: str):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    ex = CosimExecution.from_step_size(int(DT * NS))
    idx = ex.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name=name))
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    man = CosimManipulator.create_override()
    ex.add_manipulator(man)
    return ex, idx, vr, obs, man


def test_libcosim_runs_the_cart_step(fmus, cart_ref):
    lc = _libcosim()
    ex, i, vr, obs, man = _lc_execution(lc, fmus["fmi2"], "cart")
    assert ex.simulate_until(int(3.0 * NS))
    man.slave_real_values(i, [vr["T"]], [3.92])
    th, contact, t = [], [], []
    for k in range(1, 1000):
        assert ex.step()
        th.append(obs.last_real_values(i, [vr["th"]])[0])
        contact.append(obs.last_boolean_values(i, [vr["contact"]])[0])
        t.append(round(3.0 + k * DT, 9))
        if th[-1] <= HALF_PI:
            break
    _check_cart("libcosim, cart FMI 2.0", np.array(th), np.array(contact, bool), np.array(t), cart_ref)


def test_libcosim_runs_the_forklift(fmus, fork_ref):
    lc = _libcosim()
    ex, i, vr, obs, man = _lc_execution(lc, fmus["forklift_fmi2"], "forklift")
    for k, v in _fork_inputs(0.0).items():
        ex.real_initial_value(i, vr[k], v)
    rows = []
    for k in range(int(round(FORK_STOP / DT))):
        u = _fork_inputs(k * DT)
        if k > 0 and u != _fork_inputs((k - 1) * DT):
            man.slave_real_values(i, [vr[n] for n in u], list(u.values()))
        assert ex.step()
        rows.append(obs.last_real_values(i, [vr[n] for n in FORK_NAMES]))
    _check_fork("libcosim, forklift FMI 2.0", np.array(rows), fork_ref)


# ---------------------------------------------------------------------------------------------
# ecos (Vico)
# ---------------------------------------------------------------------------------------------
def _ecos_sim(ecospy, path: str, name: str):
    ss = ecospy.EcosSimulationStructure()
    ss.add_model(name, path)
    return ecospy.EcosSimulation(structure=ss, step_size=DT)


@pytest.mark.parametrize("version", ("3", "2"))
def test_ecos_runs_the_cart_step(fmus, cart_ref, version):
    ecospy = _ecospy()
    sim = _ecos_sim(ecospy, fmus[f"fmi{version}"], "cart")
    sim.init()
    sim.step(3000)
    assert abs(sim.get_time() - 3.0) < 1e-9
    sim.set_real("cart::T", 3.92)
    th, contact, t = [], [], []
    for k in range(1, 1000):
        sim.step()
        th.append(sim.get_real("cart::th"))
        contact.append(sim.get_bool("cart::contact"))
        t.append(round(3.0 + k * DT, 9))
        if th[-1] <= HALF_PI:
            break
    sim.terminate()
    sim.free()
    _check_cart(f"ecos, cart FMI {version}.0", np.array(th), np.array(contact, bool), np.array(t), cart_ref)


@pytest.mark.parametrize("version", ("3", "2"))
def test_ecos_runs_the_forklift(fmus, fork_ref, version):
    ecospy = _ecospy()
    sim = _ecos_sim(ecospy, fmus[f"forklift_fmi{version}"], "fl")
    sim.init()
    rows = []
    for k in range(int(round(FORK_STOP / DT))):
        for n, v in _fork_inputs(k * DT).items():
            sim.set_real(f"fl::{n}", v)
        sim.step()
        rows.append([sim.get_real(f"fl::{n}") for n in FORK_NAMES])
    sim.terminate()
    sim.free()
    _check_fork(f"ecos, forklift FMI {version}.0", np.array(rows), fork_ref)


# ---------------------------------------------------------------------------------------------
# two FMUs wired together: cart + LiftOffController in libcosim, from the system structure file
# ---------------------------------------------------------------------------------------------
def _structure_dir(fmus, tmp_path) -> Path:
    """fmu/systems/cart_liftoff as committed; run in place when the FMUs are in fmu/build."""
    folder = ROOT / "fmu" / "systems" / "cart_liftoff"
    if Path(fmus["fmi2"]).parent.resolve() == (ROOT / "fmu" / "build").resolve():
        return folder
    (tmp_path / "sys").mkdir()
    text = (folder / "OspSystemStructure.xml").read_text()
    for key in ("fmi2", "liftoff_controller_fmi2"):
        shutil.copy(fmus[key], tmp_path / "sys")
        text = text.replace(f"../../build/{Path(fmus[key]).name}", Path(fmus[key]).name)
    (tmp_path / "sys" / "OspSystemStructure.xml").write_text(text)
    return tmp_path / "sys"


class _Delayed:
    """The Python controller fed the plant's outputs of the previous communication point, as a
    fixed-step master that exchanges values between steps does (see liftoff_controller.c)."""

    def __init__(self, ctl):
        self.ctl, self.prev, self.T0, self.held_at = ctl, None, ctl.T0, None

    def __call__(self, t, out):
        seen = self.prev if self.prev is not None else out
        self.prev = out
        return self.ctl(t, seen)

    @property
    def held(self):
        return self.ctl.held

    @property
    def t_seen(self):
        return self.ctl.t_seen


def test_two_fmus_in_libcosim_reproduce_the_python_cosimulation(fmus, cart, tmp_path):
    lc = _libcosim()
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    ex = CosimExecution.from_osp_config_file(str(_structure_dir(fmus, tmp_path)))
    assert ex.num_slaves() == 2
    ci, ki = ex.slave_index_from_instance_name("cart"), ex.slave_index_from_instance_name("controller")
    vc = {v.name.decode(): v.reference for v in ex.slave_variables(ci)}
    vk = {v.name.decode(): v.reference for v in ex.slave_variables(ki)}
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    th, T, holding = [], [], []
    for k in range(8000):
        assert ex.step()
        th.append(obs.last_real_values(ci, [vc["th"]])[0])
        T.append(obs.last_real_values(ci, [vc["T"]])[0])      # the torque the cart was stepped with
        holding.append(obs.last_boolean_values(ki, [vk["holding"]])[0])
        if th[-1] <= HALF_PI:
            break
    th, T = np.array(th), np.array(T)
    t = np.round(np.arange(1, len(th) + 1) * DT, 12)

    # the same loop in Python on the same FMU binary (FMI 2.0 through fmpy), the controller
    # seeing the previous point's outputs: the same numbers
    ctl = cosim.LiftOffController(cart.T0, rate=2.0, t_on=cart.t_step, margin=0.1)
    same = cosim.run_fmu(cart, 0.016, _Delayed(ctl), dt=DT, t_end=8.0, version="2")
    assert len(same["series"]["th"]) - 1 == len(th)
    assert np.array_equal(same["series"]["T"][1:], T)
    # the communication points differ in the last bits (libcosim counts integer nanoseconds, the
    # Python loop adds dt), so the embedded solver's steps end at points 1e-16 s apart
    dth = np.max(np.abs(same["series"]["th"][1:] - th))
    print(f"libcosim two-FMU loop vs the Python loop with the same measurement timing: largest |dth| {dth:.1e} rad")
    assert dth < 1e-10

    # and `pysim cosim` (controller between measuring and stepping): one communication step apart
    ref = cosim.run_fmu(cart, 0.016, cosim.LiftOffController(cart.T0, rate=2.0, t_on=cart.t_step, margin=0.1),
                        dt=DT, t_end=8.0, version="2")
    t_seen = t[int(np.argmax(holding))]                  # the first step whose torque is held
    held = T[-1]
    print(f"libcosim two-FMU loop: held {held:.6f} N m from {t_seen:.3f} s, top at {t[-1]:.3f} s; "
          f"pysim cosim: held {ref['torque_held']:.6f} N m seen at {ref['t_liftoff_seen']:.3f} s, "
          f"top {ref['t_top']:.4f} s")
    assert ref["climbed"] and th[-1] <= HALF_PI
    assert t_seen - DT == pytest.approx(ref["t_liftoff_seen"], abs=1e-9)      # seen one step later
    assert held == pytest.approx(ref["torque_held"] + 2.0 * DT * 1.1, abs=1e-9)
    assert abs(t[-1] - ref["t_top"]) < 2 * DT
