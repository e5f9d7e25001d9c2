import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from contextlib import contextmanager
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


def shared_folder(tmp_path_factory, name: str) -> Path:
    """A folder that every pytest-xdist worker of this run sees (the parent of the workers' own
    base temporary folders; the base folder itself without xdist)."""
    base = tmp_path_factory.getbasetemp()
    folder = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / name
    folder.mkdir(exist_ok=True)
    return folder


@contextmanager
def locked(path: Path):
    """An exclusive lock (flock on PATH.lock) for building a file that several workers may want."""
    with open(f"{path}.lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        yield


@pytest.fixture(scope="session")
def source_binary(tmp_path_factory):
    """FMU path -> the Linux shared library that cc builds from the FMU's sources/ alone (every .c
    at the top of sources/ and the standard FMI headers, nothing else), as an importer does.
    Compiled once per test run whatever the number of workers or tests that need it (a library of
    the free-wheel cart costs about 10 CPU s); the cache key is the sources' content and the
    command, so a rebuilt FMU gets a new library."""
    from pysim.fmi import build as fmubuild
    root = shared_folder(tmp_path_factory, "source_builds")
    cc = shutil.which("cc") or shutil.which("gcc")

    def build(fmu_path) -> Path:
        if cc is None:
            pytest.skip("no C compiler (cc) installed")
        with zipfile.ZipFile(fmu_path) as z:
            names = sorted(n for n in z.namelist() if n.startswith("sources/") and not n.endswith("/"))
            digest = hashlib.sha256(b"".join(n.encode() + b"\0" + z.read(n) for n in names)
                                    + repr((cc, fmubuild.fmi_headers())).encode()).hexdigest()[:20]
            so = root / f"{digest}.so"
            with locked(so):
                if not so.exists():
                    unz = root / digest
                    for n in names:
                        z.extract(n, unz)
                    src = unz / "sources"
                    cfiles = sorted(str(p) for p in src.glob("*.c"))
                    part = root / f"{digest}.part.so"
                    subprocess.run([cc, "-shared", "-fPIC", "-O2", "-std=c99", f"-I{src}",
                                    f"-I{fmubuild.fmi_headers()}", "-o", str(part), *cfiles, "-lm"],
                                   check=True, capture_output=True, text=True)
                    part.rename(so)
        return so
    return build
