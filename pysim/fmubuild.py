"""Build the FMUs of the step-climbing cart (FMI 3.0 ME + CS, FMI 2.0 CS + ME).

The model equations come from ``pysim.model`` through CasADi's C code generation; the FMI plumbing
is hand-written C in ``fmu/src`` (one shared instance layer, one file per FMI version, an
embedded Dormand-Prince integrator with event location for co-simulation).  This module holds the
one table of FMU variables; from it come both model descriptions and the C header with the value
references, so names, units and defaults are written once.

    python -m pysim fmu build --json      # or: make fmu
"""

from __future__ import annotations

import datetime
import hashlib
import os
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import casadi as ca

from . import model
from .errors import SimulationError
from .params import SPECS, WILHELM2007

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "fmu" / "src"
BUILD = ROOT / "fmu" / "build"
MODEL_ID = "StepClimbingCart"
DEFAULT_H = 0.016                  # m, the published 16 mm step
PLATFORM3 = "x86_64-linux"
PLATFORM2 = "linux64"

UNITS = {   # unit -> SI base-unit exponents (FMI BaseUnit attributes)
    "1": {}, "m": {"m": 1}, "kg": {"kg": 1}, "kg.m2": {"kg": 1, "m": 2}, "s": {"s": 1},
    "N/m": {"kg": 1, "s": -2}, "N.s/m": {"kg": 1, "s": -1}, "m/s2": {"m": 1, "s": -2},
    "m/s": {"m": 1, "s": -1}, "rad": {"rad": 1}, "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2}, "N": {"kg": 1, "m": 1, "s": -2}, "N.m": {"kg": 1, "m": 2, "s": -2},
    "J": {"kg": 1, "m": 2, "s": -2}, "s/m": {"s": 1, "m": -1}, "m/s3": {"m": 1, "s": -3},
}
_SPEC_UNIT = {"kg": "kg", "kg m^2": "kg.m2", "m": "m", "N/m": "N/m", "N s/m": "N.s/m", "m/s^2": "m/s2",
              "N m": "N.m", "s": "s"}


@dataclass(frozen=True)
class Var:
    name: str
    kind: str              # time | param | flag | aux | input | state | deriv | output | mode
    index: int             # index into the C arrays of its kind (p, x, dx, y)
    unit: str | None
    description: str
    causality: str
    variability: str
    initial: str | None = None
    start: float | bool | None = None
    derivative_of: str | None = None


# outputs computed by cart_outputs() in fmu/src/cart.c, in this order
OUTPUTS = [
    ("al", "rad", "pitch angle of the cart, nose up positive"),
    ("d", "m", "penetration of the undeformed tyre into the lower ground (event indicator: contact while > 0)"),
    ("F_ground", "N", "vertical force of the lower ground on the tyre"),
    ("F_N", "N", "normal force of the step corner on the tyre, along corner -> wheel centre"),
    ("F_T", "N", "tangential force of the step corner on the tyre (T / R)"),
    ("mu_c", "1", "friction coefficient the corner must provide, F_T / F_N (1e300 while F_N <= 0)"),
    ("x_F", "m", "x of the wheel centre (step corner at the origin, climbing towards +x)"),
    ("y_F", "m", "y of the wheel centre (lower ground at y = -h)"),
    ("H", "J", "K + U - T (al - th); cannot rise while T is constant"),
]
TUNABLE = {"k_d", "k_dv"}          # changing damping mid-run keeps the state consistent


def variables() -> list[Var]:
    P = WILHELM2007
    out = [Var("time", "time", 0, "s", "simulation time", "independent", "continuous")]
    for i, name in enumerate(model.PARAM_NAMES):
        if name in ("T0", "t_step"):
            continue                 # the torque profile is the input's business, not the model's
        if name == "h":
            unit, doc, start = "m", "step height (the lower ground is y = -h)", DEFAULT_H
        else:
            unit, doc, start = _SPEC_UNIT[SPECS[name].unit], SPECS[name].doc, float(getattr(P, name))
        out.append(Var(name, "param", i, unit, doc, "parameter",
                       "tunable" if name in TUNABLE else "fixed", "exact", start))
    out.append(Var("equilibrium_start", "flag", 0, None,
                   "start at rest in the static equilibrium under the torque input (else at th_start, c_start)",
                   "parameter", "fixed", "exact", True))
    out.append(Var("th_start", "aux", 0, "rad", "start wheel angle if not equilibrium_start",
                   "parameter", "fixed", "exact", 2.27046436562))
    out.append(Var("c_start", "aux", 1, "m", "start tyre compression if not equilibrium_start",
                   "parameter", "fixed", "exact", 1.90110155729e-4))
    out.append(Var("T", "input", 0, "N.m", "drive torque between cart and wheel (positive climbs)",
                   "input", "continuous", None, WILHELM2007.T0))
    states = [("th", "rad", "wheel angle: corner -> wheel centre against the x axis (climbed at pi/2)"),
              ("c", "m", "radial tyre compression at the corner"),
              ("th_dot", "rad/s", "der(th)"), ("c_dot", "m/s", "der(c)")]
    for i, (name, unit, doc) in enumerate(states):
        caus = "output" if name in ("th", "c") else "local"
        out.append(Var(name, "state", i, unit, doc, caus, "continuous", "calculated"))
    dunits = ["rad/s", "m/s", "rad/s2", "m/s2"]
    for i, (name, _, _) in enumerate(states):
        out.append(Var(f"der({name})", "deriv", i, dunits[i], f"time derivative of {name}", "local",
                       "continuous", "calculated", derivative_of=name))
    for i, (name, unit, doc) in enumerate(OUTPUTS):
        out.append(Var(name, "output", i, unit, doc, "output", "continuous", "calculated"))
    out.append(Var("contact", "mode", 0, None, "the tyre rests on the lower ground", "output", "discrete",
                   "calculated"))
    return out


def _cart_p_default() -> list[float]:
    P = WILHELM2007
    return [DEFAULT_H if n == "h" else float(getattr(P, n)) for n in model.PARAM_NAMES]


def _cart_extra() -> list[str]:
    return ["/* positions in the output vector of cart_out */", f"#define CART_NRAW {len(OUTPUTS) + 1}",
            f"#define Y_D {[o[0] for o in OUTPUTS].index('d')}", f"#define Y_D_DOT {len(OUTPUTS)}"]


# ----------------------------------------------------------------------------------------------
# CasADi code generation
# ----------------------------------------------------------------------------------------------
def _generate(dest: Path, name: str, functions) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator(f"{name}.c", {"with_header": True, "casadi_real": "double", "casadi_int": "long long int"})
    for fn in functions:
        cg.add(fn)
    cwd = os.getcwd()
    try:
        os.chdir(dest)
        cg.generate()
    finally:
        os.chdir(cwd)
    return dest / f"{name}.c"


def generate_casadi(dest: Path) -> Path:
    """Write cart_casadi.c: the ODE right-hand side, the outputs and the static residual."""
    f = model.functions()
    x = ca.SX.sym("x", 4)
    q, qd = x[:2], x[2:]
    p = ca.SX.sym("p", len(model.PARAM_NAMES))
    contact, T = ca.SX.sym("contact"), ca.SX.sym("T")
    qdd = f["accel"](q, qd, p, contact, T)
    ode = ca.Function("cart_ode", [x, p, contact, T], [ca.densify(ca.vertcat(qd, qdd))], ["x", "p", "contact", "T"], ["dx"])
    o = f["outputs"](q=q, qd=qd, p=p, contact=contact, T=T)
    H = f["monitor"](q, qd, p, T)[2]
    mu_c = ca.if_else(o["F_N"] > 0, o["F_T"] / o["F_N"], 1e300)
    # the exposed outputs in the order of OUTPUTS, then d' (for the contact logic, not exposed)
    y = ca.vertcat(o["al"], o["d"], o["F_ground"], o["F_N"], o["F_T"], mu_c, o["xF"], o["yF"], H, o["d_d"])
    outs = ca.Function("cart_out", [x, p, contact, T], [ca.densify(y)], ["x", "p", "contact", "T"], ["y"])
    st = f["static"](q, p, contact, T)
    J = f["static_jac"](q, p, contact, T)[0]
    static = ca.Function("cart_static", [q, p, contact, T], [ca.densify(st), ca.densify(J)],
                         ["q", "p", "contact", "T"], ["res", "J"])
    return _generate(dest, "cart_casadi", (ode, outs, static))


def write_variables_header(dest: Path, spec: "Spec", vars_: list[Var]) -> Path:
    """variables.h: sizes, value references and their meaning for the C layer (generated)."""
    kinds = {"time": "V_TIME", "param": "V_PARAM", "flag": "V_FLAG", "aux": "V_AUX", "input": "V_INPUT",
             "state": "V_STATE", "deriv": "V_DERIV", "output": "V_OUTPUT", "mode": "V_MODE"}
    count = lambda k: sum(v.kind == k for v in vars_)
    lines = ["/* Generated by pysim/fmubuild.py from its variable table: do not edit. */",
             "#ifndef MODEL_VARIABLES_H", "#define MODEL_VARIABLES_H", "",
             f"#define MODEL_NP {len(spec.p_names)}", f"#define MODEL_NX {count('state')}",
             f"#define MODEL_NU {max(count('input'), 1)}", f"#define MODEL_NY {max(count('output'), 1)}",
             f"#define MODEL_NAUX {max(count('aux'), 1)}", f"#define MODEL_NFLAGS {max(count('flag'), 1)}",
             f"#define MODEL_NZ {spec.nz}", f"#define MODEL_NVARS {len(vars_)}", f'#define MODEL_ID "{spec.id}"',
             f'#define MODEL_TOKEN3 "{{{_guid(vars_, "3")}}}"', f'#define MODEL_GUID2 "{{{_guid(vars_, "2")}}}"', "",
             "typedef enum { V_TIME, V_PARAM, V_FLAG, V_AUX, V_INPUT, V_STATE, V_DERIV, V_OUTPUT, V_MODE } VarKind;",
             "typedef struct { const char *name; VarKind kind; int index; int tunable; double start; } VarInfo;",
             "", "static const VarInfo MODEL_VARS[MODEL_NVARS] = {"]
    for v in vars_:
        start = float(v.start) if isinstance(v.start, (int, float)) else 0.0
        lines.append(f'    {{"{v.name}", {kinds[v.kind]}, {v.index}, {int(v.variability == "tunable")}, {start!r}}},')
    lines += ["};", "", "/* indices into the CasADi parameter vector */"]
    lines += [f"#define P_{name} {i}" for i, name in enumerate(spec.p_names)]
    lines += ["", "/* defaults of the whole parameter vector (also of entries the FMU does not expose) */",
              "static const double MODEL_P_DEFAULT[MODEL_NP] = {"]
    lines += [f"    {float(val)!r},  /* {name} */" for name, val in zip(spec.p_names, spec.p_default())]
    lines += ["};", ""] + spec.extra_defines() + ["", "#endif", ""]
    path = dest / "variables.h"
    path.write_text("\n".join(lines))
    return path


# ----------------------------------------------------------------------------------------------
# Model descriptions
# ----------------------------------------------------------------------------------------------
def _guid(vars_: list[Var], version: str) -> str:
    h = hashlib.sha256((version + "".join(f"{v.name}{v.kind}{v.unit}{v.start}" for v in vars_)).encode())
    return str(uuid.UUID(h.hexdigest()[:32]))


def _unit_defs(vars_: list[Var]) -> str:
    used = sorted({v.unit for v in vars_ if v.unit})
    rows = ["  <UnitDefinitions>"]
    for u in used:
        base = " ".join(f'{k}="{e}"' for k, e in UNITS[u].items())
        rows.append(f'    <Unit name="{u}"><BaseUnit {base}/></Unit>' if base else f'    <Unit name="{u}"/>')
    rows.append("  </UnitDefinitions>")
    return "\n".join(rows)


def _attrs(**kw) -> str:
    return " ".join(f"{k}={quoteattr(str(v))}" for k, v in kw.items() if v is not None)


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v))


@dataclass(frozen=True)
class Spec:
    """One FMU: its model layer (a C file of fmu/src implementing model.h), generated CasADi code and
    variable table."""
    id: str
    description: str
    c_source: str
    generated: str                       # base name of the CasADi-generated C file
    variables: object                    # () -> list[Var]
    generate: object                     # (dest) -> Path
    p_names: tuple
    p_default: object                    # () -> list[float]
    extra_defines: object = lambda: []
    nz: int = 0
    indicator: str | None = None         # the output variable that is the event indicator


def model_description3(spec: Spec, vars_: list[Var]) -> str:
    vr = {v.name: i for i, v in enumerate(vars_)}
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    head = (f'<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="3.0" '
            f'{_attrs(modelName=spec.id, instantiationToken="{" + _guid(vars_, "3") + "}", description=spec.description, generationTool="pysim", generationDateAndTime=now, variableNamingConvention="structured")}>\n'
            f'  <ModelExchange modelIdentifier="{spec.id}" canGetAndSetFMUState="false" canSerializeFMUState="false"/>\n'
            f'  <CoSimulation modelIdentifier="{spec.id}" canHandleVariableCommunicationStepSize="true" '
            f'canGetAndSetFMUState="false" canSerializeFMUState="false" hasEventMode="false"/>\n')
    body = [_unit_defs(vars_), "  <DefaultExperiment startTime=\"0\" stopTime=\"5\" tolerance=\"1e-08\" stepSize=\"0.001\"/>",
            "  <ModelVariables>"]
    for i, v in enumerate(vars_):
        tag = "Boolean" if v.kind in ("flag", "mode") else "Float64"
        a = dict(name=v.name, valueReference=i, description=v.description, causality=v.causality,
                 variability=v.variability, initial=v.initial if v.kind not in ("time", "input") else None)
        if tag == "Float64":
            a["unit"] = v.unit
            if v.derivative_of:
                a["derivative"] = vr[v.derivative_of]
        if v.start is not None:
            a["start"] = _fmt(v.start)
        body.append(f"    <{tag} {_attrs(**a)}/>")
    body.append("  </ModelVariables>")
    body.append("  <ModelStructure>")
    body += [f'    <Output valueReference="{vr[v.name]}"/>' for v in vars_ if v.causality == "output"]
    body += [f'    <ContinuousStateDerivative valueReference="{vr[v.name]}"/>' for v in vars_ if v.kind == "deriv"]
    body += [f'    <InitialUnknown valueReference="{vr[v.name]}"/>' for v in vars_ if v.initial == "calculated"]
    if spec.indicator:
        body.append(f'    <EventIndicator valueReference="{vr[spec.indicator]}"/>')
    body.append("  </ModelStructure>")
    return head + "\n".join(body) + "\n</fmiModelDescription>\n"


def model_description2(spec: Spec, vars_: list[Var]) -> str:
    vars2 = [v for v in vars_ if v.kind != "time"]        # FMI 2.0 has no time variable
    idx = {v.name: i + 1 for i, v in enumerate(vars2)}    # 1-based indices of ScalarVariables
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    head = (f'<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="2.0" '
            f'{_attrs(modelName=spec.id, guid="{" + _guid(vars_, "2") + "}", description=spec.description, generationTool="pysim", generationDateAndTime=now, variableNamingConvention="structured", numberOfEventIndicators=spec.nz)}>\n'
            f'  <ModelExchange modelIdentifier="{spec.id}" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>\n'
            f'  <CoSimulation modelIdentifier="{spec.id}" canHandleVariableCommunicationStepSize="true" '
            f'canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>\n')
    body = [_unit_defs(vars2), "  <DefaultExperiment startTime=\"0\" stopTime=\"5\" tolerance=\"1e-08\" stepSize=\"0.001\"/>",
            "  <ModelVariables>"]
    all_vr = {v.name: i for i, v in enumerate(vars_)}     # same value references as the FMI 3 FMU
    for v in vars2:
        a = dict(name=v.name, valueReference=all_vr[v.name], description=v.description, causality=v.causality,
                 variability=v.variability, initial=v.initial if v.kind != "input" else None)
        if v.kind in ("flag", "mode"):
            inner = f"<Boolean{' start=' + quoteattr(_fmt(v.start)) if v.start is not None else ''}/>"
        else:
            ra = {"unit": v.unit}
            if v.derivative_of:
                ra["derivative"] = idx[v.derivative_of]
            if v.start is not None:
                ra["start"] = _fmt(v.start)
            inner = f"<Real {_attrs(**ra)}/>"
        body.append(f"    <ScalarVariable {_attrs(**a)}>{inner}</ScalarVariable>")
    body.append("  </ModelVariables>")
    body.append("  <ModelStructure>")
    body.append("    <Outputs>")
    body += [f'      <Unknown index="{idx[v.name]}"/>' for v in vars2 if v.causality == "output"]
    body.append("    </Outputs>")
    body.append("    <Derivatives>")
    body += [f'      <Unknown index="{idx[v.name]}"/>' for v in vars2 if v.kind == "deriv"]
    body.append("    </Derivatives>")
    body.append("    <InitialUnknowns>")
    body += [f'      <Unknown index="{idx[v.name]}"/>' for v in vars2 if v.initial == "calculated"]
    body.append("    </InitialUnknowns>")
    body.append("  </ModelStructure>")
    return head + "\n".join(body) + "\n</fmiModelDescription>\n"


# ----------------------------------------------------------------------------------------------
# Compile and pack
# ----------------------------------------------------------------------------------------------
C_SOURCES = ["solver.c", "instance.c", "model_common.c"]
C_HEADERS = ["model.h", "solver.h", "instance.h"]
FMI_SOURCES = {"3": "fmi3.c", "2": "fmi2.c"}


def fmi_headers() -> Path:
    import fmpy
    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi3Functions.h").exists():
        raise SimulationError(f"the FMI headers are missing from fmpy ({path})")
    return path


def sources(spec: Spec, version: str, gen: Path) -> list[Path]:
    return ([SRC / s for s in C_SOURCES] + [SRC / spec.c_source, SRC / FMI_SOURCES[version]] +
            [gen / f"{spec.generated}.c"])


def compile_library(spec: Spec, version: str, gen: Path, out: Path, extra_flags: list[str] | None = None) -> Path:
    """gcc: the FMI layer of one version + the shared instance layer + the model layer + its
    generated code."""
    if shutil.which("gcc") is None:
        raise SimulationError("gcc is needed to build the FMUs")
    cmd = ["gcc", "-shared", "-fPIC", "-O2", "-std=c99", "-Wall", "-Wextra", "-Wno-unused-parameter",
           "-fvisibility=hidden", f"-I{SRC}", f"-I{gen}", f"-I{fmi_headers()}", *(extra_flags or []),
           "-o", str(out), *map(str, sources(spec, version, gen)), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SimulationError(f"gcc failed building the FMI {version} binary of {spec.id}:\n{proc.stderr.strip()}")
    return out


def _pack(spec: Spec, vars_, fmu_path: Path, md: str, binary: Path, platform: str, gen: Path):
    tmp = fmu_path.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", md)
        z.write(binary, f"binaries/{platform}/{spec.id}.so")
        for s in C_SOURCES + C_HEADERS + list(FMI_SOURCES.values()) + [spec.c_source]:
            z.write(SRC / s, f"sources/{s}")
        for s in (f"{spec.generated}.c", f"{spec.generated}.h", "variables.h"):
            z.write(gen / s, f"sources/{s}")
        z.writestr("documentation/index.html", _documentation(spec, vars_))
    os.replace(tmp, fmu_path)


def _documentation(spec: Spec, vars_) -> str:
    rows = "".join(f"<tr><td>{v.name}</td><td>{v.causality}</td><td>{v.unit or ''}</td><td>{v.description}</td></tr>"
                   for v in vars_)
    return (f"<html><body><h1>{spec.id}</h1><p>{spec.description}. See the README of the pysim project.</p>"
            f"<table><tr><th>name</th><th>causality</th><th>unit</th><th>meaning</th></tr>{rows}</table></body></html>")


# ----------------------------------------------------------------------------------------------
# The forklift slip plant (pysim.wmr.forklift)
# ----------------------------------------------------------------------------------------------
_FORKLIFT_PARAM_UNITS = {
    "M": ("kg", "mass"), "I_T": ("kg.m2", "yaw inertia about the centre of mass"),
    "l12": ("m", "half the distance between the drive wheels"), "l3": ("m", "steer wheel behind the drive axle"),
    "l_MC": ("m", "centre of mass behind the drive axle"), "h_MC": ("m", "height of the centre of mass"),
    "r1": ("m", "unloaded radius of the right drive wheel"), "r2": ("m", "unloaded radius of the left drive wheel"),
    "I_r": ("kg.m2", "drive wheel and motor inertia"), "k_tyre": ("N/m", "radial tyre stiffness (rolling radius r - F_N/k)"),
    "load_lag": ("s", "lag of the load transfer"), "g": ("m/s2", "gravitational acceleration"),
    "steer_tau": ("s", "steering servo time constant"), "steer_rate": ("rad/s", "steering servo rate limit"),
    "c_x": ("s/m", "linear law, lateral (per unit load and sliding speed)"),
    "c_y": ("s/m", "linear law, longitudinal"), "Bx": ("1", "magic formula lateral B"), "Cx": ("1", "lateral C"),
    "Dx": ("1", "lateral D (peak friction)"), "Ex": ("1", "lateral E"), "By": ("1", "longitudinal B"),
    "Cy": ("1", "longitudinal C"), "Dy": ("1", "longitudinal D (peak friction)"), "Ey": ("1", "longitudinal E"),
    "magic": ("1", "traction law: 0 linear (eq. 63), 1 magic formula on the slips of eq. (39)"),
}
_FORKLIFT_STATES = [("X", "m", "x of frame R (mid drive axle) in the floor frame"), ("Y", "m", "y of frame R"),
                    ("theta", "rad", "heading: angle of the axis x_R (unwrapped)"),
                    ("vx", "m/s", "velocity of R along x_R"), ("vy", "m/s", "velocity of R along y_R (forward)"),
                    ("omega", "rad/s", "yaw rate"), ("phi1_dot", "rad/s", "right drive wheel rate (negative forward)"),
                    ("phi2_dot", "rad/s", "left drive wheel rate"), ("phi1", "rad", "right drive wheel angle (encoder)"),
                    ("phi2", "rad", "left drive wheel angle (encoder)"), ("beta3", "rad", "steering angle"),
                    ("ax_f", "m/s2", "lagged acceleration of the MC along x_R (load transfer)"),
                    ("ay_f", "m/s2", "lagged acceleration of the MC along y_R")]
_DER_UNIT = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2", "m/s2": "m/s3"}


def _forklift_defaults():
    from .wmr import forklift as F
    fk = F.load()
    return F.plant_parameters(fk, F.SCENARIOS["saturating"])


def forklift_variables() -> list[Var]:
    from .wmr import forklift as F
    P = _forklift_defaults()
    out = [Var("time", "time", 0, "s", "simulation time", "independent", "continuous")]
    for i, name in enumerate(F.PLANT_PARAMS):
        unit, doc = _FORKLIFT_PARAM_UNITS[name]
        out.append(Var(name, "param", i, unit, doc, "parameter", "fixed", "exact", float(P[i])))
    for i, (name, doc) in enumerate((("X0", "start x of R"), ("Y0", "start y of R"), ("theta0", "start heading"))):
        out.append(Var(name, "aux", i, "rad" if name == "theta0" else "m", f"{doc} (at rest)", "parameter",
                       "fixed", "exact", 0.0))
    for i, (name, unit, doc) in enumerate((("tau1", "N.m", "drive torque, right wheel"),
                                           ("tau2", "N.m", "drive torque, left wheel"),
                                           ("beta_cmd", "rad", "steering command"))):
        out.append(Var(name, "input", i, unit, doc, "input", "continuous", None, 0.0))
    for i, (name, unit, doc) in enumerate(_FORKLIFT_STATES):
        out.append(Var(name, "state", i, unit, doc, "output", "continuous", "calculated"))
    for i, (name, unit, _) in enumerate(_FORKLIFT_STATES):
        out.append(Var(f"der({name})", "deriv", i, _DER_UNIT[unit], f"time derivative of {name}", "local",
                       "continuous", "calculated", derivative_of=name))
    for i, name in enumerate(("F_N1", "F_N2", "F_N3")):
        out.append(Var(name, "output", i, "N", f"normal load of wheel {i + 1}", "output", "continuous", "calculated"))
    return out


def generate_forklift(dest: Path) -> Path:
    from .wmr import forklift as F
    f = F.rhs_function("switch")
    x = ca.SX.sym("x", len(F.STATE))
    u = ca.SX.sym("u", 3)
    p = ca.SX.sym("p", len(F.PLANT_PARAMS))
    xdot, extra = f(x, u, p)
    rhs = ca.Function("fl_rhs", [x, u, p], [ca.densify(xdot)], ["x", "u", "p"], ["xdot"])
    out = ca.Function("fl_out", [x, u, p], [ca.densify(extra[:3])], ["x", "u", "p"], ["loads"])
    return _generate(dest, "forklift_casadi", (rhs, out))


def _forklift_p_names():
    from .wmr import forklift as F
    return tuple(F.PLANT_PARAMS)


FMU_MODELS = {
    "cart": Spec(id=MODEL_ID, description="Cart whose elastic front wheel climbs a step (Wilhelm et al. 2007): "
                 "CasADi model equations, pysim FMI layer", c_source="cart.c", generated="cart_casadi",
                 variables=variables, generate=generate_casadi, p_names=tuple(model.PARAM_NAMES),
                 p_default=_cart_p_default, extra_defines=_cart_extra, nz=1, indicator="d"),
    "forklift": Spec(id="ForkliftSlipPlant", description="Tricycle forklift on a horizontal floor with slipping tyres "
                     "(Gracia & Tornero 2007, Fig. 4): the ground-truth plant of pysim.wmr.forklift",
                     c_source="forklift.c", generated="forklift_casadi", variables=forklift_variables,
                     generate=generate_forklift, p_names=(), p_default=lambda: list(_forklift_defaults())),
}


def build(out_dir: Path = BUILD, models=("cart", "forklift")) -> dict:
    """Generate, compile and pack the FMUs (FMI 3.0 and 2.0 of each model); returns their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    results, interfaces = {}, {}
    for key in models:
        spec = FMU_MODELS[key]
        if key == "forklift":
            spec = Spec(**{**spec.__dict__, "p_names": _forklift_p_names()})
        vars_ = spec.variables()
        with tempfile.TemporaryDirectory(prefix="fmubuild_") as tmp:
            gen = Path(tmp) / "gen"
            spec.generate(gen)
            write_variables_header(gen, spec, vars_)
            src_gen = out_dir / "src" / key             # kept for the sanitizer test and for debugging
            if src_gen.exists():
                shutil.rmtree(src_gen)
            shutil.copytree(gen, src_gen)
            for version, md, platform in (("3", model_description3(spec, vars_), PLATFORM3),
                                          ("2", model_description2(spec, vars_), PLATFORM2)):
                lib = compile_library(spec, version, gen, Path(tmp) / f"{spec.id}_fmi{version}.so")
                fmu = out_dir / f"{spec.id}_fmi{version}.fmu"
                _pack(spec, vars_, fmu, md, lib, platform, gen)
                results[f"{key}_fmi{version}" if key != "cart" else f"fmi{version}"] = str(fmu)
        interfaces[key] = {"fmi3": ["ModelExchange", "CoSimulation"], "fmi2": ["ModelExchange", "CoSimulation"]}
    return {"fmus": results, "interfaces": interfaces}


def fmu_path(version: str = "3", out_dir: Path = BUILD, model_key: str = "cart") -> Path:
    return Path(out_dir) / f"{FMU_MODELS[model_key].id}_fmi{version}.fmu"


def ensure_built(out_dir: Path = BUILD) -> dict:
    """Build the FMUs unless all exist and are newer than every source they come from."""
    fmus = {("fmi" + v if k == "cart" else f"{k}_fmi{v}"): fmu_path(v, out_dir, k)
            for k in FMU_MODELS for v in ("3", "2")}
    deps = list(SRC.glob("*")) + [Path(__file__), ROOT / "pysim" / "model.py", ROOT / "pysim" / "params.py",
                                  ROOT / "pysim" / "wmr" / "forklift.py", ROOT / "examples" / "robots" / "tricycle_forklift.toml"]
    if all(f.exists() for f in fmus.values()):
        oldest = min(f.stat().st_mtime for f in fmus.values())
        if all(d.stat().st_mtime <= oldest for d in deps if d.exists()):
            return {"fmus": {k: str(v) for k, v in fmus.items()}, "rebuilt": False}
    res = build(out_dir)
    res["rebuilt"] = True
    return res
