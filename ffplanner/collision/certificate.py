"""A proven lower bound on the clearance over the whole continuous motion, between samples too.

A plan's motion is known at samples ``t_k = k dt`` (DEM states ``[q, dq]``, relative angles
[rad] and rates [rad/s]), with the actuated torques held on each interval.  The certificate
bounds from below, on every interval ``[t_k, t_k+1]`` and for every *checked pair* (each SM
body with each obstacle, and the non-adjacent body pairs ``SATWorld.self_pairs``), the
Euclidean distance [m] of the two polygons at every instant.  A positive result proves that
the continuous motion does not collide.  All in absolute angles ``phi = cumsum(q)`` and
rates ``w = cumsum(dq)``; ``|.|`` is componentwise.

(G) Geometry.  A body point is ``p = sum_i a_ji e(phi_i) + R(phi_j) s`` (``s`` in body j's
    polygon, body frame; ``a_ji = W_i - len_i [i >= j]``, ``len`` the CoM-to-joint /
    joint-to-joint lengths, :func:`ffplanner.core.kinematics.sm_body_frames`).  Along the segment
    from ``phi`` to ``phi + delta`` in angle space every point of body j moves by at most
    ``N_j(delta) = sum_{i != j} |a_ji| |delta_i| + g_j |delta_j|``, ``g_j = max_s |s +
    a_jj x|`` (a maximum over the polygon's vertices: the norm is convex).  Distance to a
    fixed obstacle changes by at most the Hausdorff displacement, so ``|d(phi + delta) -
    d(phi)| <= N_j(delta)``.  For a self pair (a, b), ``p_b - p_a = R_a (len_a x - s_a) +
    sum_{a<i<b} len_i e_i + R_b s_b`` gives ``N_ab(delta) = c_a |delta_a - psi| + sum_{a<i<b}
    len_i |delta_i - psi| + c_b |delta_b - psi|`` (``c_a = max |len_a x - s_a|``, ``c_b =
    max |s_b|``) for any ``psi`` (the pair's distance is invariant under a common rotation:
    measure it in a frame turning by ``psi``); we take the smallest over ``psi = 0`` and
    ``psi = delta_j`` for every body j (the weighted median, the exact minimiser, is one of
    them).
(D) Dynamics.  :mod:`ffplanner.collision.enclosure` proves ``|d^2 phi_i / dt^2| <= alpha_k``
    on the interval (a-priori enclosure of the DEM's equations of motion under the held
    torques; ``alpha_k = inf`` when the enclosure fails: the interval is then unproven).
(I) Interpolation.  With ``|phi(t_k) - phi_k| <= eps_phi`` at both ends, the true path stays
    within ``ebar_k = alpha_k dt^2 / 8 + eps_phi`` of the straight line ``l(s)`` between the
    samples (the linear-interpolation error of a C^2 function is at most ``max|f''| dt^2/8``),
    so ``d(t) >= d(l(s)) - N(ebar)`` with ``N(ebar) = ebar G``, ``G = min(sum_i c_i, 2
    min_j sum_{i != j} c_i)`` (the second for self pairs only).
(L) Lipschitz.  ``s -> d(l(s))`` is Lipschitz with constant ``N(Delta phi_k) / dt``.  Split
    the interval into ``M`` equal parts with exact distances ``d_m`` at the ends; on each part
    ``min d(l) >= (d_m + d_{m+1} - N(Delta phi_k) / M) / 2``.

Per interval and pair: ``bound = min_m min(d_m, d_{m+1}, (d_m + d_{m+1} - N(Delta phi)/M)/2)
- ebar G - ROUNDOFF``; the signed distances of :mod:`.distance` (non-positive on overlap,
never above the true distance) keep this valid when a sample collides.  The certificate is the
minimum over pairs and intervals.

The sample allowance (``angle_error``, ``rate_error``): the bound holds for the true motion
when its absolute angles / rates at the sample times are within these of the samples.
Measured against DOP853 at rtol 1e-12 (``benchmarks/bench_certificate.py``): on solved plans
of the built-in scenarios (7.6-12.2 s, rates up to 2 rad/s) the planner's RK4 at dt = 5 ms
deviates by <= 1.2e-9 rad (rad/s) and DOP853 at rtol 1e-10 by <= 4e-10; random 20 s motions
within 2 rad/s, by <= 1.1e-8.  The defaults (1e-6 rad, 1e-5 rad/s) keep a factor >= 90.  The
error grows fast with the rates and the duration (random 14 s motions reaching 15 rad/s:
1e-3 rad for RK4): outside the planner's envelope, pass a measured value.

Also: a bound on the joint-limit margin between samples, ``min(q_j - lo_j, hi_j - q_j) >=
min over the two samples - 2 ebar`` (``q_j = phi_j - phi_{j-1}``, linear between samples).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from ffplanner.collision.distance import pair_bodies, pair_distances, pair_labels
from ffplanner.collision.enclosure import accel_enclosure, generalized_forces
from ffplanner.collision.tree_certificate import (
    tree_accel_enclosure,
    tree_generalized_forces,
    tree_pair_seminorms,
)
from ffplanner.collision.tree_world import TreeSATWorld
from ffplanner.collision.world import SATWorld
from ffplanner.core.treekin import tree_absolute_angles, tree_absolute_rates

__all__ = ["ANGLE_ERROR", "RATE_ERROR", "REFINE", "ROUNDOFF", "ClearanceCertificate",
           "certify_clearance", "certified_clearance", "interval_clearance_bounds",
           "pair_seminorms"]

logger = logging.getLogger(__name__)

#: default bound on the samples' error in every absolute angle [rad] (see the module doc)
ANGLE_ERROR = 1e-6
#: default bound on the samples' error in every absolute rate [rad/s]
RATE_ERROR = 1e-5
#: allowance for the floating-point error of the computed distances [m]
ROUNDOFF = 1e-12
#: samples whose exact distances set the bounding-box cutoff (every COARSE_STRIDE-th)
COARSE_STRIDE = 20
#: extra distance [m] above the cutoff's minimum (keeps the nearest pairs exact)
CUTOFF_MARGIN = 0.01
#: default refinement of the intervals that set the certificate (times more points)
REFINE = 8
#: at most this many intervals are refined
REFINE_MAX = 256


@dataclass(frozen=True)
class ClearanceCertificate:
    """Per-interval proven lower bounds on the clearance of a sampled motion.

    ``bounds[k]`` [m] bounds the distance of every checked pair over ``[t_k, t_k+1]`` (-inf
    where the dynamics enclosure failed); ``pair[k]`` indexes ``labels``, the pair setting it;
    ``joint_margin[k]`` [rad] bounds the distance of the actuated joints to their limits (inf
    if the arm has no limits); ``alpha[k]`` [rad/s^2] is the proven bound on the absolute
    angular accelerations.
    """

    bounds: np.ndarray
    pair: np.ndarray
    labels: tuple[str, ...]
    joint_margin: np.ndarray
    alpha: np.ndarray

    @property
    def clearance(self) -> float:
        """The certificate: min over intervals [m] (inf with nothing to check)."""
        return float(self.bounds.min()) if self.bounds.size else math.inf

    @property
    def weakest_interval(self) -> int:
        """Index k of the interval with the smallest bound."""
        return int(np.argmin(self.bounds))

    @property
    def weakest_pair(self) -> str:
        """Name of the pair that sets the certificate ("" with no pairs)."""
        p = int(self.pair[self.weakest_interval]) if self.bounds.size else -1
        return self.labels[p] if p >= 0 else ""


def pair_seminorms(world: SATWorld) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients ``c`` (P, n+1) [m/rad] of the pairs' angle seminorms (G), and a (P,) bool
    mask of the self pairs (which may be measured in a rotating frame)."""
    if isinstance(world, TreeSATWorld):
        return tree_pair_seminorms(world, pair_bodies(world))
    m = world.model
    n1 = m.n_bodies
    lengths = world.lengths
    W = np.asarray(world.dem.W, dtype=float)
    shapes = [np.asarray(b.shape, dtype=float) for b in m.bodies]
    ex = np.array([1.0, 0.0])
    rows, selfmask = [], []
    for a, b in pair_bodies(world):
        c = np.zeros(n1)
        if b < 0:  # body a against an obstacle
            aj = W - lengths * (np.arange(n1) >= a)
            c[:] = np.abs(aj)
            c[a] = np.hypot(*(shapes[a] + aj[a] * ex).T).max()
        else:
            c[a] = np.hypot(*(lengths[a] * ex - shapes[a]).T).max()
            c[a + 1:b] = lengths[a + 1:b]
            c[b] = np.hypot(*shapes[b].T).max()
        rows.append(c)
        selfmask.append(b >= 0)
    return np.array(rows).reshape(-1, n1), np.array(selfmask, dtype=bool)


def _seminorm(delta: np.ndarray, coef: np.ndarray, selfmask: np.ndarray) -> np.ndarray:
    """N_P(delta) of (G) for displacements delta (K, n+1) -> (K, P)."""
    out = np.abs(delta) @ coef.T
    if selfmask.any():
        cs = coef[selfmask]
        best = out[:, selfmask]
        for j in range(delta.shape[1]):
            best = np.minimum(best, np.abs(delta - delta[:, j:j + 1]) @ cs.T)
        out[:, selfmask] = best
    return out


def _tube_factor(coef: np.ndarray, selfmask: np.ndarray) -> np.ndarray:
    """G of (I): sup of N_P(e) over |e_i| <= 1, (P,)."""
    g = coef.sum(axis=1)
    rel = 2.0 * (coef.sum(axis=1, keepdims=True) - coef).min(axis=1)
    return np.where(selfmask, np.minimum(g, rel), g)


def _check_inputs(world: SATWorld, trajectory: np.ndarray, dt: float,
                  taus: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    n1 = world.model.n_bodies
    X = np.asarray(trajectory, dtype=float)
    if X.ndim != 2 or X.shape[1] != 2 * n1 or X.shape[0] < 2:
        raise ValueError(f"trajectory must have shape (K >= 2, {2 * n1}), got {X.shape}")
    if not np.all(np.isfinite(X)):
        raise ValueError("trajectory has a NaN or infinite value")
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be finite and > 0 (got {dt})")
    if taus is None and isinstance(world, TreeSATWorld):  # worst case within the limits
        lim = np.abs(np.asarray(world.model.torque_limits, dtype=float))
        full = np.concatenate([[0.0], lim])
        Q = full.copy()  # |Q_i| <= |tau_i| + sum over the children c of |tau_c|
        for c in range(1, n1):
            Q[world.dem.parent[c]] += full[c]
        return X, np.broadcast_to(Q, (X.shape[0] - 1, n1))
    if taus is None:  # worst case within the torque limits
        lim = np.abs(np.asarray(world.model.torque_limits, dtype=float))
        Q = np.concatenate([[0.0], lim]) + np.concatenate([lim, [0.0]])  # |tau_k| + |tau_k+1|
        return X, np.broadcast_to(Q, (X.shape[0] - 1, n1))
    T = np.asarray(taus, dtype=float)
    if T.ndim == 1:
        T = np.broadcast_to(T, (X.shape[0] - 1, T.shape[0]))
    if T.shape != (X.shape[0] - 1, n1 - 1) or not np.all(np.isfinite(T)):
        raise ValueError(f"taus must be finite, shape ({X.shape[0] - 1}, {n1 - 1}) or "
                         f"({n1 - 1},), got {np.shape(taus)}")
    if isinstance(world, TreeSATWorld):
        return X, np.abs(tree_generalized_forces(world.dem, T))
    return X, np.abs(generalized_forces(T))


def certify_clearance(world: SATWorld, trajectory: np.ndarray, dt: float,
                      taus: np.ndarray | None = None, *, angle_error: float = ANGLE_ERROR,
                      rate_error: float = RATE_ERROR, subdivisions: int = 1,
                      refine: int = REFINE, tight_everywhere: bool = False
                      ) -> ClearanceCertificate:
    """Proven per-interval clearance bounds of a sampled DEM motion (see the module doc).

    ``trajectory`` (K, 2(n+1)): DEM states ``[q, dq]`` every ``dt`` seconds; ``taus``
    (K-1, n) or (n,): the actuated torques [N m] held on each interval (None: any torques
    within the model's limits); ``angle_error`` [rad] / ``rate_error`` [rad/s]: bounds on the
    samples' error in the absolute angles / rates; ``subdivisions``: exact distances at
    ``subdivisions - 1`` extra points of every interval; ``refine``: the intervals bounded
    below the smallest sampled distance (at most ``REFINE_MAX`` of them, the lowest first) are
    bounded again with ``refine`` times as many points (1: off); ``tight_everywhere``: exact
    distances for every pair everywhere (by default pairs that cannot set the certificate get
    a cheaper bounding-box bound: ``clearance`` is the same, only their ``bounds[k]`` are
    looser).
    """
    X, Q_abs = _check_inputs(world, trajectory, dt, taus)
    if subdivisions < 1 or refine < 1 or angle_error < 0 or rate_error < 0:
        raise ValueError("subdivisions and refine must be >= 1, the sample errors >= 0")
    n1 = world.model.n_bodies
    tree = isinstance(world, TreeSATWorld)
    if tree:  # a tree's absolute angles and rates (mount angles included)
        phi = tree_absolute_angles(world.dem, X[:, :n1])
        w = tree_absolute_rates(world.dem, X[:, n1:])
    else:
        phi = np.cumsum(X[:, :n1], axis=1)
        w = np.cumsum(X[:, n1:], axis=1)
    K1 = X.shape[0] - 1
    enclosure = tree_accel_enclosure if tree else accel_enclosure
    alpha, ok = enclosure(world.dem, phi[:-1], w[:-1], Q_abs, dt, angle_error, rate_error)
    if not ok.all():
        logger.warning("certificate: the dynamics enclosure failed on %d of %d intervals",
                       int((~ok).sum()), K1)
    ebar = alpha * dt * dt / 8.0 + angle_error  # (I)
    margin = _joint_margin(world, X[:, :n1], ebar)
    coef, selfmask = pair_seminorms(world)
    labels = pair_labels(world)
    if coef.shape[0] == 0:
        inf = np.where(ok, np.inf, -np.inf)
        return ClearanceCertificate(bounds=inf, pair=np.full(K1, -1), labels=labels,
                                    joint_margin=margin, alpha=alpha)
    dphi = phi[1:] - phi[:-1]
    lip = _seminorm(dphi, coef, selfmask)  # (L) for the whole interval, (K-1, P)
    tube = ebar[:, None] * _tube_factor(coef, selfmask)[None, :]  # (I)
    cutoff = math.inf if tight_everywhere else _cutoff(world, phi, lip, tube)
    ends = _distances(world, phi, cutoff)  # (K, P)
    per_pair = _pair_bounds(world, phi[:-1], dphi, ends[:-1], ends[1:], lip, tube,
                            int(subdivisions), cutoff)
    if refine > 1:
        low = np.flatnonzero(per_pair.min(axis=1) < ends.min())
        low = low[np.argsort(per_pair[low].min(axis=1))][:REFINE_MAX]
        finer = _pair_bounds(world, phi[low], dphi[low], ends[low], ends[low + 1], lip[low],
                             tube[low], int(subdivisions) * int(refine), cutoff)
        per_pair[low] = np.maximum(per_pair[low], finer)
    pair = np.argmin(per_pair, axis=1)
    bounds = np.where(ok, per_pair[np.arange(K1), pair], -np.inf)
    return ClearanceCertificate(bounds=bounds, pair=pair, labels=labels, joint_margin=margin,
                                alpha=alpha)


def _distances(world, phi: np.ndarray, cutoff: float = math.inf) -> np.ndarray:
    """:func:`~.distance.pair_distances` (a chain's or a tree's world)."""
    return pair_distances(world, phi, cutoff)


def _pair_bounds(world: SATWorld, phi0: np.ndarray, dphi: np.ndarray, d0: np.ndarray,
                 d1: np.ndarray, lip: np.ndarray, tube: np.ndarray, M: int,
                 cutoff: float) -> np.ndarray:
    """Per-pair bounds (I, P) of intervals from ``phi0`` to ``phi0 + dphi`` (I, n+1), their
    end distances ``d0``, ``d1`` (I, P) known, split into ``M`` parts: (L) and (I)."""
    I, n1 = phi0.shape
    P = d0.shape[1]
    frac = np.arange(1, M) / M
    inner = (phi0[:, None, :] + frac[None, :, None] * dphi[:, None, :]).reshape(-1, n1)
    mid = _distances(world, inner, cutoff).reshape(I, M - 1, P)
    D = np.concatenate([d0[:, None], mid, d1[:, None]], axis=1)  # (I, M + 1, P)
    left, right = D[:, :-1], D[:, 1:]
    sub = np.minimum(np.minimum(left, right), 0.5 * (left + right - lip[:, None, :] / M))
    return sub.min(axis=1) - tube - ROUNDOFF


def _cutoff(world: SATWorld, phi: np.ndarray, lip: np.ndarray, tube: np.ndarray) -> float:
    """Distance above which a pair's bounding-box gap may replace its exact distance without
    changing the certificate.  Every ``COARSE_STRIDE``-th sample's exact distances bound the
    certificate from above (``c``); a pair-interval whose end distances exceed
    ``max(c, 0) + max lip + max tube`` (boxes apart: the polygons are disjoint, the gap is
    below their distance) is bounded above ``c`` by (L) and (I), so cannot set the minimum."""
    c = max(float(_distances(world, phi[::COARSE_STRIDE]).min()), 0.0)
    finite = tube[np.isfinite(tube)]
    return c + float(lip.max()) + (float(finite.max()) if finite.size else 0.0) + CUTOFF_MARGIN


def _joint_margin(world: SATWorld, q: np.ndarray, ebar: np.ndarray) -> np.ndarray:
    if q.shape[1] < 2:
        return np.full(len(ebar), np.inf)
    lo, hi = world.joint_bounds
    margin = np.minimum(q[:, 1:] - lo, hi - q[:, 1:]).min(axis=1)
    return np.minimum(margin[:-1], margin[1:]) - 2.0 * ebar


def interval_clearance_bounds(world: SATWorld, trajectory: np.ndarray, dt: float,
                              taus: np.ndarray | None = None, **kwargs) -> np.ndarray:
    """Per-interval proven clearance bounds [m], shape (K-1,) (see :func:`certify_clearance`)."""
    return certify_clearance(world, trajectory, dt, taus, **kwargs).bounds


def certified_clearance(world: SATWorld, trajectory: np.ndarray, dt: float,
                        taus: np.ndarray | None = None, **kwargs) -> float:
    """A proven lower bound [m] on the clearance (obstacles and self pairs) over the whole
    continuous motion sampled by ``trajectory``; <= 0 when it cannot prove clearance."""
    return certify_clearance(world, trajectory, dt, taus, **kwargs).clearance
