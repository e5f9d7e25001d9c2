"""Running independent tasks on local processes or a dask.distributed cluster, as the sweep does,
with a progress bar counted in units (samples, evaluations) rather than tasks."""

from __future__ import annotations

import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Callable, Iterable

__all__ = ["run_tasks", "ordered_map"]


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
            from distributed import Client, as_completed as dask_completed
            with Client(scheduler, timeout="30s") as client:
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
