"""Controllers by name (``open-loop``, ``pd``, ``ddp``): the one place that knows them all."""

from __future__ import annotations

from typing import Any

from ffplanner.tracking.controllers import CONTROLLERS, ComputedTorquePD, Controller, OpenLoop
from ffplanner.tracking.reference import Reference

__all__ = ["make_controller"]


def make_controller(name: str | Controller, reference: Reference, **options: Any
                    ) -> Controller:
    """A controller by name (``open-loop``, ``pd``, ``ddp``) for ``reference``."""
    if isinstance(name, Controller):
        return name
    if name == "open-loop":
        return OpenLoop(reference, **options)
    if name == "pd":
        return ComputedTorquePD(reference, **options)
    if name == "ddp":  # Crocoddyl loads on first use
        from ffplanner.tracking.ddp import DDPController

        return DDPController(reference, **options)
    raise ValueError(f"unknown controller {name!r} (one of {', '.join(CONTROLLERS)})")
