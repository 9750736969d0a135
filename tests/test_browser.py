"""The meshcat playback in a real browser: Debian's chromium, headless, with WebGL.

Two ways of driving it:

* the chromium command line (``--screenshot`` after a ``--virtual-time-budget``) on the
  self-contained HTML file: the page renders the scene (the WebGL canvas shows the orange
  base and the blue links) and the animation moves the robot between two times;
* the DevTools protocol (over tornado's websocket client, which meshcat already needs) on
  the HTML file and on the live server's page: the scene's objects exist with their
  colours, the animation clock advances in real time, and seeking the animation puts the
  base where Build SM says it is at that time; the overlay (title, legend, time readout)
  is there and follows the clock, the camera looks straight down, and the final pose is
  held at the end.

Nothing is skipped: without chromium, or if it cannot start, the tests fail saying why
(install Debian's ``chromium`` package).
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import json
import os
import shutil
import signal
import subprocess
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from tornado.websocket import websocket_connect

from ffplanner.core.kinematics import build_sm
from ffplanner.viz import viewer

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
         "--mute-audio", "--window-size=800,600"]
WIDTH, HEIGHT = 800, 600
START_TIMEOUT = 60.0  # s
CALL_TIMEOUT = 60.0  # s

# a JavaScript expression for the meshcat scene node of ``path`` (no side effects, unlike
# viewer.scene_tree.find, which creates missing nodes)
_NODE_JS = """((path) => {{ let n = viewer.scene_tree;
  for (const k of path) {{ n = n && n.children[k]; }} return n; }})({path})"""


def _node(*path: str) -> str:
    return _NODE_JS.format(path=json.dumps(["meshcat", "ffplanner", *path]))


def chromium_exe() -> str:
    exe = os.environ.get("FFPLANNER_CHROMIUM") or shutil.which("chromium") \
        or shutil.which("chromium-browser")
    if not exe:
        pytest.fail("chromium not found: the browser tests need Debian's chromium package "
                    "(apt-get install -y chromium), or FFPLANNER_CHROMIUM=/path/to/chromium",
                    pytrace=False)
    return exe


# ----------------------------------------------------------------------------- pixels


def colour_counts(png: Path) -> dict[str, int]:
    """Pixels of the robot's colours (orange base, blue links) and of anything non-background."""
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape[:2] == (HEIGHT, WIDTH), f"screenshot is {img.shape[1]}x{img.shape[0]}"
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    orange = (r > 170) & (g > 60) & (g < 190) & (b < 90) & (r - b > 120)
    blue = (b > 150) & (b - r > 80) & (b - g > 50)
    grey = (np.abs(r - g) < 12) & (np.abs(g - b) < 12)
    return {"orange": int(orange.sum()), "blue": int(blue.sum()),
            "coloured": int((~grey).sum()), "distinct": len(np.unique(img.reshape(-1, 3), axis=0))}


def orange_mask(png: Path) -> np.ndarray:
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 170) & (g > 60) & (g < 190) & (b < 90) & (r - b > 120)


def assert_renders_robot(png: Path) -> dict[str, int]:
    c = colour_counts(png)
    assert c["distinct"] > 50, f"{png.name}: the canvas looks blank ({c})"
    # the base box (0.30 m square) and the links (4 cm wide) at this camera distance
    assert c["orange"] > 8000, f"{png.name}: no orange base in the screenshot ({c})"
    assert c["blue"] > 2500, f"{png.name}: no blue links in the screenshot ({c})"
    return c


# ----------------------------------------------------------------------------- chromium


def cli_screenshot(url: str, out: Path, budget_ms: int, tmp: Path) -> Path:
    """``chromium --headless --screenshot`` of ``url`` after ``budget_ms`` of virtual time."""
    profile = tmp / f"profile-{out.stem}"
    cmd = [chromium_exe(), *FLAGS, f"--user-data-dir={profile}", f"--screenshot={out}",
           f"--virtual-time-budget={budget_ms}", url]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120,
                           stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired) as exc:
        pytest.fail(f"chromium could not take a screenshot: {exc}", pytrace=False)
    if r.returncode != 0 or not out.is_file():
        pytest.fail(f"chromium could not take a screenshot (exit {r.returncode}): "
                    f"{r.stderr[-800:]}", pytrace=False)
    return out


class Browser:
    """Headless chromium driven over the DevTools protocol on one page."""

    def __init__(self, tmp: Path) -> None:
        self.tmp = tmp
        profile = tmp / "profile-cdp"
        self.log_path = tmp / "chromium.log"
        self._log = open(self.log_path, "w")  # closed in close()
        try:
            self.proc = subprocess.Popen(
                [chromium_exe(), *FLAGS, f"--user-data-dir={profile}",
                 "--remote-debugging-port=0", "about:blank"],
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._log,
                start_new_session=True)
        except OSError as exc:
            pytest.fail(f"chromium cannot start: {exc}", pytrace=False)
        self.loop = asyncio.new_event_loop()
        self._id = 0
        try:
            port = self._devtools_port(profile / "DevToolsActivePort")
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=30) as r:
                targets = json.loads(r.read())
            ws_url = next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")
            self.ws = self.loop.run_until_complete(self._connect(ws_url))
            self.call("Page.enable")
            self.call("Emulation.setDeviceMetricsOverride", width=WIDTH, height=HEIGHT,
                      deviceScaleFactor=1, mobile=False)
        except BaseException:
            self.close()
            raise

    def _devtools_port(self, path: Path) -> int:
        deadline = time.monotonic() + START_TIMEOUT
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                break
            with contextlib.suppress(OSError, ValueError, IndexError):
                return int(path.read_text().split()[0])
            time.sleep(0.05)
        self._log.flush()
        tail = self.log_path.read_text()[-800:]
        pytest.fail(f"chromium did not start its DevTools server (exit {self.proc.poll()}): "
                    f"{tail}", pytrace=False)

    @staticmethod
    async def _connect(url: str):
        return await websocket_connect(url, max_message_size=256 << 20)

    def call(self, method: str, **params):
        """One DevTools command; returns its result (events in between are ignored)."""
        self._id += 1
        mid = self._id

        async def go():
            await self.ws.write_message(json.dumps({"id": mid, "method": method,
                                                    "params": params}))
            while True:
                msg = await asyncio.wait_for(self.ws.read_message(), CALL_TIMEOUT)
                if msg is None:
                    raise RuntimeError("the DevTools connection closed")
                data = json.loads(msg)
                if data.get("id") == mid:
                    if "error" in data:
                        raise RuntimeError(f"{method}: {data['error']}")
                    return data["result"]

        return self.loop.run_until_complete(go())

    def evaluate(self, expr: str):
        """The value of a JavaScript expression in the page (promises awaited)."""
        res = self.call("Runtime.evaluate", expression=expr, returnByValue=True,
                        awaitPromise=True)
        if "exceptionDetails" in res:
            raise RuntimeError(f"{expr[:80]}...: {res['exceptionDetails'].get('text')} "
                               f"{res['result'].get('description', '')}")
        return res["result"].get("value")

    def wait_for(self, expr: str, timeout: float = 60.0):
        """Poll ``expr`` until truthy (exceptions count as not yet); returns its value."""
        deadline = time.monotonic() + timeout
        last = None
        while time.monotonic() < deadline:
            try:
                value = self.evaluate(expr)
                if value:
                    return value
                last = value
            except RuntimeError as exc:
                last = exc
            time.sleep(0.1)
        raise AssertionError(f"timed out waiting for {expr[:120]!r} (last: {last})")

    def navigate(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def next_frames(self) -> None:
        self.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")

    def screenshot(self, out: Path) -> Path:
        data = self.call("Page.captureScreenshot", format="png")["data"]
        out.write_bytes(base64.b64decode(data))
        return out

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.call("Browser.close")
            self.proc.wait(10)
        with contextlib.suppress(Exception):
            self.ws.close()
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(10)
        self.loop.close()
        self._log.close()


# ----------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def html_file(view, tmp_path_factory) -> Path:
    return viewer.write_html(view, tmp_path_factory.mktemp("html") / "play.html")


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    b = Browser(tmp_path_factory.mktemp("chromium"))
    yield b
    b.close()


SCENE_LOADED = f"""(() => {{
  const base = {_node("sm", "base", "<object>")};
  const link = {_node("sm", "link2", "<object>")};
  if (!base || !link || !base.object.isMesh || !link.object.isMesh) return null;
  if (!(viewer.animator.duration > 0)) return null;
  return {{base: base.object.material.color.getHex(), link: link.object.material.color.getHex(),
          duration: viewer.animator.duration,
          webgl: !!viewer.renderer.getContext(),
          canvas: document.querySelector("canvas") !== null}};
}})()"""

BASE_POSE = f"""(() => {{ const o = {_node("sm", "base")}.object;
  return [o.position.x, o.position.y, o.quaternion.z, o.quaternion.w]; }})()"""


def _check_loaded(info: dict, view) -> None:
    assert info["webgl"] and info["canvas"], info
    assert info["base"] == viewer.COLORS["base"]
    assert info["link"] == viewer.COLORS["link"]
    # the motion, then the final pose held
    assert info["duration"] == pytest.approx(view.duration + viewer.HOLD_S, abs=1e-6)


OVERLAY = """(() => {
  const box = (id) => { const r = document.getElementById(id).getBoundingClientRect();
    return [r.left, r.top, r.right, r.bottom]; };
  const items = Array.from(document.querySelectorAll("#ffplanner-legend li")).map((li) => ({
    key: li.dataset.key, text: li.textContent.trim(),
    swatches: Array.from(li.querySelectorAll(".sw")).map(
      (s) => getComputedStyle(s).backgroundColor)}));
  return {title: document.getElementById("ffplanner-title").textContent,
          page_title: document.title, items: items,
          boxes: ["ffplanner-overlay", "ffplanner-legend", "ffplanner-time"].map(box),
          time: document.getElementById("ffplanner-time").textContent};
})()"""

# where points of meshcat's world frame (z up) land on the screen (normalized device
# coordinates, x right, y up), seen by the viewer's camera
PROJECT = """((pts) => {
  const world = viewer.scene_tree.children["meshcat"].object;
  world.updateMatrixWorld(true);
  viewer.camera.updateMatrixWorld(true);
  const V = viewer.camera.position.constructor;
  return pts.map(([x, y, z]) => {
    const p = new V(x, y, z).applyMatrix4(world.matrixWorld).project(viewer.camera);
    return [p.x, p.y];
  });
})"""

TIME_TEXT = 'document.getElementById("ffplanner-time").textContent'


def _css_rgb(color: int) -> str:
    return f"rgb({color >> 16 & 255}, {color >> 8 & 255}, {color & 255})"


def _check_overlay(info: dict, view) -> None:
    """Title (scenario, seed, status), legend (what the scene draws, in its colours), time
    readout: all inside the window, apart from each other."""
    # the hand plan says solved and misses its goal: the page says INVALID, not solved
    assert info["title"] == f"paper_task · seed 0 · {view.label}"
    assert info["title"].startswith("paper_task · seed 0 · INVALID: ")
    assert info["page_title"] == f"ffplanner: paper_task · seed 0 · {view.label} (6.00 s)"
    items = {i["key"]: i for i in info["items"]}
    assert list(items) == ["sm", "dem", "tree-forward", "tree-backward", "trace", "ee", "goal",
                           "obstacle"]
    assert items["sm"]["text"] == "space manipulator (base, links)"
    assert items["sm"]["swatches"] == [_css_rgb(viewer.COLORS["base"]),
                                       _css_rgb(viewer.COLORS["link"])]
    assert "DEM" in items["dem"]["text"]
    assert items["tree-forward"]["text"] == f"forward tree ({len(view.trees['forward'])} nodes)"
    assert items["tree-backward"]["swatches"] == [_css_rgb(viewer.COLORS["backward"])]
    assert items["trace"]["text"] == "end-effector trace"
    assert items["goal"]["text"] == "goal region"
    boxes = info["boxes"]
    for left, top, right, bottom in boxes:
        assert 0 <= left < right <= WIDTH and 0 <= top < bottom <= HEIGHT, boxes
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:  # no two overlap
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1], boxes


def _check_clock_runs(browser: Browser) -> None:
    """Replay from the start (the panel's reset + play): the animation time advances."""
    browser.evaluate("viewer.animator.reset(), viewer.animator.play(), true")
    t1 = browser.wait_for("viewer.animator.time > 0 && viewer.animator.time")
    time.sleep(1.0)
    t2 = browser.evaluate("viewer.animator.time")
    assert 0 < t1 < t2, (t1, t2)
    assert t2 - t1 > 0.4, f"the animation clock advanced only {t2 - t1:.3f} s in 1 s"


# ----------------------------------------------------------------------------- tests


def test_static_html_screenshots_show_the_robot_moving(html_file, tmp_path):
    """The chromium CLI renders the HTML file (no server): robot colours, motion over time."""
    url = html_file.as_uri()
    early = cli_screenshot(url, tmp_path / "early.png", 300, tmp_path)
    late = cli_screenshot(url, tmp_path / "late.png", 4300, tmp_path)
    assert_renders_robot(early)
    assert_renders_robot(late)
    moved = int((orange_mask(early) ^ orange_mask(late)).sum())
    assert moved > 3000, f"the base did not move between the screenshots ({moved} px changed)"


def test_static_html_animation_plays_and_seeks(browser, html_file, view, tmp_path):
    browser.navigate(html_file.as_uri())
    _check_loaded(browser.wait_for(SCENE_LOADED), view)
    _check_clock_runs(browser)
    # seek like the panel's time slider: the base is where Build SM puts it
    shots = {}
    for t in (0.5, 4.0):
        browser.evaluate(f"viewer.animator.pause(), viewer.animator.seek({t}), true")
        browser.next_frames()
        x, y, qz, qw = browser.evaluate(BASE_POSE)
        pose = build_sm(view.model, view.dem, view.states[round(t / view.dt), :3])
        np.testing.assert_allclose([x, y], pose.base_position, atol=1e-5)
        assert 2 * np.arctan2(qz, qw) == pytest.approx(pose.base_angle, abs=1e-5)
        shots[t] = browser.screenshot(tmp_path / f"seek_{t}.png")
        assert_renders_robot(shots[t])
    moved = int((orange_mask(shots[0.5]) ^ orange_mask(shots[4.0])).sum())
    assert moved > 3000, f"seeking did not move the base ({moved} px changed)"


def test_static_html_overlay_time_readout_and_top_down_camera(browser, html_file, view):
    browser.navigate(html_file.as_uri())
    _check_loaded(browser.wait_for(SCENE_LOADED), view)
    _check_overlay(browser.evaluate(OVERLAY), view)
    # the time readout follows the animation clock (seeking as the time slider does)
    browser.evaluate("viewer.animator.pause(), viewer.animator.seek(4.0), true")
    browser.wait_for(f"{TIME_TEXT} === 't = 4.00 s / 6.00 s'")
    # during the hold: the clock reads the end and the arm rests at the final pose
    browser.evaluate(f"viewer.animator.seek({view.duration + 0.6}), true")
    browser.next_frames()
    assert browser.wait_for(TIME_TEXT) == "t = 6.00 s / 6.00 s (end: final pose)"
    x, y, qz, qw = browser.evaluate(BASE_POSE)
    pose = build_sm(view.model, view.dem, view.states[-1, :3])
    np.testing.assert_allclose([x, y], pose.base_position, atol=1e-5)
    assert 2 * np.arctan2(qz, qw) == pytest.approx(pose.base_angle, abs=1e-5)
    # top-down: the point under the camera and the points above it project alike; +x is
    # right and +y up on the screen
    (o, px, py, pz), = [browser.evaluate(f"{PROJECT}({json.dumps(pts)})") for pts in
                        [[[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]]]
    assert np.hypot(*o) < 0.01  # the scene's centre is the screen's
    assert np.hypot(pz[0] - o[0], pz[1] - o[1]) < 1e-3
    assert px[0] - o[0] > 0.05 and abs(px[1] - o[1]) < 1e-3
    assert py[1] - o[1] > 0.05 and abs(py[0] - o[0]) < 1e-3
    # equal scales on the screen (4:3 window: NDC x spans 4/3 as many metres as NDC y)
    assert (px[0] - o[0]) * WIDTH == pytest.approx((py[1] - o[1]) * HEIGHT, rel=1e-3)


def test_live_server_page_renders_and_plays(browser, view, tmp_path):
    url = viewer.serve(view, block=False)
    try:
        assert url.startswith("http://127.0.0.1:")
        browser.navigate(url)
        _check_loaded(browser.wait_for(SCENE_LOADED), view)
        _check_overlay(browser.evaluate(OVERLAY), view)
        _check_clock_runs(browser)
        assert_renders_robot(browser.screenshot(tmp_path / "live.png"))
    finally:
        viewer.stop_server(url)
