"""One arm of a tree locked in place: the same robot with that arm welded to the base.

:func:`lock_arm` turns a tree whose arms branch at the base into the model of the same
robot with one arm rigid at given joint angles: the base and that arm's links become one
body (their mass, their CoM, their inertia about it by the parallel-axis theorem, its frame
at that CoM with the base's axes), the other arms keep their links, mounted where they
were relative to the new CoM.  The dynamics are those of the two-arm robot whose locked
joints are held still by the motors (no other change), so plans on it answer "what if
the second arm did not move".  Its collision shape is the base's (the locked arm's links
are not collision bodies of the locked model: use it without obstacles near them).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplanner.core.treekin import tree_body_frames, tree_coms
from ffplanner.model.arm import ArmModel, model_from_dict
from ffplanner.model.treedem import compute_tree_dem

__all__ = ["lock_arm"]


def lock_arm(model: ArmModel, leaf: str, q: np.ndarray) -> tuple[ArmModel, np.ndarray]:
    """The model with the arm of ``leaf`` (a path of links from the base) rigid at the
    relative angles of ``q`` (n+1,) [rad], and the start ``q`` of the locked model (the
    locked arm's angles dropped).  Raises ValueError when that arm does not branch at the
    base."""
    q = np.asarray(q, dtype=float)
    dem = compute_tree_dem(model)
    k = model.leaf_names.index(leaf)
    arm = [int(j) for j in np.flatnonzero(dem.anc[dem.leaves[k]]) if j > 0]
    for j in range(1, model.n_bodies):
        if j not in arm and any(dem.anc[j, a] for a in arm):
            raise ValueError(f"another body hangs from the arm of {leaf!r}")
    q0 = q.copy()
    q0[0] = 0.0  # in the base frame
    coms = tree_coms(dem, q0)
    org, phi = tree_body_frames(dem, q0)
    group = [0, *arm]
    m = model.masses[group]
    rc = (m[:, None] * coms[group]).sum(axis=0) / m.sum()
    inertia = sum(model.bodies[j].inertia + model.bodies[j].mass * float(
        (coms[j] - rc) @ (coms[j] - rc)) for j in group)
    base = model.bodies[0]
    shift = rc - org[0]  # the new frame's origin in the old base frame (axes the same)
    bodies: list[dict[str, Any]] = [{
        "name": base.name, "mass": float(m.sum()), "inertia": float(inertia), "L": 0.0,
        "R": float(base.R), "shape": {"polygon": (base.shape - shift).tolist()}}]
    keep = [j for j in range(1, model.n_bodies) if j not in arm]
    for j in keep:
        d = model.to_dict()["bodies"][j]
        p = int(model.parents[j])
        d["parent"] = model.bodies[p].name
        at = model.mounts[j] - (shift if p == 0 else 0.0)
        d["mount"] = {"at": [float(v) for v in at], "angle": float(model.mount_angles[j])}
        bodies.append(d)
    locked = model_from_dict({"name": f"{model.name}-{leaf}-locked", "bodies": bodies},
                             source=f"<{model.name} with the arm of {leaf} locked>")
    return locked, np.concatenate([[q[0]], q[keep]])
