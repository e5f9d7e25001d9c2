"""Command-line options of the slip-odometry study (``study.py``) for ``slip-benchmark``."""

from __future__ import annotations

import sys
from pathlib import Path

from ..core.errors import InputError

__all__ = ["add_arguments", "check", "total_runs", "run"]


def add_arguments(p):
    """The study's options of ``slip-benchmark``."""
    g = p.add_argument_group("the study (error budget, ranking with intervals, geometry calibration, approximation levels)")
    g.add_argument("--no-study", action="store_true", help="only the train/test benchmark above")
    g.add_argument("--rank-train", type=int, default=24, help="default-scenario training runs (default 24)")
    g.add_argument("--rank-test", type=int, default=12, help="default-scenario test runs (default 12)")
    g.add_argument("--lines", type=int, default=3, help="straight runs of known length for the geometry (default 3)")
    g.add_argument("--budget-train", type=int, default=3, help="training runs per budget row (default 3)")
    g.add_argument("--budget-test", type=int, default=3, help="test runs per budget row (default 3)")
    g.add_argument("--sources", metavar="LIST", help="budget sources, comma-separated (default all)")
    g.add_argument("--approx-linear", type=int, default=6,
                   help="train and test runs of the linear-traction plant for the approximation levels (default 6; 0: none)")
    g.add_argument("--bootstrap", type=int, default=2000, help="bootstrap replicates (default 2000)")
    g.add_argument("--cache", metavar="DIR", help="cache simulated runs in DIR (re-runs reuse them)")
    g.add_argument("--workers", type=int, default=2, help="processes for the budget rows and calibrations (default 2)")


def check(args):
    """Refuse bad study options (InputError, one line)."""
    for name in ("rank_train", "budget_train", "budget_test", "lines"):
        if getattr(args, name) < 1:
            raise InputError(f"--{name.replace('_', '-')} must be >= 1")
    if args.rank_test < 2:
        raise InputError("--rank-test must be >= 2 (the bootstrap needs two runs)")
    if args.approx_linear < 0:
        raise InputError("--approx-linear must be >= 0")
    if args.workers < 1:
        raise InputError("--workers must be >= 1")
    if args.bootstrap < 100:
        raise InputError("--bootstrap must be >= 100")


def total_runs(args, n_rows: int) -> int:
    """How many simulated runs the study needs (for the progress bar)."""
    return (args.rank_train + args.rank_test + args.lines + n_rows * (args.budget_train + args.budget_test)
            + 2 * args.approx_linear)


def run(args, res: dict) -> list[str]:
    """Run the study into res (keys error_budget, ranking, geometry_calibration,
    approximation_levels, conclusions); returns the text lines."""
    if args.no_study:
        return []
    check(args)
    from tqdm import tqdm
    from . import forklift as F, study as S
    sources = tuple(s.strip() for s in args.sources.split(",") if s.strip()) if args.sources else None
    fk = F.load()
    rows = S.budget_configs(fk)
    known = list(dict.fromkeys(r[0] for r in rows))
    bad = [x for x in (sources or ()) if x not in known]
    if bad or (sources is not None and not sources):
        raise InputError(f"--sources: unknown source {bad[0] if bad else '(none)'!r} ({', '.join(known)})")
    n_rows = len(rows) if not sources else 2 + sum(1 for r in rows if r[0] in sources)
    with tqdm(total=total_runs(args, n_rows), desc="slip study runs", unit="run",
              disable=args.json or not sys.stderr.isatty()) as bar:
        st = S.run_study(budget_train=args.budget_train, budget_test=args.budget_test, rank_train=args.rank_train,
                         rank_test=args.rank_test, n_lines=args.lines, approx_linear_runs=args.approx_linear,
                         cache_dir=Path(args.cache) if args.cache else None, progress=bar.update,
                         budget_sources=sources, reps=args.bootstrap, workers=args.workers)
    res.update(st)
    return ["", "slip study:"] + [f"  {c}" for c in st["conclusions"]]
