"""The native free-wheel engine's per-class code (``pysim.fmi.freecart.class_functions``, compiled
into the native library only) against the all-mode functions the FMU and the model layer use
(``freecart_ode``, ``freecart_rules``): for every mode of every class, at random states and
parameters, the same right-hand side and switching functions up to rounding; and every mode a
switch leads to from a class's mode lies in a class again (the engine never leaves the specialised
code on the runs the rules allow)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from pysim.climb import free, freesim
from pysim.climb.params import WILHELM2007 as P
from pysim.fmi import freecart

REL = 1e-10                 # relative to the largest entry of the all-mode value (rounding only)


@pytest.fixture(scope="module")
def functions():
    e = freecart.symbolic()
    args = [e["x"], e["p"], e["mode"], e["u"]]
    ode = ca.Function("ode", args, [e["dx"]])
    rules = freecart.rules_function()
    return ode, rules, freecart.class_functions()


def _modes_of(k: int) -> list[int]:
    return [m for m in range(freecart.N_MODES) if freecart.class_of(m) == k]


def _params(rng) -> np.ndarray:
    opts = freesim.FreeOptions(mu=float(rng.uniform(0.3, 1.5)), ground_friction=float(rng.uniform(0.1, 1.0)),
                               rolling_resistance=float(rng.uniform(0.0, 0.05)))
    return np.array(freesim.free_vector(P, 0.016, opts), dtype=float)


def _state(rng) -> np.ndarray:
    x = np.zeros(len(freecart.STATES))
    x[0], x[1], x[2] = rng.uniform(-0.05, -0.01), rng.uniform(0.02, 0.04), rng.uniform(-2.5, -1.5)
    x[3:6] = rng.normal(0.0, 0.3, 3)
    x[10] = rng.uniform(0.0, 2e-3)
    return x


def test_every_class_has_modes_and_the_classes_share_none():
    classes = [freecart.class_of(m) for m in range(freecart.N_MODES)]
    n = len(freecart.mode_classes())
    assert sorted(set(classes) - {-1}) == list(range(n))
    # the corner's, floor's and axle's slip directions: 2 x 2 x 2 modes in the class slipping everywhere
    assert max(classes.count(k) for k in range(n)) == 8
    assert freecart.class_of(-1) == -1 and freecart.class_of(freecart.N_MODES) == -1


def test_the_class_code_equals_the_all_mode_code(functions):
    ode, rules, per_class = functions
    rng = np.random.default_rng(7)
    worst = 0.0
    for k, (ode_k, g_k) in enumerate(per_class):
        for m in _modes_of(k):
            for _ in range(3):
                x, p, T = _state(rng), _params(rng), float(rng.uniform(0.0, 5.0))
                ref = np.array(ode(x, p, m, T)).ravel()
                got = np.array(ode_k(x, p, m, T)).ravel()
                scale = max(1.0, np.abs(ref).max())
                worst = max(worst, np.abs(got - ref).max() / scale)
                assert np.allclose(got, ref, rtol=0, atol=REL * scale), (k, m)
                g_ref = np.array(rules(x, p, m, T)[0]).ravel()[:len(free.SWITCHES)]
                g_got = np.array(g_k(x, p, m, T)).ravel()
                assert np.allclose(g_got, g_ref, rtol=0, atol=REL * max(1.0, np.abs(g_ref).max())), (k, m)
    assert worst < REL


def test_every_switch_from_a_class_leads_into_a_class(functions):
    """Where a switch's function is > 0 (the switch is taken), the mode it leads to has a class."""
    _, rules, per_class = functions
    rng = np.random.default_rng(11)
    taken = 0
    for k in range(len(per_class)):
        for m in _modes_of(k):
            for _ in range(12):
                g, nxt = (np.array(v).ravel() for v in rules(_state(rng), _params(rng), m,
                                                              float(rng.uniform(0.0, 5.0)))[:2])
                for i in np.flatnonzero(g[:len(free.SWITCHES)] > 0):
                    taken += 1
                    assert freecart.class_of(int(nxt[i])) >= 0, (m, free.SWITCHES[i], int(nxt[i]))
    assert taken > 100
