"""Saying why, and by how much, a configuration cannot keep the clearance margin.

The planner's ``clearance`` option [m] is a margin every plan keeps from the obstacles and
between the arm's own non-adjacent bodies (docs/options.md).  When the start or every goal
configuration is closer than that, no plan can keep it: the error names the pair, its
distance and the shortfall, and suggests the largest margin the configuration allows
(``--set clearance=...``).
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.collision.distance import pair_distances, pair_labels
from ffplanner.collision.world import SATWorld
from ffplanner.planners.parts import planning_worlds
from ffplanner.problem.scenario import Scenario

__all__ = ["closest_pair", "largest_margin", "margin_advice", "search_note",
           "suggested_clearance"]


def closest_pair(scenario: Scenario, q: np.ndarray) -> tuple[float, str]:
    """The smallest signed distance [m] of the checked pairs (each body with each true
    obstacle, the non-adjacent body pairs) at configuration ``q`` (relative angles [rad]),
    and the pair's name ("link3 / obstacle 0"); ``(inf, "")`` with nothing to check."""
    world = SATWorld(scenario.model, scenario.dem, scenario.obstacle_polygons)
    d = pair_distances(world, np.cumsum(np.asarray(q, dtype=float))[None])[0]
    if d.size == 0:
        return math.inf, ""
    k = int(np.argmin(d))
    return float(d[k]), pair_labels(world)[k]


def suggested_clearance(distance: float) -> float:
    """``distance`` [m] rounded down to 0.1 mm (a margin to suggest on the command line)."""
    return max(0.0, math.floor(distance * 1e4 + 1e-9) / 1e4)


def largest_margin(scenario: Scenario, q: np.ndarray, validity: str = "sat") -> float:
    """The largest clearance margin [m] (to 0.1 mm, rounded down) at which configuration
    ``q`` is valid in the planning world (:func:`~.parts.planning_worlds`: the obstacles
    grown with mitred corners, the bodies for their pairs; so at most the distance of the
    nearest pair); 0 when it is invalid even without a margin."""
    world, _ = planning_worlds(scenario, 0.0, validity)
    if not world.is_valid(q):
        return 0.0
    lo, hi = 0.0, max(closest_pair(scenario, q)[0], 0.0) + 1e-4
    while hi - lo > 1e-5:
        mid = 0.5 * (lo + hi)
        if planning_worlds(scenario, mid, validity)[0].is_valid(q):
            lo = mid
        else:
            hi = mid
    return suggested_clearance(lo)


def margin_advice(distance: float, pair: str, margin: float, keeps: float) -> str:
    """The clause an error appends: the nearest pair and its distance, the margin the
    configuration keeps (``keeps`` [m], :func:`largest_margin`), the shortfall and the
    option to change (e.g. ``"it keeps a margin of 3.2 mm (nearest: 'link3 / obstacle
    0', 3.26 mm apart), less than the clearance margin of 10 mm (short by 6.8 mm); plan
    with --set clearance=0.0032 or less"``)."""
    if distance <= 0:
        return (f"'{pair}' touch or overlap; no clearance margin can be kept "
                f"(the margin is {1000 * margin:g} mm)")
    return (f"it keeps a margin of {1000 * keeps:.1f} mm (nearest: '{pair}', "
            f"{1000 * distance:.2f} mm apart), less than the clearance margin of "
            f"{1000 * margin:g} mm (short by {1000 * (margin - keeps):.1f} mm); plan with "
            f"--set clearance={keeps:g} or less (planner option clearance, "
            "docs/options.md)")


def search_note(clearance: float, demoted: int, best_certified: float) -> str:
    """What the margin ``clearance`` [m] did to a search that found no plan (empty without
    a margin): ``demoted`` paths reached the goal but their certificate (the largest
    ``best_certified`` [m]) fell short of it."""
    if clearance == 0:
        return ""
    note = (f"; every path was held {1000 * clearance:g} mm from the obstacles and between "
            "the arm's bodies (planner option clearance)")
    if demoted:
        note += (f"; {demoted} paths reached the goal but fell short of the margin (the "
                 f"best certified {1000 * best_certified:.2f} mm, short by "
                 f"{1000 * (clearance - best_certified):.2f} mm)")
    return note + (f"; a smaller margin may find one: --set clearance="
                   f"{suggested_clearance(max(best_certified, clearance / 2)):g}")
