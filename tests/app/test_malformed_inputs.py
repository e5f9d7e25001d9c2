"""Every kind of bad input gets one line on stderr, exit status 2, no traceback and no new file.

Each case runs the command line in-process (``pysim.app.cli.main``) in a fresh working folder
that holds a few prepared files; afterwards the folder must hold exactly the same files."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from conftest import ROOT
from pysim.app.cli import main

ROBOTS = ROOT / "examples" / "robots"
H = ["--step-height", "0.016"]


def _prepare(d: Path):
    (d / "binary.toml").write_bytes(b"\xff\xfe\x00m = 1\x80\x81")
    (d / "bad.toml").write_text("m = [1, 2\n")
    (d / "unknown.toml").write_text('preset = "wilhelm2007"\nQ = 3\n')
    (d / "incomplete.toml").write_text("m = 20.0\n")
    (d / "badwheel.toml").write_text('name = "x"\n[body]\nmass = 1\ncm = [0, 0]\nyaw_inertia = 1\n'
                                     '[[wheels]]\nname = "a"\ntype = "castor"\nposition = [0, 0]\nbeta_deg = 0\nradius = 0.1\n')
    (d / "exists.txt").write_text("a file, not a folder\n")
    (d / "folder").mkdir()
    header = "t,phi1_dot,phi2_dot,beta3\n"
    rows = "".join(f"{0.01 * i:.2f},-10,-10,0\n" for i in range(20))
    (d / "log.csv").write_text(header + rows)
    (d / "binary.csv").write_bytes(b"t,phi1_dot\xff\xfe\n\x00\x01")
    (d / "huge.csv").write_text(header + "".join(f"{0.01 * i:.2f},-1e300,-10,0\n" for i in range(20)))
    (d / "two.csv").write_text(header + "0,-10,-10,0\n0.01,-10,-10,0\n")
    (d / "nocol.csv").write_text("t,phi1_dot,beta3\n" + "".join(f"{0.01 * i},-10,0\n" for i in range(20)))
    (d / "backwards.csv").write_text(header + "0,-10,-10,0\n0.02,-10,-10,0\n0.01,-10,-10,0\n")
    (d / "straight.csv").write_text(header + rows)       # a straight run: J undefined (no turning)


CASES = {
    # step height
    "height not a number": ["static", "--step-height", "abc"],
    "height nan": ["static", "--step-height", "nan"],
    "height inf": ["static", "--step-height", "inf"],
    "height negative": ["static", "--step-height", "-0.01"],
    "height zero": ["static", "--step-height", "0"],
    "height above radius": ["static", "--step-height", "0.1"],
    "height huge": ["climb", "--step-height", "1e308", "--torque", "4"],
    "height missing": ["static"],
    # torques and inputs
    "torque huge": ["climb", *H, "--torque", "1e308"],
    "torque very negative": ["climb", *H, "--torque", "-1e6"],
    "torque nan": ["climb", *H, "--torque", "nan"],
    "ramp without rate": ["climb", *H, "--torque", "4", "--input", "ramp"],
    "ramp rate zero": ["climb", *H, "--torque", "4", "--input", "ramp", "--rate", "0"],
    "ramp rate negative": ["min-torque", *H, "--input", "ramp", "--rate", "-1"],
    "unknown input": ["climb", *H, "--torque", "4", "--input", "sine"],
    "t-max before the step": ["climb", *H, "--torque", "4", "--t-max", "1"],
    "tolerance zero": ["min-torque", *H, "--tol", "0"],
    "tolerance negative": ["min-torque", *H, "--tol", "-1e-3"],
    "unknown backend": ["climb", *H, "--torque", "4", "--backend", "dymola"],
    "calibration target below preload": ["calibrate-kv", *H, "--target", "0.5"],
    # parameters
    "mass 1e300": ["static", *H, "--param", "m=1e300"],
    "mass negative": ["static", *H, "--param", "m=-1"],
    "mass not a number": ["static", *H, "--param", "m=abc"],
    "mass nan": ["static", *H, "--param", "m=nan"],
    "no equals sign": ["static", *H, "--param", "m"],
    "unknown parameter": ["static", *H, "--param", "Q=1"],
    "K zero": ["static", *H, "--param", "K=0"],
    "c_x beyond the wheelbase": ["static", *H, "--param", "c_x=1.0"],
    "c_x negative": ["static", *H, "--param", "c_x=-0.1"],
    "wheelbase below the radius": ["static", *H, "--param", "b=0.05"],
    "inertia zero": ["static", *H, "--param", "I=0"],
    "gravity zero": ["static", *H, "--param", "g=0"],
    "damping negative": ["static", *H, "--param", "k_d=-1"],
    "stiffness below bound": ["static", *H, "--param", "k_c=1e-3"],
    "c_y far away": ["static", *H, "--param", "c_y=1e3"],
    "t_step negative": ["static", *H, "--param", "t_step=-1"],
    "preload above the static torque": ["climb", *H, "--torque", "6", "--param", "T0=5"],
    "tyre too soft for the step": ["climb", *H, "--torque", "4", "--param", "m=200", "--param", "k_v=1e4",
                                   "--param", "k_c=1e4"],
    # robot files
    "robot file missing": ["static", *H, "--robot", "missing.toml"],
    "robot file binary": ["static", *H, "--robot", "binary.toml"],
    "robot file malformed": ["static", *H, "--robot", "bad.toml"],
    "robot file unknown key": ["static", *H, "--robot", "unknown.toml"],
    "robot file incomplete": ["static", *H, "--robot", "incomplete.toml"],
    "robot wheel incomplete": ["mobility", "--robot", "badwheel.toml"],
    "robot for mobility missing": ["mobility", "--robot", "nowhere.toml"],
    "steering not a number": ["mobility", "--robot", str(ROBOTS / "castor3.toml"), "--steer", "c1=abc"],
    "steering of an unknown wheel": ["mobility", "--robot", str(ROBOTS / "castor3.toml"), "--steer", "zz=10"],
    "given not a number": ["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "right.phi=x"],
    "given unknown velocity": ["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "wing.phi=1"],
    "mu malformed": ["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "right.phi=-1",
                     "--given", "left.phi=-1", "--method", "wls", "--mu", "right=1"],
    # output targets (checked before any work)
    "csv empty name": ["climb", *H, "--torque", "4", "--csv", ""],
    "csv onto a folder": ["climb", *H, "--torque", "4", "--csv", "folder"],
    "csv into a missing folder": ["climb", *H, "--torque", "4", "--csv", "nowhere/x.csv"],
    "csv into a read-only folder": ["climb", *H, "--torque", "4", "--csv", "/sys/pysim_test.csv"],
    "run onto an existing file": ["run", "--out", "exists.txt"],
    "run into a read-only folder": ["run", "--out", "/proc/pysim_test_out"],
    "run with an empty folder name": ["run", "--out", ""],
    "sweep onto an existing file": ["sweep", "--h-over-r", "0.1", "--quantities", "static", "--out", "exists.txt"],
    "sweep into a read-only folder": ["sweep", "--h-over-r", "0.1", "--quantities", "static", "--out", "/sys/pysim"],
    "sweep unknown quantity": ["sweep", "--h-over-r", "0.1", "--quantities", "speed", "--out", "sw"],
    "sweep zero workers": ["sweep", "--h-over-r", "0.1", "--workers", "0", "--out", "sw"],
    "sweep malformed list": ["sweep", "--param", "K=1:2:x", "--h-over-r", "0.1", "--out", "sw"],
    "sweep step above the radius": ["sweep", "--h-over-r", "1.5", "--out", "sw"],
    "sweep tolerance zero": ["sweep", "--h-over-r", "0.1", "--tol", "0", "--out", "sw"],
    "sweep no heights": ["sweep", "--out", "sw"],
    "uncertainty into a read-only folder": ["uncertainty", *H, "--tol", "m=0.5", "--samples", "4", "--out", "/sys/pysim"],
    "uncertainty without tolerances": ["uncertainty", *H, "--out", "unc"],
    "design onto an existing file": ["design", *H, "--vary", "c_x=0.1:0.3", "--out", "exists.txt"],
    "design without a varied parameter": ["design", *H, "--out", "des"],
    # the free-wheel model
    "corner friction zero": ["climb", *H, "--torque", "4", "--corner-friction", "0"],
    "corner friction negative": ["min-torque", *H, "--corner-friction", "-1"],
    "corner friction nan": ["climb", *H, "--torque", "4", "--corner-friction", "nan"],
    "corner friction too low to hold the preload": ["climb", *H, "--torque", "4", "--corner-friction", "0.5"],
    "approach speed negative": ["climb", *H, "--torque", "4", "--approach-speed", "-0.1"],
    "approach speed absurd": ["min-torque", *H, "--approach-speed", "300"],
    "unknown climbing wheel": ["climb", *H, "--torque", "4", "--wheel", "middle"],
    "unknown drive": ["static", *H, "--drive", "four"],
    "free-wheel model without spin inertia": ["climb", *H, "--torque", "4", "--wheel", "rear", "--param", "J_w=0"],
    "free-wheel model on a backend without it": ["climb", *H, "--torque", "4", "--corner-friction", "1", "--backend", "modelica"],
    "whole cart with one wheel chosen": ["climb", *H, "--torque", "4", "--whole", "--wheel", "rear"],
    "whole cart into one csv": ["climb", *H, "--torque", "4", "--whole", "--csv", "x.csv"],
    "animation not a gif": ["climb", *H, "--torque", "4", "--animate", "x.png"],
    "animation speed zero": ["climb", *H, "--torque", "4", "--animate", "x.gif", "--animate-speed", "0"],
    "animation into a missing folder": ["climb", *H, "--torque", "4", "--corner-friction", "1", "--animate", "no/x.gif"],
    # benchmark
    "bench zero repeats": ["bench", "--repeat", "0"],
    "bench negative repeats": ["bench", "--repeat", "-3"],
    "bench repeats not a number": ["bench", "--repeat", "many"],
    # odometry logs
    "log missing": ["estimate", "--log", "missing.csv"],
    "log binary": ["estimate", "--log", "binary.csv"],
    "log rates of 1e300": ["estimate", "--log", "huge.csv"],
    "log of two rows": ["estimate", "--log", "two.csv"],
    "log without a column": ["estimate", "--log", "nocol.csv"],
    "log time going back": ["estimate", "--log", "backwards.csv"],
    "log without turning": ["estimate", "--log", "straight.csv"],
    "estimate output onto its input": ["estimate", "--log", "log.csv", "--csv", "log.csv"],
    "estimate unknown model": ["estimate", "--log", "log.csv", "--model", "ekf"],
    "estimate parameter not a number": ["estimate", "--log", "log.csv", "--param", "k11=abc"],
    "forklift path too large": ["simulate-forklift", "--size", "10", "--csv", "out.csv"],
    "forklift speed zero": ["simulate-forklift", "--speed", "0", "--csv", "out.csv"],
    "forklift log into a read-only folder": ["simulate-forklift", "--csv", "/sys/log.csv"],
    "slip benchmark without training runs": ["slip-benchmark", "--train", "0"],
    # co-simulation and commands
    "cosim step zero": ["cosim", *H, "--dt", "0"],
    "cosim ends before the step": ["cosim", *H, "--t-end", "1"],
    "fmu unknown action": ["fmu", "flash"],
    "modelica unknown action": ["modelica", "compile"],
    "unknown command": ["fly"],
    "no command": [],
}


def _files(d: Path) -> dict[str, int]:
    return {str(p.relative_to(d)): p.stat().st_size for p in d.rglob("*")}


def test_there_are_many_cases():
    assert len(CASES) >= 60


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_one_line_exit_2_and_no_file(name, tmp_path, monkeypatch):
    _prepare(tmp_path)
    monkeypatch.chdir(tmp_path)
    before = _files(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(CASES[name])
        except SystemExit as exc:                  # argparse's own errors
            status = exc.code
    text = err.getvalue()
    assert status == 2, (name, status, text)
    assert text.count("\n") == 1 and text.endswith("\n"), (name, text)
    assert "Traceback" not in text and out.getvalue() == "", (name, text, out.getvalue())
    assert _files(tmp_path) == before, name
    assert not any(Path(p).exists() for p in ("/sys/pysim_test.csv", "/proc/pysim_test_out", "/sys/log.csv"))


def test_a_spreadsheet_log_with_a_byte_order_mark_is_read(tmp_path):
    from pysim.wmr import forklift as F, logs
    run = F.simulate(F.load(), F.SCENARIOS["ideal"], F.Experiment("rectangle", 0.5, 1.0, 0))
    plain = tmp_path / "plain.csv"
    logs.write(plain, logs.from_array(run["log"]))
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    a, b = logs.read(plain), logs.read(bom)
    assert (a.t == b.t).all() and (a.phi1 == b.phi1).all()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["estimate", "--log", str(bom), "--model", "dm", "--json"]) == 0
