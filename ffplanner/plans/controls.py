"""A plan's controls: piecewise-constant actuated torques, and their re-simulation.

:class:`Control` is one control (torques held for a number of steps); :func:`as_arrays` /
:func:`from_arrays` convert a list of them to and from the arrays ``taus`` (K, n) [N m] and
``steps`` (K,); :func:`propagate_controls` is the one forward re-simulation of a torque
sequence with a propagator (every step kept), used by the rollout of plan files, the checks
of every plan, the random tasks' witnesses and the planner's repair steering.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Control", "as_arrays", "from_arrays", "propagate_controls"]

#: steps integrated per propagator call (keeps the temporary arrays small for long controls)
CHUNK = 200_000


@dataclass(frozen=True, eq=False)
class Control:
    """Piecewise-constant actuated torques ``tau`` [N m] held for ``steps`` steps of dt.

    ``tau`` is stored as a read-only float array (a copy); two controls are equal when
    their torques and steps are, and a control hashes by its values (it can be a dict key
    or a set member)."""

    tau: np.ndarray
    steps: int

    def __post_init__(self) -> None:
        tau = np.array(self.tau, dtype=float).reshape(-1)
        tau.setflags(write=False)
        object.__setattr__(self, "tau", tau)
        object.__setattr__(self, "steps", int(self.steps))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Control):
            return NotImplemented
        return self.steps == other.steps and np.array_equal(self.tau, other.tau)

    def __hash__(self) -> int:
        return hash((tuple(self.tau.tolist()), self.steps))

    def to_dict(self) -> dict[str, Any]:
        return {"tau": [float(t) for t in self.tau], "steps": int(self.steps)}


def as_arrays(controls: Sequence[Control], n: int | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
    """``taus`` (K, n) [N m] and ``steps`` (K,) of ``controls`` (``n`` the actuated joints,
    needed only when there are no controls)."""
    if not controls:
        return np.zeros((0, n or 0)), np.zeros(0, dtype=np.int64)
    taus = np.array([c.tau for c in controls], dtype=float).reshape(len(controls), -1)
    return taus, np.array([c.steps for c in controls], dtype=np.int64)


def from_arrays(taus: np.ndarray, steps: Sequence[int]) -> list[Control]:
    """The controls of ``taus`` (K, n) [N m] and ``steps`` (K,)."""
    return [Control(tau=t, steps=int(k)) for t, k in zip(np.asarray(taus, dtype=float),
                                                          steps)]


def propagate_controls(prop, start_state: np.ndarray, taus: np.ndarray,
                       steps: Sequence[int]) -> np.ndarray:
    """Every state of the motion under piecewise-constant torques, the start included.

    ``prop`` is a state propagator (``propagate(x, taus (B, n), steps)``, e.g.
    :class:`~ffplanner.core.integrators.BatchPropagator`; its own step ``dt``), ``taus``
    (K, n) [N m] control k's torques, held for ``steps[k]`` steps (0 is skipped).  Returns
    the (sum(steps) + 1, 2(n+1)) trajectory: row i is the state after i steps."""
    x = np.asarray(start_state, dtype=float)
    steps = [int(k) for k in steps]
    taus = np.asarray(taus, dtype=float).reshape(len(steps), -1) if steps else ()
    out = np.empty((sum(steps) + 1, x.shape[0]))
    out[0] = x
    row = 1
    for tau, k in zip(taus, steps):
        done = 0
        while done < k:
            m = min(k - done, CHUNK)
            out[row:row + m] = prop.propagate(x, tau[None], m)[0]
            x = out[row + m - 1]
            row += m
            done += m
    return out
