"""The Dynamically Equivalent Manipulator (DEM), eq. (1) of the paper, for any number of links.

The DEM is a fixed-base planar arm rooted at the system CoM (the inertial origin) whose
first joint is passive (tau_1 = 0, its angle is the base attitude) and whose other joints
are the SM's joints.  Link i of the DEM has length ``W[i]`` (joint i -> joint i+1), its
CoM at ``lc[i]`` from joint i on that line, mass ``mass[i]`` and inertia ``inertia[i]``.

Note on rounding: for UARM-E, eq. (1) gives W_3 = 0.20048 m and l_c3 = 0.08848 m; the
paper's Table 3 prints 0.201 and 0.089 (rounded up).  We keep the formula exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ffplanner.model.loading import ArmModel
from ffplanner.model.treedem import TreeDEM, compute_tree_dem

__all__ = ["DEMParameters", "compute_dem", "format_dem_table"]


@dataclass(frozen=True)
class DEMParameters:
    """DEM link parameters, 0-based arrays of length n + 1 (index 0 = the passive link)."""

    W: np.ndarray  # m, link lengths
    lc: np.ndarray  # m, joint i -> CoM i
    mass: np.ndarray  # kg, m'_i (mass[0] is arbitrary > 0; we use the base mass)
    inertia: np.ndarray  # kg m^2, I'_i = I_i
    names: tuple[str, ...]
    total_mass: float  # kg, M_t of the SM

    @property
    def n_joints(self) -> int:
        """DEM joints, passive one included (n + 1)."""
        return len(self.W)

    @property
    def reach(self) -> float:
        """Largest distance of the end-effector from the CoM [m]."""
        return float(self.W.sum())


def compute_dem(model: ArmModel, first_mass: float | None = None) -> DEMParameters | TreeDEM:
    """Eq. (1): the DEM of ``model``.

    ``first_mass`` is m'_1, which does not affect the dynamics (the first link's CoM is
    on the fixed joint); it defaults to the base mass, as the paper's Table 3 shows.
    A tree (:attr:`ArmModel.is_tree`) gets its :class:`~ffplanner.model.treedem.TreeDEM`.
    """
    if model.is_tree:
        return compute_tree_dem(model)
    m = model.masses
    Mt = float(m.sum())
    L = model.L
    R = model.R
    below = np.concatenate(([0.0], np.cumsum(m)[:-1]))  # sum_{k<i} m_k
    upto = np.cumsum(m)  # sum_{k<=i} m_k
    W = (L * below + R * upto) / Mt
    lc = L * below / Mt
    mp = np.empty_like(m)
    mp[0] = m[0] if first_mass is None else float(first_mass)
    mp[1:] = Mt**2 * m[1:] / (below[1:] * upto[1:])
    if mp[0] <= 0:
        raise ValueError("m'_1 must be > 0")
    return DEMParameters(W=W, lc=lc, mass=mp, inertia=model.inertias.copy(),
                         names=tuple(b.name for b in model.bodies), total_mass=Mt)


def format_dem_table(dem: DEMParameters, decimals: int = 4) -> str:
    """The DEM table as the paper's Table 3 (m'_i, I'_i, W_i, l_ci)."""
    f = f"{{:>10.{decimals}f}}"
    head = f"{'body':<10}{'m_i (kg)':>10}{'I_i (kgm2)':>12}{'W_i (m)':>10}{'l_ci (m)':>10}"
    rows = [head, "-" * len(head)]
    for i, name in enumerate(dem.names):
        rows.append(
            f"{name:<10}" + f.format(dem.mass[i]) + "  " + f.format(dem.inertia[i])
            + f.format(dem.W[i]) + f.format(dem.lc[i])
        )
    return "\n".join(rows)
