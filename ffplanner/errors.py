"""Error types shared by the whole package."""

from __future__ import annotations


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
