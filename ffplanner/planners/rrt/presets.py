"""Named sets of planner options: ``ffplanner plan --preset NAME`` and the bench planners.

A preset is applied over the scenario's ``planner:`` block and under the options given
explicitly (``--set``, the option flags, ``plan(options=...)``), so it is the same on
every scenario unless you override a key on purpose.

* ``paper`` — the paper's algorithm as written (Algorithm 2, Sections 3-5): explicit Euler
  at dt = 1 ms, random configurations as samples, the eq. 4-5 metric everywhere, the CVF,
  a connection tried when rho < delta and the halves joined as they are, only the paper's
  Reset rule, none of our extras.  What the paper leaves open is chosen and explained in
  docs/paper-preset.md; ``bench --planner birrt-paper`` and ``rrt-paper`` (Algorithm 1)
  run it.
"""

from __future__ import annotations

from typing import Any

from ffplanner.errors import InputError

__all__ = ["PRESETS", "preset_options"]

PRESETS: dict[str, dict[str, Any]] = {
    "paper": {
        # what the paper specifies
        "algorithm": "birrt",  # Algorithm 2 (the Dual RRT Planner)
        "integrator": "euler",  # Sec. 5: "performed through Euler method"
        "dt": 0.001,  # Sec. 5: "a step size Delta T = 0.001 s"
        "metric": "paper",  # eq. 4-5 for the nearest neighbour, the targets, the connection
        "sampling": "state",  # Random Sampler: "picks a valid random configuration"
        "reset_iterations": 1000,  # Reset: judged after the first 1000 iterations
        "reset_patience": 0,  # none of our extra reset rules
        "reset_min_growth": 0,
        # none of our extras
        "connect_bias": 0.0,  # the trees aim at the same x_rand (or the goal bias)
        "goal_dive": 0,
        "goal_stop": False,  # goals checked at edge ends only
        "goal_steer": "none",
        "bridge": False,  # Build Path joins the two halves as they are
        "repair": False,
        "arrive": False,
        "connect_tries": 0,  # every pair closer than delta is tried
        "clearance": 0.0,  # the paper keeps no margin: plans may touch (our default: 1 cm)
        "limit_margin": 0.0,  # nor from the joint limits (our default: 0.05 rad)
        # what the paper leaves open (docs/paper-preset.md gives the reasons)
        "steps": 400,  # edge duration 0.4 s, as ours
        "k": 5,
        "m": 3,
        "delta_torque": 0.3,
        "scale_inputs": False,  # Table 1 in the limits as given (1 for the UARM-E anyway)
        "goal_bias": 0.15,
        "connect_delta": 0.007,  # rho < delta <=> about sum |p_a - p_b| < 1 cm
        "goal_roots": 1,  # the second tree is rooted at one IK solution, at rest
        "reset_distance": 0.08,
    },
}


def preset_options(name: str, source: str = "--preset") -> dict[str, Any]:
    """A copy of the options of preset ``name``; :class:`InputError` for an unknown name."""
    if name not in PRESETS:
        raise InputError(f"unknown preset {name!r} (known: {', '.join(PRESETS)})",
                         field=source)
    return dict(PRESETS[name])
