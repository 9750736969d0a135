"""Ctrl-C and SIGTERM while the ``ffplanner`` program is still starting.

Python turns a Ctrl-C into a :class:`KeyboardInterrupt` wherever it lands, so one that
arrives while the program imports its modules (numpy, Pinocchio, Coal: a few tenths of a
second) would print a traceback before the command's own handler
(:mod:`ffplanner.cli.signals`) is in place.  The program's entry modules
(``ffplanner/__main__.py``, ``ffplanner/cli/__main__.py``) call
:func:`exit_quietly_on_signals` first, before importing anything heavy: such a signal then
prints the command line's one line and exits ``128 + signal`` (130, 143).  Nothing has been
written yet, so there is nothing to unwind.  The command's handler replaces this one once it
runs.  (Only Python's own start-up, before any of our code, is outside its reach.)
"""

from __future__ import annotations

import os
import signal

__all__ = ["interrupted_line", "signal_name", "exit_quietly_on_signals"]


def signal_name(signum: int | None) -> str:
    """``Ctrl-C`` for SIGINT (or none yet), else the signal's name (``SIGTERM``)."""
    return "Ctrl-C" if signum in (None, signal.SIGINT) else signal.Signals(signum).name


def interrupted_line(signum: int | None) -> str:
    """The one line an interrupted command prints (without the line end)."""
    return f"ffplanner: interrupted ({signal_name(signum)}); stopped, no partial file written"


def _exit_now(signum: int, frame) -> None:  # noqa: ARG001 - signal API
    os.write(2, (interrupted_line(signum) + "\n").encode())
    os._exit(128 + signum)


def exit_quietly_on_signals() -> None:
    """Until a command installs its own handler: SIGINT and SIGTERM print the one line and
    exit ``128 + signal`` at once (the program's entry modules call this first)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _exit_now)
