"""Wheel models: the two-row slip-velocity equations of Gracia & Tornero (2007), eqs. (1)-(3).

For wheel i, with the body velocity p' = (v_x, v_y, omega) in the robot frame and the wheel's own
velocities q'_w,

    v_slip,i = A_p,i p' + A_w,i q'_w,i        (2 rows: lateral x, longitudinal y of frame E_i)

Each row is the velocity of the wheel's material point at the ground, resolved in E_i: the body
moves the steering axis at P_i = l (cos alpha, sin alpha); a castor's contact point trails at d
along the steering link (P_i + d y_S); the wheel spin adds r phi' along the wheel plane, a
Swedish wheel's roller spin adds r_r phi_r' across the roller.  The rows below come from that
vector sum (derived here, checked against the paper's printed matrices in the tests).

Velocities per wheel type (the steering angle of a centred orientable wheel is configuration, not
a velocity: it does not enter the equations):

    fixed, orientable : phi                 castor : beta_dot, phi        swedish : phi, phi_r
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

__all__ = ["WHEEL_TYPES", "VELOCITIES", "VELOCITY_UNITS", "Wheel"]

WHEEL_TYPES = ("fixed", "orientable", "castor", "swedish")
VELOCITIES = {"fixed": ("phi",), "orientable": ("phi",), "castor": ("beta_dot", "phi"),
              "swedish": ("phi", "phi_r")}
VELOCITY_UNITS = {"phi": "rad/s", "beta_dot": "rad/s", "phi_r": "rad/s"}


@dataclass(frozen=True)
class Wheel:
    """One wheel with the parameters of the paper's Fig. 1 (SI units, angles in radians).

    l, alpha : polar position of the steering axis (fixed/orientable/Swedish: of the wheel centre)
    beta     : angle from x_R to the steering link's x axis (the wheel axle for d = delta = 0)
    d, delta : castor offset along the steering link, and the angle of the wheel axle to it
    gamma    : Swedish wheel: angle of the roller axle to the wheel axle's normal (90 deg: omni wheel)
    r, r_roller : wheel radius, roller radius
    """
    name: str
    type: str
    l: float
    alpha: float
    beta: float
    r: float
    d: float = 0.0
    delta: float = 0.0
    gamma: float = 0.0
    r_roller: float = 0.0
    actuated: tuple = ()
    sensed: tuple = ()
    extra: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def velocities(self) -> tuple[str, ...]:
        return VELOCITIES[self.type]

    @property
    def steerable(self) -> bool:
        """The steering angle is a configuration variable (orientable) or a state (castor)."""
        return self.type in ("orientable", "castor")

    def with_beta(self, beta: float) -> "Wheel":
        return replace(self, beta=float(beta))

    @property
    def frame_angle(self) -> float:
        """Angle of the slip-velocity frame E (or L) against x_R."""
        return self.beta + (self.gamma if self.type == "swedish" else self.delta)

    @property
    def axis_position(self) -> np.ndarray:
        return self.l * np.array([math.cos(self.alpha), math.sin(self.alpha)])

    @property
    def contact_position(self) -> np.ndarray:
        """Contact point in the robot frame (a castor's trails the steering axis by d)."""
        p = self.axis_position
        if self.type == "castor":
            p = p + self.d * np.array([-math.sin(self.beta), math.cos(self.beta)])
        return p

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """(A_p, A_w): 2x3 and 2x len(velocities), eqs. (1)-(3)."""
        Ap, Aw = self.rows(self.beta, self.r, math)
        return np.array(Ap, dtype=float), np.array(Aw, dtype=float)

    def rows(self, beta, r, lib=math):
        """The rows of (A_p, A_w) as nested lists for a steering angle and a rolling radius that may
        be symbolic (``lib`` = math or casadi): the one place the wheel equations are written."""
        l, a = self.l, self.alpha
        cos, sin = lib.cos, lib.sin
        if self.type == "swedish":
            t, g = beta + self.gamma, self.gamma
            Ap = [[cos(t), sin(t), l * sin(t - a)],
                  [-sin(t), cos(t), l * cos(t - a)]]
            Aw = [[r * math.sin(g), 0.0],
                  [r * math.cos(g), self.r_roller]]
            return Ap, Aw
        d, dl = (self.d, self.delta) if self.type == "castor" else (0.0, 0.0)
        t = beta + dl
        Ap = [[cos(t), sin(t), l * sin(t - a) - d * math.cos(dl)],
              [-sin(t), cos(t), l * cos(t - a) + d * math.sin(dl)]]
        if self.type == "castor":
            Aw = [[-d * math.cos(dl), 0.0],
                  [d * math.sin(dl), r]]
        else:
            Aw = [[0.0], [r]]
        return Ap, Aw

    def three_row_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """The wheel equation with the third, angular row of Muir & Neuman (eq. 16):
        omega_R = omega_E - beta_dot, written as 0 = omega_R - omega_E + beta_dot with the wheel
        frame's angular velocity omega_E as one more (neither sensed nor actuated) velocity.
        Returns (A_p, A_w) with 3 rows and the wheel's velocities followed by omega_E."""
        Ap, Aw = self.matrices()
        Ap3 = np.vstack([Ap, [0.0, 0.0, 1.0]])
        row = np.zeros(Aw.shape[1] + 1)
        row[-1] = -1.0
        if self.type == "castor":
            row[self.velocities.index("beta_dot")] = 1.0
        Aw3 = np.vstack([np.hstack([Aw, np.zeros((2, 1))]), row])
        return Ap3, Aw3
