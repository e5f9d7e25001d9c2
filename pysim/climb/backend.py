"""The backend contract: a toolchain that simulates one climb of either climbing model, the paper's
(``simulate``, a ``ClimbResult``) and, where the toolchain has it, the free-wheel model
(``simulate_free``, a ``freesim.FreeResult``); ``models`` names which.

Every analysis that needs simulations (thresholds, calibration, sweeps, the report, the benchmark)
takes a ``Backend``; the registry of all of them (CasADi/IDAS, Modelica/rumoca, the FMUs through
fmpy) is ``pysim.backends``.  This module only defines the contract and the CasADi/IDAS backend,
which is the reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol, runtime_checkable

from ..core.errors import InputError
from .inputs import TorqueInput
from .params import CartParams
from .result import ClimbResult

__all__ = ["Backend", "FunctionBackend", "CASADI", "MODELS"]

MODELS = ("paper", "free")      # the paper's model (pysim.climb.model) and the free-wheel model (pysim.climb.free)


@runtime_checkable
class Backend(Protocol):
    """Simulates one climb of a cart at a step of height h (m) under a torque input."""

    name: str
    summary: str

    def simulate(self, params: CartParams, h: float, torque_input: TorqueInput, *,
                 t_max: float | None = None, stop_at_failure: bool = True, **options) -> ClimbResult:
        """Run from the preload equilibrium to a verdict (climbed / failed / undecided) or t_max (s)."""
        ...

    @property
    def models(self) -> tuple[str, ...]:
        """The climbing models (of MODELS) this toolchain runs."""
        ...

    def simulate_free(self, params: CartParams, h: float, torque_input: TorqueInput, options, *,
                      t_max: float | None = None):
        """One run of the free-wheel model (``freesim.FreeOptions``) to a verdict or t_max (s)."""
        ...


@dataclass(frozen=True)
class FunctionBackend:
    """A backend made of a simulate function that is imported on first use (so that choosing a
    backend does not import every toolchain), with fixed keyword options."""

    name: str
    summary: str
    load: Callable[[], Callable[..., ClimbResult]]
    options: dict = field(default_factory=dict)
    load_free: Callable[[], Callable] | None = None      # the free-wheel model's simulate, if the toolchain has it

    @property
    def models(self) -> tuple[str, ...]:
        """The climbing models (of MODELS) this toolchain runs."""
        return MODELS if self.load_free is not None else MODELS[:1]

    def simulate_free(self, params: CartParams, h: float, torque_input: TorqueInput, options, *,
                      t_max: float | None = None):
        """Run the backend's free-wheel simulate function; see ``Backend.simulate_free``."""
        if self.load_free is None:
            raise InputError(f"the free-wheel model does not run on the {self.name} backend")
        return self.load_free()(params, h, torque_input, options, t_max=t_max)

    def simulate(self, params: CartParams, h: float, torque_input: TorqueInput, *,
                 t_max: float | None = None, stop_at_failure: bool = True, **options) -> ClimbResult:
        """Run the backend's simulate function; see ``Backend.simulate``."""
        fn = self.load()
        return fn(params, h, torque_input, t_max=t_max, stop_at_failure=stop_at_failure,
                  **{**self.options, **options})


def _casadi():
    from .simulate import simulate
    return simulate


CASADI = FunctionBackend("casadi", "the CasADi model integrated by IDAS (the reference)", _casadi)
