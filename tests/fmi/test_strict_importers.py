"""What strict importers check, each against an oracle outside the FMU's own claims:

* InitialUnknowns: every dependency the FMU really has at initialisation (found by perturbing each
  parameter and input in fmpy and seeing which initial values change) is declared, in every FMU
  and both FMI versions; the two-FMU system fmu/systems/cart_liftoff has no algebraic loop in its
  initialisation graph, and a master that orders the initialisation by it initialises the system;
* no output of any FMU is NaN or infinite over climbs with airborne phases (fmpy, CS and ME);
* exported symbols: the Linux binaries, their rebuilds from sources/ and the Windows DLLs export
  the FMI functions and nothing else; two source-built FMUs with FMI3_FUNCTION_PREFIX link into one
  program and run there as they run alone; two FMUs loaded with RTLD_GLOBAL run as they run alone;
* serialized FMU states: refused by the other FMI version's FMU, another model and another build,
  with an error status and a log message; taken by the same FMU.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT

import fmpy  # noqa: F401  (pinned: a missing one is a failure, not a skip)
from fmpy import extract, read_model_description         # noqa: E402
from fmpy.fmi2 import FMU2Slave                           # noqa: E402
from fmpy.fmi3 import FMU3Slave                           # noqa: E402

from pysim.fmi import build as fmubuild, models as fmumodels   # noqa: E402

MODELS = ("fmi3", "fmi2", "drivecart_fmi3", "drivecart_fmi2", "forklift_fmi3", "forklift_fmi2", "freecart_fmi3",
          "freecart_fmi2")
ALL = MODELS + ("liftoff_controller_fmi2",)
SYSTEM = ROOT / "fmu" / "systems" / "cart_liftoff" / "OspSystemStructure.xml"


@pytest.fixture(scope="module")
def fmus():
    return fmumodels.build_all(only_if_changed=True)["fmus"]


@pytest.fixture(scope="module")
def unzipped(fmus, tmp_path_factory):
    root = tmp_path_factory.mktemp("unz")
    return {k: extract(p, unzipdir=str(root / k)) for k, p in fmus.items()}


def _version(path: str) -> str:
    return read_model_description(path).fmiVersion[0]


# ---------------------------------------------------------------------------------------------
# A minimal fmpy Co-Simulation instance of either version
# ---------------------------------------------------------------------------------------------
class Inst:
    def __init__(self, path: str, unz: str, log: list | None = None):
        self.md = md = read_model_description(path)
        self.v3 = md.fmiVersion.startswith("3")
        self.var = {v.name: v for v in md.modelVariables}
        cls = FMU3Slave if self.v3 else FMU2Slave
        self.fmu = cls(guid=md.guid, unzipDirectory=unz, modelIdentifier=md.coSimulation.modelIdentifier,
                       instanceName="strict", fmiCallLogger=None)
        if log is None:
            self.fmu.instantiate()
        elif self.v3:
            from fmpy.fmi3 import fmi3LogMessageCallback
            self._cb = fmi3LogMessageCallback(lambda env, status, cat, msg: log.append(msg.decode()))
            self.fmu.instantiate(loggingOn=True, logMessage=self._cb)
        else:
            from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
                fmi2CallbackFreeMemoryTYPE, calloc, free
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: log.append(msg.decode()))
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            from ctypes import byref
            from fmpy.logging import addLoggerProxy       # formats the message's printf arguments
            addLoggerProxy(byref(cb))
            self._cb = cb
            self.fmu.instantiate(callbacks=cb, loggingOn=True)

    def enter_init(self, rtol=1e-8):
        if self.v3:
            self.fmu.enterInitializationMode(tolerance=rtol, startTime=0.0)
        else:
            self.fmu.setupExperiment(tolerance=rtol, startTime=0.0)
            self.fmu.enterInitializationMode()

    def set(self, values: dict):
        for name, x in values.items():
            v = self.var[name]
            if v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(x)])
            else:
                (self.fmu.setFloat64 if self.v3 else self.fmu.setReal)([v.valueReference], [float(x)])

    def get(self, name: str):
        v = self.var[name]
        if v.type == "Boolean":
            return bool(self.fmu.getBoolean([v.valueReference])[0])
        return (self.fmu.getFloat64 if self.v3 else self.fmu.getReal)([v.valueReference])[0]

    def get_state(self):
        return self.fmu.getFMUState() if self.v3 else self.fmu.getFMUstate()

    def set_state(self, s):
        (self.fmu.setFMUState if self.v3 else self.fmu.setFMUstate)(s)

    def serialize(self, s) -> bytes:
        return bytes(self.fmu.serializeFMUState(s) if self.v3 else self.fmu.serializeFMUstate(s))

    def deserialize(self, b: bytes):
        return self.fmu.deserializeFMUState(b) if self.v3 else self.fmu.deSerializeFMUstate(b)

    def close(self):
        self.fmu.freeInstance()


# ---------------------------------------------------------------------------------------------
# 1. InitialUnknowns
# ---------------------------------------------------------------------------------------------
# the configurations each FMU is perturbed in (every start the model has), and the perturbation of
# parameters whose admissible values are discrete
CONFIGS = {"StepClimbingCart": [{}, {"equilibrium_start": False}],
           "StepClimbingCartDriven": [{}, {"equilibrium_start": False}, {"inductive": True}, {"voltage_input": True}],
           "FreeWheelCart": [{}, {"V_approach": 0.3}],
           "ForkliftSlipPlant": [{}],
           # started after t_on with the tyre seen off the ground: the old controller held at once
           "LiftOffController": [{}, {"t_on": -1.0, "contact": False}]}
DISCRETE = {"wheel": lambda v: 1.0 - v}


def _initial_values(path, unz, values: dict) -> dict:
    """Every initial unknown, read in Initialization Mode after setting values (as a master that
    propagates initial values does)."""
    inst = Inst(path, unz)
    try:
        inst.enter_init()
        inst.set(values)
        return {u.variable.name: inst.get(u.variable.name) for u in inst.md.initialUnknowns}
    finally:
        inst.close()


def _perturbed(v, value):
    if v.type == "Boolean":
        return not value
    if v.name in DISCRETE:
        return DISCRETE[v.name](value)
    return value * (1 + 1e-3) if value != 0 else 1e-3


def _start(v):
    if v.type == "Boolean":
        return str(v.start).lower() in ("true", "1")
    return float(v.start)


def measured_initial_dependencies(path: str, unz: str) -> dict[str, set[str]]:
    """For every initial unknown: the parameters and inputs whose perturbation changes it, in any
    of the model's configurations."""
    md = read_model_description(path)
    knowns = [v for v in md.modelVariables if v.causality in ("parameter", "input")]
    real = {u.variable.name: set() for u in md.initialUnknowns}
    for config in CONFIGS[md.modelName]:
        ref = _initial_values(path, unz, config)
        for k in knowns:
            vals = dict(config)
            vals[k.name] = _perturbed(k, config.get(k.name, _start(k)))
            out = _initial_values(path, unz, vals)
            for name, a in ref.items():
                if out[name] != a:
                    real[name].add(k.name)
    return real


def declared_initial_dependencies(path: str) -> dict[str, set[str] | None]:
    md = read_model_description(path)
    return {u.variable.name: None if u.dependencies is None else {d.name for d in u.dependencies}
            for u in md.initialUnknowns}


@pytest.mark.parametrize("key", ALL)
def test_initial_unknowns_declare_every_real_dependency(fmus, unzipped, key):
    declared = declared_initial_dependencies(fmus[key])
    assert all(d is not None for d in declared.values()), \
        [n for n, d in declared.items() if d is None]        # "depends on everything" is never left implicit
    real = measured_initial_dependencies(fmus[key], unzipped[key])
    missing = {n: sorted(real[n] - declared[n]) for n in real if real[n] - declared[n]}
    n_dec, n_real = sum(map(len, declared.values())), sum(map(len, real.values()))
    print(f"{key}: {n_real} measured dependencies, {n_dec} declared")
    assert not missing, missing


def test_initial_dependencies_are_not_merely_everything(fmus):
    """The declarations that matter to a master: the controller's command does not depend on the
    measurement, the flag starts false; the carts start at rest (no dependency of the velocities),
    freesim's integrals start at 0; the cart's contact does depend on the torque (the loop the
    controller must not close)."""
    ctl = declared_initial_dependencies(fmus["liftoff_controller_fmi2"])
    assert ctl["T"] == {"T0", "rate", "t_on", "T_max"} and ctl["holding"] == set()
    for v in ("3", "2"):
        cart = declared_initial_dependencies(fmus[f"fmi{v}"])
        assert cart["th_dot"] == cart["c_dot"] == cart["der(th)"] == set()
        assert "T" in cart["contact"] and "T" in cart["th"]
        free = declared_initial_dependencies(fmus[f"freecart_fmi{v}"])
        assert free["W_torque"] == free["slip_distance"] == set() and "V_approach" in free["x_dot"]


def _system(fmus) -> tuple[dict, list]:
    """The simulators (name -> FMU path) and connections of fmu/systems/cart_liftoff."""
    ns = {"o": "http://opensimulationplatform.com/MSMI/OSPSystemStructure"}
    root = ET.parse(SYSTEM).getroot()
    by_file = {Path(p).name: p for p in fmus.values()}
    sims = {s.get("name"): by_file[Path(s.get("source")).name] for s in root.iterfind("o:Simulators/o:Simulator", ns)}
    conns = []
    for c in root.iterfind("o:Connections/o:VariableConnection", ns):
        a, b = c.findall("o:Variable", ns)
        conns.append(((a.get("simulator"), a.get("name")), (b.get("simulator"), b.get("name"))))
    return sims, conns


def initialisation_graph(sims: dict, conns: list, descriptions: dict) -> dict:
    """Directed graph of the system's initialisation: an FMU's input -> each initial unknown
    output that depends on it (an absent dependencies attribute: on every input, as FMI says),
    and every connection output -> input."""
    edges: dict = {}
    for sim, md in descriptions.items():
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        for u in md.initialUnknowns:
            if u.variable.causality != "output":
                continue
            deps = inputs if u.dependencies is None else [d.name for d in u.dependencies if d.causality == "input"]
            for d in deps:
                edges.setdefault((sim, d), set()).add((sim, u.variable.name))
    for src, dst in conns:
        # the OSP file names the output first; either way the edge runs output -> input
        src_var = descriptions[src[0]].modelVariables
        if next(v for v in src_var if v.name == src[1]).causality != "output":
            src, dst = dst, src
        edges.setdefault(src, set()).add(dst)
    return edges


def topological_order(edges: dict) -> list | None:
    """The nodes in an order that follows every edge, or None if the graph has a loop."""
    nodes = set(edges) | {n for targets in edges.values() for n in targets}
    indeg = {n: 0 for n in nodes}
    for targets in edges.values():
        for n in targets:
            indeg[n] += 1
    ready = sorted(n for n in nodes if indeg[n] == 0)
    order = []
    while ready:
        n = ready.pop(0)
        order.append(n)
        for m in sorted(edges.get(n, ())):
            indeg[m] -= 1
            if indeg[m] == 0:
                ready.append(m)
    return order if len(order) == len(nodes) else None


def test_the_two_fmu_system_initialises_without_an_algebraic_loop(fmus, unzipped):
    sims, conns = _system(fmus)
    mds = {s: read_model_description(p) for s, p in sims.items()}
    order = topological_order(initialisation_graph(sims, conns, mds))
    assert order is not None, "algebraic loop in the initialisation of cart_liftoff"
    # the check finds the loop the controller closed before: its T declared without dependencies
    md_old = read_model_description(sims["controller"])
    for u in md_old.initialUnknowns:
        u.dependencies = None
    assert topological_order(initialisation_graph(sims, conns, {**mds, "controller": md_old})) is None

    # a master that honours InitialUnknowns: in Initialization Mode, each output read and each
    # input set in that order; one pass leaves every connection consistent
    key = {s: next(k for k, p in fmus.items() if p == path) for s, path in sims.items()}
    inst = {s: Inst(sims[s], unzipped[key[s]]) for s in sims}
    for i in inst.values():
        i.enter_init()
    inst["cart"].set({"h": 0.016})
    value = {}
    source = {dst: src for src, dst in conns}
    for sim, var in order:
        v = inst[sim].var[var]
        if v.causality == "output":
            value[(sim, var)] = inst[sim].get(var)
        elif v.causality == "input" and (sim, var) in source:
            inst[sim].set({var: value[source[(sim, var)]]})
    for i in inst.values():
        i.fmu.exitInitializationMode()
    for src, dst in conns:
        assert inst[src[0]].get(src[1]) == inst[dst[0]].get(dst[1]), (src, dst)
    assert inst["cart"].get("T") == pytest.approx(0.73) and inst["cart"].get("contact") is True
    for i in inst.values():
        i.close()


# ---------------------------------------------------------------------------------------------
# 2. No NaN or infinite output
# ---------------------------------------------------------------------------------------------
STEP = np.array([(0, .73), (3, .73), (3, 3.92), (5, 3.92)], dtype=[("time", float), ("T", float)])
RUNS = {   # FMU key -> (start values, stop time): climbs past the top, with the corner let go
    "cart": [({}, 4.0), ({"equilibrium_start": False, "c_start": -1e-4}, 0.5)],
    "freecart": [({"mu": 1.2}, 4.0), ({"drive_other": True}, 4.0), ({"V_approach": 0.3}, 1.0),
                 ({"mu": 0.8, "mu_g": 0.5, "c_rr": 0.02}, 4.0)],          # floor slip, rolling resistance
    "forklift": [({}, 1.5)],
    "drivecart": [({}, 4.0), ({"inductive": True}, 4.0)],     # the maxon drive, algebraic current and as a state
}
DRIVEN_STEP = np.array([(0, .73), (3, .73), (3, 4.3), (5, 4.3)], dtype=[("time", float), ("u", float)])


def _signal(model: str):
    if model == "forklift":
        return np.array([(0, -60, -45, 0), (0.5, -60, -45, 0.3), (2, -60, -45, 0.3)],
                        dtype=[("time", float), ("tau1", float), ("tau2", float), ("beta_cmd", float)])
    return DRIVEN_STEP if model == "drivecart" else STEP


@pytest.mark.parametrize("version", ["3", "2"])
@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("model", sorted(RUNS))
def test_no_output_is_ever_nan_or_infinite(fmus, model, kind, version):
    path = fmus[f"fmi{version}" if model == "cart" else f"{model}_fmi{version}"]
    md = read_model_description(path)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    unloaded = 0
    for start, stop in RUNS[model]:
        if kind == "ModelExchange" and start.get("drive_other"):
            continue        # fmpy's CVODE does not get through this run in minutes (CS covers it)
        r = fmpy.simulate_fmu(path, fmi_type=kind, stop_time=stop, output_interval=1e-3, input=_signal(model),
                              output=outputs, start_values=start, relative_tolerance=1e-8)
        for name in outputs:
            col = np.asarray(r[name], dtype=float)
            assert np.all(np.isfinite(col)), (model, kind, start, name, int(np.sum(~np.isfinite(col))))
        if model == "cart":           # the runs do have rows without corner load: there mu_c = 0, flag 0
            off = r["F_N"] <= 0
            unloaded += int(off.sum())
            assert np.all(r["mu_c_valid"][off] == 0) and np.all(r["mu_c"][off] == 0)
            on = ~off
            assert np.all(r["mu_c_valid"][on] == 1)
            assert np.allclose(r["mu_c"][on], r["F_T"][on] / r["F_N"][on], rtol=1e-14, atol=0)
    if model == "cart":
        assert unloaded > 100
        print(f"cart {kind} FMI {version}: {unloaded} rows without corner load, all finite")


def test_the_controller_outputs_are_finite(fmus):
    sig = np.array([(0, True), (3.5, True), (3.5, False), (6, False)], dtype=[("time", float), ("contact", bool)])
    r = fmpy.simulate_fmu(fmus["liftoff_controller_fmi2"], stop_time=6.0, output_interval=1e-3, input=sig,
                          output=["T", "holding"])
    assert np.all(np.isfinite(r["T"])) and r["holding"][-1]
    assert r["T"][-1] == pytest.approx(min((0.73 + 2.0 * 0.5) * 1.1, 10.0), abs=2.0 * 1e-3 * 1.1 + 1e-12)


# ---------------------------------------------------------------------------------------------
# 3. Exported symbols
# ---------------------------------------------------------------------------------------------
def _cc():
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler (cc) installed")
    return cc


def _exports(so: Path) -> set[str]:
    if shutil.which("nm") is None:
        pytest.skip("nm (binutils) is not installed")
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


@pytest.mark.slow          # cc builds every FMU from its sources
@pytest.mark.parametrize("key", ALL)
def test_linux_binaries_and_source_builds_export_only_fmi_functions(fmus, unzipped, key, source_binary):
    md = read_model_description(fmus[key])
    version = md.fmiVersion[0]
    api = fmubuild.fmi_function_names(version)
    platform = fmubuild.PLATFORM3 if version == "3" else fmubuild.PLATFORM2
    shipped = Path(unzipped[key]) / "binaries" / platform / f"{md.coSimulation.modelIdentifier}.so"
    rebuilt = source_binary(fmus[key])                  # cc on sources/ alone (conftest)
    for so in (shipped, rebuilt):
        exported = _exports(so)
        print(f"{key} {so.name}: {len(exported)} symbols exported")
        assert exported <= api, sorted(exported - api)[:20]
        assert {f"fmi{version}GetVersion", f"fmi{version}DoStep", f"fmi{version}FreeInstance"} <= exported


def _dll_exports(dll: Path) -> set[str]:
    objdump = shutil.which("x86_64-w64-mingw32-objdump")
    if objdump is None:
        pytest.skip("x86_64-w64-mingw32-objdump is not installed (Debian binutils-mingw-w64-x86-64, which "
                    "tools/system-packages.sh installs with gcc-mingw-w64-x86-64)")
    dump = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    return set(re.findall(r"^\s+\[\s*\d+\]\s+(\S+)", table, re.M))


@pytest.mark.parametrize("key", ALL)
def test_windows_dlls_export_only_fmi_functions(fmus, unzipped, key):
    md = read_model_description(fmus[key])
    version = md.fmiVersion[0]
    dll = Path(unzipped[key]) / "binaries" / fmubuild.WIN_PLATFORM[version] / f"{md.coSimulation.modelIdentifier}.dll"
    if not dll.exists():
        pytest.skip(f"{Path(fmus[key]).name} has no Windows DLL: built without mingw-w64 ({fmubuild.MINGW} "
                    "missing; `sh tools/system-packages.sh` installs gcc-mingw-w64-x86-64 when run as root)")
    exported = _dll_exports(dll)
    api = fmubuild.fmi_function_names(version)
    print(f"{key}: the DLL exports {len(exported)} symbols")
    assert exported and exported <= api, sorted(exported - api)[:20]


def _token(md) -> str:
    return md.instantiationToken if md.fmiVersion.startswith("3") else md.guid


@lru_cache(maxsize=None)
def _cs_alone(path: str, unz: str, out: str, n: int = 3300, dt: float = 1e-3) -> np.ndarray:
    """The same run as fmu/tests/two_fmus.c, through fmpy, with nothing else loaded (once per
    FMU: the linked program and both RTLD_GLOBAL runs compare with it; read-only)."""
    inst = Inst(path, unz)
    inst.enter_init()
    inst.fmu.exitInitializationMode()
    ys, t = [], 0.0
    for k in range(n):
        inst.set({"T": 3.92 if t >= 3.0 - 1e-12 else 0.73})
        inst.fmu.doStep(t, dt)
        t = (k + 1) * dt
        ys.append(inst.get(out))
    inst.fmu.terminate()
    inst.close()
    ys = np.array(ys)
    ys.flags.writeable = False
    return ys


PAIR = (("fmi3", "th"), ("freecart_fmi3", "x"))     # two FMI 3.0 FMUs of different models


@pytest.mark.slow          # cc builds two FMUs from their sources
def test_two_source_built_fmus_link_into_one_program(fmus, unzipped, tmp_path):
    cc = _cc()
    objs = []
    for (key, _), prefix in zip(PAIR, ("A_", "B_")):
        src = Path(unzipped[key]) / "sources"
        for c_file in sorted(src.glob("*.c")):          # every .c at the top of sources/, one object each
            obj = tmp_path / f"{prefix}{c_file.stem}.o"
            subprocess.run([cc, "-c", "-O2", "-std=c99", f"-DFMI3_FUNCTION_PREFIX={prefix}", f"-I{src}",
                            f"-I{fmubuild.fmi_headers()}", "-o", str(obj), str(c_file)],
                           check=True, capture_output=True, text=True)
            objs.append(str(obj))
    exe = tmp_path / "two_fmus"
    link = subprocess.run([cc, "-O2", "-std=c99", f"-I{fmubuild.fmi_headers()}", "-o", str(exe),
                           str(ROOT / "fmu" / "tests" / "two_fmus.c"), *objs, "-lm"], capture_output=True, text=True)
    assert link.returncode == 0, link.stderr[-2000:]          # e.g. "multiple definition of `instance_new'"
    args = []
    for key, out in PAIR:
        md = read_model_description(fmus[key])
        vr = {v.name: v.valueReference for v in md.modelVariables}
        args += [_token(md), str(vr["T"]), str(vr[out])]
    run = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    rows = np.array([[float(x) for x in line.split()] for line in run.stdout.splitlines()])
    for col, (key, out) in zip((1, 2), PAIR):
        alone = _cs_alone(fmus[key], unzipped[key], out)
        diff = float(np.max(np.abs(rows[:, col] - alone) / (np.abs(alone) + 1e-300)))
        print(f"{key} linked beside the other vs alone in fmpy: largest relative difference {diff:.1e}")
        assert diff < 1e-12


# a master in a process of its own (RTLD_GLOBAL changes how every later library binds): loads the
# libraries with ctypes in the order given, each with RTLD_GLOBAL, steps each once per 1 ms, prints
# their outputs as JSON
_GLOBAL_MASTER = r'''
import ctypes, json, sys
c = ctypes
spec = json.loads(sys.argv[1])
LOG = c.CFUNCTYPE(None, c.c_void_p, c.c_int, c.c_char_p, c.c_char_p)
log = LOG(lambda env, status, cat, msg: sys.stderr.write(msg.decode() + "\n"))
fmus = []
for so, token, vr_T, vr_out in spec:
    lib = c.CDLL(so, mode=c.RTLD_GLOBAL)
    lib.fmi3InstantiateCoSimulation.restype = c.c_void_p
    lib.fmi3InstantiateCoSimulation.argtypes = [c.c_char_p, c.c_char_p, c.c_char_p, c.c_bool, c.c_bool, c.c_bool,
                                                c.c_bool, c.c_void_p, c.c_size_t, c.c_void_p, LOG, c.c_void_p]
    inst = lib.fmi3InstantiateCoSimulation(b"g", token.encode(), None, False, False, False, False, None, 0, None,
                                           log, None)
    assert inst, "instantiation failed"
    lib.fmi3EnterInitializationMode.argtypes = [c.c_void_p, c.c_bool, c.c_double, c.c_double, c.c_bool, c.c_double]
    lib.fmi3DoStep.argtypes = [c.c_void_p, c.c_double, c.c_double, c.c_bool, c.c_void_p, c.c_void_p, c.c_void_p,
                               c.c_void_p]
    for f in ("fmi3SetFloat64", "fmi3GetFloat64"):
        getattr(lib, f).argtypes = [c.c_void_p, c.POINTER(c.c_uint32), c.c_size_t, c.POINTER(c.c_double), c.c_size_t]
    lib.fmi3ExitInitializationMode.argtypes = [c.c_void_p]
    assert lib.fmi3EnterInitializationMode(inst, True, 1e-8, 0.0, False, 0.0) == 0
    assert lib.fmi3ExitInitializationMode(inst) == 0
    fmus.append((lib, inst, c.c_uint32(vr_T), c.c_uint32(vr_out)))
out = [[] for _ in fmus]
t = 0.0
b = (c.c_bool * 3)()
last = c.c_double()
for k in range(3300):
    for i, (lib, inst, vT, vo) in enumerate(fmus):
        T = c.c_double(3.92 if t >= 3.0 - 1e-12 else 0.73)
        assert lib.fmi3SetFloat64(inst, c.byref(vT), 1, c.byref(T), 1) == 0
        assert lib.fmi3DoStep(inst, t, 1e-3, True, c.byref(b, 0), c.byref(b, 1), c.byref(b, 2), c.byref(last)) == 0
    t = (k + 1) * 1e-3
    for i, (lib, inst, vT, vo) in enumerate(fmus):
        y = c.c_double()
        assert lib.fmi3GetFloat64(inst, c.byref(vo), 1, c.byref(y), 1) == 0
        out[i].append(y.value)
print(json.dumps(out))
'''


def _global_run(spec: list) -> list[np.ndarray]:
    p = subprocess.run([sys.executable, "-c", _GLOBAL_MASTER, json.dumps(spec)], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    return [np.array(c) for c in json.loads(p.stdout)]


@pytest.mark.slow          # cc builds two FMUs from their sources
@pytest.mark.parametrize("build", ["shipped", "from sources"])
def test_two_fmus_loaded_rtld_global_run_as_they_run_alone(fmus, unzipped, build, source_binary):
    spec = []
    for key, out in PAIR:
        md = read_model_description(fmus[key])
        vr = {v.name: v.valueReference for v in md.modelVariables}
        if build == "shipped":
            so = Path(unzipped[key]) / "binaries" / fmubuild.PLATFORM3 / f"{md.coSimulation.modelIdentifier}.so"
        else:
            so = source_binary(fmus[key])
        spec.append([str(so), _token(md), vr["T"], vr[out]])
    together = _global_run(spec)                      # both in one process, both RTLD_GLOBAL
    for i, (key, out) in enumerate(PAIR):
        alone = _global_run([spec[i]])[0]
        assert together[i].shape == alone.shape == (3300,)
        assert np.array_equal(together[i], alone), key           # bit for bit: the same code runs
        ref = _cs_alone(fmus[key], unzipped[key], out)
        assert np.max(np.abs(alone - ref) / (np.abs(ref) + 1e-300)) < 1e-12
    assert abs(together[0][-1] - together[0][0]) > 0.1         # the cart did climb (th changes)


# ---------------------------------------------------------------------------------------------
# 4. Serialized FMU states
# ---------------------------------------------------------------------------------------------
def _stepped(path, unz, log=None, steps=5):
    """An initialised Co-Simulation instance after `steps` steps of 1 ms (the carts' torque 0.73 N m
    up to 3 s and 3.92 N m from there on; the forklift's inputs held at their start values)."""
    inst = Inst(path, unz, log)
    inst.enter_init()
    inst.fmu.exitInitializationMode()
    for k in range(steps):
        if "T" in inst.var:
            inst.set({"T": 3.92 if k >= 3000 else 0.73})
        inst.fmu.doStep(k * 1e-3, 1e-3)
    return inst


@pytest.mark.parametrize("model", ["", "freecart_", "forklift_"])
def test_fmi2_and_fmi3_refuse_each_others_serialized_state(fmus, unzipped, model):
    from fmpy.fmi1 import FMICallException
    k3, k2 = f"{model}fmi3", f"{model}fmi2"
    blobs = {}
    for key in (k3, k2):
        inst = _stepped(fmus[key], unzipped[key])
        blobs[key] = inst.serialize(inst.get_state())
        inst.close()
    assert len(blobs[k3]) == len(blobs[k2])          # same layout: only the tag tells them apart
    for key, other in ((k3, k2), (k2, k3)):
        log: list[str] = []
        inst = Inst(fmus[key], unzipped[key], log)
        inst.enter_init()
        inst.fmu.exitInitializationMode()
        with pytest.raises(FMICallException):
            inst.deserialize(blobs[other])
        want = f"written by the FMI {other[-1]}.0 FMU"
        assert any(want in m and "this is its FMI" in m for m in log), log
        # the same FMU's own state is taken and continues
        state = inst.deserialize(blobs[key])
        inst.set_state(state)
        inst.close()


def _continue_climb(inst, start=3000, n=200) -> list[float]:
    """th over n further steps of 1 ms at 3.92 N m from step `start` on."""
    out = []
    for k in range(start, start + n):
        inst.set({"T": 3.92})
        inst.fmu.doStep(k * 1e-3, 1e-3)
        out.append(inst.get("th"))
    return out


def test_a_state_of_another_build_is_refused_and_the_same_build_round_trips(fmus, unzipped):
    """Flip one byte of the build tag: refused with a message naming the build; the untouched bytes
    restore the instance so that it continues bit for bit."""
    from fmpy.fmi1 import FMICallException
    key = "fmi3"
    a = _stepped(fmus[key], unzipped[key], steps=3000)          # just before the torque step
    blob = a.serialize(a.get_state())
    ref = _continue_climb(a)
    a.close()
    start = blob.index(b"StepClimbingCart")
    tag = (Path(fmus[key]).parent / "StepClimbingCart.fingerprint").read_text()[:32]   # what the build wrote
    build_at = blob.index(tag.encode(), start)
    forged = bytearray(blob)
    forged[build_at] = ord("0") if forged[build_at] != ord("0") else ord("1")
    log: list[str] = []
    b = Inst(fmus[key], unzipped[key], log)
    b.enter_init()
    b.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        b.deserialize(bytes(forged))
    assert any("another build of StepClimbingCart" in m for m in log), log
    b.set_state(b.deserialize(blob))
    got = _continue_climb(b)
    b.close()
    assert got == ref
