"""Angles: one wrap for the whole package."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["wrap_angle"]


def wrap_angle(a):
    """Angles wrapped to [-pi, pi) [rad] (scalars or arrays)."""
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi
