"""Error types shared by the whole package, and the checks of output paths that raise them."""

from __future__ import annotations

from pathlib import Path

__all__ = ["InputError", "output_dir", "output_file"]


class InputError(ValueError):
    """Bad user input: a malformed file, an out-of-range option, an unreachable goal.

    The message is one line that names the file and the field, for example
    ``models/arm.yaml: body 'link2': mass: must be > 0 (got -1.0)``.  The command
    line prints it and exits with status 2.
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None):
        self.source = source
        self.field = field
        parts = [p for p in (source, field) if p]
        text = ": ".join([*parts, message]) if parts else message
        super().__init__(" ".join(text.split()))


def output_dir(path: str, flag: str) -> Path:
    """An output folder, created if missing; a file in the way is bad input (naming
    ``flag``)."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise InputError("is not a directory", source=str(out), field=flag)
    out.mkdir(parents=True, exist_ok=True)
    return out


def output_file(path: str | None, flag: str) -> Path | None:
    """An output file in an existing folder (None stays None); else an :class:`InputError`
    naming ``flag``."""
    if path is None:
        return None
    p = Path(path)
    if not p.parent.exists() or not p.parent.is_dir():
        raise InputError(f"folder {str(p.parent)!r} does not exist", source=str(p), field=flag)
    if p.is_dir():
        raise InputError("is a directory", source=str(p), field=flag)
    return p
