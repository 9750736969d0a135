"""numba's on-disk cache keyed by every kernel source of the package, so it cannot go stale.

numba (``cache=True``) stamps a cached kernel with the content hash of the file that
defines it, and only that file: a kernel that inlines a helper of another file (every
kernel that calls :mod:`ffplanner.core.kincore`, say) would keep its old machine code after
the helper changed.  Importing this module (the packages that hold kernels — ``core``,
``collision``, ``tasks``, ``trajopt`` — do, before any kernel is defined) puts locators in
front of numba's own for the package's files: the same cache folders (``__pycache__``,
``NUMBA_CACHE_DIR``, the user's cache), but a stamp that also holds the hash of every
``.py`` file of the package that defines numba kernels.  Any change to any of them makes
every cached entry stale; numba then recompiles, and ``ffplanner plan``'s cold-cache notice
(:mod:`ffplanner.cli.jit_cache`) says so, since it reads the same index.

Several processes may fill one cache at once (the test workers and the test suite's warm-up):
numba writes each file atomically, but its index update (read the index, take the first free
data file, write both) is not, so two processes saving two signatures of one kernel could
both take data file 1 and leave an index entry naming the other's machine code.  This
module makes that update hold an exclusive lock on ``<index>.lock`` (POSIX ``flock``).
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

from numba.core import caching

try:  # POSIX; elsewhere numba's own (unlocked) update
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None

__all__ = ["PACKAGE_ROOT", "kernel_files", "kernel_sources_hash"]

#: the package these locators serve (its copy, when the package is copied elsewhere)
PACKAGE_ROOT = Path(__file__).resolve().parents[1]


def kernel_files(root: Path = PACKAGE_ROOT) -> list[Path]:
    """The package's ``.py`` files that define numba kernels (``njit``), sorted."""
    return sorted(p for p in root.rglob("*.py") if "njit" in p.read_text(encoding="utf-8"))


@functools.cache
def kernel_sources_hash(root: Path = PACKAGE_ROOT) -> str:
    """SHA-256 over every kernel file of ``root`` (its path in the package and its bytes),
    hex; computed once per process."""
    h = hashlib.sha256()
    for p in kernel_files(root):
        h.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


def _ours(py_file: str) -> bool:
    try:
        return Path(py_file).resolve().is_relative_to(PACKAGE_ROOT)
    except OSError:
        return False


class _PackageStamp:
    """Mixin: the source stamp of a kernel is its file's and every kernel file's hash."""

    def get_source_stamp(self):
        return (super().get_source_stamp(), kernel_sources_hash())

    @classmethod
    def from_function(cls, py_func, py_file):
        if not _ours(py_file):
            return None
        return super().from_function(py_func, py_file)


class PackageUserProvidedCacheLocator(_PackageStamp, caching.UserProvidedCacheLocator):
    """``NUMBA_CACHE_DIR``, stamped by every kernel source."""


class PackageInTreeCacheLocator(_PackageStamp, caching.InTreeCacheLocator):
    """``__pycache__`` beside the module, stamped by every kernel source."""


class PackageUserWideCacheLocator(_PackageStamp, caching.UserWideCacheLocator):
    """The user's cache folder, stamped by every kernel source."""


_LOCATORS = [PackageUserProvidedCacheLocator, PackageInTreeCacheLocator,
             PackageUserWideCacheLocator]


_unlocked_save = caching.IndexDataCacheFile.save


def _locked_save(self, key, data) -> None:
    """numba's ``IndexDataCacheFile.save`` (index entry, then data file) under an exclusive
    ``flock`` of ``<index>.lock`` (see the module)."""
    os.makedirs(self._cache_path, exist_ok=True)
    with open(self._index_path + ".lock", "ab") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            _unlocked_save(self, key, data)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _install() -> None:
    classes = caching.CacheImpl._locator_classes
    for cls in reversed(_LOCATORS):
        if not any(c.__name__ == cls.__name__ and c.__module__ == cls.__module__
                   for c in classes):
            classes.insert(0, cls)
    if fcntl is not None and caching.IndexDataCacheFile.save is _unlocked_save:
        caching.IndexDataCacheFile.save = _locked_save


_install()
