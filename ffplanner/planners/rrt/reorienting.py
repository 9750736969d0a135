"""The search's use of the reorientation (:mod:`.reorient`): from the start, and from
forward nodes whose arrival finds no path shape onto the goal.  A mix-in of
:class:`~.kinodynamic.KinodynamicRRT` (it reads the planner's scenario, options, stats,
trees, steering parts and verification)."""

from __future__ import annotations

import numpy as np

from ffplanner.planners.rrt.reorient import direct_swing
from ffplanner.planners.rrt.tree import Tree

__all__ = ["ReorientingSearch"]


class ReorientingSearch:
    """Reorientation steps of the search (see the module docstring)."""

    def try_reorient(self, fwd: Tree | None, k: int = 0):
        """Reorientation (:mod:`.reorient`: loops that turn the base, then the arrival)
        from forward node ``k`` (at most every ``reorient_every`` forward nodes), or from
        the start (``fwd`` None); the joined plan must pass the verification."""
        if fwd is not None:
            if self.stats["nodes"] - self.reorient_last < self.opts.reorient_every:
                return None
            self.reorient_last = self.stats["nodes"]
        self.stats["reorient_attempts"] += 1
        x0 = self.scenario.start_state if fwd is None else fwd.states[k]
        found = self.reorient.steer(x0, self.goal_roots, self._reorient_rng)
        if found is None:
            return None
        controls = ([] if fwd is None else self.forward_controls(fwd, k)) + found.controls
        sim = self.verify(controls)
        if sim is None:
            return None
        self.stats["reorient_successes"] += 1
        self.stats["reorient_turns"] = found.turns
        self.stats["reorient_links"] = len(found.links)
        return controls, sim

    def reorient_from_start(self):
        """Before the search: when no direct swing from the start (at rest) reaches the
        goal (:func:`.reorient.direct_swing`), reorient from the start; the plan
        or None.  Then (and for goals asking a base attitude) forward nodes whose arrival
        finds no path shape onto the goal reorient too (:meth:`try_arrive`)."""
        x0, n1 = self.scenario.start_state, self.n1
        if not (self.rest and self.opts.reorient and np.all(x0[n1:] == 0.0)):
            return None
        swing = direct_swing(self.arrival, x0)
        # goals that ask for an attitude, or no valid direct swing from the start: the
        # nodes' arrivals may need the base turned
        self.needs_reorient = self.scenario.goal.base_attitude is not None or swing != "valid"
        # no valid direct swing from the start: forward nodes reorient too whether or not
        # they come near the goal (other attitudes and joints sweep the arm elsewhere)
        self.loops_from_nodes = swing != "valid"
        return self.try_reorient(None) if swing != "valid" else None

    def reorient_node(self, fwd: Tree, k: int):
        """A new forward node's reorientation (at most every ``reorient_every`` nodes)
        when the start has no valid direct swing onto the goal; the plan or None."""
        return self.try_reorient(fwd, k) if self.loops_from_nodes else None

