"""The worker processes of a local benchmark campaign: started so that they never outlive
the campaign, and stopped at once when it is interrupted.

* :func:`worker_init` (the pool's initializer): a worker ignores Ctrl-C (SIGINT reaches the
  whole process group; the parent decides and stops the workers), dies on SIGTERM, and dies
  with its parent (``PR_SET_PDEATHSIG`` on Linux), so even a parent killed by SIGKILL
  leaves no orphan computing.
* :func:`stop_pool`: cancel what has not started and terminate the running workers (a
  trial in progress is lost; every finished one is already stored).
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import sys
from concurrent.futures import ProcessPoolExecutor

__all__ = ["worker_init", "stop_pool", "start_pool"]

log = logging.getLogger(__name__)


def worker_init(parent: int) -> None:
    """Initializer of a worker of the process ``parent`` (its pid)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            import ctypes

            pr_set_pdeathsig = 1
            ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, int(signal.SIGKILL),
                                                    0, 0, 0)
    if os.getppid() != parent:  # the parent died before prctl: do not start computing
        os._exit(1)


def start_pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` processes initialised by :func:`worker_init`."""
    return ProcessPoolExecutor(max_workers=workers, initializer=worker_init,
                               initargs=(os.getpid(),))


def stop_pool(pool: ProcessPoolExecutor, timeout: float = 5.0) -> None:
    """Cancel ``pool``'s pending trials and terminate its processes (SIGTERM, then SIGKILL
    after ``timeout`` s); returns once they are gone."""
    procs = list((getattr(pool, "_processes", None) or {}).values())  # the running workers
    # the pool's own thread cancels what has not started (cancelling the futures here
    # would race with it: it fails the pending ones once the workers are gone)
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(OSError, ValueError):
            p.terminate()
    for p in procs:
        with contextlib.suppress(OSError, ValueError, AssertionError):
            p.join(timeout)
            if p.is_alive():
                p.kill()
                p.join(timeout)
    log.debug("stopped %d worker processes", len(procs))
