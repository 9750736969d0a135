"""The free-floating planar arm and its model files: the names the rest of the package uses.

The data and the YAML model files are :mod:`ffplanner.arm` (``Body``, ``ArmModel``, the
validation); a URDF becomes a model through :mod:`ffplanner.urdf_import`, built on
:mod:`ffplanner.arm`.  :func:`load_model` reads either (by the file's suffix) or a
built-in model name.  The dependencies go one way: ``arm <- urdf_import <- model``.
"""

from __future__ import annotations

from .arm import (
    BUILTIN_MODELS,
    MODEL_NAMES,
    ArmModel,
    Body,
    builtin_model_path,
    check_convex_ccw,
    finite_number,
    load_yaml_model,
    model_from_dict,
    models_dir,
    not_found_error,
    read_text,
    read_yaml,
    resolve_model_path,
)
from .urdf_import import load_model

__all__ = [
    "Body",
    "ArmModel",
    "load_model",
    "model_from_dict",
    "builtin_model_path",
    "models_dir",
    "BUILTIN_MODELS",
    "MODEL_NAMES",
    "read_text",
    "read_yaml",
    "not_found_error",
    "check_convex_ccw",
    "finite_number",
    "load_yaml_model",
    "resolve_model_path",
]
