"""The vertices of a URDF ``<mesh>`` (STL, binary or ASCII), for the end-effector of a last
link that has only mesh geometry (example-robot-data's double pendulum).

``filename`` may be ``package://PKG/REST`` (found as ``REST`` under the ancestor folder of
the URDF named ``PKG``, or as ``PKG/REST`` under an ancestor or a ``ROS_PACKAGE_PATH``
folder), ``file://PATH`` or a path relative to the URDF's folder.  A mesh that is not found
or not STL is ``None`` (its extent stays unknown; the caller says what it needs instead).
"""

from __future__ import annotations

import logging
import os
import struct
from pathlib import Path

import numpy as np

__all__ = ["resolve_mesh", "stl_vertices", "mesh_vertices"]

log = logging.getLogger(__package__)


def resolve_mesh(filename: str, urdf_dir: Path) -> Path | None:
    """The file a URDF mesh ``filename`` names, or None if it is not found."""
    if filename.startswith("file://"):
        p = Path(filename[len("file://"):])
        return p if p.is_file() else None
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://"):].partition("/")
        roots = [*Path(urdf_dir).resolve().parents]
        roots = [Path(urdf_dir).resolve(), *roots]
        env = [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        candidates = [r / rest for r in roots if r.name == pkg]
        candidates += [r / pkg / rest for r in (*roots, *env)]
        return next((c for c in candidates if c.is_file()), None)
    p = Path(filename)
    p = p if p.is_absolute() else Path(urdf_dir) / p
    return p if p.is_file() else None


def stl_vertices(path: Path) -> np.ndarray | None:
    """(K, 3) vertices [file units] of an STL file (binary or ASCII); None if it is not
    an STL file."""
    data = path.read_bytes()
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count and count > 0:  # binary: 50 bytes per triangle
            tri = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)),
                                                      ("attr", "<u2")]), count=count, offset=84)
            return tri["v"].reshape(-1, 3).astype(float)
    text = data.decode("ascii", errors="replace")
    if text.lstrip().startswith("solid"):
        verts = [line.split()[1:4] for line in text.splitlines()
                 if line.strip().startswith("vertex")]
        try:
            out = np.array(verts, dtype=float)
        except ValueError:
            return None
        return out if out.ndim == 2 and out.shape[0] > 0 and out.shape[1] == 3 else None
    return None


def mesh_vertices(filename: str, scale: list[float], urdf_dir: Path, source: str,
                  where: str) -> np.ndarray | None:
    """(K, 3) vertices [m] of a URDF mesh in its geometry frame (``scale`` applied), or
    None when it cannot be read (logged)."""
    path = resolve_mesh(filename, urdf_dir)
    if path is None:
        log.info("%s: %s: mesh %s not found: its extent is unknown", source, where, filename)
        return None
    verts = stl_vertices(path) if path.suffix.lower() == ".stl" else None
    if verts is None:
        log.info("%s: %s: mesh %s is not an STL file: its extent is unknown", source, where,
                 path)
        return None
    return verts * np.asarray(scale, dtype=float)
