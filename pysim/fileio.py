"""Writing output files atomically: a failure (or an interrupt) leaves no half-written file."""

from __future__ import annotations

import csv
import os
import tempfile
from pathlib import Path

from .errors import InputError


def write_csv(path: str | Path, header: list[str], rows, fmt: str = "{:.10g}"):
    """Write a CSV with one header row; ``rows`` yields sequences of numbers."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.exists():
        raise InputError(f"cannot write {path}: folder {parent} does not exist")
    fd, tmp = tempfile.mkstemp(dir=parent, prefix=".tmp_", suffix=".csv")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for row in rows:
                w.writerow([fmt.format(v) for v in row])
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
