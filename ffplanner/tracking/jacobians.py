"""End-effector Jacobians of the DEM: fixed-base and generalized (free-floating).

``q`` are relative angles [rad], base attitude first; positions in the inertial frame
(origin = system CoM) [m].  The *generalized Jacobian* maps the actuated joint rates to the
end-effector velocity with the base free and the angular momentum zero (the base turns by
``dtheta_1 = -(M_1a / M_11) dq_a``, :func:`ffplanner.core.momentum.attitude_gradient`).  Where
its smallest singular value is small the arm is near a *dynamic singularity*: an
end-effector error in that direction costs large joint motions to correct.
"""

from __future__ import annotations

import numpy as np

from ffplanner.core.kinematics import end_effector_jacobian
from ffplanner.core.momentum import attitude_gradient
from ffplanner.model.dem import DEMParameters

__all__ = ["end_effector_jacobian", "generalized_jacobian", "dynamic_conditioning"]


def generalized_jacobian(dem: DEMParameters, q: np.ndarray) -> np.ndarray:
    """d p_ee / d q_a (2, n) [m/rad] with the base reacting under zero angular momentum."""
    q = np.asarray(q, dtype=float)
    J = end_effector_jacobian(dem, q)
    return J[:, 1:] + np.outer(J[:, 0], attitude_gradient(dem, q[1:]))


def dynamic_conditioning(dem: DEMParameters, q: np.ndarray) -> tuple[float, float]:
    """(smallest singular value [m/rad], condition number) of the generalized Jacobian."""
    s = np.linalg.svd(generalized_jacobian(dem, q), compute_uv=False)
    return float(s[-1]), float(s[0] / s[-1])
