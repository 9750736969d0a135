"""A search tree with per-node arrays (grown by doubling, never a Python list of nodes).

A node holds the DEM state (relative angles [rad], rates [rad/s]), the actuated torque
[N m] applied over the edge that reached it, its parent, its constraint violation
frequency (CVF), the bit vector of the input sets already tried (eq. 3 indices) and the
metric features used by the nearest-neighbour search.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Tree"]


class Tree:
    """Growable node storage; ``direction`` is +1 (forward in time) or -1 (backward)."""

    def __init__(self, n_state: int, n_tau: int, n_inputs: int, n_feat: int, direction: int,
                 capacity: int = 1024):
        self.direction = direction
        self.size = 0
        self.states = np.empty((capacity, n_state))
        self.taus = np.empty((capacity, n_tau))
        self.parent = np.empty(capacity, dtype=np.int64)
        self.cvf = np.empty(capacity)
        self.tried = np.empty((capacity, n_inputs), dtype=np.bool_)
        self.n_failed = np.empty(capacity, dtype=np.int64)
        self.alive = np.empty(capacity, dtype=np.bool_)
        self.feats = np.empty((capacity, n_feat))
        self.ee = np.empty((capacity, 2))
        self.depth = np.empty(capacity, dtype=np.int64)
        self.steps = np.empty(capacity, dtype=np.int64)
        self.connect_tries = np.empty(capacity, dtype=np.int64)

    def _grow(self) -> None:
        for name in ("states", "taus", "parent", "cvf", "tried", "n_failed", "alive", "feats",
                     "ee", "depth", "steps", "connect_tries"):
            arr = getattr(self, name)
            new = np.empty((2 * arr.shape[0],) + arr.shape[1:], dtype=arr.dtype)
            new[: self.size] = arr[: self.size]
            setattr(self, name, new)

    def add(self, state: np.ndarray, tau: np.ndarray, parent: int, feat: np.ndarray,
            ee: np.ndarray, steps: int) -> int:
        """Append a node reached by ``tau`` held ``steps`` steps; returns its index."""
        if self.size == self.states.shape[0]:
            self._grow()
        i = self.size
        self.states[i] = state
        self.taus[i] = tau
        self.parent[i] = parent
        self.cvf[i] = 0.0
        self.tried[i] = False
        self.n_failed[i] = 0
        self.alive[i] = True
        self.feats[i] = feat
        self.ee[i] = ee
        self.depth[i] = 0 if parent < 0 else self.depth[parent] + 1
        self.steps[i] = steps
        self.connect_tries[i] = 0
        self.size += 1
        return i

    def path_to_root(self, i: int) -> list[int]:
        """Node indices from ``i`` up to its root, ``i`` first."""
        out = [i]
        while self.parent[out[-1]] >= 0:
            out.append(int(self.parent[out[-1]]))
        return out

    def add_cvf(self, i: int, c: int, N: int) -> None:
        """Section 3.1: node i's CVF += c/N, its m-th ancestor's += c/N^(m+1) (capped at 1)."""
        if c <= 0:
            return
        inc = c / N
        j = i
        while j >= 0 and inc > 1e-12:
            self.cvf[j] = min(1.0, self.cvf[j] + inc)
            inc /= N
            j = int(self.parent[j])
