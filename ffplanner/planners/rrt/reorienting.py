"""The search's use of the reorientation (:mod:`.reorient`): from the start, and from
forward nodes whose arrival finds no path shape onto the goal (or, with no valid direct
swing from the start, any forward node; option ``reorient_after`` delays both while the
search alone may find a shorter motion).  A mix-in of
:class:`~.kinodynamic.KinodynamicRRT` (it reads the planner's scenario, options, stats,
trees, steering parts and verification)."""

from __future__ import annotations

import numpy as np

from ffplanner.planners.rrt.loop_roots import rank_roots, root_pool
from ffplanner.planners.rrt.swing import direct_swing
from ffplanner.planners.rrt.tree import Tree

__all__ = ["ReorientingSearch"]


class ReorientingSearch:
    """Reorientation steps of the search (see the module docstring)."""

    def try_reorient(self, fwd: Tree | None, k: int = 0):
        """Reorientation (:mod:`.reorient`: loops that turn the base, then the arrival)
        from forward node ``k``, or from the start (``fwd`` None); the joined plan must
        pass the verification.  Node reorientations are ``reorient_every`` forward nodes
        apart, the gap grown by ``reorient_backoff`` after each that found no plan (a
        count of nodes, so the same seed gives the same plan)."""
        if fwd is not None:
            if self.stats["nodes"] - self.reorient_last < self.reorient_gap:
                return None
            self.reorient_last = self.stats["nodes"]
        self.stats["reorient_attempts"] += 1
        x0 = self.scenario.start_state if fwd is None else fwd.states[k]
        found = self.reorient.steer(x0, self.loop_roots(x0), self._reorient_rng)
        sim = None
        if found is not None:
            controls = ([] if fwd is None else self.forward_controls(fwd, k)) + found.controls
            sim = self.verify(controls)
        if sim is None:
            if fwd is not None:  # the back-off: the next node's gap grows
                self.reorient_gap *= self.opts.reorient_backoff
            return None
        self.stats["reorient_successes"] += 1
        self.stats["reorient_turns"] = found.turns
        self.stats["reorient_links"] = len(found.links)
        return controls, sim

    def loop_roots(self, x0: np.ndarray) -> np.ndarray:
        """The goal states at rest the loops from ``x0`` aim at (:mod:`.loop_roots`): a
        pool drawn once per search (the backward tree's roots and more from the goal,
        with the reorientation's own stream), ranked for ``x0``'s turn among the
        obstacles."""
        if self._loop_pool is None:
            self._loop_pool = root_pool(self.goal, self.goal_roots, self.world,
                                        self._reorient_rng)
        return rank_roots(self.world, x0, self._loop_pool, self.n1)

    def reorient_from_start(self):
        """Before the search: when no direct swing from the start (at rest) meets the goal
        (:func:`.reorient.direct_swing` finds no shape), reorient from the start; when the
        swing exists but collides, option ``reorient_start``: "now" the same, "defer" not
        before the search has grown ``reorient_after`` forward nodes, "fallback" at once but
        the plan kept until then (:meth:`reorient_node`, :meth:`fallback`).  The plan or
        None.  Then (and for goals asking a base attitude) forward nodes whose arrival finds
        no path shape onto the goal reorient too (:meth:`try_arrive`)."""
        x0, n1, opts = self.scenario.start_state, self.n1, self.opts
        # reorient_due: forward nodes before which no node reorients (0: at once);
        # start_pending: the start's deferred loops are still to be tried (at reorient_due)
        self.reorient_due, self.reorient_kept, self.start_pending = 0, None, False
        self.reorient_gap = float(opts.reorient_every)  # nodes to the next node's loops
        self._loop_pool = None  # the loops' goal states (loop_roots), drawn when needed
        if not (self.rest and opts.reorient and np.all(x0[n1:] == 0.0)):
            return None
        swing = self.stats["direct_swing"] = direct_swing(self.arrival, x0)
        # goals that ask for an attitude, or no valid direct swing from the start: the
        # nodes' arrivals may need the base turned
        self.needs_reorient = self.scenario.goal.base_attitude is not None or swing != "valid"
        # no valid direct swing from the start: forward nodes reorient too whether or not
        # they come near the goal (other attitudes and joints sweep the arm elsewhere)
        self.loops_from_nodes = swing != "valid"
        wait = opts.reorient_start if swing == "collides" and opts.reorient_after else "now"
        if swing == "valid":
            return None
        if wait == "now":
            return self.try_reorient(None)
        # the search alone first, for reorient_after nodes (a smaller node budget ends the
        # search before: "defer" then never loops, "fallback" returns its kept plan)
        self.reorient_due, self.start_pending = opts.reorient_after, True
        if wait == "fallback":
            self.reorient_kept = self.try_reorient(None)
            if self.reorient_kept is not None:  # counted when returned
                self.stats["reorient_successes"] -= 1
                self.kept_stats = {k: self.stats.pop(k) for k in
                                   ("reorient_turns", "reorient_links")}
                self.stats["reorient_turns"] = 0
        return None

    def fallback(self):
        """The kept plan of ``reorient_start`` "fallback" (counted as used), or None."""
        found, self.reorient_kept = self.reorient_kept, None
        if found is not None:
            self.stats["reorient_successes"] += 1
            self.stats.update(self.kept_stats)
        return found

    def reorient_node(self, fwd: Tree, k: int):
        """A new forward node's reorientation (at most every ``reorient_every`` nodes)
        when the start has no valid direct swing onto the goal; while the search alone
        has its ``reorient_after`` nodes, none, then the kept plan ("fallback") or the
        start's loops ("defer") first.  The plan or None."""
        if not self.loops_from_nodes:
            return None
        if self.stats["nodes"] < self.reorient_due:
            return None
        if self.start_pending:
            self.start_pending = False
            kept = self.opts.reorient_start == "fallback"
            found = self.fallback() if kept else self.try_reorient(None)
            if found is not None:
                return found
        return self.try_reorient(fwd, k)

    def reorient_unshaped(self, fwd: Tree, k: int):
        """Forward node ``k``'s reorientation after its arrival found no path shape onto
        the goal (goals asking an attitude, or no valid direct swing from the start; not
        while the search alone has its ``reorient_after`` nodes); the plan or None."""
        if not self.needs_reorient or self.stats["nodes"] < self.reorient_due:
            return None
        return self.try_reorient(fwd, k)
