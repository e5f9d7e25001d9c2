"""A real drive for the climbing cart: permanent-magnet DC motor, gearbox and driver.

The equations (SI units; the same in the Modelica library, so the toolchains agree):

* motor side speed w_m = N w_w (N the gear ratio, w_w the wheel's speed relative to the cart);
* armature: L di/dt = v - R i - k w_m (k = torque constant = back-EMF constant); with L = 0 (or the
  inductance neglected) the current is algebraic, i = (v - k w_m) / R;
* motor torque T_m = k i - T_f tanh(w_m / W_F), with the no-load friction T_f = k I0 regularised
  over W_F = 1 rad/s (a Coulomb friction that is smooth through standstill);
* gearbox: T_w = N eta T_m while the power flows from the motor to the wheel (T_m w_m > 0), else
  T_w = N T_m / eta, the switch made continuous over the motor speed W_F (see ``drive_terms``);
  the rotor inertia J_m and the gearbox inertia J_g turn with the wheel, so the
  wheel side sees J_m N^2 + J_g;
* driver, torque command T_cmd at the wheel (the paper's experiment): current reference
  i_ref = T_cmd / (N eta k), limited to |i| <= I_max and by the supply |v| <= V_s.  With L = 0:
  i = clip(i_ref, max(-I_max, (-V_s - k w_m)/R), min(I_max, (V_s - k w_m)/R)).  With L > 0 a
  proportional current loop v = clip(R i_ref + k w_m + L W_C (i_ref - i), -V_s, V_s), W_C = 2 pi 1 kHz,
  i_ref clipped to +-I_max.  "Saturated" means that a limit is active;
* driver, voltage input: v(t) given (step or ramp, V), clipped to +-V_s.

Losses: copper R i^2, gear T_m w_m - T_w w_w (= (1 - eta) T_m w_m forwards, (1/eta - 1) |T_m w_m|
backwards), friction T_f tanh(w_m/W_F) w_m; the electrical energy is the integral of v i.

Motor files (``examples/motors/*.toml``): the keys of MOTOR_SPECS at the top level (SI units, inf
allowed for V_s and I_max: an unlimited supply or current), ``name`` and ``description`` strings,
and a ``[sources]`` table with the source of every value (a data sheet, or why it is assumed).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from ..core.errors import InputError
from ..core.fileio import read_toml_file
from ..core.resources import motors_dir
from .params import Spec, check_value

__all__ = ["peak", "c_model", "c_parameters", "c_layout", "C_FLAGS", "C_STATES", "C_UNLIMITED", "W_F", "W_C", "MOTOR_SPECS", "MOTOR_NAMES", "INPUTS", "Motor", "load_motor", "motor_names",
           "resolve_motor", "drive_terms", "drive_variants", "voltage_input", "wheel_torque_function", "steady_wheel_torque", "DRIVE_SERIES_UNITS",
           "DRIVE_SUMMARY_UNITS"]

W_F = 1.0                       # rad/s, regularisation speed of the motor's Coulomb friction
W_C = 2 * math.pi * 1000.0      # rad/s, bandwidth of the driver's current loop (L > 0)

# Bounds: from a 1 W micromotor to a small vehicle's traction motor.
MOTOR_SPECS: dict[str, Spec] = {
    "R": Spec("ohm", "terminal resistance", minimum=1e-4, maximum=1e4, positive=True),
    "L": Spec("H", "terminal inductance (0: the current is algebraic)", minimum=0.0, maximum=10.0),
    "k": Spec("N m/A", "torque constant (= back-EMF constant, V s/rad)", minimum=1e-5, maximum=100.0, positive=True),
    "J_m": Spec("kg m^2", "rotor inertia (motor shaft)", minimum=0.0, maximum=10.0),
    "I0": Spec("A", "no-load current (sets the friction torque k I0)", minimum=0.0, maximum=1e3),
    "N": Spec("1", "gear ratio (motor speed / wheel speed)", minimum=1e-2, maximum=1e5, positive=True),
    "eta": Spec("1", "gearbox efficiency (0 < eta <= 1)", minimum=1e-3, maximum=1.0, positive=True),
    "J_g": Spec("kg m^2", "gearbox inertia at the wheel side", minimum=0.0, maximum=100.0),
    "V_s": Spec("V", "driver supply voltage (inf: unlimited)", minimum=1e-3, positive=True),
    "I_max": Spec("A", "driver current limit (inf: unlimited)", minimum=1e-4, positive=True),
}
MOTOR_NAMES = tuple(MOTOR_SPECS)      # the order of the CasADi motor parameter vector
UNBOUNDED = ("V_s", "I_max")          # the parameters that may be inf
INPUTS = ("torque", "voltage")        # what the driver is given: a wheel torque command (N m) or a voltage (V)

DRIVE_SERIES_UNITS = {
    "drive_command": "N m or V (the driver's input: wheel torque command, or voltage with --input voltage)",
    "current": "A", "voltage": "V", "motor_speed": "rad/s", "motor_torque": "N m", "wheel_torque": "N m",
    "E_electric": "J", "E_copper": "J", "E_gear": "J", "E_friction": "J", "E_tyre": "J", "t_saturated": "s",
    "saturated": "1",
}
DRIVE_SUMMARY_UNITS = {
    "peak_current": "A", "peak_motor_speed": "rad/s", "electrical_energy": "J", "copper_loss": "J",
    "gear_loss": "J", "friction_loss": "J", "saturated": "bool", "time_saturated": "s",
    "rotor_kinetic_energy_end": "J", "energy_balance_error": "J",
}


@dataclass(frozen=True)
class Motor:
    """A motor + gearbox + driver combination (SI units; see MOTOR_SPECS)."""
    R: float
    L: float
    k: float
    J_m: float
    I0: float
    N: float
    eta: float
    J_g: float
    V_s: float
    I_max: float
    name: str = "custom"
    description: str = ""
    sources: dict = field(default_factory=dict, compare=False, hash=False, repr=False)

    def __post_init__(self):
        for key, spec in MOTOR_SPECS.items():
            check_value(key, spec, getattr(self, key), what="motor parameter", allow_inf=key in UNBOUNDED)

    @property
    def T_f(self) -> float:
        """Coulomb friction torque of the motor, N m (k I0)."""
        return self.k * self.I0

    @property
    def J_reflected(self) -> float:
        """Inertia the drive adds at the wheel, kg m^2: J_m N^2 + J_g."""
        return self.J_m * self.N ** 2 + self.J_g

    def vector(self) -> list[float]:
        """Values in the order of MOTOR_NAMES (the CasADi motor parameter vector)."""
        return [float(getattr(self, k)) for k in MOTOR_NAMES]

    def values(self) -> dict[str, float]:
        return {k: float(getattr(self, k)) for k in MOTOR_NAMES}

    def with_overrides(self, gear_ratio: float | None = None, supply_voltage: float | None = None,
                       current_limit: float | None = None) -> "Motor":
        """The combination with the CLI's --gear-ratio, --supply-voltage, --current-limit applied."""
        changes = {k: v for k, v in (("N", gear_ratio), ("V_s", supply_voltage), ("I_max", current_limit))
                   if v is not None}
        if not changes:
            return self
        sources = {**self.sources, **{k: "set on the command line" for k in changes}}
        return dataclasses.replace(self, **changes, sources=sources)

    def rest_voltage(self, T: float) -> float:
        """The voltage (V) that holds the wheel torque T (N m) at standstill: T R / (N eta k) (the
        friction tanh(0) = 0 and no back-EMF at rest; the start of a voltage input from the preload)."""
        return T * self.R / (self.N * self.eta * self.k)

    def stall_wheel_torque(self) -> float:
        """Largest wheel torque at standstill, N m: N eta k min(I_max, V_s / R)."""
        return self.N * self.eta * self.k * min(self.I_max, self.V_s / self.R)

    def to_dict(self) -> dict:
        def num(v):
            return v if math.isfinite(v) else None      # JSON has no inf: null = unlimited
        return {"name": self.name, **{k: num(v) for k, v in self.values().items()},
                "J_reflected": self.J_reflected, "T_f": self.T_f, "stall_wheel_torque": num(self.stall_wheel_torque())}


def voltage_input(motor: Motor, T0: float, V: float, t_on: float, rate: float | None = None):
    """The driver's voltage input (an ``inputs.TorqueInput`` whose values are volts): from the voltage
    that holds the preload torque T0 (N m) at standstill, a step at t_on (s) to V (V), or with ``rate``
    (V/s) a ramp from there capped at V."""
    from .inputs import TorqueInput
    return TorqueInput("ramp" if rate is not None else "step", T0=motor.rest_voltage(T0), T1=V, t_on=t_on,
                       rate=rate if rate is not None else 0.0)


def motor_names() -> list[str]:
    """The example motor files shipped with the package (file names without .toml)."""
    return sorted(p.stem for p in motors_dir().glob("*.toml"))


def resolve_motor(path: str | Path) -> Path:
    """A motor file: a path, or the name of a shipped example (with or without .toml)."""
    path = Path(path)
    if not path.is_file():
        name = path.name if path.suffix == ".toml" else path.name + ".toml"
        if path.parent == Path(".") and (motors_dir() / name).is_file():
            return motors_dir() / name
    return path


def load_motor(path: str | Path) -> Motor:
    """Read a motor file (schema in the module docstring); every problem is a one-line InputError."""
    path = resolve_motor(path)
    data = read_toml_file(path, "motor file", f"or name a shipped motor: {', '.join(motor_names())}")
    data = dict(data)
    name = data.pop("name", path.stem)
    description = data.pop("description", "")
    sources = data.pop("sources", {})
    if not isinstance(name, str) or not isinstance(description, str):
        raise InputError(f"{path}: name and description must be strings")
    if not isinstance(sources, dict) or not all(isinstance(v, str) for v in sources.values()):
        raise InputError(f"{path}: [sources] must be a table of strings (the source of each value)")
    unknown = [k for k in data if k not in MOTOR_SPECS]
    if unknown:
        raise InputError(f"{path}: unknown motor parameter(s) {', '.join(unknown)}; known: {', '.join(MOTOR_NAMES)}")
    missing = [k for k in MOTOR_NAMES if k not in data]
    if missing:
        raise InputError(f"{path}: missing motor parameter(s) {', '.join(missing)} "
                         f"({'; '.join(f'{k} in {MOTOR_SPECS[k].unit}' for k in missing)})")
    unsourced = [k for k in MOTOR_NAMES if not sources.get(k, "").strip()]
    if unsourced:
        raise InputError(f"{path}: [sources] needs the source (a data sheet, or why it is assumed) of "
                         f"{', '.join(unsourced)}")
    for k, v in data.items():
        if isinstance(v, int) and not isinstance(v, bool):
            data[k] = float(v)
    try:
        return Motor(**data, name=name, description=description, sources=sources)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


# ----------------------------------------------------------------------------------------------
# the equations, once, as CasADi expressions
# ----------------------------------------------------------------------------------------------
def _clip(x, lo, hi):
    return ca.fmin(ca.fmax(x, lo), hi)


def drive_terms(u, w_w, i_state, mp, input: str = "torque", inductive: bool = False) -> dict:
    """The drive's quantities as CasADi expressions.

    u: the driver's input (wheel torque command in N m, or the voltage in V with input "voltage");
    w_w: the wheel speed relative to the cart (rad/s); i_state: the current (A; used only when
    ``inductive``: then it is a state); mp: the motor parameter vector (MOTOR_NAMES).
    Returns i, v, w_m, T_m, T_w, di (the current's rate, 0 when algebraic), the powers P_el (v i),
    P_cu, P_gear, P_fric (W) and sat (1 while a limit is active)."""
    P = {n: mp[MOTOR_NAMES.index(n)] for n in MOTOR_NAMES}
    R, L, k, N, eta, V_s, I_max = (P[n] for n in ("R", "L", "k", "N", "eta", "V_s", "I_max"))
    w_m = N * w_w
    if input == "torque":
        i_ref = u / (N * eta * k)
        if inductive:
            i_refc = _clip(i_ref, -I_max, I_max)
            v_raw = R * i_refc + k * w_m + L * W_C * (i_refc - i_state)
            v = _clip(v_raw, -V_s, V_s)
            i = i_state
            sat = ca.logic_or(i_refc != i_ref, v != v_raw)
        else:
            lo = ca.fmax(-I_max, (-V_s - k * w_m) / R)
            hi = ca.fmin(I_max, (V_s - k * w_m) / R)
            i = _clip(i_ref, lo, hi)
            v = R * i + k * w_m
            sat = i != i_ref
    elif input == "voltage":
        v = _clip(u, -V_s, V_s)
        sat = v != u
        i = i_state if inductive else (v - k * w_m) / R
    else:
        raise InputError(f"unknown driver input {input!r} ({', '.join(INPUTS)})")
    di = (v - R * i - k * w_m) / L if inductive else ca.SX(0)
    T_fric = k * P["I0"] * ca.tanh(w_m / W_F)
    T_m = k * i - T_fric
    # The gearbox's direction switch (eta forwards, 1/eta backwards) made continuous: T_w = N eta^g T_m
    # with g = 1 while the power flows to the wheel or the motor stands (x = w_m sign(T_m) >= 0) and
    # g = 1 - 2 tanh(x / W_F)^2 -> -1 once it flows back faster than a few W_F.  At standstill this is
    # the forward law of the agreed model (T_w = N eta T_m, so the wheel gets T_cmd); a sharp switch
    # at w_m = 0 is a sliding mode the integrators chatter on.  Inside the band -W_F < x < 0 the gear
    # loss T_m w_m - T_w w_w may be slightly negative (at most (1 - eta) |T_m| W_F).
    x = w_m * ca.sign(T_m)
    g = ca.if_else(x >= 0, 1, 1 - 2 * ca.tanh(x / W_F) ** 2)
    T_w = N * T_m * ca.exp(g * ca.log(eta))
    return dict(i=i, v=v, w_m=w_m, T_m=T_m, T_w=T_w, di=di, P_el=v * i, P_cu=R * i ** 2,
                P_gear=T_m * w_m - T_w * w_w, P_fric=T_fric * w_m, sat=ca.if_else(sat, 1, 0))


def drive_variants(u, w_w, i_state, mp, voltage, inductive) -> dict:
    """drive_terms of the driver variant that the 0/1 expressions ``voltage`` (the input u is the
    voltage, V; else the wheel torque command, N m) and ``inductive`` (the current i_state is a state)
    select, by if_else (every variant is evaluated, the others' values discarded: one expression for
    generated code that serves all four).  L only divides in the inductive variant, which is
    selected only with L > 0, so it is replaced by 1 where it is 0."""
    L = mp[MOTOR_NAMES.index("L")]
    mp_ind = ca.vertcat(*[ca.if_else(L > 0, L, 1.0) if n == "L" else mp[j] for j, n in enumerate(MOTOR_NAMES)])
    V = {(inp, ind): drive_terms(u, w_w, i_state, mp_ind if ind else mp, input=inp, inductive=ind)
         for inp in INPUTS for ind in (False, True)}
    volt, ind = voltage == 1, inductive == 1

    def pick(key):
        return ca.if_else(volt, ca.if_else(ind, V["voltage", True][key], V["voltage", False][key]),
                          ca.if_else(ind, V["torque", True][key], V["torque", False][key]))

    return {key: pick(key) for key in V["torque", False]}


@lru_cache(maxsize=None)
def wheel_torque_function(input: str = "torque") -> ca.Function:
    """(u, w_w, mp) -> (T_w, i, v, sat): the algebraic-current drive (L = 0) as a CasADi function."""
    u, w, i = ca.SX.sym("u"), ca.SX.sym("w_w"), ca.SX.sym("i")
    mp = ca.SX.sym("mp", len(MOTOR_NAMES))
    d = drive_terms(u, w, i, mp, input=input, inductive=False)
    return ca.Function(f"wheel_torque_{input}", [u, w, mp], [d["T_w"], d["i"], d["v"], d["sat"]],
                       ["u", "w_w", "mp"], ["T_w", "i", "v", "sat"])


def steady_wheel_torque(motor: Motor, u: float, w_w, input: str = "torque") -> np.ndarray:
    """The wheel torque (N m) the drive delivers at the wheel speeds w_w (rad/s) in steady state
    (the current settled: the algebraic-current drive), for the input u (N m or V)."""
    w = np.atleast_1d(np.asarray(w_w, dtype=float))
    f = wheel_torque_function(input).map(w.size)
    return np.array(f(np.full(w.size, u), w, np.tile(np.array(motor.vector())[:, None], (1, w.size)))[0]).ravel()


# ----------------------------------------------------------------------------------------------
# the drive in the paper's model: what simulate() needs (pysim.climb.simulate, drive=Drive(...))
# ----------------------------------------------------------------------------------------------
ENERGY_STATES = ("E_electric", "E_copper", "E_gear", "E_friction", "E_tyre", "t_saturated")


@dataclass(frozen=True)
class Drive:
    """A motor combination driving the paper's cart: the torque between the (massless) wheel and the
    cart is the drive's wheel torque less the reflected inertia's J_r psi'' (J_r = J_m N^2 + J_g,
    psi = al - th the wheel's angle relative to the cart, so the wheel speed comes from the
    kinematics); with ``input = "voltage"`` the run's input values are volts.  ``inductance``
    False neglects L (the current becomes algebraic; threshold searches do this, see
    ``barrier_torque``).  The extra states after (th, c, th', c') are the current (when L > 0 and
    not neglected) and the accumulated energies of ENERGY_STATES."""
    motor: Motor
    input: str = "torque"
    inductance: bool = True

    def __post_init__(self):
        if self.input not in INPUTS:
            raise InputError(f"unknown driver input {self.input!r} ({', '.join(INPUTS)})")

    @property
    def inductive(self) -> bool:
        return self.inductance and self.motor.L > 0

    def vector(self) -> list[float]:
        return self.motor.vector()

    def _at_rest(self, u: float) -> tuple[float, float]:
        T_w, i, _, _ = wheel_torque_function(self.input)(u, 0.0, self.motor.vector())
        return float(T_w), float(i)

    def rest_torque(self, u: float) -> float:
        """Wheel torque (N m) at standstill with the input u (the preload equilibrium's torque)."""
        return self._at_rest(u)[0]

    def barrier_torque(self, u: float) -> float | None:
        """A constant torque T* for the energy proof of a failure with the input u held: T* is the
        wheel torque at standstill.  With the algebraic current the delivered torque is at most T*
        while the wheel turns forwards and at least T* while it turns back (current limit, back-EMF,
        friction and the gearbox's direction-dependent efficiency all act that way when the current
        at standstill is >= 0), so H = K + J_r psi'^2 / 2 + U - T* (al - th) cannot rise.  None
        (no proof: the run ends undecided) with an inductive current, whose loop stores energy."""
        if self.inductive:
            return None
        T_w, i = self._at_rest(u)
        return T_w if i >= 0 else None

    def x0_extra(self, u0: float) -> list[float]:
        return ([self._at_rest(u0)[1]] if self.inductive else []) + [0.0] * len(ENERGY_STATES)

    def stall_view(self, tin):
        """The run's input as wheel torques at standstill (for the domain checks of torques)."""
        from .inputs import TorqueInput
        if self.input == "torque":
            return tin
        return dataclasses.replace(tin, T0=self.rest_torque(tin.T0), T1=self.rest_torque(tin.T1),
                                   rate=abs(self.rest_torque(tin.T0 + tin.rate) - self.rest_torque(tin.T0))
                                   if tin.kind == "ramp" else tin.rate) if isinstance(tin, TorqueInput) else tin

    # --- CasADi functions -----------------------------------------------------------------
    def functions(self) -> dict:
        return _drive_functions(self.input, self.inductive)

    def integrator(self, rtol: float, atol: float, n_out: int):
        return _drive_integrator(self.input, self.inductive, rtol, atol, n_out)

    def z0(self, x, p, contact, u) -> np.ndarray:
        return np.array(self.functions()["accel"](x, p, self.vector(), contact, u)).ravel()

    def monitor(self, n: int = 1) -> ca.Function:
        """(q, qd, p, T) -> (d, d_d, H, F_N) as the model's monitor, H with the rotor's energy."""
        return _drive_monitor(self.motor.J_reflected, n)

    def finish(self, res):
        """The run's result with the drive's series and summary: x back to the four states, torque
        = the torque acting between wheel and cart (N m), the command under series 'drive_command'."""
        F = self.functions()["outputs"]
        n = res.t.size
        P = np.tile(np.array(list(res.params.vector()) + [res.h])[:, None], (1, n))
        MP = np.tile(np.array(self.vector())[:, None], (1, n))
        out = F(res.x, P, MP, res.contact[None, :], res.torque[None, :])     # column by column
        o = dict(zip(F.name_out(), (np.array(a).ravel() for a in out)))
        k0 = 4 + (1 if self.inductive else 0)
        energies = {name: res.x[k0 + j] for j, name in enumerate(ENERGY_STATES)}
        series = {"drive_command": res.torque, "current": o["i"], "voltage": o["v"], "motor_speed": o["w_m"],
                  "motor_torque": o["T_m"], "wheel_torque": o["T_w"], "saturated": o["sat"], **energies}
        cut = dataclasses.replace(res, x=res.x[:4], torque=o["T_eff"], series_overrides=series)
        cart = o["E_cart"]          # K + U of the cart
        rotor = 0.5 * self.motor.J_reflected * o["psi_d"] ** 2
        magnetic = 0.5 * self.motor.L * o["i"] ** 2 if self.inductive else np.zeros(n)
        stored = cart - cart[0] + rotor - rotor[0] + magnetic - magnetic[0]
        return dataclasses.replace(cut, stats={**res.stats, "drive": self.summary(res, series, stored, float(rotor[-1]))})

    def summary(self, res, series: dict, stored: np.ndarray | None, rotor_end: float) -> dict:
        """The JSON 'drive' block (DRIVE_SUMMARY_UNITS) of a run ``res`` from its drive series
        (DRIVE_SERIES_UNITS keys; the energies counted from the start of the run or the torque step),
        the change of the stored energy (cart, rotor, inductance; J) on the same samples, and the
        rotor's kinetic energy at the end (J).  ``stored`` None: the backend integrates no energies,
        so the energies, time_saturated and the balance are None."""
        kinks = [e["t"] for e in res.events] + [res.torque_input.t_on, res.torque_input.t_const]
        E = {k: np.asarray(series[k]) for k in ENERGY_STATES}

        def final(k):
            return None if stored is None else float(E[k][-1])
        balance = None if stored is None else float(np.max(np.abs(
            E["E_electric"] - (stored + E["E_tyre"] + E["E_copper"] + E["E_gear"] + E["E_friction"]))))
        return {"motor": self.motor.name, "input": self.input, "inductance": self.inductive,
                "peak_current": peak(res.t, np.abs(series["current"]), kinks),
                "peak_motor_speed": peak(res.t, np.abs(series["motor_speed"]), kinks),
                "electrical_energy": final("E_electric"), "copper_loss": final("E_copper"),
                "gear_loss": final("E_gear"), "friction_loss": final("E_friction"),
                "saturated": bool((stored is not None and E["t_saturated"][-1] > 0)
                                  or np.any(np.asarray(series["saturated"]) > 0)),
                "time_saturated": final("t_saturated"), "rotor_kinetic_energy_end": rotor_end,
                "energy_balance_error": balance, "units": DRIVE_SUMMARY_UNITS}


def _drive_core(S, mp, u, i_state, input: str, inductive: bool) -> dict:
    """The driven cart's equations on the model's symbols S: the drive's terms at the wheel speed
    psi' = al' - th', the torque between wheel and cart T_eff = T_w - J_r psi'' and the accelerations
    that solve the Lagrange residual with it (linear in qdd)."""
    E = S.e
    J_r = mp[MOTOR_NAMES.index("J_m")] * mp[MOTOR_NAMES.index("N")] ** 2 + mp[MOTOR_NAMES.index("J_g")]
    psi_d = E["al_d"] - S.qd[0]
    psi_dd = ca.jtimes(psi_d, S.q, S.qd) + ca.jtimes(psi_d, S.qd, S.qdd)
    d = drive_terms(u, psi_d, i_state, mp, input=input, inductive=inductive)
    T_eff = d["T_w"] - J_r * psi_dd
    res = ca.substitute(E["residual"], S.torque, T_eff)
    A = ca.jacobian(res, S.qdd)
    b = ca.substitute(res, S.qdd, ca.DM.zeros(2))
    return dict(d=d, T_eff=T_eff, res=res, qdd=ca.solve(A, -b), psi_d=psi_d, J_r=J_r)


def peak(t: np.ndarray, y: np.ndarray, kinks=()) -> float:
    """The largest value of a sampled series, refined between the samples: where the largest sample is a
    strict interior maximum with no kink (a switch, the input's step or the end of its ramp: times in
    ``kinks``, s) from its left to its right neighbour, the vertex of the parabola through the three samples (exact to O(dt^3), so two engines
    with different output grids agree); else the largest sample (a flat top at a limit stays the limit)."""
    k = int(np.argmax(y))
    if not 0 < k < y.size - 1 or not (y[k] > y[k - 1] and y[k] > y[k + 1]):
        return float(y[k])
    t0, t1, t2 = t[k - 1], t[k], t[k + 1]
    if not t0 < t1 < t2 or any(t0 <= tk <= t2 for tk in kinks):
        return float(y[k])
    # Lagrange parabola through the three points, its vertex
    d1, d2 = (y[k] - y[k - 1]) / (t1 - t0), (y[k + 1] - y[k]) / (t2 - t1)
    a = (d2 - d1) / (t2 - t0)
    tv = 0.5 * (t0 + t1) - d1 / (2 * a)
    return float(y[k] + d1 * (tv - t1) + a * (tv - t0) * (tv - t1)) if a < 0 else float(y[k])


def _drive_symbols(input: str, inductive: bool):
    from . import model
    S = model.symbols()
    E = S.e
    mp = ca.SX.sym("mp", len(MOTOR_NAMES))
    u = ca.SX.sym("u")
    n_e = len(ENERGY_STATES) + (1 if inductive else 0)
    xe = ca.SX.sym("xe", n_e)
    x = ca.vertcat(S.q, S.qd, xe)
    Y = _drive_core(S, mp, u, xe[0] if inductive else ca.SX(0), input, inductive)
    d = Y["d"]
    rates = ca.vertcat(*([d["di"]] if inductive else []), d["P_el"], d["P_cu"], d["P_gear"], d["P_fric"],
                       2 * E["D"], d["sat"])
    return dict(S=S, E=E, mp=mp, u=u, x=x, d=d, T_eff=Y["T_eff"], res=Y["res"], qdd=Y["qdd"], rates=rates,
                psi_d=Y["psi_d"])


# ----------------------------------------------------------------------------------------------
# the driven cart for the C engine (the native backend and the driven cart FMU): one explicit ODE
# for every driver variant, chosen by two 0/1 parameters, generated into C by CasADi
# ----------------------------------------------------------------------------------------------
C_FLAGS = ("voltage_input", "inductive")      # after MOTOR_NAMES in the parameter vector (0 or 1)
C_STATES = ("i",) + ENERGY_STATES + ("W_cart",)   # after (th, c, th', c'); W_cart = integral of T_eff psi' dt
C_UNLIMITED = 1e300           # stands for inf (V_s, I_max unlimited) where a parameter must be finite


def c_parameters(drive: "Drive") -> list[float]:
    """The motor part of the C model's parameter vector: MOTOR_NAMES (inf as C_UNLIMITED, which
    clips identically), then C_FLAGS."""
    return [min(v, C_UNLIMITED) for v in drive.vector()] + [float(drive.input == "voltage"), float(drive.inductive)]


def c_layout(drive: "Drive", x_c: np.ndarray) -> np.ndarray:
    """The C model's states (rows) in the layout of the IDAS drive model: (th, c, th', c'), the current
    if inductive, ENERGY_STATES."""
    keep = [0, 1, 2, 3] + ([4] if drive.inductive else []) + [5 + j for j in range(len(ENERGY_STATES))]
    return x_c[keep]


@lru_cache(maxsize=None)
def c_model() -> dict:
    """The driven cart as CasADi expressions for code generation: states x = (th, c, th', c', C_STATES),
    the input u (N m or V), the parameter vector p = (model.PARAM_NAMES, MOTOR_NAMES, C_FLAGS), the
    contact mode; dx (the accelerations solved from the residual, the current's rate, the energies'
    rates), the drive's quantities, and T_rest, i_rest: the wheel torque and current at standstill
    (the preload equilibrium's torque and the start current).  The four variants of drive_terms are
    selected by C_FLAGS with if_else (every branch evaluated, the other's value discarded)."""
    from . import model
    S = model.symbols()
    E = S.e
    mp = ca.SX.sym("mp", len(MOTOR_NAMES))
    fl = ca.SX.sym("fl", len(C_FLAGS))
    u = ca.SX.sym("u")
    xe = ca.SX.sym("xe", len(C_STATES))
    # L only divides in the inductive variant, which the flag selects only with L > 0
    L = mp[MOTOR_NAMES.index("L")]
    mp_ind = ca.vertcat(*[ca.if_else(L > 0, L, 1.0) if n == "L" else mp[j] for j, n in enumerate(MOTOR_NAMES)])

    def variant(inp, ind):
        Y = _drive_core(S, mp_ind if ind else mp, u, xe[0], inp, ind)
        d = Y["d"]
        T_eff = ca.substitute(Y["T_eff"], S.qdd, Y["qdd"])
        rest = drive_terms(u, ca.SX(0), ca.SX(0), mp, input=inp, inductive=False)
        rates = ca.vertcat(d["di"], d["P_el"], d["P_cu"], d["P_gear"], d["P_fric"], 2 * E["D"], d["sat"],
                           T_eff * Y["psi_d"])
        return dict(dx=ca.vertcat(S.qd, Y["qdd"], rates), T_eff=T_eff, i=d["i"], v=d["v"], w_m=d["w_m"],
                    T_m=d["T_m"], T_w=d["T_w"], sat=d["sat"], T_rest=rest["T_w"], i_rest=rest["i"])

    V = {(inp, ind): variant(inp, ind) for inp in INPUTS for ind in (False, True)}
    volt, ind = fl[0] > 0.5, fl[1] > 0.5

    def pick(key):
        return ca.if_else(volt, ca.if_else(ind, V["voltage", True][key], V["voltage", False][key]),
                          ca.if_else(ind, V["torque", True][key], V["torque", False][key]))

    J_r = mp[MOTOR_NAMES.index("J_m")] * mp[MOTOR_NAMES.index("N")] ** 2 + mp[MOTOR_NAMES.index("J_g")]
    psi_d = E["al_d"] - S.qd[0]
    out = {k: pick(k) for k in V["torque", False]}
    return dict(S=S, x=ca.vertcat(S.q, S.qd, xe), p=ca.vertcat(S.p, mp, fl), mp=mp, fl=fl, u=u,
                J_r=J_r, psi_d=psi_d, rotor=0.5 * J_r * psi_d ** 2, **out)


@lru_cache(maxsize=None)
def _drive_functions(input: str, inductive: bool) -> dict:
    Y = _drive_symbols(input, inductive)
    S, d = Y["S"], Y["d"]
    sub = lambda e: ca.substitute(e, S.qdd, Y["qdd"])      # noqa: E731 - outputs at consistent accelerations
    args = [Y["x"], S.p, Y["mp"], S.contact, Y["u"]]
    names = ["x", "p", "mp", "contact", "u"]
    outs = {"i": d["i"], "v": d["v"], "w_m": d["w_m"], "T_m": d["T_m"], "T_w": d["T_w"], "sat": d["sat"],
            "T_eff": sub(Y["T_eff"]), "psi_d": Y["psi_d"], "E_cart": Y["E"]["kinetic"] + Y["E"]["U"]}
    return {"accel": ca.Function("drive_accel", args, [Y["qdd"]], names, ["qdd"]),
            "outputs": ca.Function("drive_outputs", args, list(outs.values()), names, list(outs))}


@lru_cache(maxsize=None)
def _psi_dot() -> ca.Function:
    from . import model
    S = model.symbols()
    return ca.Function("psi_dot", [S.q, S.qd, S.p], [S.e["al_d"] - S.qd[0]])


@lru_cache(maxsize=64)
def _drive_monitor(J_r: float, n: int) -> ca.Function:
    from . import model
    mon = model.functions()["monitor"]
    q, qd = ca.SX.sym("q", 2), ca.SX.sym("qd", 2)
    p, T = ca.SX.sym("p", mon.size1_in(2)), ca.SX.sym("T")
    d, d_d, H, F_N = mon(q, qd, p, T)
    f = ca.Function("drive_monitor", [q, qd, p, T], [d, d_d, H + 0.5 * J_r * _psi_dot()(q, qd, p) ** 2, F_N],
                    ["q", "qd", "p", "T"], ["d", "d_d", "H", "F_N"])
    return f if n == 1 else f.map(n)


@lru_cache(maxsize=16)
def _drive_integrator(input: str, inductive: bool, rtol: float, atol: float, n_out: int):
    from ..core.jit import in_jit_folder, jit_options
    from .simulate import Integrator
    Y = _drive_symbols(input, inductive)
    S, E = Y["S"], Y["E"]
    tau = ca.SX.sym("tau")
    a0, a1, t0, span = (ca.SX.sym(n) for n in ("a0", "a1", "t0", "span"))
    u_t = a0 + a1 * (t0 + tau * span)
    sub = lambda e: ca.substitute(e, Y["u"], u_t)      # noqa: E731
    dae = {"x": Y["x"], "z": S.qdd, "p": ca.vertcat(S.p, Y["mp"], S.contact, a0, a1, t0, span), "t": tau,
           "ode": span * sub(ca.vertcat(S.qd, S.qdd, Y["rates"])),
           "alg": sub(Y["res"]),
           "quad": span * sub(ca.vertcat(Y["T_eff"] * Y["psi_d"], 2 * E["D"]))}
    grid = np.linspace(0, 1, n_out + 1)[1:]
    opts = {"reltol": rtol, "abstol": atol, "suppress_algebraic": True, "max_num_steps": 100000,
            "disable_internal_warnings": True, **jit_options()}
    with in_jit_folder():
        F = ca.integrator(f"climb_drive_{input}_{int(inductive)}_{n_out}", "idas", dae, 0.0, list(grid), opts)
    return Integrator(F=F, tau=grid, dae=dae, opts=opts)
