"""Distance functions rho(a, b) between tree nodes and a target state.

Both work on a per-node *feature* array so that the nearest-neighbour search is one
vectorized pass over the tree (no Python loop over nodes):

* ``paper`` — eq. (4)-(5): x = -sum_j |p_j^a - p_j^b| over the DEM joint positions
  (joints 2..n+1 and the end-effector, metres), tau = sum |tau_a - tau_b| [N m],
  v = sum |dq_a - dq_b| [rad/s], rho = k1(x) |x| + k2(x) tau + k3(x) v with the paper's
  sigmoids.  The paper writes rho = k1 x + ...; with x <= 0 that would prefer far nodes,
  so we use |x|, which makes rho >= 0 and 0 only at the same joint positions.
* ``default`` — a weighted Euclidean distance in state space: the actuated joint angles
  [rad], the base attitude as a chord ``attitude_weight * (cos, sin)`` (so it wraps), and
  all joint rates times ``velocity_weight`` [s].  The base attitude is weighted low
  because the dynamics do not depend on it (the connection step exploits that); see
  BENCHMARKS.md for the comparison with the paper's metric.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.core import detmath as dm
from ffplanner.core.kinematics import dem_joint_positions
from ffplanner.errors import InputError
from ffplanner.model.dem import DEMParameters
from ffplanner.problem.options import DEFAULTS

__all__ = ["Metric", "make_metric", "paper_weights", "euclidean"]


def euclidean(feats: np.ndarray, target: np.ndarray) -> np.ndarray:
    """``sqrt(sum_f (feats[:, f] - target[f])^2)`` per row (N, F) -> (N,), the squares summed
    in feature order (the arithmetic of the compiled nearest neighbour,
    :mod:`ffplanner.planners.rrt.nearest`: the same distances to the last bit)."""
    feats = np.asarray(feats, dtype=float)
    v = feats[:, 0] - target[0]
    s = v * v
    for f in range(1, feats.shape[1]):
        v = feats[:, f] - target[f]
        s += v * v
    return np.sqrt(s)


def paper_weights(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. (5): the sigmoid weights k1, k2, k3 for x = -sum |p_a - p_b| (x <= 0).
    (exp of :mod:`ffplanner.core.detmath`: the same bits on any CPU.)"""
    k1 = 0.8 - 0.1 / (1.0 + dm.exp(-5.0 - 100.0 * x))
    k2 = 1.5e-3 / (1.0 + dm.exp(-6.0 - 50.0 * x))
    k3 = 5e-6 / (1.0 + dm.exp(-5.0 - 120.0 * x))
    return k1, k2, k3


@dataclass(frozen=True)
class Metric:
    """A metric over (state, torque) pairs, evaluated against feature arrays."""

    name: str
    dem: DEMParameters
    velocity_weight: float = DEFAULTS.velocity_weight
    attitude_weight: float = DEFAULTS.attitude_weight

    @property
    def n_joints(self) -> int:
        return self.dem.n_joints

    def features(self, states: np.ndarray, taus: np.ndarray) -> np.ndarray:
        """Per-node features (..., F) from states (..., 2(n+1)) and torques (..., n)."""
        n1 = self.n_joints
        dq = states[..., n1:]
        if self.name == "paper":
            pos = dem_joint_positions(self.dem, states[..., :n1])[..., 1:, :]
            flat = pos.reshape(pos.shape[:-2] + (-1,))
            return np.concatenate([flat, taus, dq], axis=-1)
        th = states[..., :1]
        chord = self.attitude_weight * np.concatenate([dm.cos(th), dm.sin(th)], axis=-1)
        return np.concatenate([chord, states[..., 1:n1], self.velocity_weight * dq], axis=-1)

    def distance(self, feats: np.ndarray, target: np.ndarray) -> np.ndarray:
        """rho(node, target) for every row of ``feats`` (N, F) against one ``target`` (F,)."""
        if self.name != "paper":
            return euclidean(feats, target)
        d = feats - target
        n1 = self.n_joints
        P = 2 * n1
        pos = d[:, :P].reshape(-1, n1, 2)
        x = -np.sqrt((pos**2).sum(axis=2)).sum(axis=1)
        tau = np.abs(d[:, P:P + n1 - 1]).sum(axis=1)
        v = np.abs(d[:, P + n1 - 1:]).sum(axis=1)
        k1, k2, k3 = paper_weights(x)
        return k1 * np.abs(x) + k2 * tau + k3 * v


def make_metric(name: str, dem: DEMParameters,
                velocity_weight: float = DEFAULTS.velocity_weight,
                attitude_weight: float = DEFAULTS.attitude_weight) -> Metric:
    if name not in ("default", "paper"):
        raise ValueError(f"unknown metric {name!r}")
    if name == "paper" and not hasattr(dem, "lc"):  # a TreeDEM: no DEM chain to weigh
        raise InputError("the paper's metric needs a serial chain's DEM (a tree: use the "
                         "default metric)", field="metric")
    return Metric(name=name, dem=dem, velocity_weight=velocity_weight,
                  attitude_weight=attitude_weight)
