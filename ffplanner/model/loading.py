"""The free-floating planar arm and its model files: the names the rest of the package uses.

The data and the YAML model files are :mod:`ffplanner.model.arm` (``Body``, ``ArmModel``, the
validation); a URDF becomes a model through :mod:`ffplanner.model.urdf_read`, built on
:mod:`ffplanner.model.arm`.  :func:`load_model` reads either (by the file's suffix) or a
built-in model name.  The dependencies go one way: ``arm <- urdf_import <- model``.
"""

from __future__ import annotations

from ffplanner.model import arm as _arm
from ffplanner.model.arm import *  # noqa: F403 - the names of arm.__all__, re-exported
from ffplanner.model.urdf_read import load_model

__all__ = ["load_model", *_arm.__all__]
