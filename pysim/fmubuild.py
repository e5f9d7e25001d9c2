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
    "J": {"kg": 1, "m": 2, "s": -2},
}
_SPEC_UNIT = {"kg": "kg", "kg m^2": "kg.m2", "m": "m", "N/m": "N/m", "N s/m": "N.s/m", "m/s^2": "m/s2",
              "N m": "N.m", "s": "s"}


@dataclass(frozen=True)
class Var:
    name: str
    kind: str              # param | bparam | input | state | deriv | output | boutput | time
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
    out.append(Var("equilibrium_start", "bparam", 0, None,
                   "start at rest in the static equilibrium under the torque input (else at th_start, c_start)",
                   "parameter", "fixed", "exact", True))
    out.append(Var("th_start", "xstart", 0, "rad", "start wheel angle if not equilibrium_start",
                   "parameter", "fixed", "exact", 2.27046436562))
    out.append(Var("c_start", "xstart", 1, "m", "start tyre compression if not equilibrium_start",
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
    out.append(Var("contact", "boutput", 0, None, "the tyre rests on the lower ground", "output", "discrete",
                   "calculated"))
    return out


# ----------------------------------------------------------------------------------------------
# CasADi code generation
# ----------------------------------------------------------------------------------------------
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
    dest.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator("cart_casadi.c", {"with_header": True, "casadi_real": "double",
                                            "casadi_int": "long long int"})
    for fn in (ode, outs, static):
        cg.add(fn)
    cwd = os.getcwd()
    try:
        os.chdir(dest)
        cg.generate()
    finally:
        os.chdir(cwd)
    return dest / "cart_casadi.c"


def write_variables_header(dest: Path, vars_: list[Var]) -> Path:
    """variables.h: value references and their meaning for the C layer (generated, not edited)."""
    kinds = {"time": "V_TIME", "param": "V_PARAM", "bparam": "V_BPARAM", "xstart": "V_XSTART",
             "input": "V_INPUT", "state": "V_STATE", "deriv": "V_DERIV", "output": "V_OUTPUT",
             "boutput": "V_BOUTPUT"}
    lines = ["/* Generated by pysim/fmubuild.py from its variable table: do not edit. */",
             "#ifndef CART_VARIABLES_H", "#define CART_VARIABLES_H", "",
             f"#define CART_NP {len(model.PARAM_NAMES)}", "#define CART_NX 4", f"#define CART_NY {len(OUTPUTS)}", f"#define CART_NRAW {len(OUTPUTS) + 1}",
             f"#define CART_NVARS {len(vars_)}", f'#define CART_MODEL_ID "{MODEL_ID}"',
             f'#define CART_TOKEN3 "{{{_guid(vars_, "3")}}}"', f'#define CART_GUID2 "{{{_guid(vars_, "2")}}}"', "",
             "typedef enum { V_TIME, V_PARAM, V_BPARAM, V_XSTART, V_INPUT, V_STATE, V_DERIV, V_OUTPUT, V_BOUTPUT } VarKind;",
             "typedef struct { const char *name; VarKind kind; int index; int tunable; double start; } VarInfo;",
             "", "static const VarInfo CART_VARS[CART_NVARS] = {"]
    for v in vars_:
        start = float(v.start) if isinstance(v.start, (int, float)) else 0.0
        lines.append(f'    {{"{v.name}", {kinds[v.kind]}, {v.index}, {int(v.variability == "tunable")}, {start!r}}},')
    lines += ["};", "", "/* indices into the CasADi parameter vector */"]
    for i, name in enumerate(model.PARAM_NAMES):
        lines.append(f"#define P_{name} {i}")
    lines += ["", "/* defaults of the parameters the FMU does not expose (T0, t_step: the input's business) */",
              "static const double CART_P_DEFAULT[CART_NP] = {"]
    P = WILHELM2007
    for name in model.PARAM_NAMES:
        val = DEFAULT_H if name == "h" else float(getattr(P, name))
        lines.append(f"    {val!r},  /* {name} */")
    lines += ["};", "", "/* positions in the output vector of cart_out */",
              f"#define Y_D {[o[0] for o in OUTPUTS].index('d')}", f"#define Y_D_DOT {len(OUTPUTS)}", "", "#endif", ""]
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


_DOC = ("Cart whose elastic front wheel climbs a step (Wilhelm et al. 2007): CasADi model equations, "
        "pysim fmu layer")


def model_description3(vars_: list[Var]) -> str:
    vr = {v.name: i for i, v in enumerate(vars_)}
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    head = (f'<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="3.0" '
            f'{_attrs(modelName=MODEL_ID, instantiationToken="{" + _guid(vars_, "3") + "}", description=_DOC, generationTool="pysim", generationDateAndTime=now, variableNamingConvention="structured")}>\n'
            f'  <ModelExchange modelIdentifier="{MODEL_ID}" canGetAndSetFMUState="false" canSerializeFMUState="false"/>\n'
            f'  <CoSimulation modelIdentifier="{MODEL_ID}" canHandleVariableCommunicationStepSize="true" '
            f'canGetAndSetFMUState="false" canSerializeFMUState="false" hasEventMode="false"/>\n')
    body = [_unit_defs(vars_), "  <DefaultExperiment startTime=\"0\" stopTime=\"5\" tolerance=\"1e-08\" stepSize=\"0.001\"/>",
            "  <ModelVariables>"]
    for i, v in enumerate(vars_):
        tag = "Boolean" if v.kind in ("bparam", "boutput") else "Float64"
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
    for v in vars_:
        if v.causality == "output":
            body.append(f'    <Output valueReference="{vr[v.name]}"/>')
    for v in vars_:
        if v.kind == "deriv":
            body.append(f'    <ContinuousStateDerivative valueReference="{vr[v.name]}"/>')
    for v in vars_:
        if v.initial == "calculated":
            body.append(f'    <InitialUnknown valueReference="{vr[v.name]}"/>')
    body.append(f'    <EventIndicator valueReference="{vr["d"]}"/>')
    body.append("  </ModelStructure>")
    return head + "\n".join(body) + "\n</fmiModelDescription>\n"


def model_description2(vars_: list[Var]) -> str:
    vars2 = [v for v in vars_ if v.kind != "time"]        # FMI 2.0 has no time variable
    idx = {v.name: i + 1 for i, v in enumerate(vars2)}    # 1-based indices of ScalarVariables
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    head = (f'<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription fmiVersion="2.0" '
            f'{_attrs(modelName=MODEL_ID, guid="{" + _guid(vars_, "2") + "}", description=_DOC, generationTool="pysim", generationDateAndTime=now, variableNamingConvention="structured", numberOfEventIndicators=1)}>\n'
            f'  <ModelExchange modelIdentifier="{MODEL_ID}" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>\n'
            f'  <CoSimulation modelIdentifier="{MODEL_ID}" canHandleVariableCommunicationStepSize="true" '
            f'canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>\n')
    body = [_unit_defs(vars2), "  <DefaultExperiment startTime=\"0\" stopTime=\"5\" tolerance=\"1e-08\" stepSize=\"0.001\"/>",
            "  <ModelVariables>"]
    all_vr = {v.name: i for i, v in enumerate(vars_)}     # same value references as the FMI 3 FMU
    for v in vars2:
        a = dict(name=v.name, valueReference=all_vr[v.name], description=v.description, causality=v.causality,
                 variability=v.variability, initial=v.initial if v.kind != "input" else None)
        if v.kind in ("bparam", "boutput"):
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
C_SOURCES = ["cart.c", "solver.c", "instance.c"]
FMI_SOURCES = {"3": "fmi3.c", "2": "fmi2.c"}


def fmi_headers() -> Path:
    import fmpy
    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi3Functions.h").exists():
        raise SimulationError(f"the FMI headers are missing from fmpy ({path})")
    return path


def compile_library(version: str, gen: Path, out: Path, extra_flags: list[str] | None = None) -> Path:
    """gcc: the FMI layer of one version + the shared instance layer + the generated model code."""
    if shutil.which("gcc") is None:
        raise SimulationError("gcc is needed to build the FMUs")
    sources = [SRC / s for s in C_SOURCES] + [SRC / FMI_SOURCES[version], gen / "cart_casadi.c"]
    cmd = ["gcc", "-shared", "-fPIC", "-O2", "-std=c99", "-Wall", "-Wextra", "-Wno-unused-parameter",
           "-fvisibility=hidden", f"-I{SRC}", f"-I{gen}", f"-I{fmi_headers()}", *(extra_flags or []),
           "-o", str(out), *map(str, sources), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SimulationError(f"gcc failed building the FMI {version} binary:\n{proc.stderr.strip()}")
    return out


def _pack(fmu_path: Path, md: str, binary: Path, platform: str, gen: Path):
    tmp = fmu_path.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", md)
        z.write(binary, f"binaries/{platform}/{MODEL_ID}.so")
        for s in C_SOURCES + list(FMI_SOURCES.values()) + ["cart.h", "solver.h", "instance.h"]:
            z.write(SRC / s, f"sources/{s}")
        z.write(gen / "cart_casadi.c", "sources/cart_casadi.c")
        z.write(gen / "cart_casadi.h", "sources/cart_casadi.h")
        z.write(gen / "variables.h", "sources/variables.h")
        z.writestr("documentation/index.html", _documentation())
    os.replace(tmp, fmu_path)


def _documentation() -> str:
    rows = "".join(f"<tr><td>{v.name}</td><td>{v.causality}</td><td>{v.unit or ''}</td><td>{v.description}</td></tr>"
                   for v in variables())
    return (f"<html><body><h1>{MODEL_ID}</h1><p>{_DOC}. See the README of the pysim project.</p>"
            f"<table><tr><th>name</th><th>causality</th><th>unit</th><th>meaning</th></tr>{rows}</table></body></html>")


def build(out_dir: Path = BUILD) -> dict:
    """Generate, compile and pack both FMUs; returns their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    vars_ = variables()
    with tempfile.TemporaryDirectory(prefix="fmubuild_") as tmp:
        gen = Path(tmp) / "gen"
        generate_casadi(gen)
        write_variables_header(gen, vars_)
        src_gen = out_dir / "src"            # kept for debugging builds and the sanitizer test
        if src_gen.exists():
            shutil.rmtree(src_gen)
        shutil.copytree(gen, src_gen)
        results = {}
        for version, md, platform in (("3", model_description3(vars_), PLATFORM3),
                                      ("2", model_description2(vars_), PLATFORM2)):
            lib = compile_library(version, gen, Path(tmp) / f"{MODEL_ID}_fmi{version}.so")
            fmu = out_dir / f"{MODEL_ID}_fmi{version}.fmu"
            _pack(fmu, md, lib, platform, gen)
            results[f"fmi{version}"] = str(fmu)
    return {"fmus": results, "interfaces": {"fmi3": ["ModelExchange", "CoSimulation"],
                                            "fmi2": ["ModelExchange", "CoSimulation"]}}


def fmu_path(version: str = "3", out_dir: Path = BUILD) -> Path:
    return Path(out_dir) / f"{MODEL_ID}_fmi{version}.fmu"


def ensure_built(out_dir: Path = BUILD) -> dict:
    """Build the FMUs unless both exist and are newer than every source they come from."""
    fmus = [fmu_path("3", out_dir), fmu_path("2", out_dir)]
    deps = list(SRC.glob("*")) + [Path(__file__), ROOT / "pysim" / "model.py", ROOT / "pysim" / "params.py"]
    if all(f.exists() for f in fmus):
        oldest = min(f.stat().st_mtime for f in fmus)
        if all(d.stat().st_mtime <= oldest for d in deps if d.exists()):
            return {"fmus": {"fmi3": str(fmus[0]), "fmi2": str(fmus[1])}, "rebuilt": False}
    res = build(out_dir)
    res["rebuilt"] = True
    return res

