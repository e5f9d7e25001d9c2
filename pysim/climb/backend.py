"""The backend contract: a toolchain that simulates one climb and returns a ``ClimbResult``.

Every analysis that needs simulations (thresholds, calibration, sweeps, the report, the benchmark)
takes a ``Backend``; the registry of all of them (CasADi/IDAS, Modelica/rumoca, the FMUs through
fmpy) is ``pysim.backends``.  This module only defines the contract and the CasADi/IDAS backend,
which is the reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol, runtime_checkable

from .inputs import TorqueInput
from .params import CartParams
from .result import ClimbResult

__all__ = ["Backend", "FunctionBackend", "CASADI"]


@runtime_checkable
class Backend(Protocol):
    """Simulates one climb of a cart at a step of height h (m) under a torque input."""

    name: str
    summary: str

    def simulate(self, params: CartParams, h: float, torque_input: TorqueInput, *,
                 t_max: float | None = None, stop_at_failure: bool = True, **options) -> ClimbResult:
        """Run from the preload equilibrium to a verdict (climbed / failed / undecided) or t_max (s)."""
        ...


@dataclass(frozen=True)
class FunctionBackend:
    """A backend made of a simulate function that is imported on first use (so that choosing a
    backend does not import every toolchain), with fixed keyword options."""

    name: str
    summary: str
    load: Callable[[], Callable[..., ClimbResult]]
    options: dict = field(default_factory=dict)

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
