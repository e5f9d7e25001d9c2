"""The command line: JSON answers and clean failures on bad input."""
import json
import subprocess
import sys

import pytest

from conftest import ROOT  # noqa: E402


def run(*args, **kw):
    return subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True, **kw)


def test_static_json():
    r = run("static", "--step-height", "0.016", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["torque"] == pytest.approx(4.6554, abs=1e-3)
    assert out["theta_init_deg"] > 90


def test_climb_json_and_csv(tmp_path):
    csv = tmp_path / "climb.csv"
    r = run("climb", "--step-height", "0.016", "--torque", "3.92", "--json", "--csv", str(csv))
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["climbed"] is True and out["t_top"] > out["t_liftoff"] > 3.0
    header = csv.read_text().splitlines()[0]
    assert header.startswith("t [s],th [rad]")


def test_toml_robot(tmp_path):
    f = tmp_path / "cart.toml"
    f.write_text('[step_climbing]\npreset = "wilhelm2007"\nm = 25.0\n')
    r = run("static", "--step-height", "0.016", "--json", "--robot", str(f))
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["params"]["m"] == 25.0


@pytest.mark.parametrize("args", [
    ["static", "--step-height", "0"],
    ["static", "--step-height", "-0.01"],
    ["static", "--step-height", "0.08"],                  # >= r
    ["static", "--step-height", "nan"],
    ["static", "--step-height", "0.016", "--param", "m=-1"],
    ["static", "--step-height", "0.016", "--param", "bogus=1"],
    ["static", "--step-height", "0.016", "--param", "k_c=nan"],
    ["climb", "--step-height", "0.016", "--torque", "4", "--input", "ramp"],   # no rate
    ["min-torque", "--step-height", "0.016", "--input", "ramp", "--rate", "-1"],
    ["static"],
])
def test_bad_input_exits_2_with_one_line(args):
    r = run(*args)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1
    assert "Traceback" not in r.stderr


def test_malformed_toml(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("m = = 3\n")
    r = run("static", "--step-height", "0.016", "--robot", str(f))
    assert r.returncode == 2 and "malformed TOML" in r.stderr


def test_no_half_written_csv_on_bad_input(tmp_path):
    csv = tmp_path / "x.csv"
    r = run("climb", "--step-height", "0.2", "--torque", "4", "--csv", str(csv))
    assert r.returncode == 2 and not csv.exists()
    assert not list(tmp_path.iterdir())


def test_every_subcommand_has_a_description_defaults_and_exit_statuses():
    from pysim.app.cli import COMMANDS, build_parser
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) == set(COMMANDS)
    for name, p in sub.choices.items():
        text = p.format_help()
        assert p.description and p.description.endswith("."), name
        assert "exit status: 0 success" in text and "2 bad input" in text, name
    climb = sub.choices["climb"].format_help()
    assert "(default: step)" in climb or "default step" in climb
    r = run("--version")
    assert r.returncode == 0 and r.stdout.startswith("pysim ")


def test_free_wheel_climb_on_two_toolchains(tmp_path):
    """--corner-friction selects the free-wheel model; the FMU backend gives the same run as IDAS
    (slip distance and top time to 1e-6), and the CSV carries the free model's columns with units."""
    csv = tmp_path / "slip.csv"
    args = ("climb", "--step-height", "0.016", "--torque", "3.92", "--corner-friction", "1.2", "--json")
    a = run(*args, "--csv", str(csv))
    b = run(*args, "--backend", "fmu-cs")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    a, b = json.loads(a.stdout), json.loads(b.stdout)
    assert a["verdict"] == b["verdict"] == "climbed"
    assert a["slip_distance"] > 0 and a["time_slipping"] > 0 and a["corner_releases"] == 0
    assert b["slip_distance"] == pytest.approx(a["slip_distance"], rel=1e-6)
    assert b["t_top"] == pytest.approx(a["t_top"], abs=1e-6)
    assert csv.read_text().splitlines()[0].startswith("t [s],x [m],y [m],phi [rad]")


def test_whole_cart_and_rear_wheel_statics():
    r = run("min-torque", "--step-height", "0.016", "--whole", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["deciding_wheel"] == "rear" and out["torque"] == out["rear"]["torque"] > out["front"]["torque"]
    s = json.loads(run("static", "--step-height", "0.016", "--wheel", "rear", "--json").stdout)
    assert s["torque"] > 4.6554 and s["wheel"] == "rear"
