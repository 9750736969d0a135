"""Discrete torque inputs (the paper's Table 1 and eq. 3) and the Input Sampler."""

from __future__ import annotations

import numpy as np

__all__ = ["input_table", "input_index", "input_indices", "sample_input_sets"]


def input_table(tau: np.ndarray, delta: np.ndarray, limits: np.ndarray, k: int) -> np.ndarray:
    """Table 1: per actuated joint, ``k`` torques from tau - delta to tau + delta [N m].

    ``tau`` (n,) is the node's torque, ``delta`` (n,) the half range and ``limits`` (n,)
    the torque limits; values are clipped to ``[-limits, limits]``.  Returns (n, k).
    """
    steps = np.linspace(-1.0, 1.0, k)
    table = np.asarray(tau)[:, None] + np.asarray(delta)[:, None] * steps[None, :]
    return np.clip(table, -np.asarray(limits)[:, None], np.asarray(limits)[:, None])


def input_index(columns: np.ndarray, k: int) -> int:
    """Eq. (3), 0-based: the index L - 1 of the input set with 0-based ``columns`` (n,).

    The paper's L = 1 + sum_j (i_j - 1) k^(n - j) with 1-based i_j; this returns L - 1.
    """
    return int(np.ravel_multi_index(tuple(np.asarray(columns)), (k,) * len(columns)))


def input_indices(columns: np.ndarray, k: int) -> np.ndarray:
    """Eq. (3) for many sets: ``columns`` (B, n) -> (B,) 0-based indices."""
    columns = np.asarray(columns)
    return np.ravel_multi_index(tuple(columns.T), (k,) * columns.shape[1])


def sample_input_sets(rng: np.random.Generator, n: int, k: int, m: int) -> np.ndarray:
    """The Input Sampler: ``m`` of the ``k`` columns per joint -> all m**n sets (B, n)."""
    picks = [np.sort(rng.choice(k, size=m, replace=False)) for _ in range(n)]
    grids = np.meshgrid(*picks, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)
