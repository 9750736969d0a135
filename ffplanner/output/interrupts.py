"""Interrupts held back while a native solver calls back into Python.

Crocoddyl's solvers call our action models (Python) from C++; a :class:`KeyboardInterrupt`
raised inside such a callback cannot cross the C++ frames and aborts the process
(``terminate called after throwing ... error_already_set``).  Code that calls such a
solver wraps the call in :func:`native_section`; the command line's signal handler
(:mod:`ffplanner.cli.signals`) then only records the signal (:func:`defer`) while
:func:`deferring` is true, and the section raises the :class:`KeyboardInterrupt` itself
when the solver returns (one chunk of iterations: well under a second).
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator

__all__ = ["native_section", "deferring", "defer"]

_state = {"depth": 0, "pending": None}


def deferring() -> bool:
    """Whether a native section is running (a signal must not raise now)."""
    return _state["depth"] > 0


def defer(signum: int) -> None:
    """Record ``signum``: the outermost :func:`native_section` raises when it ends."""
    _state["pending"] = signum


@contextlib.contextmanager
def native_section() -> Iterator[None]:
    """Run a native solver that calls back into Python; an interrupt that arrived during
    it is raised (as :class:`KeyboardInterrupt`) once it returns."""
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
        pending = _state["pending"]
        if _state["depth"] == 0 and pending is not None:
            _state["pending"] = None
            if sys.exc_info()[0] is None:  # not while another exception propagates
                raise KeyboardInterrupt
