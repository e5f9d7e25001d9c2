"""What another tool or platform gets: source FMUs that compile from sources/ alone (plain cc and
fmpy's CMake builder) to the same trajectory, the Windows x86_64 DLL (full FMI export set, only
system DLLs imported, and under wine the 16 mm climb to the same events), the glibc symbol
versions the Linux binaries need, the FMI XML schemas, the documentation inside each FMU."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import zipfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT

import fmpy  # noqa: E402  (pinned)

from pysim.fmi import build as fmubuild, models as fmumodels   # noqa: E402

KEYS = ("fmi3", "fmi2", "drivecart_fmi3", "drivecart_fmi2", "forklift_fmi3", "forklift_fmi2", "freecart_fmi3",
        "freecart_fmi2")


@pytest.fixture(scope="module")
def fmus():
    return fmumodels.build_all(only_if_changed=True)["fmus"]


def _version(key: str) -> str:
    return key[-1]


def _platform(key: str) -> str:
    return fmubuild.PLATFORM3 if _version(key) == "3" else fmubuild.PLATFORM2


def _ident(path: str) -> str:
    return fmpy.read_model_description(path).coSimulation.modelIdentifier


def _trajectory(path: str) -> np.ndarray:
    """A Co-Simulation run through fmpy: the cart's torque step, the forklift's torques and steering."""
    md = fmpy.read_model_description(path)
    if md.modelName == "StepClimbingCart":
        sig = np.array([(0, .73), (3, .73), (3, 3.92), (4, 3.92)], dtype=[("time", float), ("T", float)])
        out, start, stop = ["th", "c", "th_dot", "F_N"], 2.9, 3.7
    elif md.modelName == "StepClimbingCartDriven":     # the maxon drive's command step: climbs
        sig = np.array([(0, .73), (3, .73), (3, 4.3), (4, 4.3)], dtype=[("time", float), ("u", float)])
        out, start, stop = ["th", "c", "th_dot", "F_N", "current", "E_electric"], 2.9, 3.7
    elif md.modelName == "FreeWheelCart":         # slips from the torque step on and climbs
        sig = np.array([(0, .73), (3, .73), (3, 3.92), (4, 3.92)], dtype=[("time", float), ("T", float)])
        out, start, stop = ["x", "y", "phi", "F_N", "slip_distance"], 2.9, 3.3
        r = fmpy.simulate_fmu(path, fmi_type="CoSimulation", stop_time=stop, output_interval=1e-3, input=sig,
                              output=out, relative_tolerance=1e-8, start_values={"mu": 1.2})
        sel = r["time"] >= start
        return np.array([r[k][sel] for k in out])
    else:
        sig = np.array([(0, -60, -45, 0), (0.5, -60, -45, 0.3), (2, -60, -45, 0.3)],
                       dtype=[("time", float), ("tau1", float), ("tau2", float), ("beta_cmd", float)])
        out, start, stop = ["X", "Y", "theta", "vy", "F_N1"], 0.0, 1.5
    r = fmpy.simulate_fmu(path, fmi_type="CoSimulation", stop_time=stop, output_interval=1e-3, input=sig,
                          output=out, relative_tolerance=1e-8)
    sel = r["time"] >= start
    return np.array([r[k][sel] for k in out])


@lru_cache(maxsize=None)
def _shipped_trajectory(path: str) -> np.ndarray:
    """_trajectory of a shipped FMU, computed once: both rebuilds (cc, fmpy's CMake) compare with it."""
    out = _trajectory(path)
    out.flags.writeable = False
    return out


def _repack(path: str, dest: Path, binary: Path, key: str) -> Path:
    """A copy of the FMU whose Linux binary is the rebuilt one (and nothing else changed)."""
    out = dest / Path(path).name
    target = f"binaries/{_platform(key)}/{_ident(path)}.so"
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename != target:
                dst.writestr(item, src.read(item.filename))
        dst.write(binary, target)
    return out


def _sources_only(path: str, dest: Path) -> Path:
    """Only sources/ of an FMU, in a folder of its own."""
    with zipfile.ZipFile(path) as z:
        for name in z.namelist():
            if name.startswith("sources/"):
                z.extract(name, dest)
    return dest / "sources"


@pytest.mark.slow          # cc builds every FMU from its sources
@pytest.mark.parametrize("key", KEYS)
def test_every_file_of_sources_compiles_to_the_same_fmu(fmus, key, tmp_path, source_binary):
    """cc on every .c of sources/ (nothing else but the standard FMI headers) gives a binary with
    the same trajectory, to the last bit or to 1e-12 where libm versions differ."""
    src = _sources_only(fmus[key], tmp_path / "unz")
    cfiles = sorted(str(p) for p in src.glob("*.c"))
    if _version(key) == "3":            # the build description lists exactly these files
        bd = fmpy.model_description.read_build_description(str(src / "buildDescription.xml"))
        assert sorted(bd[0].sourceFileSets[0].sourceFiles) == sorted(Path(c).name for c in cfiles)
    else:
        md = fmpy.read_model_description(fmus[key])
        listed = md.buildConfigurations[0].sourceFileSets[0].sourceFiles
        assert sorted(listed) == sorted(Path(c).name for c in cfiles)
    so = source_binary(fmus[key])           # cc on those files alone (conftest; shared with the strict importers)
    rebuilt = _repack(fmus[key], tmp_path, so, key)
    a, b = _shipped_trajectory(fmus[key]), _trajectory(str(rebuilt))
    assert a.shape == b.shape
    assert np.max(np.abs(a - b) / (np.abs(a) + 1e-300)) < 1e-12


@pytest.mark.slow          # fmpy's CMake builds every FMU from its sources
@pytest.mark.parametrize("key", KEYS)
def test_fmpys_builder_compiles_the_source_fmu(fmus, key, tmp_path):
    """fmpy's own platform-binary builder (CMake) reads the build description / SourceFiles."""
    if shutil.which("cmake") is None and not (Path(os.sys.executable).parent / "cmake").exists():
        pytest.skip("cmake is not installed")
    from fmpy import extract
    from fmpy.build import build_platform_binary
    unz = Path(extract(fmus[key], unzipdir=str(tmp_path / "unz")))
    built = unz / "binaries" / _platform(key) / f"{_ident(fmus[key])}.so"
    built.unlink()                                            # only the sources remain for Linux
    env_path = os.environ.get("PATH", "")
    os.environ["PATH"] = f"{Path(os.sys.executable).parent}:{env_path}"   # the venv's cmake
    (tmp_path / "build").mkdir()
    try:
        build_platform_binary(unz, build_dir=tmp_path / "build")
    finally:
        os.environ["PATH"] = env_path
    assert built.exists()
    rebuilt = _repack(fmus[key], tmp_path, built, key)
    a, b = _shipped_trajectory(fmus[key]), _trajectory(str(rebuilt))
    assert np.max(np.abs(a - b) / (np.abs(a) + 1e-300)) < 1e-12


# ---------------------------------------------------------------------------------------------
# Windows
# ---------------------------------------------------------------------------------------------
def _objdump():
    exe = shutil.which("x86_64-w64-mingw32-objdump")
    if exe is None:
        pytest.skip("x86_64-w64-mingw32-objdump is not installed (Debian package binutils-mingw-w64-x86-64, "
                    "pulled in by gcc-mingw-w64-x86-64; `make fmu` installs it when run as root)")
    return exe


def _dll(path: str, key: str, dest: Path) -> Path:
    name = f"binaries/{fmubuild.WIN_PLATFORM[_version(key)]}/{_ident(path)}.dll"
    with zipfile.ZipFile(path) as z:
        if name not in z.namelist():
            pytest.skip(f"{Path(path).name} has no Windows binary: it was built without mingw-w64 "
                        f"({fmubuild.MINGW} missing; `make fmu` installs gcc-mingw-w64-x86-64 when run as root)")
        return Path(z.extract(name, dest))


@pytest.mark.parametrize("key", KEYS)
def test_windows_dll_exports_the_full_fmi_function_set(fmus, key, tmp_path):
    objdump = _objdump()
    dll = _dll(fmus[key], key, tmp_path)
    dump = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    assert "file format pei-x86-64" in subprocess.run([objdump, "-f", str(dll)], capture_output=True,
                                                       text=True).stdout
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    exported = set(re.findall(r"\]\s+(fmi[23]\w+)", table))
    missing = fmubuild.fmi_function_names(_version(key)) - exported
    assert not missing, missing
    imports = {m.lower() for m in re.findall(r"DLL Name:\s+(\S+)", dump)}
    assert imports <= {"kernel32.dll", "msvcrt.dll"} or all(
        i in ("kernel32.dll", "msvcrt.dll") or i.startswith("api-ms-win-crt-") for i in imports), imports


def _wine():
    for exe in ("wine64", "/usr/lib/wine/wine64", "wine"):
        path = shutil.which(exe) or (exe if os.path.exists(exe) else None)
        if path:
            return path
    return None


@pytest.mark.slow          # mingw and wine
def test_windows_dll_climbs_the_step_under_wine(fmus, tmp_path):
    """A mingw-built master loads the FMI 3.0 DLL under wine and runs the 16 mm climb; the same
    master built with gcc runs the Linux binary: same events, the same trajectory to the solver's
    tolerance."""
    dll = _dll(fmus["fmi3"], "fmi3", tmp_path)
    if fmubuild.mingw() is None:
        pytest.skip("mingw-w64 is not installed")
    wine = _wine()
    if wine is None:
        pytest.skip("wine is not installed (Debian package wine64; `make fmu` installs it when run as root)")
    md = fmpy.read_model_description(fmus["fmi3"])
    vr = {v.name: str(v.valueReference) for v in md.modelVariables}
    args = [md.instantiationToken, vr["T"], vr["th"], vr["contact"]]
    driver = ROOT / "fmu" / "tests" / "climb_driver.c"
    exe = tmp_path / "climb_driver.exe"
    subprocess.run([fmubuild.mingw(), "-O2", "-std=c99", f"-I{fmubuild.fmi_headers()}", "-o", str(exe), str(driver)],
                   check=True, capture_output=True)
    env = {**os.environ, "WINEDEBUG": "-all", "WINEPREFIX": str(Path(os.environ.get("PYSIM_WINEPREFIX", "/tmp/pysim-wine"))),
           "DISPLAY": ""}
    try:
        p = subprocess.run([wine, str(exe), str(dll), *args], capture_output=True, text=True, timeout=300, env=env)
    except subprocess.TimeoutExpired:
        pytest.skip("wine did not finish within 300 s here")
    if p.returncode != 0 and "liftoff" not in p.stdout:
        pytest.skip(f"wine cannot run Windows programs here (exit {p.returncode}): {p.stderr.strip()[-300:]}")
    native = tmp_path / "climb_driver"
    subprocess.run(["gcc", "-O2", "-std=c99", f"-I{fmubuild.fmi_headers()}", "-o", str(native), str(driver), "-ldl"],
                   check=True, capture_output=True)
    with zipfile.ZipFile(fmus["fmi3"]) as z:
        so = z.extract(f"binaries/{fmubuild.PLATFORM3}/{md.coSimulation.modelIdentifier}.so", tmp_path)
    q = subprocess.run([str(native), so, *args], capture_output=True, text=True, timeout=120, check=True)

    def parse(out):
        ev = dict(line.split() for line in out.splitlines() if line.startswith(("liftoff", "top")))
        th = np.array([float(line.split()[1]) for line in out.splitlines() if line[:1].isdigit()])
        return ev, th
    ev_w, th_w = parse(p.stdout)
    ev_l, th_l = parse(q.stdout)
    print(f"wine: {ev_w}, linux: {ev_l}, largest th difference {np.max(np.abs(th_w - th_l)):.2e} rad")
    assert ev_w == ev_l and set(ev_w) == {"liftoff", "top"}
    assert abs(float(ev_w["liftoff"]) - 3.083) < 1.5e-3 and abs(float(ev_w["top"]) - 3.667) < 1.5e-3
    # the two C libraries' sin/cos/pow differ in the last bits, so the adaptive step sequences part:
    # the trajectories agree to the embedded solver's tolerance (rtol 1e-8 of th ~ 2 rad)
    assert th_w.shape == th_l.shape and np.max(np.abs(th_w - th_l)) < 2e-8


# ---------------------------------------------------------------------------------------------
# Linux: glibc symbol versions
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("key", KEYS + ("liftoff_controller_fmi2",))
def test_linux_binaries_need_no_glibc_newer_than_2_17(fmus, key, tmp_path):
    if shutil.which("objdump") is None:
        pytest.skip("objdump is not installed")
    with zipfile.ZipFile(fmus[key]) as z:
        so = z.extract(f"binaries/{_platform(key)}/{_ident(fmus[key])}.so", tmp_path)
    dump = subprocess.run(["objdump", "-p", so], capture_output=True, text=True, check=True).stdout
    refs = dump.split("Version References:", 1)[1] if "Version References:" in dump else ""
    names = set(re.findall(r"0x[0-9a-f]+ 0x[0-9a-f]+ \d+ (\S+)", refs))
    print(f"{key}: requires " + ", ".join(sorted(names)))
    assert all(re.fullmatch(r"GLIBC_[0-9.]+", n) for n in names), names     # e.g. no GLIBC_ABI_DT_RELR
    versions = sorted(tuple(int(x) for x in n[6:].split(".")) for n in names)
    assert versions and max(versions) <= (2, 17), versions


# ---------------------------------------------------------------------------------------------
# XML schemas and documentation
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("key", KEYS)
def test_model_and_build_descriptions_follow_the_fmi_schemas(fmus, key):
    from lxml import etree
    schema_dir = Path(fmpy.__file__).parent / "schema" / f"fmi{_version(key)}"
    main = "fmi3ModelDescription.xsd" if _version(key) == "3" else "fmi2ModelDescription.xsd"
    with zipfile.ZipFile(fmus[key]) as z:
        docs = {"modelDescription.xml": (main, z.read("modelDescription.xml"))}
        if _version(key) == "3":
            docs["sources/buildDescription.xml"] = ("fmi3BuildDescription.xsd", z.read("sources/buildDescription.xml"))
    for name, (xsd, text) in docs.items():
        schema = etree.XMLSchema(etree.parse(str(schema_dir / xsd)))
        doc = etree.fromstring(text)
        assert schema.validate(doc), (key, name, [str(e) for e in schema.error_log][:5])


@pytest.mark.parametrize("key", KEYS)
def test_documentation_is_inside_the_fmu(fmus, key):
    with zipfile.ZipFile(fmus[key]) as z:
        html = z.read("documentation/index.html").decode()
        png = z.read("documentation/model.png")
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    assert "model.png" in html and "MIT" in html and "Assumptions" in html
    assert ("Gracia" in html) if key.startswith("forklift") else ("Wilhelm" in html)
    md = fmpy.read_model_description(fmus[key])
    for v in md.modelVariables:               # every variable with its unit in the table
        assert f"<code>{v.name}</code>" in html
    assert md.license and md.author and md.version and md.copyright


def test_log_categories_and_boolean_tyre_law(fmus):
    for key in KEYS:
        md = fmpy.read_model_description(fmus[key])
        cats = {c.name for c in md.logCategories}
        assert {"logEvents", "logStatusError"} <= cats, key
    for key in ("forklift_fmi3", "forklift_fmi2"):
        v = {x.name: x for x in fmpy.read_model_description(fmus[key]).modelVariables}["magic"]
        assert v.type == "Boolean" and v.causality == "parameter"
