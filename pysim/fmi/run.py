"""Run the project's FMUs with fmpy: one Co-Simulation instance class for every model (FMI 3.0
or 2.0, parameters and start inputs set, initialised; then ``step``/``get``), with the one event
strategy of the co-simulation drivers: a step in which an event happened is taken again from a
saved FMU state, bisecting its size until it ends at the event (``step_locating``).  Model-specific
drivers are in ``cart``, ``freecart`` and ``forklift``.
"""

from __future__ import annotations

import atexit
import shutil
import tempfile
from functools import lru_cache
from pathlib import Path

from ..core.errors import SimulationError
from .build import Spec, ensure_built

__all__ = ["DEFAULT_RTOL", "LOCATE_TOL", "CoSimFMU", "fmu_file"]

DEFAULT_RTOL = 1e-8
LOCATE_TOL = 1e-10       # s: the co-simulation drivers locate every event (switch, top, domain limit) to this


@lru_cache(maxsize=4)
def _unpacked(path: str, mtime: float):
    """Model description and extraction folder of one FMU file (cached per file version)."""
    from fmpy import extract, read_model_description
    md = read_model_description(path)
    folder = tempfile.mkdtemp(prefix="pysim_fmu_")
    atexit.register(shutil.rmtree, folder, True)
    extract(path, unzipdir=folder)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return md, folder, vr


def fmu_file(spec: Spec, version: str = "3") -> str:
    """The FMU file of a model, built first if needed."""
    return str(ensure_built(spec, version))


class CoSimFMU:
    """A Co-Simulation instance of one of the project's FMUs (FMI 3.0 or 2.0) on fmpy's low-level
    API: parameters and start inputs set, initialised; then step() and get()."""

    def __init__(self, spec: Spec, values: dict[str, float], *, version: str = "3",
                 rtol: float = DEFAULT_RTOL, t0: float = 0.0, flags: dict[str, bool] | None = None):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        path = fmu_file(spec, version)
        md, folder, self.vr = _unpacked(path, Path(path).stat().st_mtime)
        self.version = version
        self.messages: list[str] = []
        kw = dict(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=spec.key)
        self.fmu = (FMU3Slave if version == "3" else FMU2Slave)(**kw)
        if version == "3":
            self.fmu.instantiate(logMessage=self._log3)
            self.fmu.enterInitializationMode(tolerance=rtol, startTime=t0)
        else:
            self.fmu.instantiate(callbacks=None)
            self.fmu.setupExperiment(tolerance=rtol, startTime=t0)
            self.fmu.enterInitializationMode()
        self.set(values)
        if flags:
            self.set_bool(flags)
        self.fmu.exitInitializationMode()
        self.t = t0

    def _log3(self, env, status, category, message):
        self.messages.append(message.decode() if isinstance(message, bytes) else str(message))

    def set(self, values: dict[str, float]):
        vrs, vals = [self.vr[k] for k in values], [float(v) for v in values.values()]
        if self.version == "3":
            self.fmu.setFloat64(vrs, vals)
        else:
            self.fmu.setReal(vrs, vals)

    def set_bool(self, values: dict[str, bool]):
        vrs, vals = [self.vr[k] for k in values], [bool(v) for v in values.values()]
        self.fmu.setBoolean(vrs, vals)

    def get(self, names) -> list[float]:
        get = self.fmu.getFloat64 if self.version == "3" else self.fmu.getReal
        return list(get([self.vr[n] for n in names]))

    def do_step(self, dt: float):
        try:
            self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=dt)
        except Exception as exc:  # noqa: BLE001 - fmpy raises on an error status
            detail = self.messages[-1] if self.messages else str(exc)
            raise SimulationError(f"the co-simulation FMU failed at t = {self.t:.6g} s: {detail}") from None
        self.t += dt

    def save(self):
        """An FMU state to return to with restore()."""
        get = self.fmu.getFMUState if self.version == "3" else self.fmu.getFMUstate
        return get(), self.t

    def restore(self, saved):
        """Back to a state of save() (the old state stays valid)."""
        (self.fmu.setFMUState if self.version == "3" else self.fmu.setFMUstate)(saved[0])
        self.t = saved[1]

    def free_state(self, saved):
        """Release a state of save()."""
        (self.fmu.freeFMUState if self.version == "3" else self.fmu.freeFMUstate)(saved[0])

    def step_locating(self, span: float, changed, tol: float = LOCATE_TOL):
        """One communication step of ``span`` s; where ``changed(outputs)`` holds at its end (an
        event happened in the step), the step is taken again from a saved FMU state, bisecting its
        size to ``tol``, so that it ends at the first point where ``changed`` holds.  Returns the
        outputs at the end, whether it was located, and the number of extra steps."""
        saved = self.save()
        try:
            self.do_step(span)
            out = self.outputs()
            if not changed(out):
                return out, False, 0
            lo, hi, n = 0.0, span, 0
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                self.restore(saved)
                self.do_step(mid)
                n += 1
                if changed(self.outputs()):
                    hi = mid
                else:
                    lo = mid
            self.restore(saved)
            self.do_step(hi)
            return self.outputs(), True, n
        finally:
            self.free_state(saved)

    def outputs(self) -> dict:
        """The outputs a driver reads after each step (each model's class defines them)."""
        raise NotImplementedError

    def close(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
