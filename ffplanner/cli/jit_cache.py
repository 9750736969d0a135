"""Is numba's on-disk cache of our compiled kernels cold?  (Cheap: reads the cache index.)

Every ``numba.njit`` kernel of the package is compiled with ``cache=True``: numba writes
the machine code next to the module, in ``__pycache__`` (or, where that folder is not
writable, under the user's cache folder, or ``NUMBA_CACHE_DIR`` when set), and later
processes load it in milliseconds instead of compiling for about 20 s.  The first run after
an install, or after a kernel's source changes, compiles; the command line says so.
"""

from __future__ import annotations

import logging

__all__ = ["planning_kernels", "cold_kernels"]

log = logging.getLogger(__name__)


def planning_kernels() -> dict:
    """The kernels a plan compiles: name -> numba dispatcher."""
    from ffplanner.collision.world import _world_kernel
    from ffplanner.core.integrators import _propagate

    return {"integrators._propagate": _propagate, "collision.world._world_kernel": _world_kernel}


def _cached_signatures(dispatcher) -> int | None:
    """Signatures in the dispatcher's on-disk cache index (None: cannot tell)."""
    try:
        return len(dispatcher._cache._cache_file._load_index())
    except Exception as exc:  # noqa: BLE001 - numba internals: degrade to "cannot tell"
        log.debug("numba cache index unreadable: %s", exc)
        return None


def cold_kernels(kernels: dict | None = None) -> list[str]:
    """Names of the kernels with nothing in numba's on-disk cache (they will compile)."""
    kernels = planning_kernels() if kernels is None else kernels
    return [name for name, d in kernels.items() if _cached_signatures(d) == 0]
