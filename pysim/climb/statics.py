"""Static torques: the rigid-wheel model (Wilhelm et al. 2007, Sec. II.A) and the quasi-static
limit of the elastic model.

The rigid model is the slider-crank of Fig. 1 with the wheel centre at distance r from the
corner.  Virtual work with the drive torque acting between wheel and cart, T (d al - d th), against
gravity, m g d y_B, gives the torque that holds the cart at any wheel angle th along the climb,

    T(th) = m g (d y_B / d th) / (d al / d th - 1),

evaluated here by automatic differentiation of the same geometry the dynamic model uses.  At the
base of the step (al = 0) it reduces to T = -m g r cos(th) (b - c_x) / (b - r cos th), which is
eq. (1) for c_x = b/2; c_y drops out there.
"""

from __future__ import annotations

import math

import numpy as np

from . import model
from ..core.errors import SimulationError
from .params import CartParams
from .result import param_vector
from .domain import HALF_PI, check_step_height, theta_init_rigid

__all__ = ["rigid_torque_curve", "rigid_static", "nondimensional_static", "quasi_static_threshold"]


def rigid_torque_curve(params: CartParams, h: float, n: int = 401) -> dict:
    """Static torque T(th) (N m) and pitch al(th) (rad) from the base of the step to the top."""
    h = check_step_height(params, h)
    th0 = theta_init_rigid(params.r, h)
    th = np.linspace(th0, HALF_PI, n)
    f = model.functions()["static_rigid"].map(n)
    T, al = (np.array(a).ravel() for a in f(th[None, :], np.array(param_vector(params, h))))
    return {"th": th, "T": T, "al": al}


def rigid_static(params: CartParams, h: float) -> dict:
    """Rigid-wheel static torque (N m) at the base of a step of height h (m), its peak along the
    climb and the contact angle (deg), by virtual work on the rigid geometry."""
    curve = rigid_torque_curve(params, h)
    i = int(np.argmax(curve["T"]))
    th0 = curve["th"][0]
    return {
        "torque": float(curve["T"][0]),                    # N m, at the base of the step
        "torque_peak": float(curve["T"][i]),               # N m, maximum along the climb
        "theta_peak_deg": math.degrees(curve["th"][i]),
        "theta_init_deg": math.degrees(th0),
        "cos_theta_init": math.cos(th0),
        "torque_nd": float(curve["T"][0]) / (params.m * params.g * params.b),
        "step_height": h,
        "h_over_r": h / params.r,
        "b_over_r": params.b / params.r,
    }


def nondimensional_static(h_over_r: float, b_over_r: float, cx_over_b: float = 0.5,
                          cy_over_b: float = 0.0) -> float:
    """Peak static torque T/(m g b) as a function of the non-dimensional groups (eq. 3 corrected).

    Evaluated with the dimensional model on a cart with m g = 1 N and b = 1 m.
    """
    from .params import WILHELM2007
    r = 1.0 / b_over_r
    cart = WILHELM2007.replace(m=1.0, g=1.0, b=1.0, r=r, c_x=cx_over_b, c_y=cy_over_b)
    return rigid_static(cart, h_over_r * r)["torque_peak"]


def quasi_static_threshold(params: CartParams, h: float, n: int = 241) -> dict:
    """Largest torque needed to hold the elastic cart in equilibrium along the climb.

    At each wheel angle th the static balance V_q = 0 of the effective potential is solved for the
    compression c and the torque T (the ground spring acts while it is compressed).
    """
    from .simulate import equilibrium
    h = check_step_height(params, h)
    q_eq, _ = equilibrium(params, h, params.T0)
    f = model.compiled("quasi_static")
    p = param_vector(params, h)
    scale_T = params.m * params.g * params.r

    def solve(th, c, T):
        """(c, T) of the equilibrium at th: the branch (on / off the ground) consistent with d."""
        found = []
        for contact in (0, 1):
            cc, TT = c, T
            for _ in range(60):
                Vq, J, d = f([th, cc], p, contact, TT)
                step = np.linalg.solve(np.array(J), -np.array(Vq).ravel())
                cc, TT = cc + step[0], TT + step[1]
                if abs(step[0]) < 1e-12 * params.r and abs(step[1]) < 1e-10 * scale_T:
                    d = float(f([th, cc], p, contact, TT)[2])
                    violation = max(-d, 0.0) if contact else max(d, 0.0)
                    if violation == 0.0:
                        return cc, TT
                    found.append((violation, cc, TT))
                    break
        # Right at lift-off the two branches meet at d = 0; rounding can leave both a hair off.
        if found and min(found)[0] < 1e-7 * params.r:
            return min(found)[1:]
        raise SimulationError(f"quasi-static equilibrium not found at th = {math.degrees(th):.4f} deg")

    ths = np.linspace(float(q_eq[0]), HALF_PI, n)
    c, T = float(q_eq[1]), params.T0
    Ts, cs = [], []
    for th in ths:
        c, T = solve(th, c, T)
        Ts.append(T)
        cs.append(c)
    Ts = np.array(Ts)
    i = int(np.argmax(Ts))
    # The peak sits on a kink (ground lift-off) or a smooth maximum: refine it on a fine grid
    # between the grid neighbours, continuing the solution from the coarse point before them.
    j = max(i - 1, 0)
    fine = np.linspace(ths[j], ths[min(i + 1, n - 1)], 401)
    c, T = cs[j], Ts[j]
    T_pk, th_pk = Ts[i], ths[i]
    for th in fine:
        c, T = solve(th, c, T)
        if T > T_pk:
            T_pk, th_pk = T, th
    return {"torque": T_pk, "theta_peak_deg": math.degrees(th_pk), "th": ths, "T": Ts, "c": np.array(cs)}
