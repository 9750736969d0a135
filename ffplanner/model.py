"""The free-floating planar arm and its model files: the names the rest of the package uses.

The data and the YAML model files are :mod:`ffplanner.arm` (``Body``, ``ArmModel``, the
validation); a URDF becomes a model through :mod:`ffplanner.urdf_import`, built on
:mod:`ffplanner.arm`.  :func:`load_model` reads either (by the file's suffix) or a
built-in model name.  The dependencies go one way: ``arm <- urdf_import <- model``.
"""

from __future__ import annotations

from . import arm as _arm
from .arm import *  # noqa: F403 - the names of arm.__all__, re-exported
from .urdf_import import load_model

__all__ = ["load_model", *_arm.__all__]
