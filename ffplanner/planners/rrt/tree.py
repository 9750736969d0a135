"""A search tree with per-node arrays (grown by doubling, never a Python list of nodes).

A node holds the DEM state (relative angles [rad], rates [rad/s]), the actuated torque
[N m] applied over the edge that reached it, its parent, its constraint violation
frequency (CVF), the input sets already tried (eq. 3 indices) and the metric features
used by the nearest-neighbour search.

The tried input sets are kept in memory proportional to what was tried, whatever the
size ``k**n`` of the index space: every expansion appends its indices as one chunk to a
shared int64 log, and a node links its chunks (newest first).  A node never expanded
costs two int64 (its newest chunk, -1, and its count); an expansion costs 8 bytes per
tried set plus 16 per chunk.
"""

from __future__ import annotations

import numpy as np

from ffplanner.plans.plan import Control

__all__ = ["Tree", "TriedLog", "forward_controls", "backward_controls", "build_controls"]


class TriedLog:
    """Append-only chunks of int64 eq.-3 indices; each chunk points to the one before it
    of the same node (-1: none)."""

    def __init__(self, capacity: int = 1024):
        self.values = np.empty(4 * capacity, dtype=np.int64)
        self.start = np.zeros(capacity + 1, dtype=np.int64)  # chunk c = values[start[c]:start[c+1]]
        self.prev = np.empty(capacity, dtype=np.int64)
        self.n_chunks = 0

    @property
    def n_values(self) -> int:
        return int(self.start[self.n_chunks])

    def append(self, head: int, idx: np.ndarray) -> int:
        """Store ``idx`` as a new chunk after chunk ``head``; returns the new chunk."""
        idx = np.asarray(idx, dtype=np.int64)
        c, v0 = self.n_chunks, self.n_values
        v1 = v0 + idx.size
        if c == self.prev.shape[0]:
            self.prev = np.concatenate([self.prev, np.empty_like(self.prev)])
            self.start = np.concatenate([self.start, np.zeros(c, dtype=np.int64)])
        if v1 > self.values.shape[0]:
            grown = np.empty(max(2 * self.values.shape[0], v1), dtype=np.int64)
            grown[:v0] = self.values[:v0]
            self.values = grown
        self.values[v0:v1] = idx
        self.prev[c] = head
        self.start[c + 1] = v1
        self.n_chunks = c + 1
        return c

    def collect(self, head: int) -> np.ndarray:
        """All indices of the chain ending at chunk ``head``, sorted."""
        parts = []
        while head >= 0:
            parts.append(self.values[self.start[head]:self.start[head + 1]])
            head = int(self.prev[head])
        return np.sort(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)

    def nbytes(self, used: bool = True) -> int:
        """Bytes held: the used part (``used``) or everything allocated."""
        if used:
            return 8 * (self.n_values + 2 * self.n_chunks + 1)
        return self.values.nbytes + self.start.nbytes + self.prev.nbytes


_NODE_ARRAYS = ("states", "taus", "parent", "cvf", "tried_head", "n_tried", "n_failed",
                "alive", "feats", "ee", "depth", "steps", "connect_tries")


class Tree:
    """Growable node storage; ``direction`` is +1 (forward in time) or -1 (backward).

    ``n_inputs`` is the size of the input index space, ``k**n`` (a Python int)."""

    def __init__(self, n_state: int, n_tau: int, n_inputs: int, n_feat: int, direction: int,
                 capacity: int = 1024):
        self.direction = direction
        self.n_inputs = int(n_inputs)
        self.size = 0
        self.states = np.empty((capacity, n_state))
        self.taus = np.empty((capacity, n_tau))
        self.parent = np.empty(capacity, dtype=np.int64)
        self.cvf = np.empty(capacity)
        self.tried_head = np.empty(capacity, dtype=np.int64)  # newest chunk in the log
        self.n_tried = np.empty(capacity, dtype=np.int64)
        self.n_failed = np.empty(capacity, dtype=np.int64)
        self.alive = np.empty(capacity, dtype=np.bool_)
        self.feats = np.empty((capacity, n_feat))
        self.ee = np.empty((capacity, 2))
        self.depth = np.empty(capacity, dtype=np.int64)
        self.steps = np.empty(capacity, dtype=np.int64)
        self.connect_tries = np.empty(capacity, dtype=np.int64)
        self.tried_log = TriedLog(capacity)

    def _grow(self) -> None:
        for name in _NODE_ARRAYS:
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
        self.tried_head[i] = -1
        self.n_tried[i] = 0
        self.n_failed[i] = 0
        self.alive[i] = True
        self.feats[i] = feat
        self.ee[i] = ee
        self.depth[i] = 0 if parent < 0 else self.depth[parent] + 1
        self.steps[i] = steps
        self.connect_tries[i] = 0
        self.size += 1
        return i

    # ------------------------------------------------------------------ tried inputs
    def tried_indices(self, i: int) -> np.ndarray:
        """The eq.-3 indices tried from node i, sorted (int64)."""
        return self.tried_log.collect(int(self.tried_head[i]))

    def is_tried(self, i: int, idx: np.ndarray) -> np.ndarray:
        """Which of the indices ``idx`` were tried from node i (bool, like ``idx``)."""
        idx = np.asarray(idx, dtype=np.int64)
        if self.tried_head[i] < 0:
            return np.zeros(idx.shape, dtype=np.bool_)
        return np.isin(idx, self.tried_indices(i))

    def mark_tried(self, i: int, idx: np.ndarray) -> None:
        """Record the untried, distinct indices ``idx`` as tried from node i."""
        idx = np.asarray(idx, dtype=np.int64)
        if idx.size == 0:
            return
        self.tried_head[i] = self.tried_log.append(int(self.tried_head[i]), idx)
        self.n_tried[i] += idx.size

    def nbytes(self, used: bool = True) -> int:
        """Bytes of the tree's storage: the rows of its ``size`` nodes and the used part
        of the tried log (``used``), or everything allocated (spare capacity included)."""
        rows = 0
        for name in _NODE_ARRAYS:
            arr = getattr(self, name)
            rows += (arr[: self.size].nbytes if used else arr.nbytes)
        return rows + self.tried_log.nbytes(used)

    # ------------------------------------------------------------------ paths, CVF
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


def forward_controls(tree: Tree, i: int) -> list[Control]:
    """Controls from the forward tree's root to node i."""
    path = tree.path_to_root(i)[::-1]
    return [Control(tau=tree.taus[j].copy(), steps=int(tree.steps[j])) for j in path[1:]]


def backward_controls(tree: Tree, j: int) -> list[Control]:
    """Controls from the backward tree's node j forward in time to its root."""
    path = tree.path_to_root(j)
    return [Control(tau=tree.taus[k].copy(), steps=int(tree.steps[k])) for k in path[:-1]]


def build_controls(fwd: Tree, i: int, bwd: Tree | None, j: int) -> list[Control]:
    """Build Path: the forward half then the backward half, in forward time."""
    out = forward_controls(fwd, i)
    if bwd is not None:
        out += backward_controls(bwd, j)
    return out
