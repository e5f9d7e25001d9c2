"""The one registry of climb backends.  The CLI, thresholds, sweeps, the report and the benchmark
all take their backends from here (by name on the command line, as ``Backend`` objects in Python).

    >>> from pysim import backends
    >>> backends.names()
    ['casadi', 'native', 'modelica', 'fmu-cs', 'fmu-me']

``DEFAULT`` (casadi, the reference) is the default of a single climb; ``THRESHOLD_DEFAULT``
(native, one compiled call per simulation) that of everything that needs many simulations:
threshold searches, the calibration of k_v, sweeps and the design studies.  The free-wheel model
has its own simulators (``free_simulator``, on FREE_BACKENDS); its threshold searches run on
FREE_THRESHOLD_DEFAULT (native) too.
"""

from __future__ import annotations

from .climb.backend import CASADI, Backend, FunctionBackend
from .core.errors import InputError

__all__ = ["Backend", "BACKENDS", "get", "names", "DEFAULT", "THRESHOLD_DEFAULT", "FREE_BACKENDS", "FREE_THRESHOLD_DEFAULT",
           "free_simulator"]


def _native():
    from .native.engine import simulate
    return simulate


def _modelica():
    from .modelica.backend import simulate
    return simulate


def _fmu_cs():
    from .fmi.cart import simulate_cs
    return simulate_cs


def _fmu_me():
    from .fmi.cart import simulate_me
    return simulate_me


BACKENDS: dict[str, Backend] = {b.name: b for b in (
    CASADI,
    FunctionBackend("native", "the whole hybrid simulation in one compiled call (the FMUs' C solver and model "
                              "code, events and failure proof in C)", _native),
    FunctionBackend("modelica", "the Modelica library WheelGround compiled and simulated by rumoca", _modelica),
    FunctionBackend("fmu-cs", "the FMI 3.0 FMU (built on first use) through fmpy, co-simulation stepped at 1 ms",
                    _fmu_cs),
    FunctionBackend("fmu-me", "the FMI 3.0 FMU through fmpy, model exchange with fmpy's CVODE", _fmu_me),
)}
DEFAULT = "casadi"               # one climb
THRESHOLD_DEFAULT = "native"     # threshold searches, calibration, sweeps, design studies


def names() -> list[str]:
    """The registered backend names, the default first."""
    return list(BACKENDS)


def get(backend: str | Backend) -> Backend:
    """A backend by name (a ``Backend`` object is returned as it is)."""
    if isinstance(backend, Backend):
        return backend
    try:
        return BACKENDS[backend]
    except (KeyError, TypeError):
        raise InputError(f"unknown backend {backend!r} ({', '.join(BACKENDS)})") from None


# The free-wheel model (corner slip, leaving the corner, approach, rear and non-powered wheels): the
# toolchains that return its ``freesim.FreeResult`` (the Modelica version is compared in the tests).
FREE_BACKENDS = ("casadi", "native", "fmu-cs", "fmu-me")
FREE_THRESHOLD_DEFAULT = "native"   # the free model's threshold searches (one compiled call per simulation)


def free_simulator(backend: str):
    """``simulate(params, h, torque_input, options, t_max=None)`` of the free-wheel model on a backend."""
    if backend == "casadi":
        from .climb.freesim import simulate_free
        return simulate_free
    if backend == "native":
        from .native.free import simulate_free_native
        return simulate_free_native
    if backend in ("fmu-cs", "fmu-me"):
        from .fmi.freecart import simulate_free_fmu

        def simulate(params, h, torque_input, options, t_max=None):
            return simulate_free_fmu(params, h, torque_input, options, interface=backend[-2:], t_max=t_max)
        return simulate
    raise InputError(f"the free-wheel model runs on {', '.join(FREE_BACKENDS)}, not {backend!r} "
                     "(its Modelica version, modelica/WheelGround/Vehicles/FreeWheelCart.mo, is checked by the tests)")
