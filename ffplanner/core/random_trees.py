"""Random trees of bodies (two arms on one base, or branching anywhere), for tests.

:func:`random_tree_dict` draws a UARM-E-like base and ``n`` links, each hung from a body
listed before it (the base or a link, at random), mounted at a random point of its parent
(a link: along it, a little off its axis; the base: on its boundary) at a random mount
angle; masses, inertias, lengths and CoMs as :func:`ffplanner.core.chains.random_chain_dict`
draws them.  The mapping is a model file's (``parent`` by name, ``mount: {at, angle}``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplanner.model.arm import ArmModel, model_from_dict

__all__ = ["random_tree_dict", "random_tree", "random_two_arm_dict"]


def _link(name: str, rng: np.random.Generator, length: float) -> dict[str, Any]:
    mass = 5.0 * length * rng.uniform(0.7, 1.3) + 0.05
    com = rng.uniform(0.4, 0.6)
    lim = rng.uniform(2.0, 2.8)
    return {"name": name, "mass": float(mass),
            "inertia": float(rng.uniform(0.1, 0.3) * mass * length**2),
            "L": float(com * length), "R": float((1 - com) * length),
            "shape": {"width": float(rng.uniform(0.03, 0.05))},
            "joint_limits": [-float(lim), float(lim)], "torque_limit": 0.1}


def random_tree_dict(n: int, rng: np.random.Generator) -> dict[str, Any]:
    """The model-file mapping of a random tree with ``n`` links (see the module)."""
    if n < 1:
        raise ValueError(f"a tree needs at least one link (got n = {n})")
    side = rng.uniform(0.2, 0.3)
    bodies: list[dict[str, Any]] = [{
        "name": "base", "mass": float(rng.uniform(3.0, 6.0)),
        "inertia": float(rng.uniform(0.02, 0.06)), "L": 0.0, "R": 0.5 * side,
        "shape": {"box": [side, side]}}]
    for i in range(n):
        link = _link(f"l{i + 1}", rng, rng.uniform(0.1, 0.25))
        p = int(rng.integers(0, i + 1))
        link["parent"] = bodies[p]["name"]
        if p == 0:
            a = rng.uniform(-np.pi, np.pi)
            at = [0.5 * side * np.cos(a), 0.5 * side * np.sin(a)]
        else:
            par = bodies[p]
            at = [rng.uniform(0.3, 1.0) * (par["L"] + par["R"]), rng.uniform(-0.02, 0.02)]
        link["mount"] = {"at": [float(v) for v in at], "angle": float(rng.uniform(-np.pi, np.pi))}
        bodies.append(link)
    return {"name": f"random-tree-{n}", "bodies": bodies}


def random_two_arm_dict(n_a: int, n_b: int, rng: np.random.Generator) -> dict[str, Any]:
    """Two chains (``n_a`` and ``n_b`` links) on one base at random mounts and angles."""
    d = random_tree_dict(1, rng)
    bodies = d["bodies"][:1]
    side = bodies[0]["shape"]["box"][0]
    for arm, n in (("a", n_a), ("b", n_b)):
        for i in range(n):
            link = _link(f"{arm}{i + 2}", rng, rng.uniform(0.1, 0.25))
            if i == 0:
                a = rng.uniform(-np.pi, np.pi)
                link["parent"] = "base"
                link["mount"] = {"at": [float(0.5 * side * np.cos(a)),
                                        float(0.5 * side * np.sin(a))],
                                 "angle": float(a + rng.uniform(-0.5, 0.5))}
            bodies.append(link)
    return {"name": f"random-two-arm-{n_a}-{n_b}", "bodies": bodies}


def random_tree(n: int, rng: np.random.Generator) -> ArmModel:
    """A random tree model with ``n`` links (validated as a model file)."""
    return model_from_dict(random_tree_dict(n, rng), source=f"<random tree, n = {n}>")
