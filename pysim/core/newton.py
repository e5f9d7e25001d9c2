"""Damped Newton iteration for the small static problems of the models (equilibria)."""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["damped_newton"]


def damped_newton(residual_jacobian: Callable, q0, admissible: Callable, *, iterations: int = 60,
                  tol: float = 1e-14) -> tuple[np.ndarray, bool]:
    """Solve residual(q) = 0 from q0 by Newton steps halved (down to 1e-6) until the candidate is
    admissible (keeps the iteration on the physical branch).  ``residual_jacobian(q)`` returns
    (residual, Jacobian).  Returns (q, converged): converged once a step is below ``tol``."""
    q = np.array(q0, dtype=float)
    for _ in range(iterations):
        res, J = residual_jacobian(q)
        try:
            dq = np.linalg.solve(np.array(J, dtype=float), -np.array(res, dtype=float).ravel())
        except np.linalg.LinAlgError:
            return q, False
        step = 1.0
        while step > 1e-6:
            cand = q + step * dq
            if admissible(cand):
                break
            step *= 0.5
        q = cand
        if np.max(np.abs(step * dq)) < tol:
            return q, True
    return q, False
