"""File input and output: TOML reading with clean errors, and atomic writers (a failure or an
interrupt leaves no half-written file)."""

from __future__ import annotations

import csv
import json
import os
import tempfile
import tomllib
from pathlib import Path

from .errors import InputError
from .jsonutil import jsonable

__all__ = ["write_csv", "write_json", "read_toml"]


def _atomic_write(path: str | Path, suffix: str, write, newline: str | None = None) -> Path:
    """Write through ``write(fh)`` into a temporary file beside ``path``, then rename it over
    ``path``: readers see the old file or the whole new one, never a part."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise InputError(f"cannot write {path}: folder {parent} does not exist")
    fd, tmp = tempfile.mkstemp(dir=parent, prefix=".tmp_", suffix=suffix)
    try:
        with os.fdopen(fd, "w", newline=newline) as fh:
            write(fh)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def write_csv(path: str | Path, header: list[str], rows, fmt: str = "{:.10g}") -> Path:
    """Write a CSV with one header row; ``rows`` yields sequences of numbers."""
    def write(fh):
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([fmt.format(v) for v in row])
    return _atomic_write(path, ".csv", write, newline="")


def write_json(path: str | Path, data, indent: int | None = 1) -> Path:
    """Write ``data`` as JSON (numpy values as numbers, non-finite floats as null)."""
    return _atomic_write(path, ".json", lambda fh: json.dump(jsonable(data), fh, indent=indent))


def read_toml(path: str | Path) -> dict:
    """A robot file's TOML as a dict; unreadable or malformed files are an InputError."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(f"cannot read robot file {path}: {exc.strerror or exc}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"malformed TOML in {path}: {exc}") from None
