import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session")
def cart():
    from pysim.climb.params import WILHELM2007
    return WILHELM2007


def _bare_venv(path: Path) -> Path:
    """A new virtual environment that sees the test environment's packages (through a .pth file,
    whose own .pth files are not processed there, so the editable pysim is not visible) but has
    no pysim of its own."""
    subprocess.run([sys.executable, "-m", "venv", str(path)], check=True, capture_output=True)
    python = path / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          check=True, capture_output=True, text=True).stdout.strip()
    Path(site, "_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return python


@pytest.fixture(scope="session")
def wheel(tmp_path_factory) -> Path:
    """pysim built as a wheel from the checkout (hatchling, no network)."""
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    "-w", str(out), str(ROOT)], check=True, capture_output=True, text=True)
    return next(out.glob("pysim-*.whl"))


@pytest.fixture(scope="session")
def bare_python(tmp_path_factory) -> Path:
    """The Python of an environment with pysim's dependencies but without pysim."""
    return _bare_venv(tmp_path_factory.mktemp("bare") / "venv")


@pytest.fixture(scope="session")
def installed_python(tmp_path_factory, wheel) -> Path:
    """The Python of a fresh environment into which the wheel was installed with pip."""
    python = _bare_venv(tmp_path_factory.mktemp("installed") / "venv")
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", "--no-deps", "--no-index", str(wheel)],
                   check=True, capture_output=True, text=True)
    return python


def clean_env(**extra) -> dict:
    """The environment for subprocesses that must not see the checkout through PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(extra)
    return env
