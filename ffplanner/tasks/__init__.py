"""Random tasks nobody tuned for, solvable by construction (``ffplanner tasks``).

* :mod:`.witness` -- the smooth rest-to-rest witness motion and its open-loop replay;
* :mod:`.obstacles` -- boxes clear of the witness, blocking the straight joint-space path;
* :mod:`.writer` -- verification and the files (``task_000.yaml``, ``.witness.json``);
* :mod:`.generate` -- :func:`generate_tasks`, the API;
* :mod:`.command` -- the command line (:func:`add_tasks_command`).

The heavy modules load lazily (PEP 562), so the command line starts fast.
"""

from typing import Any

__all__ = ["generate_tasks", "generate_task", "Task", "TaskOptions", "add_tasks_command"]


def __getattr__(name: str) -> Any:
    if name == "add_tasks_command":
        from .command import add_tasks_command

        return add_tasks_command
    if name in ("generate_tasks", "generate_task", "Task", "TaskOptions"):
        from . import generate

        return getattr(generate, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
