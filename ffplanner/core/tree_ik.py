"""Inverse kinematics of a tree per arm: joint configurations that put the named leaves'
end-effectors on their goal points [m, inertial frame at the system CoM].

Every end-effector depends on every joint (moving one arm shifts the base and so the
other arms), so the named leaves are solved together: from random starts within the
joint limits (the base attitude on the whole circle, or within a band), damped
least-squares steps on the stacked position errors with the tree core's Jacobians
(:func:`ffplanner.core.treekin.tree_end_effector_jacobians`), kept within the limits.  A leaf
not named is free: its joints take whatever the solve leaves them (any pose the ``accept``
test, e.g. collision-free, takes).  With no leaf named the draws are returned as they are.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from ffplanner.core.treekin import tree_end_effector_jacobians, tree_end_effectors
from ffplanner.errors import InputError
from ffplanner.model.arm import ArmModel
from ffplanner.model.treedem import TreeDEM

__all__ = ["leaf_reach", "solve_tree_ik", "tree_ik_from"]


def leaf_reach(dem: TreeDEM) -> np.ndarray:
    """Upper bound of each end-effector's distance from the CoM [m] (n_leaves,)."""
    return np.hypot(dem.E[..., 0], dem.E[..., 1]).sum(axis=1)


def _draw(model: ArmModel, rng: np.random.Generator, k: int,
          base_attitude: tuple[float, float] | None) -> np.ndarray:
    if base_attitude is None:
        th = rng.uniform(-np.pi, np.pi, k)
    else:
        th = base_attitude[0] + rng.uniform(-base_attitude[1], base_attitude[1], k)
    return np.column_stack([th, rng.uniform(model.joint_lower, model.joint_upper,
                                            (k, model.n_actuated))])


def _newton(model: ArmModel, dem: TreeDEM, Q: np.ndarray, rows: np.ndarray,
            goals: np.ndarray, fixed_base: bool, iters: int = 60) -> np.ndarray:
    """Damped least squares on the named leaves, every row of Q at once."""
    lo = np.concatenate(([-np.inf], model.joint_lower))
    hi = np.concatenate(([np.inf], model.joint_upper))
    for _ in range(iters):
        err = goals[None] - tree_end_effectors(dem, Q)[:, rows]  # (K, E, 2)
        if np.abs(err).max() < 1e-12:
            break
        J = tree_end_effector_jacobians(dem, Q)[:, rows].reshape(len(Q), -1, Q.shape[1])
        if fixed_base:
            J[..., 0] = 0.0
        e = err.reshape(len(Q), -1)
        JJt = np.einsum("kij,klj->kil", J, J) + 1e-6 * np.eye(J.shape[1])
        step = np.einsum("kij,ki->kj", J, np.linalg.solve(JJt, e[..., None])[..., 0])
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        Q = np.clip(Q + step * np.minimum(1.0, 0.5 / np.maximum(norm, 1e-300)), lo, hi)
    return Q


def _goal_rows(model: ArmModel, goals: Mapping[str, np.ndarray]
               ) -> tuple[np.ndarray, np.ndarray]:
    names = model.leaf_names
    rows = []
    for name in goals:
        if name not in names:
            raise InputError(f"{name!r} is not an end-effector (leaves: {', '.join(names)})",
                             field="goal.end_effector")
        rows.append(names.index(name))
    G = np.array([np.asarray(goals[n], dtype=float) for n in goals]).reshape(-1, 2)
    return np.array(rows, dtype=np.int64), G


def tree_ik_from(model: ArmModel, dem: TreeDEM, goals: Mapping[str, np.ndarray],
                 Q0: np.ndarray) -> np.ndarray:
    """The damped least-squares solve from the starts ``Q0`` (K, n+1), base attitude kept
    (a local solve: the arrival's final angles); rows that miss are returned as reached."""
    rows, G = _goal_rows(model, goals)
    return _newton(model, dem, np.array(Q0, dtype=float), rows, G, fixed_base=True)


def solve_tree_ik(model: ArmModel, dem: TreeDEM, goals: Mapping[str, np.ndarray],
                  rng: np.random.Generator, count: int = 1, max_tries: int = 4000,
                  accept: Callable[[np.ndarray], bool] | None = None, batch: int = 64,
                  base_attitude: tuple[float, float] | None = None,
                  tol: float = 1e-9) -> np.ndarray:
    """``count`` configurations (count, n+1) [rad] with each named leaf's end-effector
    within ``tol`` [m] of its goal, joints within their limits, accepted by ``accept``;
    ``base_attitude = (theta, half_width)`` keeps the base attitude in that band.

    Raises :class:`InputError` for an unknown leaf, a goal out of reach, or when no
    solution is found in ``max_tries`` starts.
    """
    rows_a, G = _goal_rows(model, goals)
    rows = rows_a.tolist()
    reach = leaf_reach(dem)
    for name, r, g in zip(goals, rows, G):
        if np.hypot(*g) > reach[r]:
            raise InputError(f"goal of {name!r} [{g[0]:.4f}, {g[1]:.4f}] is out of reach "
                             f"({np.hypot(*g):.4f} m from the CoM, at most {reach[r]:.4f})",
                             field="goal.end_effector")
    found: list[np.ndarray] = []
    tries = 0
    while tries < max_tries and len(found) < count:
        k = min(batch, max_tries - tries)
        tries += k
        Q = _draw(model, rng, k, base_attitude)
        if len(rows):
            Q = _newton(model, dem, Q, rows_a, G, fixed_base=base_attitude is not None)
            err = np.abs(tree_end_effectors(dem, Q)[:, rows_a] - G[None]).max(axis=(1, 2))
            Q = Q[err <= tol]
        for q in Q:
            if accept is None or accept(q):
                found.append(q)
                if len(found) >= count:
                    break
    if len(found) < count:
        raise InputError(f"no inverse-kinematics solution for {', '.join(goals)} within the "
                         f"joint limits{' and accepted' if accept else ''} after {tries} starts",
                         field="goal.end_effector")
    return np.array(found[:count])
