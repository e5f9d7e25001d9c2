"""No-slip kinematics of a wheeled mobile robot (Gracia & Tornero 2007, Sec. 2).

The compound equation (6) stacks every wheel's two rows: v_slip = A q', with
q' = (v_x, v_y, omega, wheel velocities...) in the robot frame.  Without slip A q' = 0 (8), so
q' = B eta with B a basis of the null space of A (9) and the mobility m = k - rank A (10).

A set of m velocities can be assigned (chosen freely, the rest following) iff det B_a != 0 (12),
equivalently iff rank A_na = rank A (14), where A_na are the columns of the other velocities.  For
sets of another size this module also reports whether the set *determines* the motion
(rank B_a = m: redundant sensors) and whether it is *free* (rank B_a = |a|: no constraint among
the assigned values).  A configuration is singular for a set when the set determines the motion
at other steering angles of the same mobility but not at these (e.g. three castors whose steering
links meet in one point: their rolling rates cannot see a rotation about it).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import null_space

from ..core.errors import InputError
from .robot import Robot

__all__ = ["BODY_VELOCITIES", "BODY_UNITS", "RANK_RTOL", "DET_TOL", "rank", "rot_z", "Kinematics", "generic",
           "mobility_report"]

BODY_VELOCITIES = ("vx", "vy", "omega")
BODY_UNITS = {"vx": "m/s", "vy": "m/s", "omega": "rad/s"}
RANK_RTOL = 1e-9
DET_TOL = 1e-9            # on the row-normalised determinant |det B_a| / prod |row_i|


def rank(M: np.ndarray) -> int:
    """Numerical rank of a matrix (SVD, relative tolerance)."""
    if M.size == 0:
        return 0
    s = np.linalg.svd(M, compute_uv=False)
    return int(np.sum(s > RANK_RTOL * max(1.0, s[0])))


def rot_z(theta: float) -> np.ndarray:
    """The rotation about z by ``theta`` (rad), 3x3, acting on (vx, vy, omega)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Kinematics:
    """The compound matrix A of a robot in one configuration (its steering angles)."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.names = list(BODY_VELOCITIES) + [f"{w.name}.{v}" for w in robot.wheels for v in w.velocities]
        self.k = len(self.names)
        self.rows = [f"{w.name}.{axis}" for w in robot.wheels for axis in ("x", "y")]
        A = np.zeros((2 * len(robot.wheels), self.k))
        col = 3
        for i, w in enumerate(robot.wheels):
            Ap, Aw = w.matrices()
            A[2 * i:2 * i + 2, :3] = Ap
            A[2 * i:2 * i + 2, col:col + Aw.shape[1]] = Aw
            col += Aw.shape[1]
        self.A = A
        self.rank = rank(A)
        self.mobility = self.k - self.rank
        self.B = null_space(A, rcond=RANK_RTOL) if self.mobility else np.zeros((self.k, 0))

    # --- velocity sets ----------------------------------------------------------------------
    def index(self, names) -> list[int]:
        out = []
        for n in names:
            if n not in self.names:
                raise InputError(f"unknown velocity {n!r} (velocities: {', '.join(self.names)})")
            out.append(self.names.index(n))
        if len(set(out)) != len(out):
            raise InputError("a velocity is given twice")
        return out

    def wheel_set(self, kind: str) -> list[str]:
        """The velocities the description marks as 'actuated' or 'sensed'."""
        return [f"{w.name}.{v}" for w in self.robot.wheels for v in getattr(w, kind)]

    def global_matrix(self, theta: float) -> np.ndarray:
        """A for the body velocity in the global frame G (eq. 7), heading theta."""
        T = np.eye(self.k)
        T[:3, :3] = rot_z(-theta)
        return self.A @ T

    def assignability(self, names) -> dict:
        idx = self.index(names)
        na = [j for j in range(self.k) if j not in idx]
        Ba = self.B[idx, :]
        r_Ba = rank(Ba)
        out = {"velocities": list(names), "size": len(idx), "mobility": self.mobility,
               "determines_motion": bool(r_Ba == self.mobility),
               "free": bool(r_Ba == len(idx)), "det_test": None, "rank_test": None}
        if len(idx) == self.mobility:
            # B has orthonormal columns, so its rows have norms <= 1; a row below the rank tolerance
            # is a velocity that is identically zero (e.g. v_x of a differential drive)
            row_norms = np.linalg.norm(Ba, axis=1)
            if not len(idx):
                det_norm = 1.0
            elif np.min(row_norms) <= RANK_RTOL:
                det_norm = 0.0
            else:
                det_norm = abs(np.linalg.det(Ba)) / float(np.prod(row_norms))
            out["det_B_a_normalised"] = float(det_norm)
            out["det_test"] = bool(det_norm > DET_TOL)                  # eq. (12)
            out["rank_test"] = bool(rank(self.A[:, na]) == self.rank)   # eq. (14)
        out["assignable"] = bool(out["free"] and out["determines_motion"])
        return out

    # --- solutions --------------------------------------------------------------------------
    def solve(self, assigned: dict[str, float], tol: float = 1e-9) -> np.ndarray:
        """Forward, inverse or mixed no-slip solution: every velocity from the assigned ones
        (eq. 12).  A redundant set must be consistent (no slip); otherwise use the LS/WLS models."""
        names = list(assigned)
        idx = self.index(names)
        qa = np.array([float(assigned[n]) for n in names])
        if not np.all(np.isfinite(qa)):
            raise InputError("assigned velocities must be finite numbers")
        info = self.assignability(names)
        if not info["determines_motion"]:
            raise InputError(f"{', '.join(names)} do not determine the motion here (mobility {self.mobility}; "
                             f"{'singular configuration' if len(names) >= self.mobility else 'too few velocities'})")
        Ba = self.B[idx, :]
        eta, *_ = np.linalg.lstsq(Ba, qa, rcond=None)
        if np.linalg.norm(Ba @ eta - qa) > tol * max(1.0, np.linalg.norm(qa)):
            raise InputError(f"the assigned velocities contradict the no-slip constraints (residual "
                             f"{np.linalg.norm(Ba @ eta - qa):.3g}); use the least-squares slip models")
        return self.B @ eta

    def slip(self, q: np.ndarray) -> np.ndarray:
        """Sliding velocities v_slip = A q' (eq. 6), two per wheel (x: lateral, y: longitudinal)."""
        return self.A @ np.asarray(q, dtype=float)

    def as_dict(self, q: np.ndarray) -> dict[str, float]:
        return {n: float(v) for n, v in zip(self.names, q)}


def generic(robot: Robot, samples: int = 5, seed: int = 0) -> list[Kinematics]:
    """The robot at random steering angles of its steerable wheels (or itself if it has none)."""
    steer = [w.name for w in robot.wheels if w.steerable]
    if not steer:
        return [Kinematics(robot)]
    rng = np.random.default_rng(seed)
    return [Kinematics(robot.with_steering({n: rng.uniform(-math.pi, math.pi) for n in steer}))
            for _ in range(samples)]


def mobility_report(robot: Robot) -> dict:
    """k, rank, mobility, assignability of the actuated, sensed and body velocity sets, and
    whether this configuration is singular for any of them."""
    kin = Kinematics(robot)
    # other configurations with the same mobility (steering that keeps a common rotation centre,
    # as Ackermann steering does, is special: random angles there change the mobility instead)
    gen = [g for g in generic(robot) if g.mobility == kin.mobility]
    sets = {"actuated": kin.wheel_set("actuated"), "sensed": kin.wheel_set("sensed"),
            "body": list(BODY_VELOCITIES)}
    assign, singular_sets = {}, []
    for key, names in sets.items():
        if not names:
            assign[key] = None
            continue
        here = kin.assignability(names)
        there = [g.assignability(names) for g in gen]
        here["elsewhere_determines_motion"] = any(t["determines_motion"] for t in there) if there else None
        assign[key] = here
        if here["elsewhere_determines_motion"] and not here["determines_motion"]:
            singular_sets.append(key)
    return {"robot": robot.name, "k": kin.k, "rank": kin.rank, "mobility": kin.mobility,
            "velocities": kin.names, "assignable": assign,
            "singular": bool(singular_sets), "singular_sets": singular_sets,
            "wheels": [{"name": w.name, "type": w.type, "velocities": list(w.velocities),
                        "steering_deg": math.degrees(w.beta) if w.steerable else None} for w in robot.wheels]}
