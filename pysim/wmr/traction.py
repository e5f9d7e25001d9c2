"""Traction laws: the frictional force of the ground on a wheel as a function of its sliding velocity
(Gracia & Tornero 2007, eqs. 38-39, 53, 63).

Every law maps the 2-D sliding velocity v (m/s, in the wheel frame: x lateral, y longitudinal) and
the normal load F_N (N) to the frictional force F = -F_N f(v) (N), opposing the sliding.
``v_ref`` (m/s) is the speed of the wheel centre over the ground, used only by the laws written
in slip ratio / slip angle (eq. 39).  Sign conventions follow ``wheels``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError

__all__ = ["Linear", "Viscous", "Coulomb", "Stribeck", "magic_formula", "slip_ratio", "slip_angle",
           "MagicFormula", "LAWS"]


def _check(**kw):
    for k, v in kw.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise InputError(f"traction law: {k} must be a finite number >= 0, got {v!r}")


def _unit(v: np.ndarray, eps: float) -> np.ndarray:
    """v / |v|, regularised within eps of zero (a smooth Coulomb law)."""
    return v / np.sqrt(v @ v + eps * eps)


@dataclass(frozen=True)
class Linear:
    """F = -F_N diag(c_x, c_y) v: friction linear in the sliding velocity (eq. 63), c in s/m."""
    c_x: float
    c_y: float

    def __post_init__(self):
        _check(c_x=self.c_x, c_y=self.c_y)

    def __call__(self, v, F_N, v_ref=0.0):
        return -F_N * np.array([self.c_x * v[0], self.c_y * v[1]])


@dataclass(frozen=True)
class Viscous:
    """Isotropic viscous friction F = -F_N c v (c in s/m)."""
    c: float

    def __post_init__(self):
        _check(c=self.c)

    def __call__(self, v, F_N, v_ref=0.0):
        return -F_N * self.c * np.asarray(v, dtype=float)


@dataclass(frozen=True)
class Coulomb:
    """F = -F_N mu v/|v| (dynamic friction), smoothed within v_eps (m/s) of zero sliding."""
    mu: float
    v_eps: float = 1e-4

    def __post_init__(self):
        _check(mu=self.mu, v_eps=self.v_eps)

    def __call__(self, v, F_N, v_ref=0.0):
        return -F_N * self.mu * _unit(np.asarray(v, dtype=float), self.v_eps)


@dataclass(frozen=True)
class Stribeck:
    """Coulomb + static friction decaying with the Stribeck speed v_s (m/s) + viscous c_v (s/m):
    mu(|v|) = mu_c + (mu_s - mu_c) exp(-(|v|/v_s)^2) + c_v |v|."""
    mu_c: float
    mu_s: float
    v_s: float
    c_v: float = 0.0
    v_eps: float = 1e-4

    def __post_init__(self):
        _check(mu_c=self.mu_c, mu_s=self.mu_s, v_s=self.v_s, c_v=self.c_v, v_eps=self.v_eps)
        if self.v_s <= 0:
            raise InputError("traction law: the Stribeck speed v_s must be > 0 m/s")

    def mu(self, speed: float) -> float:
        return self.mu_c + (self.mu_s - self.mu_c) * math.exp(-(speed / self.v_s) ** 2) + self.c_v * speed

    def __call__(self, v, F_N, v_ref=0.0):
        v = np.asarray(v, dtype=float)
        return -F_N * self.mu(float(np.hypot(*v))) * _unit(v, self.v_eps)


def magic_formula(x, B: float, C: float, D: float, E: float, lib=math):
    """The magic-formula-type curve D sin(C atan(B x - E (B x - atan(B x)))): linear for small x
    (slope B C D, the slip stiffness), saturating at D.  ``lib`` = math or casadi (symbolic x)."""
    return D * lib.sin(C * lib.atan(B * x - E * (B * x - lib.atan(B * x))))


def slip_ratio(v_slip_y: float, rim_speed: float, v_wheel: float) -> float:
    """Longitudinal slip ratio of eq. (39): v_slip / max(|phi' r|, |v_wheel|) (0 when both are 0)."""
    den = max(abs(rim_speed), abs(v_wheel))
    return 0.0 if den == 0 else v_slip_y / den


def slip_angle(v_slip_x: float, v_wheel: float) -> float:
    """Slip angle of eq. (39): atan(v_slip / v_wheel), rad (+-pi/2 for a wheel sliding sideways at rest)."""
    if v_wheel == 0:
        return math.copysign(0.5 * math.pi, v_slip_x) if v_slip_x else 0.0
    return math.atan(v_slip_x / abs(v_wheel))


@dataclass(frozen=True)
class MagicFormula:
    """Combined-slip-free magic-formula law: longitudinal mu_y(s) and lateral mu_x(alpha_s), with
    s and alpha_s from eq. (39) and v_ref the wheel centre's speed; each component opposes its
    sliding."""
    B: float = 10.0
    C: float = 1.9
    D: float = 0.9
    E: float = 0.97
    v_min: float = 0.05        # m/s: below this reference speed the ratios use v_min

    def __post_init__(self):
        _check(B=self.B, C=self.C, D=self.D, v_min=self.v_min)

    def __call__(self, v, F_N, v_ref=0.0):
        v = np.asarray(v, dtype=float)
        ref = max(abs(v_ref), self.v_min)
        s = slip_ratio(v[1], ref + v[1], ref)
        a = slip_angle(v[0], ref)
        return -F_N * np.array([magic_formula(a, self.B, self.C, self.D, self.E),
                                magic_formula(s, self.B, self.C, self.D, self.E)])


LAWS = {"linear": Linear, "viscous": Viscous, "coulomb": Coulomb, "stribeck": Stribeck, "magic": MagicFormula}
