"""Which goal configurations a reorientation turns the base towards (issue 20).

An end-effector goal is met by a whole family of configurations: for each base attitude
in the goal's attitude range, up to two elbow branches.  The backward tree is rooted at a
few of them drawn at random (option ``goal_roots``), but among obstacles near the system's
centre of mass the base cannot turn through every attitude: as it turns, its corners (and
the arm, which turns with it) sweep round the CoM, and a box there blocks one way round,
or both.  So the loops aim at goal configurations chosen for the turn they need:
:func:`rank_roots` ranks a pool of them (the backward tree's roots and ``_POOL`` more,
drawn once per search from the injected goal, valid in the planner's world) by whether
the base can turn from the node's attitude to theirs, with the arm held at the node's
joints or at the goal's, clear of the obstacles (:func:`sweep_clear`; short way or long
way), then by the size of that turn [rad]; the first ``_TRIED`` are steered to.
"""

from __future__ import annotations

import math

import numpy as np

from ffplanner.core.angles import wrap_angle
from ffplanner.errors import InputError

__all__ = ["sweep_clear", "rank_roots", "root_pool"]

_POOL = 24  # goal configurations drawn for the loops (besides the backward tree's roots)
_TRIED = 4  # goal configurations a reorientation is steered to
_SWEEP = np.linspace(0.0, 1.0, 49)  # attitude samples of a turn (<= 0.13 rad apart)


def sweep_clear(world, theta0: float, joints: np.ndarray, turn: float) -> bool:
    """Whether the base, turned from ``theta0`` by ``turn`` [rad, signed: which way round]
    with the actuated joints held at ``joints`` [rad], has every pose valid in ``world``
    (a validity checker: ``valid(Q) -> bool[...]``)."""
    th = theta0 + _SWEEP * turn
    Q = np.column_stack([th, np.tile(np.asarray(joints, dtype=float), (len(th), 1))])
    return bool(np.all(world.valid(Q)))


def root_pool(goal, roots: np.ndarray, world, rng: np.random.Generator,
              extra: int = _POOL) -> np.ndarray:
    """The backward tree's ``roots`` (states at rest, rows) and up to ``extra`` more goal
    states at rest from ``goal.roots`` (the injected goal region) valid in ``world``:
    fewer when the goal has fewer (a joint goal has one), the roots alone when none."""
    for count in (extra, extra // 3):
        if count <= 0:
            break
        try:
            more = goal.roots(rng, count, world)
        except InputError:
            continue
        return np.vstack([roots, more])
    return roots


def rank_roots(world, x0: np.ndarray, pool: np.ndarray, n1: int,
               count: int = _TRIED) -> np.ndarray:
    """The ``count`` rows of ``pool`` (goal states at rest) best to turn the base to from
    state ``x0``: first those whose turn (short way or long way) is clear with the joints
    held at the node's and at the goal's (:func:`sweep_clear`), then those clear with one
    of them, then the rest; within each, the smallest clear turn (else the short one)
    first; ties in pool order."""
    theta0, a0 = float(x0[0]), x0[1:n1]
    keys = []
    for i, root in enumerate(pool):
        need = float(wrap_angle(root[0] - theta0))
        best, clear_best = abs(need), 0
        for turn in (need, need - 2.0 * math.pi * math.copysign(1.0, need)):
            clear = (int(sweep_clear(world, theta0, a0, turn))
                     + int(sweep_clear(world, float(root[0]), root[1:n1], -turn)))
            if clear > clear_best or (clear == clear_best and clear and abs(turn) < best):
                best, clear_best = abs(turn), clear
        keys.append((-clear_best, best, i))
    return pool[[k[2] for k in sorted(keys)[:count]]]
