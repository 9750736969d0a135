"""The live viewer: a meshcat server (ZeroMQ + web) on 127.0.0.1 showing a plan.

:func:`serve` starts the server in a child Python process, sends it the scene and the
animation and returns the page's URL (or, blocking, serves until Ctrl-C).  The page at
``/static/`` is meshcat's own with our overlay (title, legend, time readout) added.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import logging
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings
import webbrowser
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import zmq

from ffplanner.errors import InputError
from ffplanner.plans.plan import PlanLike, Rollout, as_rollout
from ffplanner.viz.viewer.html import add_overlay
from ffplanner.viz.viewer.scene import build_scene, plan_animation

with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    import meshcat
    from meshcat.servers.zmqserver import VIEWER_HTML, VIEWER_ROOT

log = logging.getLogger(__name__)

__all__ = ["ViewerServer", "serve", "stop_server"]

# Run in a child Python: meshcat's server bound to 127.0.0.1 (web and ZeroMQ), on the
# requested web port or the first free one from 7000; prints its URLs then goes quiet.
# argv[2], if given, is the page to serve at /static/ (meshcat's own page with our overlay).
_SERVER_SCRIPT = r"""
import os, sys
import tornado.web
from meshcat.servers.zmqserver import ZMQWebSocketBridge

PAGE = sys.argv[2] if len(sys.argv) > 2 else ""

class Page(tornado.web.RequestHandler):
    def get(self):
        self.set_header("Cache-Control", "no-store")
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write(PAGE)

class Bridge(ZMQWebSocketBridge):
    def make_app(self):
        app = super().make_app()
        if PAGE:  # before meshcat's static files
            app.add_handlers(r".*", [(r"/static/(?:index\.html)?", Page)])
        listen = app.listen
        app.listen = lambda port, **kw: listen(port, address="127.0.0.1", **kw)
        return app

port = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1] else None
try:
    bridge = Bridge(host="127.0.0.1", port=port)
except OSError as exc:
    print("error=" + " ".join(str(exc).split()), flush=True)
    raise SystemExit(3)
print("zmq_url=" + bridge.zmq_url, flush=True)
print("web_url=" + bridge.web_url, flush=True)
null = os.open(os.devnull, os.O_WRONLY)
os.dup2(null, 1)
os.dup2(null, 2)
try:
    bridge.run()
except KeyboardInterrupt:
    pass
"""


@dataclass
class ViewerServer:
    """A meshcat server process started by :func:`serve`, and the visualizer talking to it."""

    process: subprocess.Popen
    url: str
    zmq_url: str
    vis: Any = None

    def stop(self) -> None:
        """End the server process (and close this side's ZeroMQ socket)."""
        if self.vis is not None:
            with contextlib.suppress(Exception):
                self.vis.window.zmq_socket.close(linger=0)
            self.vis = None
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(5)


_SERVERS: dict[str, ViewerServer] = {}


def _read_line(proc: subprocess.Popen, deadline: float) -> str:
    """One line of the server's stdout (unbuffered, so select sees what is left)."""
    assert proc.stdout is not None
    buf = b""
    while not buf.endswith(b"\n"):
        left = deadline - time.monotonic()
        if left <= 0:
            raise RuntimeError("the meshcat server did not start within the time limit")
        ready, _, _ = select.select([proc.stdout], [], [], left)
        if ready:
            ch = os.read(proc.stdout.fileno(), 1)
            if not ch:
                raise RuntimeError(f"the meshcat server exited (status {proc.wait(5)})")
            buf += ch
    return buf.decode("utf-8").strip()


def _start_server(port: int | None, timeout: float = 30.0, page: str = ""
                  ) -> tuple[subprocess.Popen, str, str]:
    """Start the meshcat server process (serving ``page`` at ``/static/`` if given, else
    meshcat's own page); returns it, its ZeroMQ URL and its page's URL."""
    if port is not None and not (0 < int(port) < 65536):
        raise InputError(f"must be a port number 1..65535 (got {port})", field="--port")
    argv = [sys.executable, "-u", "-c", _SERVER_SCRIPT, "" if port is None else str(int(port))]
    if page:
        argv.append(page)
    with tempfile.TemporaryFile() as errors:  # what the server says before it goes quiet
        proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=errors, start_new_session=True)
        try:
            first = _read_line(proc, time.monotonic() + timeout)
            if first.startswith("error="):
                proc.wait(5)
                raise InputError(f"cannot serve on port {port}: {first[6:]}", field="--port")
            zmq_url = first.split("=", 1)[1]
            web_url = _read_line(proc, time.monotonic() + timeout).split("=", 1)[1]
        except RuntimeError as exc:
            errors.seek(0)
            tail = " ".join(errors.read().decode("utf-8", "replace").split()[-40:])
            _end(proc)
            raise RuntimeError(f"{exc}: {tail}" if tail else str(exc)) from None
        except BaseException:
            _end(proc)
            raise
    proc.stdout.close()  # the server's stdout is /dev/null from here on
    return proc, zmq_url, web_url


def _end(proc: subprocess.Popen) -> None:
    """Kill a server process that failed to start (if it still runs) and reap it."""
    if proc.poll() is None:
        proc.kill()
    proc.wait(5)
    if proc.stdout is not None:
        proc.stdout.close()


def live_page(view: Rollout) -> str:
    """meshcat's live viewer page (it connects to its server) with our overlay."""
    page = (Path(VIEWER_ROOT) / VIEWER_HTML).read_text(encoding="utf-8")
    return add_overlay(page, view)


def _start_viewer(view: Rollout, port: int | None, fps: float, detach: bool) -> ViewerServer:
    """Start a server, send it the scene and the animation, register it; returns it."""
    proc, zmq_url, url = _start_server(port, page=live_page(view))
    server = ViewerServer(process=proc, url=url, zmq_url=zmq_url)
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL itself
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        server.vis = vis
        vis.window.zmq_socket.setsockopt(zmq.RCVTIMEO, 60_000)
        vis.window.zmq_socket.setsockopt(zmq.LINGER, 0)
        build_scene(vis, view)
        if view.duration > 0:
            vis.set_animation(plan_animation(vis, view, fps=fps), play=True, repetitions=1)
    except BaseException:
        server.stop()
        raise
    _SERVERS[url] = server
    if not detach:
        atexit.register(server.stop)
    return server


def serve(plan: PlanLike, open_browser: bool = False, block: bool = True,
          port: int | None = None, fps: float = 30.0, detach: bool = False) -> str:
    """Serve the plan's playback with meshcat on 127.0.0.1; returns the page's URL.

    Starts a meshcat server process (web ``port``, or the first free one from 7000),
    sends it the scene and the animation (which plays whenever a browser connects) and,
    with ``block``, serves until Ctrl-C (or SIGTERM / SIGHUP), then stops the server and
    raises the :class:`KeyboardInterrupt` on (the command line says so in one line and
    exits 130, as every command does); if the server process ends by itself it returns
    the URL.  Without ``block`` it returns at once; the server runs until
    :func:`stop_server` or the end of this Python process (or, with ``detach``, until it is
    killed: its pid is logged).
    """
    view = as_rollout(plan)
    if not block:
        server = _start_viewer(view, port, fps, detach)
        log.info("meshcat viewer of %s at %s", view.source, server.url)
        if detach:
            pid = server.process.pid
            log.info("the viewer server keeps running (pid %d): stop it with `kill %d`",
                     pid, pid)
        if open_browser:
            webbrowser.open(server.url, new=2)
        return server.url
    previous = _interrupt_on_termination()
    url = ""
    try:
        server = _start_viewer(view, port, fps, detach=False)
        url = server.url
        log.info("meshcat viewer of %s at %s", view.source, url)
        if open_browser:
            webbrowser.open(url, new=2)
        log.info("press Ctrl-C to stop the viewer")
        while server.process.poll() is None:
            time.sleep(0.5)
        log.warning("the meshcat server exited (status %s)", server.process.returncode)
    except KeyboardInterrupt:
        log.info("viewer stopped")
        raise
    finally:
        if url:
            stop_server(url)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return url


def _interrupt_on_termination() -> dict[int, Any]:
    """Make SIGTERM and SIGHUP stop a blocking viewer as Ctrl-C does (main thread only).

    The server runs in its own session (so a terminal's Ctrl-C reaches only this process);
    without this, ``kill`` of the viewer would leave the server behind.  Returns the
    previous handlers.
    """
    def interrupt(signum, frame):
        handler = previous.get(signum)
        if callable(handler):  # the command line's own (it records which signal): chained
            handler(signum, frame)
        raise KeyboardInterrupt

    previous: dict[int, Any] = {}
    if threading.current_thread() is not threading.main_thread():
        return previous
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None:
            previous[sig] = signal.signal(sig, interrupt)
    return previous


def stop_server(url: str | None = None) -> None:
    """Stop the viewer server at ``url`` (None: every one this process started)."""
    urls = list(_SERVERS) if url is None else [url]
    for u in urls:
        server = _SERVERS.pop(u, None)
        if server is not None:
            server.stop()
