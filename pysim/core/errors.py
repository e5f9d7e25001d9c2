"""Exception types shared by the package.

`InputError` is what the CLI turns into a one-line message and exit status 2: anything the user
can fix (a parameter out of range, a malformed file, an impossible geometry).  `SimulationError`
means the numerics did not deliver (an integrator or Newton failure): it is reported, never turned
into a verdict.
"""

__all__ = ["InputError", "SimulationError"]


class InputError(ValueError):
    """Bad user input: a clear, single-line message naming the problem."""


class SimulationError(RuntimeError):
    """The simulation or a nonlinear solve failed to converge."""
