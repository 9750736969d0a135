"""numba's cache cannot go stale: a kernel that inlines a helper of another file is
recompiled when that helper changes (ffplanner.core.jit keys the cache by every kernel
source of the package)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import ffplanner
from ffplanner.core import jit

PROBE = """
import numpy as np
from ffplanner.cli.jit_cache import cold_kernels
from ffplanner.core.momentum import _gradient_kernel
cold = int(bool(cold_kernels({"gradient": _gradient_kernel})))  # the plan command's notice
out = np.empty((1, 2))
_gradient_kernel(np.array([[0.3, 0.2]]), np.array([0.1, 0.2, 0.2]), np.array([0.0, 0.1, 0.1]),
                 np.array([5.0, 1.0, 1.0]), np.array([0.1, 0.01, 0.01]), out)
import ffplanner
print(float(out[0, 0]), sum(_gradient_kernel.stats.cache_hits.values()), ffplanner.__file__,
      cold)
"""


def _probe(root: Path) -> tuple[float, int]:
    """The kernel's result in a fresh process importing the copy at ``root``, and whether
    it came from numba's cache (1) or was compiled (0)."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PYTHONPATH"] = str(root)
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=root, env=env, check=True,
                         capture_output=True, text=True).stdout.split()
    assert Path(out[2]).is_relative_to(root)  # the copy, not the installed package
    assert int(out[3]) == 1 - int(out[1])  # the cold-cache notice says what will happen
    return float(out[0]), int(out[1])


def test_editing_an_inlined_helper_recompiles_its_callers(tmp_path):
    root = tmp_path / "copy"
    shutil.copytree(Path(ffplanner.__file__).parent, root / "ffplanner",
                    ignore=shutil.ignore_patterns("__pycache__"))
    before, hit = _probe(root)
    assert hit == 0  # compiled
    again, hit = _probe(root)
    assert again == before and hit == 1  # from the cache
    helper = root / "ffplanner" / "core" / "kincore.py"
    text = helper.read_text()
    assert "c[i] = math.cos(phi)\n" in text
    helper.write_text(text.replace("c[i] = math.cos(phi)\n", "c[i] = 2.0 * math.cos(phi)\n",
                                   1))  # momentum.py (the caller) is unchanged
    after, hit = _probe(root)
    assert hit == 0 and after != before  # recompiled: the new helper's result


def test_the_stamp_covers_every_kernel_file():
    files = {p.relative_to(jit.PACKAGE_ROOT).as_posix() for p in jit.kernel_files()}
    assert {"core/kincore.py", "core/momentum.py", "core/dynamics.py",
            "collision/world.py", "collision/sat.py"} <= files
    assert len(jit.kernel_sources_hash()) == 64


def test_every_kernel_module_is_stamped_before_its_first_kernel():
    """A kernel file lives in core/ or collision/ (their package imports the stamp) or
    imports from them before its first kernel (the locators are in place by then)."""
    for path in jit.kernel_files():
        rel = path.relative_to(jit.PACKAGE_ROOT).as_posix()
        if rel.startswith(("core/", "collision/")) or rel == "cli/jit_cache.py":
            continue
        head = path.read_text().split("njit", 1)[0]
        assert "from ffplanner.core" in head or "from ffplanner.collision" in head, rel


def test_two_processes_saving_two_signatures_keep_both(tmp_path, monkeypatch):
    """numba's index update under the lock (ffplanner.core.jit): two savers of two
    signatures of one kernel, the first paused after reading the index, keep two entries
    with their own data files (unlocked, the second entry is lost: both read an empty
    index and take data file 1)."""
    import threading
    import time

    from numba.core import caching

    f = caching.IndexDataCacheFile(str(tmp_path), "kernel-1.py1", ("stamp", 1))
    g = caching.IndexDataCacheFile(str(tmp_path), "kernel-1.py1", ("stamp", 1))
    slow = threading.Event()
    real = caching.IndexDataCacheFile._save_index

    def save_index(self, overloads):
        if self is f:
            slow.set()
            time.sleep(0.3)  # the other saver runs meanwhile
        real(self, overloads)

    monkeypatch.setattr(caching.IndexDataCacheFile, "_save_index", save_index)
    t = threading.Thread(target=f.save, args=("sig-a", b"code of a"))
    t.start()
    slow.wait()
    g.save("sig-b", b"code of b")
    t.join()
    assert f.load("sig-a") == b"code of a"
    assert f.load("sig-b") == b"code of b"
