"""Pieces of the command line kept out of :mod:`ffplanner.cli`: the planner options of a
run (``--set`` checked key by key), argument types, the compile notice and the progress
display of ``ffplanner plan``."""

from __future__ import annotations

import argparse
import dataclasses
import math
import shutil
import sys
from typing import Any, TextIO

from ffplanner.errors import InputError, unknown_key

__all__ = ["nonneg_int", "pos_int", "planner_overrides", "compile_notice", "PlanProgress",
           "plural"]


def plural(count: int, word: str) -> str:
    """``1 restart``, ``2 restarts``, ``0 restarts``."""
    return f"{count} {word}{'' if count == 1 else 's'}"


def _duration(seconds: float) -> str:
    """A time left for people: ``45 s``, ``12 min``, ``1 h 44 min``."""
    if seconds < 120:
        return f"{seconds:.0f} s"
    minutes = round(seconds / 60)
    return f"{minutes} min" if minutes < 60 else f"{minutes // 60} h {minutes % 60:02d} min"


def pos_int(text: str) -> int:
    """An argparse type: an integer >= 1 (``--jobs``)."""
    value = nonneg_int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1 (got {value})")
    return value


def nonneg_int(text: str) -> int:
    """An argparse type: an integer >= 0 (seeds)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer (got {text!r})") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0 (got {value})")
    return value


def _unknown_option(key: str, names: list[str], source: str) -> InputError:
    return unknown_key(key, names, source=source, what="planner option",
                       note=" (every option: docs/options.md)", list_known=False)


def _parse_value(text: str) -> Any:
    import yaml

    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def planner_overrides(scenario, set_items: list[str] | None, flags: dict[str, Any],
                      preset: str | None = None, settings: dict[str, Any] | None = None):
    """The options of one run: the scenario's ``planner:`` block, then the registered
    planner's ``settings`` (``--planner``, :mod:`ffplanner.planners.registry`), then the
    ``preset``'s
    options (:mod:`ffplanner.planners.rrt.presets`), then ``--set KEY=VALUE``, then the dedicated
    flags (``flags``: option name -> value, None = not given).

    Each layer is validated on its own so an error blames its origin: the scenario file,
    ``--set`` (an unknown key gets a "did you mean"), or the command line.  Returns
    ``(overrides, options)``: the command-line options as a dict (for
    :func:`ffplanner.planners.rrt.plan`) and the validated :class:`PlannerOptions`.
    """
    from ffplanner.planners.rrt import PlannerOptions
    from ffplanner.problem.options import GROUPS

    names = [f.name for f in dataclasses.fields(PlannerOptions)]
    block = f"{scenario.source}: planner"
    for key in scenario.planner:
        if key not in names:
            raise _unknown_option(str(key), names, block)
    PlannerOptions.from_dict(scenario.planner, source=block)
    base: dict[str, Any] = dict(settings or {})
    if preset is not None:
        from ffplanner.planners.rrt.presets import preset_options

        base.update(preset_options(preset))
    sets: dict[str, Any] = {}
    for item in set_items or []:
        if "=" not in item:
            raise InputError("must be KEY=VALUE", source="--set", field=item)
        key, value = (part.strip() for part in item.split("=", 1))
        group, _, member = key.partition(".")
        if member and group in GROUPS and member in GROUPS[group][1]:
            key = member  # --set reset.reset_patience=0: the group's option
        if key not in names:
            raise _unknown_option(key, names, "--set")
        sets[key] = _parse_value(value)
    PlannerOptions.from_dict({**scenario.planner, **base, **sets}, source="--set")
    overrides = {**base, **sets, **{k: v for k, v in flags.items() if v is not None}}
    opts = PlannerOptions.from_dict({**scenario.planner, **overrides}, source="command line")
    return overrides, opts


def compile_notice(enabled: bool = True, stream: TextIO | None = None,
                   kernels: dict | None = None) -> bool:
    """One line on stderr when numba's cache of the planning kernels (or of ``kernels``:
    name -> dispatcher) is cold, so they are about to compile; returns whether it was
    printed."""
    if not enabled:
        return False
    from ffplanner.cli.jit_cache import cold_kernels

    if not cold_kernels(kernels):
        return False
    stream = sys.stderr if stream is None else stream
    stream.write("ffplanner: compiling the numba kernels (first run only, about 20 s) ...\n")
    stream.flush()
    return True


class PlanProgress:
    """The planner's progress callback for the command line (one call per second).

    On a terminal: one line rewritten in place (carriage return) with a bar of the share
    of the node budget used and an upper bound on the time left (the time to spend the
    rest of the budget at the current node rate, or the time limit if sooner; the search
    ends earlier when it finds a plan).  Otherwise one line per report.
    """

    def __init__(self, max_nodes: int, stream: TextIO | None = None, tty: bool | None = None,
                 time_limit: float | None = None, bar: int = 16):
        self.max_nodes = int(max_nodes)
        self.stream = sys.stderr if stream is None else stream
        self.tty = self.stream.isatty() if tty is None else tty
        self.time_limit = time_limit
        self.bar = bar
        self.first: tuple[float, int] | None = None
        self.drawn = False

    def time_left(self, st: dict) -> float | None:
        """Upper bound [s] on the search's remaining time, None while unknown."""
        elapsed, nodes = float(st["elapsed_s"]), int(st["nodes"])
        # the node rate since the first report (the first second holds the set-up: IK,
        # compiles): unknown at the first report
        e0, n0 = self.first if self.first is not None else (elapsed, nodes)
        rate = (nodes - n0) / (elapsed - e0) if elapsed > e0 and nodes > n0 else None
        left = None if rate is None else max(self.max_nodes - nodes, 0) / rate
        if self.time_limit is not None:
            limit = max(self.time_limit - elapsed, 0.0)
            left = limit if left is None else min(left, limit)
        return left

    def line(self, st: dict) -> str:
        share = min(int(st["nodes"]) / self.max_nodes, 1.0) if self.max_nodes else 0.0
        left = self.time_left(st)
        # no bound while the node rate is unknown (the first report); then the time to
        # spend the rest of the budget: the search ends sooner when it finds a plan
        eta = "" if left is None else f"at most {_duration(left)} left"
        best = st.get("best_goal_m", math.inf)
        closest = f"{best:.3f} m" if math.isfinite(best) else "—"
        restarts = plural(int(st["restarts"]), "restart")
        if self.tty:  # the restarts last: cut first on a narrow terminal
            filled = round(share * self.bar)
            return (f"[{'#' * filled}{'.' * (self.bar - filled)}] {100 * share:3.0f} % of "
                    f"{self.max_nodes} nodes, {st['elapsed_s']:.0f} s, "
                    + (f"{eta}, " if eta else "") + f"closest {closest}, {restarts}")
        return (f"ffplanner: {st['elapsed_s']:6.1f} s  {st['nodes']:6d} nodes "
                f"({100 * share:.0f} % of {self.max_nodes})  {st['iterations']:6d} iterations  "
                f"{restarts}  closest to goal {closest}" + (f"  {eta}" if eta else ""))

    def __call__(self, st: dict) -> None:
        text = self.line(st)
        if self.first is None:
            self.first = (float(st["elapsed_s"]), int(st["nodes"]))
        if self.tty:
            width = shutil.get_terminal_size((100, 24)).columns - 1
            self.stream.write("\r" + text[:width] + "\x1b[K")
            self.drawn = True
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """End the in-place line (call once the search returns)."""
        if self.drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self.drawn = False
