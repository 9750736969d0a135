"""The viewer's page: the overlay (title, legend, time readout) and the self-contained HTML.

:func:`write_html` writes one HTML file with meshcat's JavaScript, the scene and the
animation inlined; it opens in any browser without a server.  It is produced in process by
:class:`OfflineWindow`, which runs meshcat's own server-side scene bookkeeping and
``static_html`` code without opening a socket.  :func:`overlay_html` is the part of the page
that is ours: it is added to this file and to the live server's page alike.
"""

from __future__ import annotations

import html as _html
import json
import logging
import os
import warnings
from pathlib import Path

import umsgpack

from ffplanner.errors import InputError
from ffplanner.output import write_text
from ffplanner.plans.plan import PlanLike, Rollout, as_rollout
from ffplanner.viz.viewer.scene import (
    build_scene,
    final_summary,
    goal_summary,
    legend_entries,
    plan_animation,
    plan_title,
)

with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    from meshcat.servers.tree import SceneTree
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

log = logging.getLogger(__name__)

__all__ = ["OfflineWindow", "offline_visualizer", "overlay_html", "add_overlay", "scene_html",
           "write_html"]


class _ReplySocket:
    """Collects what meshcat's server-side handler would send back over ZeroMQ."""

    def __init__(self) -> None:
        self.reply: bytes = b""

    def send(self, data: bytes) -> None:
        self.reply = bytes(data)


class OfflineWindow:
    """A stand-in for meshcat's ``ViewerWindow`` that needs no server and no socket.

    ``send`` runs meshcat's own server-side command handler
    (``ZMQWebSocketBridge.handle_zmq``) in this process on this object's scene tree, so
    ``get_scene`` (what ``Visualizer.static_html`` calls) returns exactly the HTML the real
    server would.  ``commands`` records (type, path) of every command received.
    """

    web_url = "about:blank"

    def __init__(self) -> None:
        self.tree = SceneTree()
        self.zmq_socket = _ReplySocket()
        self.websocket_pool: set = set()
        self.commands: list[tuple[str, str]] = []

    def forward_to_websockets(self, frames) -> None:  # no browser is attached
        pass

    def _handle(self, frames: list[bytes]) -> bytes:
        ZMQWebSocketBridge.handle_zmq(self, frames)
        return self.zmq_socket.reply

    def send(self, command) -> None:
        data = command.lower()
        reply = self._handle([data["type"].encode("utf-8"), data["path"].encode("utf-8"),
                              umsgpack.packb(data)])
        if reply != b"ok":
            raise RuntimeError(f"meshcat rejected {data['type']} {data['path']}: {reply!r}")
        self.commands.append((data["type"], data["path"]))

    def get_scene(self) -> str:
        return self._handle([b"get_scene"]).decode("utf-8")

    def open(self):
        return self


def offline_visualizer():
    """A ``meshcat.Visualizer`` on an :class:`OfflineWindow` (for static HTML, no server)."""
    return meshcat.Visualizer(window=OfflineWindow())


# ----------------------------------------------------------------------------- overlay

_STYLE = """<style>
#ffplanner-overlay, #ffplanner-legend, #ffplanner-time {
  position: fixed; z-index: 10; font: 12px/1.35 sans-serif; color: #111;
  background: rgba(255, 255, 255, 0.82); border-radius: 4px; padding: 4px 8px;
  pointer-events: none; }
#ffplanner-overlay { left: 8px; top: 8px; max-width: 60vw; }
#ffplanner-title { font-weight: bold; font-size: 14px; }
#ffplanner-legend { left: 8px; bottom: 8px; margin: 0; list-style: none; }
#ffplanner-legend .sw { display: inline-block; width: 12px; height: 10px; margin-right: 2px;
  vertical-align: -1px; border: 1px solid rgba(0, 0, 0, 0.35); }
#ffplanner-time { right: 8px; bottom: 8px; font: bold 16px monospace; }
</style>"""

# the time readout follows meshcat's animation clock: the motion time, then "end" while the
# final pose is held
_SCRIPT = """<script>
(function () {
  const T = %(T)s;
  const el = document.getElementById("ffplanner-time");
  function fmt(t) { return t.toFixed(2) + " s"; }
  function tick() {
    let t = 0;  // the clip's own time: it follows play, the time slider and seek alike
    try {
      const a = viewer.animator;
      t = a.actions.length ? a.actions[0].time : (a.time || 0);
    } catch (e) { t = 0; }
    el.dataset.t = String(t);
    el.textContent = t < T ? "t = " + fmt(t) + " / " + fmt(T)
                           : "t = " + fmt(T) + " / " + fmt(T) + " (end: final pose)";
    requestAnimationFrame(tick);
  }
  tick();
})();
</script>"""


def _css(color: int) -> str:
    return f"#{color:06x}"


def overlay_html(view: Rollout) -> str:
    """Our part of the viewer page: the title (scenario, seed, status), the goal, the legend
    and the time readout (``#ffplanner-title``, ``-goal``, ``-legend``, ``-time``)."""
    esc = _html.escape
    items = []
    for key, label, colors in legend_entries(view):
        sw = "".join(f'<span class="sw" style="background:{_css(c)}"></span>' for c in colors)
        items.append(f'<li data-key="{esc(key)}" data-colors="{esc(json.dumps(colors))}">'
                     f"{sw} {esc(label)}</li>")
    n = len(view.plan.steps)
    info = f"{view.duration:.2f} s of motion, {n} control{'s' if n != 1 else ''}"
    return "\n".join([
        _STYLE,
        '<div id="ffplanner-overlay">',
        f'<div id="ffplanner-title">{esc(plan_title(view))}</div>',
        f'<div id="ffplanner-info">{esc(info)}</div>',
        f'<div id="ffplanner-goal">{esc(goal_summary(view))}</div>',
        f'<div id="ffplanner-final">{esc(final_summary(view))}</div>',
        "</div>",
        f'<ul id="ffplanner-legend">{"".join(items)}</ul>',
        f'<div id="ffplanner-time">t = 0.00 s / {view.duration:.2f} s</div>',
        _SCRIPT % {"T": repr(float(view.duration))},
    ])


def add_overlay(page: str, view: Rollout) -> str:
    """``page`` (meshcat's HTML) with the overlay before ``</body>`` and the plan's title."""
    head, sep, tail = page.rpartition("</body>")
    if not sep:
        raise ValueError("not an HTML page (no </body>)")
    page = head + overlay_html(view) + "\n" + sep + tail
    title = _html.escape(f"ffplanner: {plan_title(view)} ({view.duration:.2f} s)")
    return page.replace("<title>MeshCat</title>", f"<title>{title}</title>", 1)


def scene_html(plan: PlanLike, fps: float = 30.0) -> str:
    """The self-contained HTML page (viewer, scene, animation and overlay) of a plan."""
    view = as_rollout(plan)
    vis = offline_visualizer()
    build_scene(vis, view)
    if view.duration > 0:
        vis.set_animation(plan_animation(vis, view, fps=fps), play=True, repetitions=1)
    return add_overlay(vis.static_html(), view)


def write_html(plan: PlanLike, path: str | os.PathLike, fps: float = 30.0) -> Path:
    """Write the plan's playback as ONE self-contained HTML file; returns its path."""
    html = scene_html(plan, fps=fps)
    out = Path(path)
    try:
        write_text(out, html)  # whole or not at all
    except OSError as exc:
        raise InputError(f"cannot write file ({exc.strerror})", source=str(out)) from None
    log.info("wrote %s (%.1f MB)", out, len(html.encode("utf-8")) / 1e6)
    return out
