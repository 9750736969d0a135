"""Random tasks nobody tuned for, solvable by construction (``ffplanner tasks``).

* :mod:`.witness` -- the smooth rest-to-rest witness motion and its open-loop replay;
* :mod:`.obstacles` -- boxes clear of the witness, blocking the straight joint-space path;
* :mod:`.writer` -- verification and the files (``task_000.yaml``, ``.witness.json``);
* :mod:`.generate` -- :func:`generate_tasks`, the API;
(The command line is :mod:`ffplanner.cli.tasks`.)

The heavy modules load lazily (PEP 562), so the command line starts fast.
"""

from typing import Any

__all__ = ["generate_tasks", "generate_task", "Task", "TaskOptions"]


def __getattr__(name: str) -> Any:
    if name in ("generate_tasks", "generate_task", "Task", "TaskOptions"):
        from ffplanner.tasks import generate

        return getattr(generate, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
