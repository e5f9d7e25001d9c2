"""Running independent tasks on local processes or a dask.distributed cluster, with a progress bar
counted in units (samples, evaluations) rather than tasks; ``connect`` checks a cluster before
any work is sent to it (used by the sweep, the uncertainty and the design studies)."""

from __future__ import annotations

import os
import re
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Callable, Iterable

from ..core.errors import InputError

__all__ = ["SCHEMES", "check_address", "scheduler_timeout", "connect", "run_tasks", "ordered_map"]


# ----------------------------------------------------------------------------------------------
# dask.distributed: the cluster must run the same pysim as this process
# ----------------------------------------------------------------------------------------------
_PROBE_SOURCE = """
def probe():
    import importlib, platform, sys
    try:
        module = importlib.import_module("pysim.core.version")
        return platform.node(), module.__version__, sys.executable, ""
    except Exception as exc:
        return platform.node(), None, sys.executable, f"{type(exc).__name__}: {exc}"
"""


def _probe():
    """A function that reports whether pysim imports where it runs.  Defined as if in __main__ so
    that dask ships it by value: it must run on hosts where pysim does not import."""
    namespace = {"__name__": "__main__"}
    exec(_PROBE_SOURCE, namespace)
    return namespace["probe"]


SCHEMES = ("tcp", "tls", "ws", "wss")


def check_address(address: str) -> str:
    """Refuse a scheduler address that is not SCHEME://HOST:PORT (SCHEMES; the port 1 to 65535)
    before anything is contacted; returns it."""
    m = re.fullmatch(r"([a-z]+)://(\[[0-9a-fA-F:]+\]|[^\s/:\[\]]+):(\d+)/?", str(address).strip())
    if m is None or m.group(1) not in SCHEMES or not 1 <= int(m.group(3)) <= 65535:
        raise InputError(f"scheduler address {address!r} is not SCHEME://HOST:PORT with SCHEME one of "
                         f"{', '.join(SCHEMES)} and a port from 1 to 65535 (e.g. tcp://host:8786)")
    return str(address).strip()


TIMEOUT_VARIABLE = "PYSIM_SCHEDULER_TIMEOUT"
DEFAULT_TIMEOUT = 20.0     # s


def scheduler_timeout() -> float:
    """How long (s) ``connect`` keeps trying to reach a scheduler: $PYSIM_SCHEDULER_TIMEOUT, else
    DEFAULT_TIMEOUT; a value that is not a positive finite number of seconds is an InputError."""
    text = os.environ.get(TIMEOUT_VARIABLE, "").strip()
    if not text:
        return DEFAULT_TIMEOUT
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value < float("inf"):
        raise InputError(f"{TIMEOUT_VARIABLE}={text!r} is not a positive number of seconds")
    return value


def connect(address: str, timeout: float | None = None):
    """A dask.distributed Client for ``address``, after checking that the scheduler and every
    worker import the same pysim version as this process (the scheduler unpickles the tasks, the
    workers run them).  Any problem is one InputError that names the host and what it lacks.
    ``timeout`` (s, default scheduler_timeout()) bounds the attempts to reach the scheduler."""
    check_address(address)
    timeout = scheduler_timeout() if timeout is None else timeout
    import logging
    import warnings
    from distributed import Client
    from ..core.version import __version__
    logging.getLogger("distributed").setLevel(logging.ERROR)     # its version warnings are not our error line
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            client = Client(address, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"cannot reach the dask scheduler at {address}: {str(exc).splitlines()[0]}") from None
    try:
        probe = _probe()
        found = {"scheduler": client.run_on_scheduler(probe)}
        workers = client.run(probe)
        if not workers:
            raise InputError(f"the dask cluster at {address} has no workers (start some with: dask worker {address})")
        found.update({f"worker {addr}": res for addr, res in workers.items()})
        for role, (host, version, python, error) in found.items():
            if version is None:
                raise InputError(f"dask cluster {address}: the {role} on host {host} cannot import pysim ({error}); "
                                 f"install pysim into its Python ({python}) and restart it")
            if version != __version__:
                raise InputError(f"dask cluster {address}: the {role} on host {host} has pysim {version}, "
                                 f"this process {__version__}; install the same version everywhere")
    except BaseException:
        client.close()
        raise
    return client


def _bar(total: int, desc: str, unit: str, progress: bool):
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, disable=not progress or not sys.stderr.isatty())


def run_tasks(fn: Callable, tasks: list, *, size: Callable = len, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, desc: str = "tasks", unit: str = "it") -> list:
    """fn(task) for every task (in parallel), the results in the order of the tasks; the bar
    advances by size(task) as each task finishes."""
    out = [None] * len(tasks)
    with _bar(sum(size(t) for t in tasks), desc, unit, progress) as bar:
        if scheduler:
            from distributed import as_completed as dask_completed
            with connect(scheduler) as client:
                futures = client.map(fn, tasks, pure=False)
                index = {f.key: i for i, f in enumerate(futures)}
                for fut in dask_completed(futures):
                    i = index[fut.key]
                    out[i] = fut.result()
                    bar.update(size(tasks[i]))
            return out
        n = workers or os.cpu_count() or 1
        if n == 1 or len(tasks) == 1:
            for i, t in enumerate(tasks):
                out[i] = fn(t)
                bar.update(size(t))
            return out
        with ProcessPoolExecutor(max_workers=n) as pool:
            futs = {pool.submit(fn, t): i for i, t in enumerate(tasks)}
            for fut in as_completed(futs):
                i = futs[fut]
                out[i] = fut.result()
                bar.update(size(tasks[i]))
    return out


def ordered_map(fn: Callable, items: Iterable, *, workers: int | None = None, scheduler: str | None = None) -> list:
    """[fn(x) for x in items], in parallel, for a caller that wants a map (scipy's ``workers``)."""
    items = list(items)
    return run_tasks(fn, items, size=lambda _: 1, workers=workers, scheduler=scheduler, progress=False)
