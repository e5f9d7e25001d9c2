"""Every kind of bad input gets one line on stderr, exit status 2, no traceback and no new file.

Each case runs the command line in-process (``pysim.app.cli.main``) in a fresh working folder
that holds a few prepared files; afterwards the folder must hold exactly the same files."""

from __future__ import annotations

import contextlib
import io
import shutil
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
    (d / "table.toml").write_text('[step_climbing]\npreset = "wilhelm2007"\n[step_climbing.m]\nvalue = 20\n')
    (d / "deep.toml").write_text("m = " + "[" * 5000 + "]" * 5000 + "\n")
    (d / "bigfield.csv").write_text(header + "0," + "1" * 200_000 + ",-10,0\n")
    turning = "".join(f"{0.01 * i:.2f},-10,-12,0.1\n" for i in range(200))
    (d / "turning.csv").write_text(header + turning)
    if SWEEP_TEMPLATE is not None:                      # a finished sweep, then damaged in five ways
        for name, damage in SWEEP_DAMAGE.items():
            shutil.copytree(SWEEP_TEMPLATE, d / name)
            damage(d / name)


def _append_text(path: Path, text: str):
    with open(path, "a") as fh:
        fh.write(text)


def _truncate_last_row(path: Path):
    lines = path.read_text().splitlines()
    path.write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2] + "\n")


def _folder_for_csv(folder: Path):
    (folder / "sweep.csv").unlink()
    (folder / "sweep.csv").mkdir()


SWEEP = ["sweep", "--h-over-r", "0.1", "--quantities", "static", "--workers", "1"]
SWEEP_DAMAGE = {
    "sw_garbage": lambda f: _append_text(f / "sweep.csv", "garbage,row\n"),
    "sw_truncated": lambda f: _truncate_last_row(f / "sweep.csv"),
    "sw_binary": lambda f: (f / "sweep.csv").write_bytes(bytes(range(256)) * 4),
    "sw_list_config": lambda f: (f / "sweep_config.json").write_text("[]"),
    "sw_typed_config": lambda f: (f / "sweep_config.json").write_text('{"config": {"base": 3}}'),
    "sw_csv_folder": _folder_for_csv,
}
SWEEP_TEMPLATE: Path | None = None


@pytest.fixture(scope="module", autouse=True)
def _sweep_template(tmp_path_factory):
    """One finished sweep (the static torque at h/r = 0.1), copied and damaged for the sweep cases."""
    global SWEEP_TEMPLATE
    folder = tmp_path_factory.mktemp("sweep") / "ok"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        assert main([*SWEEP, "--out", str(folder)]) == 0
    SWEEP_TEMPLATE = folder
    yield
    SWEEP_TEMPLATE = None


CASES = {
    # step height
    "height not a number": (["static", "--step-height", "abc"], 'is not a number'),
    "height nan": (["static", "--step-height", "nan"], 'not a finite number'),
    "height inf": (["static", "--step-height", "inf"], 'not a finite number'),
    "height negative": (["static", "--step-height", "-0.01"], 'step height must be > 0'),
    "height zero": (["static", "--step-height", "0"], 'step height must be > 0'),
    "height above radius": (["static", "--step-height", "0.1"], 'must be below the wheel radius'),
    "height huge": (["climb", "--step-height", "1e308", "--torque", "4"], 'must be below the wheel radius'),
    "height missing": (["static"], 'required: --step-height'),
    # torques and inputs
    "torque huge": (["climb", *H, "--torque", "1e308"], 'beyond the plausible range'),
    "torque very negative": (["climb", *H, "--torque", "-1e6"], 'beyond the plausible range'),
    "torque nan": (["climb", *H, "--torque", "nan"], 'not a finite number'),
    "ramp without rate": (["climb", *H, "--torque", "4", "--input", "ramp"], 'needs --rate'),
    "ramp rate zero": (["climb", *H, "--torque", "4", "--input", "ramp", "--rate", "0"], 'ramp rate must be > 0'),
    "ramp rate negative": (["min-torque", *H, "--input", "ramp", "--rate", "-1"], 'ramp rate must be > 0'),
    "unknown input": (["climb", *H, "--torque", "4", "--input", "sine"], "invalid choice: 'sine'"),
    "t-max before the step": (["climb", *H, "--torque", "4", "--t-max", "1"], 'must be after the start of the torque change'),
    "tolerance zero": (["min-torque", *H, "--tol", "0"], 'tolerance must be > 0'),
    "tolerance negative": (["min-torque", *H, "--tol", "-1e-3"], 'tolerance must be > 0'),
    "unknown backend": (["climb", *H, "--torque", "4", "--backend", "dymola"], "invalid choice: 'dymola'"),
    "calibration target below preload": (["calibrate-kv", *H, "--target", "0.5"], 'must exceed the preload'),
    # parameters
    "mass 1e300": (["static", *H, "--param", "m=1e300"], 'm (cart mass) must be <= 10000 kg'),
    "mass negative": (["static", *H, "--param", "m=-1"], 'm (cart mass) must be > 0'),
    "mass not a number": (["static", *H, "--param", "m=abc"], "--param m: 'abc' is not a number"),
    "mass nan": (["static", *H, "--param", "m=nan"], 'm must be finite'),
    "no equals sign": (["static", *H, "--param", "m"], 'expects name=value'),
    "unknown parameter": (["static", *H, "--param", "Q=1"], "unknown parameter 'Q'"),
    "K zero": (["static", *H, "--param", "K=0"], 'K must be a finite number > 0'),
    "c_x beyond the wheelbase": (["static", *H, "--param", "c_x=1.0"], 'outside the wheelbase'),
    "c_x negative": (["static", *H, "--param", "c_x=-0.1"], 'c_x (centre of mass'),
    "wheelbase below the radius": (["static", *H, "--param", "b=0.05"], 'must exceed the wheel radius'),
    "inertia zero": (["static", *H, "--param", "I=0"], 'parameter I (pitch inertia'),
    "gravity zero": (["static", *H, "--param", "g=0"], 'parameter g (gravitational'),
    "damping negative": (["static", *H, "--param", "k_d=-1"], 'parameter k_d ('),
    "stiffness below bound": (["static", *H, "--param", "k_c=1e-3"], 'k_c (radial tyre stiffness at the step corner) must be >= 1'),
    "c_y far away": (["static", *H, "--param", "c_y=1e3"], 'c_y (centre of mass above'),
    "t_step negative": (["static", *H, "--param", "t_step=-1"], 't_step (time'),
    "preload above the static torque": (["climb", *H, "--torque", "6", "--param", "T0=5"], 'is not below the rigid static torque'),
    "tyre too soft for the step": (["climb", *H, "--torque", "4", "--param", "m=200", "--param", "k_v=1e4",
                                   "--param", "k_c=1e4"], 'the tyre is too soft'),
    # robot files
    "robot file missing": (["static", *H, "--robot", "missing.toml"], 'cannot read robot file missing.toml'),
    "robot file binary": (["static", *H, "--robot", "binary.toml"], 'not a text (UTF-8) TOML file'),
    "robot file malformed": (["static", *H, "--robot", "bad.toml"], 'malformed TOML in bad.toml'),
    "robot file unknown key": (["static", *H, "--robot", "unknown.toml"], "unknown parameter 'Q'"),
    "robot file incomplete": (["static", *H, "--robot", "incomplete.toml"], 'missing parameters I, b'),
    "robot wheel incomplete": (["mobility", "--robot", "badwheel.toml"], 'wheels[0] (a).d: missing'),
    "robot for mobility missing": (["mobility", "--robot", "nowhere.toml"], 'cannot read robot file nowhere.toml'),
    "steering not a number": (["mobility", "--robot", str(ROBOTS / "castor3.toml"), "--steer", "c1=abc"], "--steer c1: 'abc' is not a number"),
    "steering of an unknown wheel": (["mobility", "--robot", str(ROBOTS / "castor3.toml"), "--steer", "zz=10"], "no wheel named 'zz'"),
    "given not a number": (["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "right.phi=x"], "--given right.phi: 'x' is not a number"),
    "given unknown velocity": (["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "wing.phi=1"], "unknown velocity 'wing.phi'"),
    "mu malformed": (["kinematics", "--robot", str(ROBOTS / "differential_drive.toml"), "--given", "right.phi=-1",
                     "--given", "left.phi=-1", "--method", "wls", "--mu", "right=1"], 'expected MUX,MUY'),
    # output targets (checked before any work)
    "csv empty name": (["climb", *H, "--torque", "4", "--csv", ""], '--csv: empty file name'),
    "csv onto a folder": (["climb", *H, "--torque", "4", "--csv", "folder"], '--csv folder is a directory'),
    "csv into a missing folder": (["climb", *H, "--torque", "4", "--csv", "nowhere/x.csv"], 'folder nowhere does not exist'),
    "csv into a read-only folder": (["climb", *H, "--torque", "4", "--csv", "/sys/pysim_test.csv"], '/sys is not writable'),
    "run onto an existing file": (["run", "--out", "exists.txt"], 'is an existing file, not a folder'),
    "run into a read-only folder": (["run", "--out", "/proc/pysim_test_out"], '/proc is not writable'),
    "run with an empty folder name": (["run", "--out", ""], 'empty folder name'),
    "sweep onto an existing file": (["sweep", "--h-over-r", "0.1", "--quantities", "static", "--out", "exists.txt"], 'is an existing file, not a folder'),
    "sweep into a read-only folder": (["sweep", "--h-over-r", "0.1", "--quantities", "static", "--out", "/sys/pysim"], '/sys is not writable'),
    "sweep unknown quantity": (["sweep", "--h-over-r", "0.1", "--quantities", "speed", "--out", "sw"], "--quantities: unknown 'speed'"),
    "sweep zero workers": (["sweep", "--h-over-r", "0.1", "--workers", "0", "--out", "sw"], '--workers must be between 1 and 256'),
    "sweep malformed list": (["sweep", "--param", "K=1:2:x", "--h-over-r", "0.1", "--out", "sw"], 'expected numbers a,b,c or start:stop:count'),
    "sweep step above the radius": (["sweep", "--h-over-r", "1.5", "--out", "sw"], 'is not between 0 and r'),
    "sweep tolerance zero": (["sweep", "--h-over-r", "0.1", "--tol", "0", "--out", "sw"], '--tol and --rate must be > 0'),
    "sweep no heights": (["sweep", "--out", "sw"], '--step-height --h-over-r is required'),
    "uncertainty into a read-only folder": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "4", "--out", "/sys/pysim"], '/sys is not writable'),
    "uncertainty without tolerances": (["uncertainty", *H, "--out", "unc"], 'give at least one tolerance'),
    "design onto an existing file": (["design", *H, "--vary", "c_x=0.1:0.3", "--out", "exists.txt"], 'is an existing file, not a folder'),
    "design without a varied parameter": (["design", *H, "--out", "des"], 'give at least one --vary'),
    # the free-wheel model
    "corner friction zero": (["climb", *H, "--torque", "4", "--corner-friction", "0"], 'corner friction coefficient must be > 0'),
    "corner friction negative": (["min-torque", *H, "--corner-friction", "-1"], 'corner friction coefficient must be > 0'),
    "corner friction nan": (["climb", *H, "--torque", "4", "--corner-friction", "nan"], 'not a finite number'),
    "corner friction too low to hold the preload": (["climb", *H, "--torque", "4", "--corner-friction", "0.5"], 'cannot rest against the corner'),
    "approach speed negative": (["climb", *H, "--torque", "4", "--approach-speed", "-0.1"], 'approach speed must be between 0 and 5'),
    "floor friction negative": (["climb", *H, "--torque", "4", "--ground-friction", "-0.5"], 'ground (floor) friction coefficient must be >= 0'),
    "floor friction nan": (["min-torque", *H, "--ground-friction", "nan"], 'not a finite number'),
    "floor and corner too weak to hold the preload": (["climb", *H, "--torque", "4", "--corner-friction", "0.05", "--ground-friction", "0.01"], 'floor and corner together cannot hold'),
    "rolling resistance above 1": (["climb", *H, "--torque", "4", "--rolling-resistance", "2"], 'rolling resistance coefficient must be >= 0 and <= 1'),
    "approach speed absurd": (["min-torque", *H, "--approach-speed", "300"], 'approach speed must be between 0 and 5'),
    "unknown climbing wheel": (["climb", *H, "--torque", "4", "--wheel", "middle"], "invalid choice: 'middle'"),
    "unknown drive": (["static", *H, "--drive", "four"], "invalid choice: 'four'"),
    "free-wheel model without spin inertia": (["climb", *H, "--torque", "4", "--wheel", "rear", "--param", "J_w=0"], "needs the wheel's spin inertia J_w > 0"),
    "motor ramp on the modelica backend": (["climb", *H, "--torque", "5", "--input", "ramp", "--rate", "2", "--motor", "maxon_353297", "--backend", "modelica", "--csv", "out.csv"], "take a step command, not a ramp"),
    "motor ramps in a modelica sweep": (["sweep", "--h-over-r", "0.2", "--motor", "maxon_353297", "--backend", "modelica", "--out", "sw"], "driven cart takes a step command, not a ramp"),
    "motor ramps in a modelica uncertainty study": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "4", "--motor", "maxon_353297", "--backend", "modelica", "--quantities", "step,ramp", "--out", "unc"], "driven cart takes a step command, not a ramp"),
    "inductive voltage drive on the modelica backend": (["climb", *H, "--input", "voltage", "--voltage", "2", "--motor", "maxon_353297", "--backend", "modelica"], "neglects the inductance (L = 0.000161 H of maxon_353297): add --neglect-inductance"),
    "free-wheel model on a backend without it": (["climb", *H, "--torque", "4", "--corner-friction", "1", "--backend", "modelica"], "not 'modelica'"),
    "whole cart with one wheel chosen": (["climb", *H, "--torque", "4", "--whole", "--wheel", "rear"], 'leave out --wheel'),
    "whole cart into one csv": (["climb", *H, "--torque", "4", "--whole", "--csv", "x.csv"], '--whole makes two runs'),
    "animation not a gif": (["climb", *H, "--torque", "4", "--animate", "x.png"], 'must end in .gif'),
    "animation speed zero": (["climb", *H, "--torque", "4", "--animate", "x.gif", "--animate-speed", "0"], '--animate-speed must be between'),
    "animation into a missing folder": (["climb", *H, "--torque", "4", "--corner-friction", "1", "--animate", "no/x.gif"], 'folder no does not exist'),
    # benchmark
    "bench zero repeats": (["bench", "--repeat", "0"], '--repeat must be between 1 and 100'),
    "bench negative repeats": (["bench", "--repeat", "-3"], '--repeat must be between 1 and 100'),
    "bench repeats not a number": (["bench", "--repeat", "many"], "invalid int value: 'many'"),
    # odometry logs
    "log missing": (["estimate", "--log", "missing.csv"], 'cannot read log missing.csv'),
    "log binary": (["estimate", "--log", "binary.csv"], 'not a text (UTF-8) CSV file'),
    "log rates of 1e300": (["estimate", "--log", "huge.csv"], 'beyond the plausible range |phi1_dot|'),
    "log of two rows": (["estimate", "--log", "two.csv"], 'a log needs at least 10'),
    "log without a column": (["estimate", "--log", "nocol.csv"], "missing column 'phi2_dot'"),
    "log time going back": (["estimate", "--log", "backwards.csv"], 'does not increase'),
    "log without turning": (["estimate", "--log", "straight.csv"], 'J is undefined for this log'),
    "estimate output onto its input": (["estimate", "--log", "log.csv", "--csv", "log.csv"], 'is the input file log.csv'),
    "estimate unknown model": (["estimate", "--log", "log.csv", "--model", "ekf"], "invalid choice: 'ekf'"),
    "estimate parameter not a number": (["estimate", "--log", "log.csv", "--param", "k11=abc"], "--param k11: 'abc' is not a number"),
    "forklift path too large": (["simulate-forklift", "--size", "10", "--csv", "out.csv"], '--size must be in [0.2, 5]'),
    "forklift speed zero": (["simulate-forklift", "--speed", "0", "--csv", "out.csv"], '--speed must be in [0.2, 4]'),
    "forklift log into a read-only folder": (["simulate-forklift", "--csv", "/sys/log.csv"], '/sys is not writable'),
    "slip benchmark without training runs": (["slip-benchmark", "--train", "0"], '--train and --test must be between 1 and 500'),
    # co-simulation and commands
    "cosim step zero": (["cosim", *H, "--dt", "0"], '--dt must be in (0, 0.1]'),
    "cosim ends before the step": (["cosim", *H, "--t-end", "1"], '--t-end must be after t_step'),
    "fmu unknown action": (["fmu", "flash"], "invalid choice: 'flash'"),
    "fmu unknown model": (["fmu", "build", "--model", "bogus"], "unknown FMU model 'bogus' (known: cart,"),
    "modelica unknown action": (["modelica", "compile"], "invalid choice: 'compile'"),
    "unknown command": (["fly"], "invalid choice: 'fly'"),
    "no command": ([], 'required: command'),
    # one parameter set twice, or a table where its number belongs
    "parameter given twice": (["static", *H, "--param", "K=146", "--param", "K=500"], "--param K given twice"),
    "K and the stiffness it sets": (["static", *H, "--param", "K=146", "--param", "k_c=1e5"], "give K or k_c, not both"),
    "K_v and k_v": (["climb", *H, "--torque", "4", "--param", "K_v=300", "--param", "k_v=1e5"], "give K_v or k_v"),
    "sweep parameter given twice": ([*SWEEP, "--param", "K=1,2", "--param", "K=3", "--out", "sw"], "--param K given twice"),
    "sweep K and k_c": ([*SWEEP, "--param", "K=100,200", "--param", "k_c=1e5", "--out", "sw"], "give K or k_c"),
    "estimate parameter given twice": (["estimate", "--log", "log.csv", "--param", "k11=1", "--param", "k11=2"],
                                       "--param k11 given twice"),
    "robot file with a table for a number": (["static", *H, "--robot", "table.toml"], "m must be a number, got a table"),
    "robot file nested thousands deep": (["static", *H, "--robot", "deep.toml"], "nested too deeply"),
    # outputs that collide
    "csv and animation onto one file": (["climb", *H, "--torque", "4", "--csv", "same.gif", "--animate", "same.gif"],
                                        "is the same file as --csv"),
    "csv named as a folder": (["climb", *H, "--torque", "4", "--csv", "newdir/"], "ends in a path separator"),
    "animation speed below the range": (["climb", *H, "--torque", "4", "--animate", "x.gif", "--animate-speed", "1e-310"],
                                        "--animate-speed must be between"),
    "animation speed denormal": (["climb", *H, "--torque", "4", "--animate", "x.gif", "--animate-speed", "5e-324"],
                                 "--animate-speed must be between"),
    "slip benchmark cache onto a file": (["slip-benchmark", "--cache", "exists.txt"], "is an existing file, not a folder"),
    # targets that cannot be met
    "calibration target unreachable": (["calibrate-kv", *H, "--target", "100"], "is not reachable"),
    # clusters, seeds and sizes
    "scheduler without a scheme": ([*SWEEP, "--scheduler", "notaurl", "--out", "sw"], "is not SCHEME://HOST:PORT"),
    "scheduler over http": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "4", "--scheduler", "http://h:8786",
                             "--out", "unc"], "is not SCHEME://HOST:PORT"),
    "scheduler without a port": (["design", *H, "--vary", "c_x=0.1:0.3", "--scheduler", "tcp://127.0.0.1", "--out", "des"],
                                 "is not SCHEME://HOST:PORT"),
    "scheduler port out of range": (["design", *H, "--vary", "c_x=0.1:0.3", "--scheduler", "tcp://h:99999", "--out", "des"],
                                    "is not SCHEME://HOST:PORT"),
    "seed negative": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "4", "--seed", "-1", "--out", "unc"],
                      "a seed must be from 0 to 2**32 - 1"),
    "design seed negative": (["design", *H, "--vary", "c_x=0.1:0.3", "--seed", "-1", "--out", "des"], "a seed must be from 0"),
    "forklift seed negative": (["simulate-forklift", "--seed", "-1", "--csv", "out.csv"], "a seed must be from 0"),
    "uncertainty samples beyond memory": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "1000000000", "--out", "unc"],
                                          "--samples must be an integer from 2 to 100000"),
    "uncertainty unknown quantity": (["uncertainty", *H, "--tol", "m=0.5", "--samples", "2", "--quantities", "stp",
                                               "--out", "unc"], "--quantities: unknown 'stp'"),
    "sweep range beyond memory": ([*SWEEP, "--param", "K=1:2:100000000", "--out", "sw"], "100000000 values, more than"),
    "sweep grid beyond memory": (["sweep", "--h-over-r", "0.1:0.2:1000", "--param", "K=1:2:1000", "--out", "sw"],
                                 "the grid has 1000000 points"),
    # damaged sweep folders (resumed, or restarted)
    "sweep csv with a garbage row": ([*SWEEP, "--out", "sw_garbage"], "sweep.csv is damaged (line 3 has fewer fields"),
    "sweep csv with a truncated row": ([*SWEEP, "--out", "sw_truncated"], "sweep.csv is damaged (line 2"),
    "sweep csv binary": ([*SWEEP, "--out", "sw_binary"], "sweep.csv is damaged (not a CSV text file"),
    "sweep config a list": ([*SWEEP, "--out", "sw_list_config"], "without a readable sweep_config.json"),
    "sweep config of wrong types": ([*SWEEP, "--out", "sw_typed_config"], "without a readable sweep_config.json"),
    "sweep restart onto a folder named sweep.csv": ([*SWEEP, "--out", "sw_csv_folder", "--restart"],
                                                    "sweep.csv is a folder, not the sweep's sweep.csv"),
    # logs and estimates
    "log field over the csv limit": (["estimate", "--log", "bigfield.csv"], "field larger than field limit"),
    "estimate parameter overflowing": (["estimate", "--log", "turning.csv", "--param", "k11=1e308"],
                                       "the estimated path is not finite"),
}

# cases run with an environment variable set: name -> (variable, value relative to the working folder)
ENVIRONMENT = {"native backend with PYSIM_FMU_DIR a file": ("PYSIM_FMU_DIR", "exists.txt"),
               "native backend with PYSIM_FMU_DIR below a file": ("PYSIM_FMU_DIR", "exists.txt/fmu"),
               "native backend with PYSIM_FMU_DIR read-only": ("PYSIM_FMU_DIR", "/proc/pysim_fmu")}
CASES.update({
    "native backend with PYSIM_FMU_DIR a file": (["climb", *H, "--torque", "4", "--backend", "native"],
                                                 "FMU build folder (PYSIM_FMU_DIR) exists.txt/native: exists.txt is a file"),
    "native backend with PYSIM_FMU_DIR below a file": (["climb", *H, "--torque", "4", "--backend", "native"],
                                                       "exists.txt is a file, not a folder"),
    "native backend with PYSIM_FMU_DIR read-only": (["climb", *H, "--torque", "4", "--backend", "native"],
                                                    "/proc is not writable"),
})


def _files(d: Path) -> dict[str, int]:
    return {str(p.relative_to(d)): p.stat().st_size for p in d.rglob("*")}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_one_line_exit_2_and_no_file(name, tmp_path, monkeypatch):
    """Exit 2, one line on stderr that names the rule broken (the case's fragment, so a case refused
    for another reason fails), nothing on stdout, no file created or changed."""
    _prepare(tmp_path)
    monkeypatch.chdir(tmp_path)
    if name in ENVIRONMENT:
        import pysim.native.build as nb
        import pysim.native.engine as ne
        var, value = ENVIRONMENT[name]
        monkeypatch.setenv(var, value)
        monkeypatch.setattr(nb, "_built", {})          # the library is looked up again
        monkeypatch.setattr(ne, "_libs", {})
    argv, fragment = CASES[name]
    before = _files(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = main(argv)
        except SystemExit as exc:                  # argparse's own errors
            status = exc.code
    text = err.getvalue()
    assert status == 2, (name, status, text)
    assert text.count("\n") == 1 and text.endswith("\n"), (name, text)
    assert fragment in text, (name, fragment, text)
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
