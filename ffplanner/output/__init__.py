"""What every writer of the package shares: valid JSON and files that appear whole or not
at all.

* :func:`json_safe` / :func:`dumps`: JSON has no ``inf`` or ``NaN``; a non-finite number
  (an unbounded quantity such as the clearance of a motion with no obstacles) is written
  as ``null``, which readers take as "not applicable".  Numpy scalars and arrays become
  plain numbers and lists.
* :func:`atomic_path` / :func:`write_text` / :func:`write_bytes`: a file is written to a
  temporary file beside it and renamed over the target only once complete, so an
  interrupted command (Ctrl-C, SIGTERM) leaves the old file or none, never a partial one.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

__all__ = ["json_safe", "dumps", "finite_or_none", "atomic_path", "write_text",
           "write_bytes"]


def finite_or_none(value: float | None) -> float | None:
    """``float(value)``, or None when ``value`` is None, infinite or NaN."""
    if value is None:
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def json_safe(obj: Any) -> Any:
    """A copy of ``obj`` that :func:`json.dumps` writes as valid JSON: non-finite floats
    become None, numpy scalars and arrays plain Python numbers and lists, tuples lists."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Mapping):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    tolist = getattr(obj, "tolist", None)  # numpy arrays and scalars
    if callable(tolist):
        return json_safe(tolist())
    return obj


def dumps(obj: Any, **kwargs: Any) -> str:
    """``json.dumps`` of :func:`json_safe` ``(obj)``, refusing NaN/inf (never written)."""
    return json.dumps(json_safe(obj), allow_nan=False, **kwargs)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same folder, same suffix) to write to; renamed
    over ``path`` when the block ends normally, removed when it raises (an interrupt
    included)."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=f".part{target.suffix}",
                               dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        mode = 0o666 & ~_umask()
        os.chmod(tmp_path, mode)
        os.replace(tmp_path, target)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp_path.unlink()
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (see :func:`atomic_path`); returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding=encoding)
    return Path(path)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_path`); returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
