"""The DDP controllers' feedback gains from a Crocoddyl shooting problem: one backward
(Riccati) pass about the reference, no forward iterations — shared by the chain's
(:mod:`.ddp`) and the tree's (:mod:`.tree_ddp`) controllers."""

from __future__ import annotations

import crocoddyl
import numpy as np

from ffplanner.output.interrupts import native_section

__all__ = ["riccati_gains"]


def riccati_gains(problem: crocoddyl.ShootingProblem, xs: list[np.ndarray],
                  us: list[np.ndarray]) -> np.ndarray:
    """Gains ``K_k`` (K, nu, ndx) of ``problem`` linearised about the states ``xs`` (K + 1)
    and controls ``us`` (K); Ctrl-C is raised after the C++ pass, never inside it."""
    solver = crocoddyl.SolverDDP(problem)
    with native_section():
        solver.setCandidate(xs, us, False)
        problem.calc(solver.xs, solver.us)  # the derivatives need the model data
        solver.computeDirection(True)
    return np.array(solver.K)
