"""The path constraint ``path: {base_attitude: [lo, hi]}``: the base attitude theta_1
(continuous, unwrapped) [rad] stays in the band over the whole motion.

* Planning: :class:`BandWorld` wraps a validity checker and also rejects every
  configuration whose theta_1 is outside the band shrunk by ``margin`` [rad] on each side
  (every integration step of every edge, so every edge keeps it at its samples).
* Proof between samples: over an interval the true theta_1 stays within
  ``ebar = alpha dt^2 / 8 + eps`` of the straight line between its samples (``alpha``
  the proven bound on the absolute angular accelerations of the clearance certificate's
  enclosure, ``eps`` the samples' angle error), so :func:`attitude_enclosure` gives a
  proven enclosure ``[min, max]`` of theta_1 over the continuous motion.  A plan keeps the
  band when that enclosure is inside it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BandWorld", "attitude_enclosure", "band_report", "PLAN_MARGIN"]

#: rad: the band is shrunk by this on each side while planning (room for the proof)
PLAN_MARGIN = 1e-3


class BandWorld:
    """A validity checker (:class:`~.parts.ValidityChecker`) that also keeps theta_1 in
    ``[lo + margin, hi - margin]``; every other attribute is the wrapped checker's."""

    def __init__(self, world, band: tuple[float, float], margin: float = PLAN_MARGIN):
        self.inner = world
        self.band = (float(band[0]), float(band[1]))
        self.margin = float(margin)
        self._lo = self.band[0] + self.margin
        self._hi = self.band[1] - self.margin

    def __getattr__(self, name: str):
        return getattr(self.inner, name)

    def in_band(self, Q: np.ndarray) -> np.ndarray:
        """theta_1 of configurations (..., n+1) within the shrunk band -> bool (...)."""
        th = np.asarray(Q)[..., 0]
        return (th >= self._lo) & (th <= self._hi)

    def valid(self, Q: np.ndarray) -> np.ndarray:
        return self.inner.valid(Q) & self.in_band(Q)

    def valid_paths(self, Q: np.ndarray) -> np.ndarray:
        return self.inner.valid_paths(Q) & self.in_band(Q).all(axis=-1)

    def is_valid(self, q: np.ndarray) -> bool:
        return bool(self.inner.is_valid(q) and self.in_band(np.asarray(q)))


def attitude_enclosure(theta: np.ndarray, alpha: np.ndarray, dt: float, eps: float
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Per interval, proven ``(low, high)`` [rad] of theta_1 between the samples ``theta``
    (K,) taken every ``dt`` [s], from the acceleration bounds ``alpha`` (K-1,) [rad/s^2]
    and the samples' error ``eps`` [rad] (``alpha`` inf: unbounded)."""
    theta = np.asarray(theta, dtype=float)
    ebar = np.asarray(alpha, dtype=float) * dt * dt / 8.0 + eps
    a, b = theta[:-1], theta[1:]
    return np.minimum(a, b) - ebar, np.maximum(a, b) + ebar


def band_report(theta: np.ndarray, alpha: np.ndarray, dt: float, eps: float,
                band: tuple[float, float]) -> tuple[list[float], str | None]:
    """The proven range ``[min, max]`` of theta_1 over the motion and, when it leaves the
    band, the words saying when (None when the band is kept)."""
    low, high = attitude_enclosure(theta, alpha, dt, eps)
    rng = [float(low.min()), float(high.max())]
    out = (low < band[0]) | (high > band[1])
    if not out.any():
        return rng, None
    k = int(np.argmax(out))
    return rng, (f"the base attitude may leave the band [{band[0]:g}, {band[1]:g}] rad "
                 f"between t = {k * dt:.3f} and {(k + 1) * dt:.3f} s (proven range "
                 f"[{rng[0]:.4f}, {rng[1]:.4f}] rad)")
