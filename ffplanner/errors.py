"""Error types shared by the whole package, and the checks of output paths that raise them."""

from __future__ import annotations

import difflib
from pathlib import Path

__all__ = ["InputError", "unknown_key", "output_dir", "output_file"]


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


def unknown_key(key: object, known, *, source: str | None = None, field: str | None = None,
                what: str = "key", hint: str = "", note: str = "", list_known: bool = True
                ) -> InputError:
    """The error of an unknown ``key`` among ``known``: one line naming the file
    (``source``) and the field (default: the key), with the closest known name
    ("did you mean 'obstacles'?", :func:`difflib.get_close_matches`) when there is one,
    else (``list_known``) every known name; ``hint`` goes before the suggestion, ``note``
    after it."""
    names = sorted(str(k) for k in known)
    close = difflib.get_close_matches(str(key), names, n=1, cutoff=0.6)
    mean = (f"; did you mean {close[0]!r}?" if close
            else f" (known: {', '.join(names)})" if list_known else "")
    return InputError(f"unknown {what}{hint}{mean}{note}", source=source,
                      field=str(key) if field is None else field)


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
