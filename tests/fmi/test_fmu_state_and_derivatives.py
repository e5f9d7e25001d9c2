"""FMU state (get/set/serialise, bit-for-bit continuation, a new instance from the bytes) and the
directional/adjoint derivatives (against central finite differences at random states; the declared
ModelStructure against the numerical sparsity)."""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

import fmpy  # noqa: E402  (pinned)

from pysim.fmi import build as fmubuild, models as fmumodels   # noqa: E402

VERSIONS = ("3", "2")


@pytest.fixture(scope="module")
def fmus():
    return fmumodels.build_all(only_if_changed=True)["fmus"]


class Instance:
    """One FMI 3.0 or 2.0 instance (CS or ME) of a project FMU on fmpy's low-level API."""

    def __init__(self, path: str, version: str, kind: str = "cs", values: dict | None = None, rtol: float = 1e-8):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Model, FMU2Slave
        from fmpy.fmi3 import FMU3Model, FMU3Slave
        md = read_model_description(path)
        self.md, self.version, self.kind = md, version, kind
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.vars = {v.name: v for v in md.modelVariables}
        iface = md.coSimulation if kind == "cs" else md.modelExchange
        cls = {("3", "cs"): FMU3Slave, ("3", "me"): FMU3Model, ("2", "cs"): FMU2Slave, ("2", "me"): FMU2Model}
        self.fmu = cls[(version, kind)](guid=md.guid, unzipDirectory=extract(path),
                                        modelIdentifier=iface.modelIdentifier, instanceName="t")
        self.fmu.instantiate()
        if version == "3":
            self.fmu.enterInitializationMode(tolerance=rtol, startTime=0.0)
        else:
            self.fmu.setupExperiment(tolerance=rtol, startTime=0.0)
            self.fmu.enterInitializationMode()
        if values:
            self.set(values)
        self.fmu.exitInitializationMode()
        if kind == "me" and version == "3":
            self.fmu.updateDiscreteStates()
            self.fmu.enterContinuousTimeMode()
        elif kind == "me":
            self.fmu.newDiscreteStates()
            self.fmu.enterContinuousTimeMode()
        self.t = 0.0

    def set(self, values: dict):
        (self.fmu.setFloat64 if self.version == "3" else self.fmu.setReal)([self.vr[k] for k in values],
                                                                          [float(v) for v in values.values()])

    def get(self, names) -> np.ndarray:
        return np.array((self.fmu.getFloat64 if self.version == "3" else self.fmu.getReal)([self.vr[n] for n in names]))

    def step(self, dt: float):
        self.fmu.doStep(self.t, dt)
        self.t = round(self.t + dt, 12)

    # FMU state, in either version
    def get_state(self):
        return self.fmu.getFMUState() if self.version == "3" else self.fmu.getFMUstate()

    def set_state(self, s):
        (self.fmu.setFMUState if self.version == "3" else self.fmu.setFMUstate)(s)

    def free_state(self, s):
        (self.fmu.freeFMUState if self.version == "3" else self.fmu.freeFMUstate)(s)

    def serialize(self, s) -> bytes:
        return self.fmu.serializeFMUState(s) if self.version == "3" else self.fmu.serializeFMUstate(s)

    def deserialize(self, b: bytes):
        return self.fmu.deserializeFMUState(b) if self.version == "3" else self.fmu.deSerializeFMUstate(b)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


CART_OUT = ["th", "c", "th_dot", "c_dot", "al", "d", "F_ground", "F_N", "F_T", "H", "x_F", "y_F"]
FORK_OUT = ["X", "Y", "theta", "vx", "vy", "omega", "phi1_dot", "phi2_dot", "beta3", "F_N1", "F_N2", "F_N3"]


def _run(inst, n, dt, inputs, names):
    rows = []
    for k in range(n):
        inst.set(inputs(inst.t))
        inst.step(dt)
        rows.append(inst.get(names))
    return np.array(rows)


CASES = {
    # the 16 mm climb: saved at 3.05 s, 33 ms before the tyre leaves the ground, so the
    # continuation crosses the contact switch (event location, step-size history)
    "cart": (lambda fmus, v: fmus[f"fmi{v}"], CART_OUT, lambda t: {"T": 3.92 if t >= 3.0 - 1e-12 else 0.73}, 3.05, 400),
    "forklift": (lambda fmus, v: fmus[f"forklift_fmi{v}"], FORK_OUT,
                 lambda t: {"tau1": -60.0, "tau2": -45.0, "beta_cmd": 0.3 if t > 0.5 else 0.0}, 1.0, 400),
}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", sorted(CASES))
def test_fmu_state_restores_the_continuation_bit_for_bit(fmus, version, model):
    path_of, names, inputs, t_save, n = CASES[model]
    dt = 1e-3
    a = Instance(path_of(fmus, version), version)
    _run(a, int(round(t_save / dt)), dt, inputs, names)
    saved_t = a.t
    state = a.get_state()
    blob = a.serialize(state)
    first = _run(a, n, dt, inputs, names)
    a.set_state(state)
    a.t = saved_t
    again = _run(a, n, dt, inputs, names)
    assert np.array_equal(first, again)                  # bit for bit, not approximately
    if model == "cart":                                  # the continuation did cross the lift-off
        assert first[0, names.index("d")] > 0 > first[-1, names.index("d")]
    a.free_state(state)
    a.close()
    # a new instance (default start, somewhere else in time) takes the serialized state
    b = Instance(path_of(fmus, version), version)
    _run(b, 10, dt, inputs, names)
    b.set_state(b.deserialize(blob))
    b.t = saved_t
    assert np.array_equal(_run(b, n, dt, inputs, names), first)
    b.close()


def test_a_serialized_state_of_another_fmu_is_refused(fmus):
    cart = Instance(fmus["fmi3"], "3")
    blob = cart.serialize(cart.get_state())
    fork = Instance(fmus["forklift_fmi3"], "3")
    with pytest.raises(Exception):
        fork.deserialize(blob)
    with pytest.raises(Exception):
        cart.deserialize(blob[:-1])
    cart.close()
    fork.close()


# ---------------------------------------------------------------------------------------------
# directional and adjoint derivatives
# ---------------------------------------------------------------------------------------------
def _random_cart_states(rng, n):
    """States in the climb's region: the tyre pressed on the corner (F_N > 0), in and out of
    ground contact."""
    out = []
    while len(out) < n:
        x = [rng.uniform(1.6, 2.3), rng.uniform(5e-5, 6e-4), rng.uniform(-4.0, 0.5), rng.uniform(-0.02, 0.02)]
        out.append(x)
    return out


def _random_forklift_states(rng, n):
    return [[rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3), rng.uniform(-0.3, 0.3), rng.uniform(0.2, 2.0),
             rng.uniform(-0.5, 0.5), rng.uniform(-8, -1), rng.uniform(-8, -1), rng.uniform(-5, 5), rng.uniform(-5, 5),
             rng.uniform(-0.5, 0.5), rng.uniform(-1, 1), rng.uniform(-1, 1)] for _ in range(n)]


def _unknowns_knowns(inst):
    md = inst.md
    states = [d.variable.derivative.name for d in md.derivatives]
    derivs = [d.variable.name for d in md.derivatives]
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Float64", "Real")
               and v.name not in states]
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    return states, derivs, outputs, inputs


def _values(inst, derivs, outputs):
    return np.concatenate([inst.get(derivs), inst.get(outputs)])


def _set_x(inst, x):
    x = np.ascontiguousarray(x, dtype=float)
    inst.fmu.setContinuousStates(x.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(x))


def _jacobians(inst, x, u, states, derivs, outputs, inputs):
    """The FMU's Jacobian column by column (directional derivatives with unit seeds), its
    transpose from the adjoint (FMI 3.0), and central differences."""
    vr = inst.vr
    unk = [vr[n] for n in derivs + outputs]
    kn = [vr[n] for n in states + inputs]
    nom = [float(inst.vars[n].nominal or 1.0) for n in states] + [1.0] * len(inputs)
    _set_x(inst, x)
    inst.set(dict(zip(inputs, u)))
    J = np.zeros((len(unk), len(kn)))
    for j in range(len(kn)):
        seed = [0.0] * len(kn)
        seed[j] = 1.0
        J[:, j] = inst.fmu.getDirectionalDerivative(unk, kn, seed)
    JT = None
    if inst.version == "3":
        JT = np.zeros((len(kn), len(unk)))
        for i in range(len(unk)):
            seed = [0.0] * len(unk)
            seed[i] = 1.0
            JT[:, i] = inst.fmu.getAdjointDerivative(unk, kn, seed, nSensitivity=len(kn))
    F = np.zeros_like(J)
    _set_x(inst, x)
    inst.set(dict(zip(inputs, u)))
    fmag = np.abs(_values(inst, derivs, outputs))
    steps = np.array([1e-4 * n for n in nom])
    for j in range(len(kn)):         # fourth-order central differences (error ~ h^4 and eps |f| / h)
        h = 1e-4 * nom[j]
        vals = {}
        for k in (2, 1, -1, -2):
            xx, uu = np.array(x, float), np.array(u, float)
            if j < len(states):
                xx[j] += k * h
            else:
                uu[j - len(states)] += k * h
            _set_x(inst, xx)
            inst.set(dict(zip(inputs, uu)))
            vals[k] = _values(inst, derivs, outputs)
        F[:, j] = (-vals[2] + 8 * vals[1] - 8 * vals[-1] + vals[-2]) / (12 * h)
    _set_x(inst, x)
    inst.set(dict(zip(inputs, u)))
    # what the differences cannot resolve: rounding of the function values over the step
    noise = 1e3 * np.finfo(float).eps * np.outer(np.maximum(fmag, 1e-300), 1.0 / steps)
    return J, JT, F, noise


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", ["cart", "forklift"])
def test_directional_derivatives_match_finite_differences(fmus, version, model):
    rng = np.random.default_rng(14)
    path = fmus[f"fmi{version}"] if model == "cart" else fmus[f"forklift_fmi{version}"]
    inst = Instance(path, version, kind="me")
    states, derivs, outputs, inputs = _unknowns_knowns(inst)
    xs = _random_cart_states(rng, 6) if model == "cart" else _random_forklift_states(rng, 6)
    worst = 0.0
    for x in xs:
        u = [rng.uniform(0.5, 5.0)] if model == "cart" else [rng.uniform(-80, 80), rng.uniform(-80, 80),
                                                            rng.uniform(-0.5, 0.5)]
        J, JT, F, noise = _jacobians(inst, x, u, states, derivs, outputs, inputs)
        assert np.all(np.isfinite(J)), (x, u)
        # within 1e-6 of each entry, plus what the differences cannot resolve
        excess = np.abs(J - F) / (1e-6 * np.abs(F) + noise)
        assert np.max(excess) <= 1.0, (model, x, u, np.unravel_index(np.argmax(excess), excess.shape))
        big = np.abs(F) > 1e3 * noise
        worst = max(worst, float(np.max(np.abs(J - F)[big] / np.abs(F)[big])))
        if JT is not None:                              # the adjoint is the same matrix, transposed
            assert np.allclose(JT.T, J, rtol=1e-14, atol=0.0)
    print(f"{model} FMI {version}: largest relative difference directional derivative vs 4th-order central FD "
          f"(entries well above the FD's rounding) {worst:.2e}")
    inst.close()


@pytest.mark.parametrize("model", ["cart", "forklift"])
def test_declared_dependencies_are_the_numerical_sparsity(fmus, model):
    """Every (unknown, known) pair the ModelStructure leaves out has a zero derivative at random
    states, and every declared pair is nonzero at some of them."""
    rng = np.random.default_rng(7)
    path = fmus["fmi3"] if model == "cart" else fmus["forklift_fmi3"]
    inst = Instance(path, "3", kind="me")
    states, derivs, outputs, inputs = _unknowns_knowns(inst)
    md = inst.md
    declared = {}
    for u in list(md.outputs) + list(md.derivatives):
        if u.variable.name in derivs + outputs:
            declared[u.variable.name] = {d.name for d in (u.dependencies or [])}
    seen = np.zeros((len(derivs) + len(outputs), len(states) + len(inputs)), bool)
    xs = _random_cart_states(rng, 8) if model == "cart" else _random_forklift_states(rng, 8)
    for x in xs:
        u = [rng.uniform(0.5, 5.0)] if model == "cart" else list(rng.uniform(-60, 60, 2)) + [rng.uniform(-0.5, 0.5)]
        J, _, _, _ = _jacobians(inst, x, u, states, derivs, outputs, inputs)
        seen |= J != 0
    knowns = states + inputs
    steps = {"mu_c_valid"}      # piecewise constant: zero derivative, a jump at F_N = 0 (checked below)
    for i, name in enumerate(derivs + outputs):
        numerical = {knowns[j] for j in range(len(knowns)) if seen[i, j]}
        assert numerical == (set() if name in steps else declared[name]), name
    if model == "cart":                                 # the flag's jump: across F_N = k_c c + k_d c' = 0
        assert declared["mu_c_valid"] == declared["F_N"] == {"c", "c_dot"}
    if model == "forklift":                             # no direct feedthrough at all
        assert not any(set(inputs) & declared[o] for o in outputs)
    else:                                               # the cart's feedthrough: only F_T, mu_c and H
        assert {o for o in outputs if "T" in declared[o]} == {"F_T", "mu_c", "H"}
    inst.close()


def test_dependency_kinds_follow_the_expressions(fmus):
    md = fmpy.read_model_description(fmus["fmi3"])
    kinds = {u.variable.name: dict(zip([d.name for d in (u.dependencies or [])], u.dependenciesKind or []))
             for u in md.outputs + md.derivatives}
    assert kinds["F_N"] == {"c": "fixed", "c_dot": "tunable"}        # F_N = k_c c + k_d c'  (k_d tunable)
    assert kinds["der(th)"] == {"th_dot": "constant"}
    assert kinds["th"] == {"th": "constant"}
    assert kinds["contact"] == {}                                    # changes only at events
    assert set(kinds["der(c_dot)"].values()) == {"dependent"}


def test_nominals_reach_the_importer(fmus):
    for version in VERSIONS:
        inst = Instance(fmus[f"fmi{version}"], version, kind="me")
        nominals = (ctypes.c_double * 4)()
        inst.fmu.getNominalsOfContinuousStates(nominals, 4)
        assert list(nominals) == [1.0, 1e-3, 1.0, 1e-2]
        inst.close()


def test_mu_c_is_zero_and_flagged_without_corner_load(fmus):
    """No output is ever NaN: with the tyre not pressed on the corner (c < 0, F_N < 0) mu_c is 0 and
    mu_c_valid 0; pressed, mu_c is F_T / F_N and mu_c_valid 1."""
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave
    md = read_model_description(fmus["fmi3"])
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unz = extract(fmus["fmi3"])
    for c_start, loaded in ((-1e-4, False), (1e-4, True)):
        f = FMU3Slave(guid=md.guid, unzipDirectory=unz, modelIdentifier=md.coSimulation.modelIdentifier)
        f.instantiate()
        f.enterInitializationMode()
        f.setBoolean([vr["equilibrium_start"]], [False])
        f.setFloat64([vr["c_start"]], [c_start])
        f.exitInitializationMode()
        F_N, F_T, mu, valid = f.getFloat64([vr["F_N"], vr["F_T"], vr["mu_c"], vr["mu_c_valid"]])
        if loaded:
            assert F_N > 0 and valid == 1.0 and mu == F_T / F_N
        else:
            assert F_N < 0 and valid == 0.0 and mu == 0.0
        f.terminate()
        f.freeInstance()


def test_nominals_make_model_exchange_accurate_at_a_loose_tolerance(cart, fmus):
    """fmpy's CVODE scales its absolute tolerance by the nominals: at rtol 1e-4 (a common default)
    the top now comes within 1.5 ms of IDAS's (5.9 ms early with all nominals 1)."""
    from pysim.climb import inputs, simulate as S
    from pysim.fmi import climbfmu
    tin = inputs.step(3.92, cart.T0, cart.t_step)
    ref = S.simulate(cart, 0.016, tin)
    res = climbfmu.simulate_me(cart, 0.016, tin, rtol=1e-4)
    sel = (res.t >= 3.0) & (res.t <= min(res.t_top, ref.t_top))
    dth = float(np.max(np.abs(res.x[0, sel] - np.interp(res.t[sel], ref.t, ref.x[0]))))
    print(f"ME at rtol 1e-4: top {1e3 * (res.t_top - ref.t_top):+.2f} ms vs IDAS, largest |dth| {dth:.2e} rad")
    assert res.verdict == "climbed" and abs(res.t_top - ref.t_top) < 1.5e-3
    assert dth < 5e-3


def test_initial_unknowns_declare_what_they_are_computed_from(fmus):
    md = fmpy.read_model_description(fmus["forklift_fmi3"])
    init = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.initialUnknowns}
    assert init["X"] == {"X0"} and init["theta"] == {"theta0"} and init["vy"] == set()
    assert "tau1" in init["der(phi1_dot)"] and "M" in init["F_N1"]
    md = fmpy.read_model_description(fmus["fmi3"])
    init = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.initialUnknowns}
    assert {"T", "m", "h", "k_c", "equilibrium_start"} <= init["th"]
    assert not {"k_d", "k_dv"} & init["th"]               # the static equilibrium has no damping in it


@pytest.mark.parametrize("key", ["fmi3", "forklift_fmi3"])
def test_casadi_imports_the_fmi3_fmus(fmus, key, tmp_path):
    """CasADi's FMI 3.0 import (DaeBuilder; it needs dependencies on every unknown and refused the
    FMUs before) evaluates the FMU's right-hand side and, through the directional derivatives,
    its Jacobian: both equal the CasADi expressions the FMU was generated from."""
    import casadi as ca
    from fmpy import extract
    from pysim.fmi import cart as fmucart, forklift as fmuforklift
    folder = extract(fmus[key], unzipdir=str(tmp_path / "unz"))
    dae = ca.DaeBuilder("m", str(folder))
    md = fmpy.read_model_description(fmus[key])
    assert dae.x() == [d.variable.derivative.name for d in md.derivatives]
    assert dae.u() == [v.name for v in md.modelVariables if v.causality == "input"]
    f = dae.create("f", ["x", "u"], ["ode"])
    spec = fmucart.SPEC if key == "fmi3" else fmuforklift.SPEC
    sym = spec.symbolic()
    mode = sym["mode"] if sym["mode"] is not None else ca.SX.sym("unused")
    ref = ca.Function("ref", [sym["x"], sym["u"], sym["p"], mode],
                      [sym["dx"], ca.jacobian(sym["dx"], ca.vertcat(sym["x"], sym["u"]))])
    xs, us = ca.MX.sym("x", dae.nx()), ca.MX.sym("u", dae.nu())
    jac = ca.Function("fmu_jacobian", [xs, us], [ca.jacobian(f(xs, us), ca.vertcat(xs, us))])
    rng = np.random.default_rng(3)
    for _ in range(3):
        if key == "fmi3":   # in contact (the FMU's mode after its equilibrium start)
            x, u, m = _random_cart_states(rng, 1)[0], [rng.uniform(0.5, 5)], 1.0
        else:
            x, u, m = _random_forklift_states(rng, 1)[0], [-50.0, -40.0, 0.2], 0.0
        dx_ref, J_ref = ref(x, u, spec.p_default(), m)
        assert np.allclose(np.array(f(x, u)).ravel(), np.array(dx_ref).ravel(), rtol=1e-13, atol=0)
        assert np.allclose(np.array(jac(x, u)), np.array(J_ref), rtol=1e-12, atol=1e-12)
