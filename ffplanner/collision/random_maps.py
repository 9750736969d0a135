"""Seeded random obstacle maps around the arm, for tests, benchmarks and stress scenarios."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["cluttered_map"]


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def cluttered_map(seed: int = 2024, n: int = 18, radii: tuple[float, float] = (0.28, 0.60)
                  ) -> list[np.ndarray]:
    """``n`` seeded convex counter-clockwise obstacles [m, inertial frame] with centres
    ``radii`` from the CoM: every other one a rotated box (0.02..0.07 m sides), the rest
    random convex 3..7-gons (0.012..0.04 m semi-axes)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        r, a = rng.uniform(*radii), rng.uniform(-math.pi, math.pi)
        c = r * np.array([math.cos(a), math.sin(a)])
        if i % 2 == 0:
            sx, sy = rng.uniform(0.02, 0.07, 2) / 2
            p = np.array([[-sx, -sy], [sx, -sy], [sx, sy], [-sx, sy]])
        else:
            k = int(rng.integers(3, 8))
            ang = np.cumsum(rng.uniform(0.5, 1.0, k))
            ang *= 2 * math.pi / ang[-1]
            rad = rng.uniform(0.012, 0.04, 2)
            p = np.stack([rad[0] * np.cos(ang), rad[1] * np.sin(ang)], axis=1)
        out.append(p @ _rot(rng.uniform(0, math.pi)).T + c)
    return out
