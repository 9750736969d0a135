"""Random free-floating serial chains with 1..n actuated joints, for tests and benchmarks.

:func:`random_chain` draws a UARM-E-like arm: a square base, an arm of 0.35..0.6 m split
into ``n`` links at random, about 5 kg per metre of arm (the Table 2 links' density),
inertias 0.1..0.3 m (L + R)^2 about the CoM, the CoM at 40..60 % of each link.  Torque
limits are not drawn: each is set so that its joint alone at its limit (free-floating, arm
straight, at rest) accelerates at ``accel`` rad/s^2, by default 3..6, half the two-joint
UARM-E's 6.3 and 11.5: with more and lighter links the joints' accelerations add up, and
with 6..12 chains of four links or more race to the rate bound and the joint limits under
the planner's defaults (edges of 0.4 s, rates under 2 rad/s); with 3..6 they do not.
The model is built through :func:`ffplanner.model.loading.model_from_dict` (validated as a file).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplanner.core.dynamics import mass_matrix
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import ArmModel, model_from_dict

__all__ = ["random_chain", "random_chain_dict"]


def random_chain_dict(n: int, rng: np.random.Generator) -> dict[str, Any]:
    """The model-file mapping of a random chain, torque limits 0.1 N m (placeholders)."""
    if n < 1:
        raise ValueError(f"a chain needs at least one actuated joint (got n = {n})")
    side = rng.uniform(0.2, 0.3)
    bodies: list[dict[str, Any]] = [{
        "name": "base", "mass": rng.uniform(3.0, 6.0), "inertia": rng.uniform(0.02, 0.06),
        "L": 0.0, "R": 0.5 * side, "shape": {"box": [side, side]}}]
    shares = 0.5 + rng.random(n)
    lengths = rng.uniform(0.35, 0.6) * shares / shares.sum()
    for i, length in enumerate(lengths):
        mass = 5.0 * length * rng.uniform(0.7, 1.3) + 0.05
        com = rng.uniform(0.4, 0.6)
        lim = rng.uniform(2.0, 2.8)
        bodies.append({"name": f"link{i + 2}", "mass": float(mass),
                       "inertia": float(rng.uniform(0.1, 0.3) * mass * length**2),
                       "L": float(com * length), "R": float((1 - com) * length),
                       "shape": {"width": float(rng.uniform(0.03, 0.05))},
                       "joint_limits": [-float(lim), float(lim)], "torque_limit": 0.1})
    return {"name": f"random-chain-{n}", "bodies": bodies}


def random_chain(n: int, rng: np.random.Generator,
                 accel: tuple[float, float] = (3.0, 6.0)) -> ArmModel:
    """A random chain with ``n`` actuated joints whose torque limits [N m] give
    accelerations in ``accel`` [rad/s^2] (see the module docstring)."""
    data = random_chain_dict(n, rng)
    draft = model_from_dict(data)
    # joint j alone at its limit: ddq_j = (M^-1)_jj tau_j (the base and the others free)
    minv = np.diag(np.linalg.inv(mass_matrix(compute_dem(draft), np.zeros(n + 1))))[1:]
    for body, target, g in zip(data["bodies"][1:], rng.uniform(*accel, n), minv):
        body["torque_limit"] = float(f"{target / g:.3g}")
    return model_from_dict(data, source=f"<random chain, n = {n}>")
