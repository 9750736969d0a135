"""The import options of a URDF in a small YAML file beside it: ``ARM.urdf.yaml`` for
``ARM.urdf`` (a URDF often lacks what a planner needs: the double pendulum's joints have
``lower="0" upper="0" effort="0"``).  For example::

    # double_pendulum.urdf.yaml
    default_joint_limits: [-2.5, 2.5]   # rad, model angles, for joints without a range
    default_torque_limit: 0.05          # N m, for joints without an effort
    # base: uarm-e                      # the base body's model (name, or a path from here)
    # name: my_arm                      # the model name (default: the URDF robot name)
    # link_width: 0.04                  # m, the links' rectangles
    # tip: link3                        # the link whose origin is the end-effector
    # tol: 1.0e-4                       # relative tolerance of the planarity checks

Every key is optional; an unknown one is a one-line error with a "did you mean".
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ffplanner.errors import InputError, unknown_key
from ffplanner.model.arm import read_yaml

__all__ = ["SIDECAR_KEYS", "sidecar_path", "sidecar_options", "check_urdf_options"]

SIDECAR_KEYS = ("default_joint_limits", "default_torque_limit", "base", "name", "link_width",
                "tip", "tol", "allow_axial_offsets")


def sidecar_path(urdf: str | Path) -> Path:
    """``ARM.urdf`` -> ``ARM.urdf.yaml`` (beside it)."""
    p = Path(urdf)
    return p.with_name(p.name + ".yaml")


def _number(value: Any, source: str, field: str, positive: bool = True) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
            value) or (positive and value <= 0):
        raise InputError(f"must be a finite number{' > 0' if positive else ''} (got "
                         f"{value!r})", source=source, field=field)
    return float(value)


def check_urdf_options(data: Any, source: str, base_dir: Path | None = None
                       ) -> dict[str, Any]:
    """Validated import options (keyword arguments of
    :func:`~ffplanner.model.urdf_read.import_urdf`) from a mapping; errors name ``source``
    and the key.  A ``base`` path is taken relative to ``base_dir``."""
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise InputError("must be a mapping of URDF import options", source=source)
    out: dict[str, Any] = {}
    for key, value in data.items():
        if key not in SIDECAR_KEYS:
            raise unknown_key(key, SIDECAR_KEYS, source=source)
        if key == "default_joint_limits":
            if not isinstance(value, (list, tuple)) or len(value) != 2:
                raise InputError("must be [lower, upper] in rad", source=source, field=key)
            lo, hi = (_number(v, source, key, positive=False) for v in value)
            if not lo < hi:
                raise InputError(f"lower must be < upper (got [{lo}, {hi}])", source=source,
                                 field=key)
            out[key] = (lo, hi)
        elif key in ("default_torque_limit", "link_width", "tol"):
            out[key] = _number(value, source, key)
        elif key == "allow_axial_offsets":
            if not isinstance(value, bool):
                raise InputError("must be true or false", source=source, field=key)
            out[key] = value
        else:  # base, name, tip: strings
            if not isinstance(value, str) or not value:
                raise InputError("must be a non-empty string", source=source, field=key)
            if key == "base" and base_dir is not None and (base_dir / value).exists():
                value = str(base_dir / value)
            out[key] = value
    return out


def sidecar_options(urdf: str | Path) -> dict[str, Any]:
    """The import options in ``ARM.urdf.yaml`` beside ``urdf`` ({} when there is none)."""
    path = sidecar_path(urdf)
    if not path.is_file():
        return {}
    return check_urdf_options(read_yaml(path), str(path), path.parent)
