"""meshcat playback of a plan file: a live viewer on localhost, one self-contained HTML file,
or a GIF / MP4 rendered headless.

The parts:

* :mod:`.scene` — the meshcat scene (space manipulator, its DEM, obstacles, goal, trees,
  end-effector trace; camera top-down) and the animation (the final pose held at the end);
* :mod:`.html` — the overlay (title, legend, time readout) and the self-contained HTML
  file (:func:`write_html`);
* :mod:`.server` — the live meshcat server on 127.0.0.1 (:func:`serve`);
* :mod:`.video` — GIF and MP4 export (:func:`write_gif`, :func:`write_mp4`);
The command ``ffplanner view`` is :mod:`ffplanner.cli.view`.

Plans are read and re-simulated by :meth:`ffplanner.plans.plan.Plan.rollout`.  The
names below load their module on first use, so ``import ffplanner.viz.viewer`` is cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Rollout": "ffplanner.plans.rollout",
    "as_rollout": "ffplanner.plans.plan",
    "COLORS": ".scene",
    "HOLD_S": ".scene",
    "build_scene": ".scene",
    "plan_animation": ".scene",
    "OfflineWindow": ".html",
    "offline_visualizer": ".html",
    "overlay_html": ".html",
    "scene_html": ".html",
    "write_html": ".html",
    "ViewerServer": ".server",
    "serve": ".server",
    "stop_server": ".server",
    "render_frames": ".video",
    "write_gif": ".video",
    "write_mp4": ".video",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])
