"""Sensor logs of the forklift: CSV with header ``t,phi1_dot,phi2_dot,beta3`` (s, rad/s, rad/s, rad)
and optional truth columns ``x,y,theta`` (m, m, rad: the pose of frame R, theta the angle of x_R,
unwrapped).  The rate in row k is the encoder count difference over (t_{k-1}, t_k] divided by the
period (0 in the first row); the steering reading is the one at t_k.  Forward travel gives negative
wheel rates (eqs. 64, 81); beta3 is counter-clockwise from x_R to the wheel axle.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.errors import InputError

__all__ = ["BOUNDS", "MIN_ROWS", "SENSOR_COLUMNS", "TRUTH_COLUMNS", "UNITS", "Log", "from_array", "read", "write"]

SENSOR_COLUMNS = ("t", "phi1_dot", "phi2_dot", "beta3")
TRUTH_COLUMNS = ("x", "y", "theta")
UNITS = {"t": "s", "phi1_dot": "rad/s", "phi2_dot": "rad/s", "beta3": "rad", "x": "m", "y": "m", "theta": "rad"}
# Plausibility bounds of the logged values (|value| <= bound): 1e4 rad/s is about 95 000 rpm; the
# steering angle is an angle; the truth pose of a factory-floor vehicle stays within 1000 km.
BOUNDS = {"t": 1e7, "phi1_dot": 1e4, "phi2_dot": 1e4, "beta3": 2 * math.pi, "x": 1e6, "y": 1e6, "theta": 1e6}
MIN_ROWS = 10            # fewer samples than this (0.1 s at 10 ms) is no experiment


@dataclass
class Log:
    t: np.ndarray
    phi1: np.ndarray
    phi2: np.ndarray
    beta: np.ndarray
    truth: np.ndarray | None = None      # (n, 3) or None
    source: str = "<memory>"

    @property
    def has_truth(self) -> bool:
        return self.truth is not None


def from_array(a: np.ndarray, source: str = "<memory>") -> Log:
    """A Log from an array with columns t, phi1_dot, phi2_dot, beta3[, x, y, theta]."""
    a = np.asarray(a, dtype=float)
    return Log(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4:7] if a.shape[1] >= 7 else None, source)


def read(path: str | Path) -> Log:
    """Read a sensor log CSV; malformed files are an InputError naming the line."""
    path = Path(path)
    try:
        fh = open(path, newline="", encoding="utf-8-sig")     # -sig: a spreadsheet's byte-order mark
    except OSError as exc:
        raise InputError(f"cannot read log {path}: {exc.strerror or exc}") from None
    try:
        with fh:
            return _parse(path, csv.reader(fh))
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a text (UTF-8) CSV file (byte {exc.start}: {exc.reason})") from None
    except csv.Error as exc:                  # a field over csv's size limit, a NUL byte, ...
        raise InputError(f"{path}: not a readable CSV file ({str(exc).splitlines()[0][:80]})") from None


def _parse(path: Path, reader) -> Log:
    """The rows of an open log file, checked; see ``read``."""
    try:
        header = [h.strip() for h in next(reader)]
    except StopIteration:
        raise InputError(f"{path}: empty log") from None
    names = [h.split("[")[0].strip() for h in header]
    missing = [c for c in SENSOR_COLUMNS if c not in names]
    if missing:
        raise InputError(f"{path}:1: missing column {missing[0]!r} (need {','.join(SENSOR_COLUMNS)})")
    truth_present = [c for c in TRUTH_COLUMNS if c in names]
    if truth_present and len(truth_present) != 3:
        raise InputError(f"{path}:1: truth columns must be all of x,y,theta or none")
    cols = [names.index(c) for c in SENSOR_COLUMNS + (TRUTH_COLUMNS if truth_present else ())]
    rows = []
    for lineno, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < len(header):
            raise InputError(f"{path}:{lineno}: {len(row)} fields, the header has {len(header)}")
        vals = []
        for j in cols:
            try:
                v = float(row[j])
            except ValueError:
                raise InputError(f"{path}:{lineno}: {names[j]} = {row[j]!r} is not a number") from None
            if not math.isfinite(v):
                raise InputError(f"{path}:{lineno}: {names[j]} = {row[j]!r} is not finite")
            if abs(v) > BOUNDS[names[j]]:
                raise InputError(f"{path}:{lineno}: {names[j]} = {row[j]} {UNITS[names[j]]} is beyond the "
                                 f"plausible range |{names[j]}| <= {BOUNDS[names[j]]:g} {UNITS[names[j]]}")
            vals.append(v)
        if rows and vals[0] <= rows[-1][0]:
            raise InputError(f"{path}:{lineno}: time {vals[0]} s does not increase (previous {rows[-1][0]} s)")
        rows.append(vals)
    if len(rows) < MIN_ROWS:
        raise InputError(f"{path}: {len(rows)} samples; a log needs at least {MIN_ROWS}")
    return from_array(np.array(rows), str(path))


def write(path: str | Path, log: Log):
    """Write atomically (no half-written file on failure)."""
    from ..core.fileio import write_csv
    cols = list(SENSOR_COLUMNS) + (list(TRUTH_COLUMNS) if log.has_truth else [])
    data = np.column_stack([log.t, log.phi1, log.phi2, log.beta] + ([log.truth] if log.has_truth else []))
    write_csv(path, cols, data)
