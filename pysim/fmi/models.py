"""The registry of the project's FMU models (``pysim fmu build`` builds them all, or those named
with ``--model``)."""

from __future__ import annotations

from pathlib import Path

from ..core.errors import InputError
from . import MODEL_NAMES, cart, controller, drivecart, forklift, freecart
from .build import Spec, build

__all__ = ["MODELS", "CONTROLLER", "MODEL_NAMES", "build_all"]

MODELS: dict[str, Spec] = {s.key: s for s in (cart.SPEC, drivecart.SPEC, forklift.SPEC, freecart.SPEC)}
CONTROLLER = "liftoff_controller"          # the hand-written controller FMU (FMI 2.0 only)
assert MODEL_NAMES == (*MODELS, CONTROLLER), "pysim.fmi.MODEL_NAMES must name the models of MODELS"


def build_all(out_dir: Path | None = None, only_if_changed: bool = False, models=None) -> dict:
    """Build (or, with only_if_changed, bring up to date) the FMUs of every model, and the
    hand-written controller FMU that the two-FMU co-simulation wires to the cart; ``models`` (names
    of MODEL_NAMES) limits the build to those.  Every model goes through the same ``build`` (build
    folder, C sources, compilers): the selection only shortens the list."""
    names = MODEL_NAMES if models is None else tuple(dict.fromkeys(models))
    unknown = [m for m in names if m not in MODEL_NAMES]
    if unknown or not names:
        raise InputError(f"unknown FMU model {unknown[0]!r} (known: {', '.join(MODEL_NAMES)})" if unknown
                         else f"no FMU model named (known: {', '.join(MODEL_NAMES)})")
    res = build([MODELS[m] for m in names if m in MODELS], out_dir, only_if_changed=only_if_changed)
    if CONTROLLER in names:
        if not (only_if_changed and controller.up_to_date(out_dir)):
            res["rebuilt"].append(CONTROLLER)
        res["fmus"]["liftoff_controller_fmi2"] = str(controller.build(out_dir, only_if_changed=only_if_changed))
    return res
