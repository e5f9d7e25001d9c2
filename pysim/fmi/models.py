"""The registry of the project's FMU models (``pysim fmu build`` builds them all)."""

from __future__ import annotations

from pathlib import Path

from . import cart, forklift
from .build import Spec, build

__all__ = ["MODELS", "build_all"]

MODELS: dict[str, Spec] = {"cart": cart.SPEC, "forklift": forklift.SPEC}


def build_all(out_dir: Path | None = None, only_if_changed: bool = False) -> dict:
    """Build (or, with only_if_changed, bring up to date) the FMUs of every model."""
    return build(list(MODELS.values()), out_dir, only_if_changed=only_if_changed)
