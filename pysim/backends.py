"""The one registry of climb backends.  The CLI, thresholds, sweeps, the report and the benchmark
all take their backends from here (by name on the command line, as ``Backend`` objects in Python).

    >>> from pysim import backends
    >>> backends.names()
    ['casadi', 'native', 'modelica', 'fmu-cs', 'fmu-me']

``DEFAULT`` (casadi, the reference) is the default of a single climb; ``THRESHOLD_DEFAULT``
(native, one compiled call per simulation) that of everything that needs many simulations:
threshold searches, the calibration of k_v, sweeps and the design studies.  Each entry runs the
paper's model and, where its toolchain has it (``Backend.models``: FREE_BACKENDS), the free-wheel
model; ``simulate(model, params, h, torque_input, backend)`` is the one entry for both, and the free
model's threshold searches run on FREE_THRESHOLD_DEFAULT (native) too.
"""

from __future__ import annotations

from dataclasses import replace

from .climb.backend import CASADI, Backend, FunctionBackend
from .core.errors import InputError

__all__ = ["Backend", "BACKENDS", "get", "names", "DEFAULT", "THRESHOLD_DEFAULT", "FREE_BACKENDS", "FREE_THRESHOLD_DEFAULT",
           "free_simulator", "simulate", "with_drive", "DRIVE_BACKENDS"]


def _native():
    from .native.engine import simulate
    return simulate


def _modelica():
    from .modelica.backend import simulate
    return simulate


def _fmu_cs():
    from .fmi.climbfmu import simulate_cs
    return simulate_cs


def _fmu_me():
    from .fmi.climbfmu import simulate_me
    return simulate_me


def _casadi_free():
    from .climb.freesim import simulate_free
    return simulate_free


def _native_free():
    from .native.free import simulate_free_native
    return simulate_free_native


def _fmu_free(interface: str):
    def load():
        from .fmi.freecart import simulate_free_fmu

        def simulate(params, h, torque_input, options, t_max=None):
            return simulate_free_fmu(params, h, torque_input, options, interface=interface, t_max=t_max)
        return simulate
    return load


BACKENDS: dict[str, Backend] = {b.name: b for b in (
    replace(CASADI, load_free=_casadi_free),
    FunctionBackend("native", "the whole hybrid simulation in one compiled call (the FMUs' C solver and model "
                              "code, events and failure proof in C)", _native, load_free=_native_free),
    FunctionBackend("modelica", "the Modelica library WheelGround compiled and simulated by rumoca", _modelica),
    FunctionBackend("fmu-cs", "the FMI 3.0 FMU (built on first use) through fmpy, co-simulation stepped at 1 ms",
                    _fmu_cs, load_free=_fmu_free("cs")),
    FunctionBackend("fmu-me", "the FMI 3.0 FMU through fmpy, model exchange with fmpy's CVODE", _fmu_me,
                    load_free=_fmu_free("me")),
)}
DEFAULT = "casadi"               # one climb
THRESHOLD_DEFAULT = "native"     # threshold searches, calibration, sweeps, design studies


def names() -> list[str]:
    """The registered backend names, the default first."""
    return list(BACKENDS)


# the backends that run the paper's model with a real drive (the FMU backends on StepClimbingCartDriven,
# modelica on the library's driven carts)
DRIVE_BACKENDS = ("casadi", "native", "fmu-cs", "fmu-me", "modelica")


def with_drive(drive, backend: str | Backend = "casadi") -> Backend:
    """The backend that simulates the paper's model with a real drive (``pysim.climb.drive.Drive``):
    CasADi/IDAS, ``native`` (the same drive equations generated into C, ``pysim.fmi.drivecart``), the
    FMU backends ``fmu-cs`` / ``fmu-me`` (the driven cart FMU built from that C code) or ``modelica``
    (the library's driven carts, the motor's values as modifiers, step commands); a backend without
    the drive is refused.  Its name says the motor combination; it pickles, so studies send it to
    their worker processes."""
    base = get(get(backend).name.partition("+")[0])      # a driven backend: its toolchain, with this drive
    if base.name not in DRIVE_BACKENDS:
        raise InputError(f"a motor (--motor) runs on the {', '.join(DRIVE_BACKENDS)} backends, not {base.name}: "
                         f"{base.name} has the ideal torque source only")
    import hashlib
    m = drive.motor
    values = hashlib.sha256(repr(m.vector()).encode()).hexdigest()[:8]     # every value (a sweep's resume key)
    name = (f"{base.name}+{m.name}(N={m.N:g},V_s={m.V_s:g},I_max={m.I_max:g},{drive.input}"
            f"{'' if drive.inductive else ',L neglected'},{values})")
    return replace(base, name=name, summary=f"{base.summary}, driven by {m.name}", options={"drive": drive})


def get(backend: str | Backend) -> Backend:
    """A backend by name (a ``Backend`` object is returned as it is)."""
    if isinstance(backend, Backend):
        return backend
    try:
        return BACKENDS[backend]
    except (KeyError, TypeError):
        raise InputError(f"unknown backend {backend!r} ({', '.join(BACKENDS)})") from None


# The free-wheel model (corner slip, leaving the corner, approach, rear and non-powered wheels): the
# toolchains whose entry has it (``models``; its Modelica version is compared in the tests).
FREE_BACKENDS = tuple(n for n, b in BACKENDS.items() if "free" in b.models)
FREE_THRESHOLD_DEFAULT = "native"   # the free model's threshold searches (one compiled call per simulation)


def free_simulator(backend: str):
    """``simulate(params, h, torque_input, options, t_max=None)`` of the free-wheel model on a backend."""
    b = get(backend)
    if "free" not in b.models:
        raise InputError(f"the free-wheel model runs on {', '.join(FREE_BACKENDS)}, not {backend!r} "
                         "(its Modelica version, modelica/WheelGround/Vehicles/FreeWheelCart.mo, is checked by the tests)")
    return b.load_free()


def simulate(model: str, params, h: float, torque_input, backend: str | Backend = DEFAULT, *, options=None,
             t_max: float | None = None):
    """One climb of either model (``"paper"`` or ``"free"``, climb.backend.MODELS) on a backend: the one
    entry with the same shape for both (``options``: the free model's ``freesim.FreeOptions``)."""
    b = get(backend)
    if model not in b.models:
        raise InputError(f"the {model} model does not run on the {b.name} backend (it runs {', '.join(b.models)})")
    if model == "free":
        from .climb.freesim import FreeOptions
        return b.simulate_free(params, h, torque_input, options or FreeOptions(), t_max=t_max)
    if options is not None:
        raise InputError("options belong to the free-wheel model")
    return b.simulate(params, h, torque_input, t_max=t_max)
