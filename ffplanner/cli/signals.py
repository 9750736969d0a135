"""Ctrl-C and SIGTERM on the command line: stop within a second, say so in one line, exit
``128 + signal`` (130 for Ctrl-C, 143 for SIGTERM), leave no partial file.

:func:`interrupts` turns SIGTERM into the same :class:`KeyboardInterrupt` as Ctrl-C, so
one path unwinds both: the writers write to a temporary file and rename it when whole
(:mod:`ffplanner.output`), a benchmark campaign stops its workers and keeps every finished
trial (:mod:`ffplanner.bench.workers`).  A second signal during that unwinding exits at
once.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from collections.abc import Iterator

from ffplanner.output.interrupts import defer, deferring
from ffplanner.output.startup import interrupted_line, signal_name

__all__ = ["Interrupt", "interrupts", "exit_status", "report"]


class Interrupt:
    """The signal that stopped the command (``signum`` None until one arrives)."""

    def __init__(self) -> None:
        self.signum: int | None = None

    @property
    def name(self) -> str:
        return signal_name(self.signum)


def exit_status(state: Interrupt) -> int:
    """``128 + signal``: 130 for Ctrl-C (SIGINT), 143 for SIGTERM."""
    return 128 + int(state.signum or signal.SIGINT)


@contextlib.contextmanager
def interrupts() -> Iterator[Interrupt]:
    """Within the block, SIGINT and SIGTERM raise :class:`KeyboardInterrupt` (the first
    one; a second exits at once with its status).  The previous handlers come back after."""
    state = Interrupt()

    def handler(signum: int, frame) -> None:  # noqa: ARG001 - signal API
        if state.signum is not None:  # a second signal while unwinding: stop now
            os._exit(128 + signum)
        state.signum = signum
        if deferring():  # inside a C++ solver's Python callback: raised when it returns
            defer(signum)
            return
        raise KeyboardInterrupt

    wanted = (signal.SIGINT, signal.SIGTERM)
    try:
        previous = {s: signal.signal(s, handler) for s in wanted}
    except ValueError:  # not the main thread: leave the handlers alone
        yield state
        return
    try:
        yield state
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def report(state: Interrupt, stream=None) -> None:
    """The one line an interrupted command prints (on a fresh line)."""
    stream = sys.stderr if stream is None else stream
    fresh = "\r\x1b[K" if stream.isatty() else ""  # over a progress line drawn in place
    stream.write(f"{fresh}{interrupted_line(state.signum)}\n")
    stream.flush()
