"""The DEM of a tree of bodies (two arms on one base, or any tree rooted at the base).

A tree model (:attr:`ffplanner.model.arm.ArmModel.is_tree`) has, per link k, a parent p(k)
listed earlier, a mount ``u_k`` (the joint's place in the parent's body frame [m]; the base
frame is at its CoM) and a mount angle ``a_k`` [rad].  Absolute angles:
``phi_0 = theta_1`` (the base attitude), ``phi_k = phi_p(k) + a_k + q_k``.

**Barycentric vectors.**  With no external force the system CoM is fixed (the inertial
origin).  For body j let ``l_j = (L_j, 0)`` (its CoM in its frame; 0 for the base),
``M_sub(j)`` the mass of j and everything hanging from it, and

    c_j = (m_j l_j + sum_{children ch of j} M_sub(ch) u_ch) / M_t        (body j frame).

Then the origin of every body k (base: its CoM; a link: its joint) is a sum of one
body-fixed vector per body, rotated by that body's absolute angle:

    o_k = sum_j Rot(phi_j) O[k, j],   O[k, j] = u_{j -> k} - c_j   (j a strict ancestor of k)
                                      O[k, j] = -c_j              (otherwise),

``u_{j -> k}`` the mount, in j's frame, of the child of j on the path to k.  CoM k is
``o_k + Rot(phi_k) l_k``, the end-effector of leaf k ``o_k + Rot(phi_k) (L_k + R_k, 0)``.
``b_ij = O[j, i]`` are Wittenburg's barycentric vectors of body i.

**Kinetic energy.**  From these, ``T = 1/2 w^T H(phi) w`` in the absolute rates ``w``:

    H_ii = I_i + sum_k m_k |C[k, i]|^2     (constant; C[k, i] = O[k, i] + [k = i] l_i)
    H_ij = -M_t (Rot(phi_i) b_ij) . (Rot(phi_j) b_ji)                 (i != j)

and Lagrange's equations in the absolute angles are ``H dw + h = Q`` with
``h_i = M_t sum_j (Rot_i b_ij x Rot_j b_ji) w_j^2`` (x: the planar cross product).  With
``w = A dq`` (``A[i, k] = 1`` when joint k is on the path from the base to body i, the
base's "joint" theta_1 included), the joint-space dynamics is
``(A^T H A) ddq + A^T h = tau`` with ``tau_1 = 0`` (passive).

**The DEM per arm.**  An arm is the path base -> leaf.  For a chain this is eq. (1) of the
paper: link j's vector to the next joint is ``W_j = l_j + ... - c_j`` along x, the DEM's
``l_c`` and ``m'`` follow with ``sum_{k<j} m_k`` read as ``M_t - M_sub(j)`` (the mass not
hanging from j) and ``sum_{k<=j} m_k`` as ``M_t - M_sub(j) + m_j``.  For a tree the
virtual base link at the CoM carries one such DEM chain per arm, starting at the **virtual
base vector** ``b_0,arm = u_arm - c_0`` (base frame); every coupling of the base and the
arm's links is that chain's.  What a fixed-base mechanism cannot have is the coupling of
two arms: ``H_ij = -M_t (Rot_i c_i) . (Rot_j c_j)`` for i, j on different arms (moving one
arm shifts the base, hence the other arm), and the passive link's inertia is
``I'_0 = H_00 - sum_arms |b_0,arm|^2 sum_{k in arm} m'_k``.  docs/two-arms.md writes this
out.  The per-arm ``l_c`` and ``m'`` are given for links with one child (arms that branch
only at the base); the dynamics above holds for any tree.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ffplanner.model.arm import ArmModel

__all__ = ["TreeDEM", "ArmDEM", "compute_tree_dem", "format_tree_dem_table"]


@dataclass(frozen=True)
class ArmDEM:
    """The DEM chain of one arm (base -> leaf), 0-based over the arm's links."""

    leaf: str
    bodies: tuple[int, ...]  # body indices of the arm's links, base excluded
    base_vector: np.ndarray  # (2,) virtual base vector b_0,arm [m], base frame
    W: np.ndarray  # (n_arm, 2) each link's vector to the next joint / tip [m], link frame
    lc: np.ndarray  # (n_arm,) DEM CoM distance [m] (NaN for a link with several children)
    mass: np.ndarray  # (n_arm,) m' [kg] (NaN for a link with several children)


@dataclass(frozen=True)
class TreeDEM:
    """The tree's barycentric description (module docstring): everything the tree kernels
    need, as float64 / int64 arrays over the bodies in file order (0 = the base)."""

    names: tuple[str, ...]
    parent: np.ndarray  # (nb,) int64, -1 for the base
    mount_angle: np.ndarray  # (nb,) rad
    mass: np.ndarray  # (nb,) kg (the SM's masses)
    inertia: np.ndarray  # (nb,) kg m^2 (the SM's inertias about the CoMs)
    total_mass: float  # kg
    c: np.ndarray  # (nb, 2) c_j, body frame [m]
    O: np.ndarray  # (nb, nb, 2): origin k = sum_j Rot(phi_j) O[k, j] [m]
    C: np.ndarray  # (nb, nb, 2): CoM k = sum_j Rot(phi_j) C[k, j] [m]
    leaves: tuple[int, ...]  # body index of each end-effector's leaf
    E: np.ndarray  # (n_leaves, nb, 2): end-effector of leaf = sum_j Rot(phi_j) E[e, j]
    lengths: np.ndarray  # (nb,) L + R of each link (R_1 for the base) [m]
    anc: np.ndarray  # (nb, nb) float: 1 where joint k (column) moves body i (row)
    K: np.ndarray  # (nb,) H_ii [kg m^2]
    arms: tuple[ArmDEM, ...]
    base_inertia: float  # I'_0 of the virtual base link [kg m^2]
    #: the lead end-effector (an index into ``leaves``): the one that the chain-shaped
    #: API (``kinematics.end_effector``, the planner's end-effector point) reports
    lead: int = 0

    def with_lead(self, leaf: int) -> TreeDEM:
        """This DEM with end-effector ``leaf`` (an index into ``leaves``) as the lead."""
        return replace(self, lead=int(leaf))

    @property
    def W(self) -> None:  # pragma: no cover - a guard
        raise AttributeError("a tree's DEM has no chain vector W: use ffplanner.core.treekin")

    @property
    def n_joints(self) -> int:
        """Joints, the passive one included (n + 1)."""
        return len(self.names)

    @property
    def reach(self) -> float:
        """An upper bound of any end-effector's distance from the CoM [m]."""
        return float(np.hypot(self.E[..., 0], self.E[..., 1]).sum(axis=1).max())


def _ancestors(parent: np.ndarray) -> np.ndarray:
    """anc[i, k] = 1.0 when body k is body i or one of its ancestors."""
    nb = len(parent)
    anc = np.zeros((nb, nb))
    for i in range(nb):
        k = i
        while k >= 0:
            anc[i, k] = 1.0
            k = int(parent[k])
    return anc


def _arm_dem(k_leaf: int, parent, anc, O, E_leaf, sub, model: ArmModel, Mt: float) -> ArmDEM:
    path = [k for k in range(1, len(parent)) if anc[k_leaf, k]]
    W = np.array([O[path[i + 1], k] if i + 1 < len(path) else E_leaf[k]
                  for i, k in enumerate(path)])
    n_children = np.bincount(parent[1:], minlength=len(parent))
    lc = np.full(len(path), np.nan)
    mp = np.full(len(path), np.nan)
    for i, k in enumerate(path):
        if n_children[k] <= 1:
            outside = Mt - sub[k]  # "sum_{k<j} m_k" of the chain
            lc[i] = model.bodies[k].L * outside / Mt
            mp[i] = Mt**2 * model.bodies[k].mass / (outside * (outside + model.bodies[k].mass))
    return ArmDEM(leaf=model.bodies[k_leaf].name, bodies=tuple(path),
                  base_vector=O[path[0], 0].copy(), W=W, lc=lc, mass=mp)


def compute_tree_dem(model: ArmModel) -> TreeDEM:
    """The barycentric vectors, the kinetic-energy constants and the per-arm DEM chains
    of a tree model (any :class:`ArmModel`; for a chain they give eq. (1) of the paper)."""
    parent = model.parents
    nb = model.n_bodies
    m = model.masses
    Mt = float(m.sum())
    u = model.mounts
    ell = np.zeros((nb, 2))
    ell[1:, 0] = model.L[1:]
    sub = m.copy()
    for k in range(nb - 1, 0, -1):
        sub[parent[k]] += sub[k]
    c = m[:, None] * ell
    for k in range(1, nb):
        c[parent[k]] += sub[k] * u[k]
    c /= Mt
    anc = _ancestors(parent)
    O = np.empty((nb, nb, 2))
    for k in range(nb):
        for j in range(nb):
            O[k, j] = -c[j]
            if j != k and anc[k, j]:
                child = next(ch for ch in range(j + 1, nb) if parent[ch] == j and anc[k, ch])
                O[k, j] += u[child]
    C = O.copy()
    for k in range(nb):
        C[k, k] += ell[k]
    lengths = np.concatenate(([model.R[0]], (model.L + model.R)[1:]))
    leaves = model.leaves
    E = np.empty((len(leaves), nb, 2))
    for e, k in enumerate(leaves):
        E[e] = O[k]
        E[e, k, 0] += lengths[k]
    K = model.inertias + np.einsum("k,kjd,kjd->j", m, C, C)
    arms = tuple(_arm_dem(k, parent, anc, O, E[e], sub, model, Mt) for e, k in enumerate(leaves))
    base_inertia = float(K[0] - sum(float(a.base_vector @ a.base_vector) * float(np.nansum(a.mass))
                                    for a in arms))
    return TreeDEM(names=tuple(b.name for b in model.bodies), parent=parent,
                   mount_angle=model.mount_angles, mass=m, inertia=model.inertias,
                   total_mass=Mt, c=c, O=O, C=C, leaves=leaves, E=E,
                   lengths=lengths.astype(np.float64), anc=anc, K=K, arms=arms,
                   base_inertia=base_inertia)


def format_tree_dem_table(dem: TreeDEM, decimals: int = 4) -> str:
    """The tree's DEM, per arm: the virtual base vector, then each link's W (x, y in the
    link frame), l_c and m' (``-`` for a link with several children)."""
    f = f"{{:>10.{decimals}f}}"

    def num(x: float) -> str:
        return f.format(x) if np.isfinite(x) else f"{'-':>10}"

    mcol = "m'_i (kg)"
    head = (f"{'body':<10}{mcol:>10}{'I_i (kgm2)':>12}{'W_x (m)':>10}{'W_y (m)':>10}"
            f"{'l_ci (m)':>10}")
    rows = [f"virtual base link at the system CoM: I'_0 = {dem.base_inertia:.{decimals}f} "
            f"kg m^2 (the base's {dem.inertia[0]:.{decimals}f})"]
    for arm in dem.arms:
        rows += ["", f"arm to end-effector {arm.leaf!r}", head, "-" * len(head)]
        bx, by = arm.base_vector
        rows.append(f"{dem.names[0]:<10}{'':>10}{'':>12}" + f.format(bx) + f.format(by)
                    + f"{'':>10}   (virtual base vector)")
        for i, k in enumerate(arm.bodies):
            rows.append(f"{dem.names[k]:<10}" + num(arm.mass[i]) + "  " + f.format(dem.inertia[k])
                        + f.format(arm.W[i, 0]) + f.format(arm.W[i, 1]) + num(arm.lc[i]))
    return "\n".join(rows)
