"""Obstacles of a random task: boxes clear of the witness, blocking the straight path.

The *straight path* is the naive motion: the actuated joints linearly from their start to
their final angles, the base reacting with zero angular momentum
(:func:`ffplanner.core.momentum.attitude_along`).  A box blocks it when some configuration of
that path collides with the box (touching counts, as everywhere in the project).

Placement, for each box in turn: points inside the links of the straight path (its middle
part) are candidates; each one's distance ``d`` to everything the witness sweeps (every
body, at every replay step) is computed, and a box centred on a point with
``d >= margin + slack + its half-diagonal`` lies inside a disc that keeps ``margin`` from
the witness -- while it contains a point the straight path passes through.  Each box is
then checked exactly (SAT against the witness with the box grown by ``margin``, and
against the straight path).  When no candidate is left, the box is a *distractor* placed
the same way around a random point of the workspace annulus.
All lengths in metres, inertial frame (origin = system CoM); angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ffplanner.collision.tree_world import make_sat_world
from ffplanner.collision.world import inflate_polygon, polygon_distance
from ffplanner.model.dem import DEMParameters
from ffplanner.core.kinematics import sm_body_polygons
from ffplanner.model.loading import ArmModel
from ffplanner.core.momentum import attitude_along
from ffplanner.problem.scenario import box_polygon

__all__ = ["ObstacleOptions", "Box", "straight_path", "body_sweep", "sweep_distance",
           "blocks", "min_room", "Site", "survey", "place_obstacles"]


@dataclass(frozen=True)
class ObstacleOptions:
    """How obstacles are placed (metres, radians)."""

    margin: float = 0.02  # m: every box keeps at least this from every body of the witness
    slack: float = 0.003  # m: extra room for rounding and the motion between replay steps
    min_side: float = 0.02  # m
    max_half_diagonal: float = 0.06  # m (boxes up to about 0.085 x 0.085)
    gap: float = 0.01  # m between boxes
    sigma_range: tuple[float, float] = (0.1, 0.9)  # part of the straight path to block
    sigma_samples: int = 41
    points_per_link: int = 6  # candidate points per link and straight-path sample
    reach: float = 0.03  # m: candidate centres lie in the links grown by this much
    distractor_points: int = 400
    sweep_stride: int = 2  # replay steps between the witness samples of the distance
    straight_samples: int = 1001  # samples of the straight path for the blocking check
    decimals: int = 4  # rounding of centres, sizes and angles in the task file


@dataclass(frozen=True)
class Box:
    """A box obstacle as written in a scenario file."""

    center: tuple[float, float]  # m
    size: tuple[float, float]  # m
    angle: float  # rad

    @property
    def polygon(self) -> np.ndarray:
        return box_polygon(np.array(self.center), np.array(self.size), self.angle)

    def to_spec(self) -> dict:
        return {"box": {"center": list(self.center), "size": list(self.size),
                        "angle": self.angle}}


def straight_path(dem: DEMParameters, q0: np.ndarray, end_a: np.ndarray, samples: int
                  ) -> np.ndarray:
    """Configurations (samples, n+1) [rad] of the straight joint-space path from ``q0``
    (base attitude first) to the actuated angles ``end_a``, the base reacting."""
    sigma = np.linspace(0.0, 1.0, samples)[:, None]
    qa = q0[1:] + sigma * (np.asarray(end_a) - q0[1:])
    return np.concatenate([attitude_along(dem, q0[0], qa)[:, None], qa], axis=1)


def body_sweep(model: ArmModel, dem: DEMParameters, Q: np.ndarray) -> list[np.ndarray]:
    """Every body's polygon at every configuration of ``Q`` (K, n+1): one (K, V_i, 2)
    array per body [m, inertial frame]."""
    return sm_body_polygons(model, dem, np.asarray(Q, dtype=float))


@numba.njit(cache=True, nogil=True)
def _sweep_distance_kernel(points, polys, out):  # pragma: no cover - compiled
    """out[p] = min(out[p], distance from points[p] to the union of polys (K, V, 2)).

    A polygon is skipped when its bounding circle is already farther than the best so far.
    """
    K, V, _ = polys.shape
    cx = np.empty(K)
    cy = np.empty(K)
    rad = np.empty(K)
    for k in range(K):
        x = 0.0
        y = 0.0
        for v in range(V):
            x += polys[k, v, 0]
            y += polys[k, v, 1]
        x /= V
        y /= V
        r = 0.0
        for v in range(V):
            r = max(r, math.hypot(polys[k, v, 0] - x, polys[k, v, 1] - y))
        cx[k] = x
        cy[k] = y
        rad[k] = r
    for p in range(points.shape[0]):
        px = points[p, 0]
        py = points[p, 1]
        best = out[p]
        for k in range(K):
            if best == 0.0:
                break
            if math.hypot(px - cx[k], py - cy[k]) - rad[k] >= best:
                continue
            inside = True
            dmin = np.inf
            for v in range(V):
                ax = polys[k, v, 0]
                ay = polys[k, v, 1]
                w = v + 1 if v + 1 < V else 0
                ex = polys[k, w, 0] - ax
                ey = polys[k, w, 1] - ay
                qx = px - ax
                qy = py - ay
                if ex * qy - ey * qx < 0.0:
                    inside = False
                t = (qx * ex + qy * ey) / (ex * ex + ey * ey)
                t = min(1.0, max(0.0, t))
                dmin = min(dmin, math.hypot(qx - t * ex, qy - t * ey))
            best = 0.0 if inside else min(best, dmin)
        out[p] = best


def sweep_distance(points: np.ndarray, sweep: list[np.ndarray]) -> np.ndarray:
    """Distance [m] from each point (P, 2) to the union of the convex CCW polygons of
    ``sweep`` (one (K, V, 2) array per body; 0 for points inside one)."""
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    out = np.full(len(pts), np.inf)
    for polys in sweep:
        _sweep_distance_kernel(pts, np.ascontiguousarray(polys, dtype=np.float64), out)
    return out


def blocks(model: ArmModel, dem: DEMParameters, polygons: list[np.ndarray], Q: np.ndarray
           ) -> bool:
    """True when some configuration of ``Q`` collides with one of ``polygons``."""
    if not polygons:
        return False
    hit = ~make_sat_world(model, dem, polygons).valid(Q) & make_sat_world(model, dem, []).valid(Q)
    return bool(np.any(hit))


def _points_in_links(rng: np.random.Generator, model: ArmModel, dem: DEMParameters,
                     Q: np.ndarray, per_link: int, reach: float) -> np.ndarray:
    """Random points inside the links (not the base) grown by ``reach`` [m], at each
    configuration of ``Q``."""
    pts = []
    for body in body_sweep(model, dem, Q)[1:]:
        polys = np.array([inflate_polygon(p, reach) for p in body])
        K, V, _ = polys.shape
        w = rng.dirichlet(np.ones(V), size=(K, per_link))  # convex weights of the corners
        pts.append(np.einsum("kpv,kvj->kpj", w, polys).reshape(-1, 2))
    return np.concatenate(pts)


def _annulus_points(rng: np.random.Generator, dem: DEMParameters, count: int) -> np.ndarray:
    r = rng.uniform(0.5 * dem.reach, dem.reach + 0.05, count)
    a = rng.uniform(-math.pi, math.pi, count)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)


def _fit_box(rng: np.random.Generator, center: np.ndarray, room: float,
             opts: ObstacleOptions) -> Box | None:
    """A random box centred at ``center`` inside the disc of radius ``room`` [m]."""
    h_max = min(room, opts.max_half_diagonal)
    h_min = opts.min_side / math.sqrt(2)
    if h_max < h_min:
        return None
    h = rng.uniform(max(h_min, 0.8 * h_max), h_max)
    ratio = min(math.sqrt(0.5), opts.min_side / (2 * h))
    alpha = rng.uniform(math.asin(ratio), math.acos(ratio))
    d = opts.decimals
    unit = 10.0**-d
    size = tuple(max(unit, math.floor(v / unit) * unit)
                 for v in (2 * h * math.cos(alpha), 2 * h * math.sin(alpha)))
    return Box(center=(round(float(center[0]), d), round(float(center[1]), d)),
               size=(round(size[0], d), round(size[1], d)),
               angle=round(float(rng.uniform(0.0, math.pi)), d))


def _try_place(rng: np.random.Generator, model: ArmModel, dem: DEMParameters,
               points: np.ndarray, dist: np.ndarray, placed: list[Box],
               witness_Q: np.ndarray, opts: ObstacleOptions, block_Q: np.ndarray | None = None,
               tries: int = 40) -> Box | None:
    """A box around one of ``points`` clear of the witness (exact check) and of ``placed``
    and, with ``block_Q``, colliding with some configuration of it."""
    room = dist - opts.margin - opts.slack
    ok = np.flatnonzero(dist >= min_room(opts))
    for i in rng.permutation(ok)[:tries]:
        box = _fit_box(rng, points[i], float(room[i]), opts)
        if box is None:
            continue
        poly = box.polygon
        if any(polygon_distance(poly, b.polygon) < opts.gap for b in placed):
            continue
        if block_Q is not None and not blocks(model, dem, [poly], block_Q):
            continue
        grown = make_sat_world(model, dem, [inflate_polygon(poly, opts.margin)])
        if np.all(grown.valid(witness_Q)):
            return box
    return None


def min_room(opts: ObstacleOptions) -> float:
    """The distance [m] to the witness a candidate point needs for the smallest box."""
    return opts.margin + opts.slack + opts.min_side / math.sqrt(2)


@dataclass
class Site:
    """What placement needs to know about one witness and its straight path."""

    witness_Q: np.ndarray  # (K, n+1) configurations of the witness replay, every step
    sweep: list[np.ndarray]  # every body's polygon along the witness (every sweep_stride)
    straight_Q: np.ndarray  # (straight_samples, n+1) the straight path
    candidates: np.ndarray  # (P, 2) m: points inside the links along the straight path
    distances: np.ndarray  # (P,) m: from each candidate to the witness sweep

    @property
    def room(self) -> float:
        """The largest candidate distance [m]: a blocking box fits if >= :func:`min_room`."""
        return float(self.distances.max())


def survey(rng: np.random.Generator, model: ArmModel, dem: DEMParameters,
           witness_Q: np.ndarray, end_a: np.ndarray, opts: ObstacleOptions | None = None
           ) -> Site:
    """The witness sweep, the straight path from ``witness_Q[0]`` to the actuated angles
    ``end_a`` and random candidate points inside its links (the ``sigma_range`` part)."""
    opts = opts or ObstacleOptions()
    sweep = body_sweep(model, dem, witness_Q[::opts.sweep_stride])
    Qs = straight_path(dem, witness_Q[0], end_a, opts.straight_samples)
    lo, hi = opts.sigma_range
    rows = np.unique(np.round(np.linspace(lo, hi, opts.sigma_samples) * (len(Qs) - 1)))
    cand = _points_in_links(rng, model, dem, Qs[rows.astype(int)], opts.points_per_link,
                            opts.reach)
    return Site(witness_Q=witness_Q, sweep=sweep, straight_Q=Qs, candidates=cand,
                distances=sweep_distance(cand, sweep))


def place_obstacles(rng: np.random.Generator, model: ArmModel, dem: DEMParameters,
                    site: Site, count: int, opts: ObstacleOptions | None = None
                    ) -> tuple[list[Box], list[bool]]:
    """``count`` boxes clear of the witness of ``site`` by ``margin``, each blocking the
    straight path where possible.

    Returns the boxes (fewer than ``count`` when no room is left) and, for each, whether it
    blocks the straight path.
    """
    opts = opts or ObstacleOptions()
    boxes: list[Box] = []
    blocking: list[bool] = []
    for _ in range(count):
        box = _try_place(rng, model, dem, site.candidates, site.distances, boxes,
                         site.witness_Q, opts, block_Q=site.straight_Q)
        if box is None:  # nothing left to block: a distractor
            pts = _annulus_points(rng, dem, opts.distractor_points)
            box = _try_place(rng, model, dem, pts, sweep_distance(pts, site.sweep), boxes,
                             site.witness_Q, opts)
        if box is None:
            break
        boxes.append(box)
        blocking.append(blocks(model, dem, [box.polygon], site.straight_Q))
    return boxes, blocking
