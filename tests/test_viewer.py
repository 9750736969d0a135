"""The meshcat viewer without a browser: plan loading, scene, animation, HTML, server, CLI.

The plans here are built by hand (no planner run): the paper task with a few
constant-torque controls, states from :class:`BatchPropagator`, fake trees.
"""

from __future__ import annotations

import argparse
import base64
import json
import re
import socket
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import umsgpack

from ffplanner.cli.view import add_view_command, cli_view
from ffplanner.core.integrators import BatchPropagator
from ffplanner.core.kinematics import build_sm
from ffplanner.errors import InputError
from ffplanner.plans.plan import Control, Plan
from ffplanner.problem.scenario import load_scenario
from ffplanner.viz import viewer
from ffplanner.viz.viewer import server as vserver

#: (tau_2, tau_3) [N m] and steps of dt = 1 ms: 6 s of motion that swings the arm and
#: turns the base by ~0.7 rad (well inside the 0.1 N m limits)
HAND_CONTROLS = [((-0.010, -0.002), 2000), ((0.010, 0.002), 2000), ((0.0, 0.006), 1000),
                 ((0.0, -0.006), 1000)]

EXPECTED_PATHS = {
    "/meshcat/ffplanner/sm/base", "/meshcat/ffplanner/sm/link2", "/meshcat/ffplanner/sm/link3",
    "/meshcat/ffplanner/dem/link1", "/meshcat/ffplanner/dem/link2",
    "/meshcat/ffplanner/dem/link3", "/meshcat/ffplanner/obstacles/obstacle_0",
    "/meshcat/ffplanner/goal", "/meshcat/ffplanner/trees/forward",
    "/meshcat/ffplanner/trees/backward", "/meshcat/ffplanner/path", "/meshcat/ffplanner/ee",
    "/meshcat/ffplanner/com",
}
ANIMATED = {"/meshcat/ffplanner/sm/base", "/meshcat/ffplanner/sm/link2",
            "/meshcat/ffplanner/sm/link3", "/meshcat/ffplanner/dem/link1",
            "/meshcat/ffplanner/dem/link2", "/meshcat/ffplanner/dem/link3",
            "/meshcat/ffplanner/ee"}


def hand_plan(controls=HAND_CONTROLS, integrator: str = "rk4", dt: float = 0.001,
              status: str = "solved", seed: int = 0) -> Plan:
    """A Plan of the paper task with constant-torque controls and fake trees."""
    sc = load_scenario("paper_task")
    prop = BatchPropagator(sc.dem, dt=dt, method=integrator)
    x = sc.start_state
    ctrls, states, ee = [], [], []
    for tau, steps in controls:
        seg = prop.propagate(x, np.array(tau)[None], steps)[0]
        x = seg[-1]
        ctrls.append(Control(np.array(tau, dtype=float), steps))
        states.append(x)
        ee.append(build_sm(sc.model, sc.dem, x[:3]).end_effector)
    rng = np.random.default_rng(seed)
    goal = np.array(sc.goal.end_effector)
    fwd = np.vstack([build_sm(sc.model, sc.dem, sc.start_q).end_effector[None], *ee])
    fwd = np.vstack([fwd, fwd[rng.integers(0, len(fwd), 25)] + rng.normal(0, 0.03, (25, 2))])
    bwd = goal + rng.normal(0, 0.03, (20, 2))
    return Plan(status=status, scenario=sc.to_dict(), integrator=integrator, dt=dt,
                      start_state=sc.start_state, controls=ctrls,
                      states=np.array(states) if states else None, seed=seed,
                      trees={"forward": fwd, "backward": bwd})


def write_hand_plan(path: Path, **kw) -> Path:
    path.write_text(hand_plan(**kw).to_json())
    return path


def html_commands(html: str) -> list[dict]:
    """The meshcat commands inlined in a static HTML page, decoded."""
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"\)', html)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


_UUID_KEYS = {"uuid", "geometry", "material"}  # keys whose string values are uuids


def _strip_uuids(x):
    """``x`` without the per-object uuids (which differ from one build to the next)."""
    if isinstance(x, dict):
        return {k: _strip_uuids(v) for k, v in x.items()
                if not (k in _UUID_KEYS and isinstance(v, str))}
    if isinstance(x, list):
        return [_strip_uuids(v) for v in x]
    return x


# ----------------------------------------------------------------------------- plan


def test_plan_view_resimulates_every_step(view, plan_file):
    data = json.loads(plan_file.read_text())
    total = sum(c["steps"] for c in data["controls"])
    assert view.states.shape == (total + 1, 6)
    assert view.duration == pytest.approx(total * 0.001)
    np.testing.assert_array_equal(view.states[0], data["start_state"])
    ends = np.cumsum([c["steps"] for c in data["controls"]])
    np.testing.assert_allclose(view.states[ends], np.array(data["states"]), atol=1e-12)
    assert set(view.trees) == {"forward", "backward"}
    assert view.scenario.name == "paper_task"
    assert len(view.scenario.obstacles) == 1


def test_plan_view_accepts_result_dict_and_euler():
    plan = hand_plan(controls=[((0.01, 0.0), 300)], integrator="euler")
    a = viewer.as_rollout(plan)
    b = viewer.as_rollout(plan.to_dict())
    np.testing.assert_array_equal(a.states, b.states)
    assert a.integrator == "euler"
    np.testing.assert_allclose(a.states[-1], plan.states[-1], atol=1e-12)


def _corrupt(data: dict, what: str) -> dict:
    d = json.loads(json.dumps(data))
    if what == "format":
        d["format"] = "something/else"
    elif what == "no_controls":
        del d["controls"]
    elif what == "tau_length":
        d["controls"][0]["tau"] = [0.1]
    elif what == "steps":
        d["controls"][1]["steps"] = -3
    elif what == "dt":
        d["dt"] = 0
    elif what == "integrator":
        d["integrator"] = "leapfrog"
    elif what == "start_state":
        d["start_state"] = d["start_state"][:4]
    elif what == "scenario":
        d["scenario"]["model"]["bodies"][1]["mass"] = -1.0
    elif what == "scenario_type":
        d["scenario"] = [1, 2]
    elif what == "obstacle":
        d["scenario"]["obstacles"][0]["polygon"] = [[0, 0], [1, 1]]
    elif what == "trees":
        d["trees"]["forward"] = [[0.1, "x"]]
    return d


@pytest.mark.parametrize("what", ["format", "no_controls", "tau_length", "steps", "dt",
                                  "integrator", "start_state", "scenario", "scenario_type",
                                  "obstacle", "trees"])
def test_cli_view_malformed_plan_raises_input_error(tmp_path, plan_file, what):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(_corrupt(json.loads(plan_file.read_text()), what)))
    args = argparse.Namespace(plan=str(bad), html=str(tmp_path / "out.html"), no_block=True,
                              port=None)
    with pytest.raises(InputError) as exc:
        cli_view(args)
    msg = str(exc.value)
    assert str(bad) in msg and "\n" not in msg
    assert not (tmp_path / "out.html").exists()  # nothing written


@pytest.mark.parametrize("text", ["", "{not json", "[1, 2]"])
def test_cli_view_not_a_plan(tmp_path, text):
    bad = tmp_path / "bad.json"
    bad.write_text(text)
    args = argparse.Namespace(plan=str(bad), html=None, no_block=True, port=None)
    with pytest.raises(InputError, match="bad.json"):
        cli_view(args)
    with pytest.raises(InputError, match="cannot read"):
        cli_view(argparse.Namespace(plan=str(tmp_path / "missing.json"), html=None,
                                           no_block=True, port=None))


# ----------------------------------------------------------------------------- scene


def test_build_scene_adds_the_expected_paths(view):
    vis = viewer.offline_visualizer()
    paths = viewer.build_scene(vis, view)
    assert set(paths) == EXPECTED_PATHS
    objects = {p for t, p in vis.window.commands if t == "set_object"}
    assert EXPECTED_PATHS <= objects
    # the bodies start at the plan's start pose
    tree = vis.window.tree
    node = tree["meshcat"]["ffplanner"]["sm"]["base"]
    cmd = umsgpack.unpackb(node.transform)
    T = np.array(cmd["matrix"]).reshape(4, 4).T  # column-major in meshcat
    pose = build_sm(view.model, view.dem, view.states[0, :3])
    np.testing.assert_allclose(T[:2, 3], pose.base_position, atol=1e-12)
    assert np.arctan2(T[1, 0], T[0, 0]) == pytest.approx(pose.base_angle)
    # the base is orange, the links blue (the browser tests look for these colours)
    obj = umsgpack.unpackb(node.object)["object"]
    assert obj["materials"][0]["color"] == viewer.COLORS["base"]
    link = umsgpack.unpackb(tree["meshcat"]["ffplanner"]["sm"]["link2"].object)["object"]
    assert link["materials"][0]["color"] == viewer.COLORS["link"]


def test_plan_animation_frames_follow_the_motion(view):
    vis = viewer.offline_visualizer()
    viewer.build_scene(vis, view)
    anim = viewer.plan_animation(vis, view, fps=30)
    clips = {p.lower(): c for p, c in anim.clips.items()}
    assert set(clips) == ANIMATED
    base = clips["/meshcat/ffplanner/sm/base"]
    frames = base.tracks["position"].frames
    assert len(frames) == 182  # 6 s at 30 fps, both ends, and the end of the hold
    assert frames[-2] / base.fps == pytest.approx(view.duration)
    assert frames[-1] / base.fps == pytest.approx(view.duration + viewer.HOLD_S)
    # the last two keys = final SM pose (base position and attitude from Build SM): the
    # arm rests there for HOLD_S
    pose = build_sm(view.model, view.dem, view.states[-1, :3])
    for k in (-2, -1):
        np.testing.assert_allclose(base.tracks["position"].values[k][:2], pose.base_position,
                                   atol=1e-12)
        qx, qy, qz, qw = base.tracks["quaternion"].values[k]
        assert 2 * np.arctan2(qz, qw) == pytest.approx(pose.base_angle)
    assert base.tracks["position"].values[-3] != base.tracks["position"].values[-2]
    # the base moves and rotates
    yaw = [2 * np.arctan2(q[2], q[3]) for q in base.tracks["quaternion"].values]
    assert max(yaw) - min(yaw) > 0.5
    ee = clips["/meshcat/ffplanner/ee"].tracks["position"].values
    np.testing.assert_allclose(ee[-1][:2], pose.end_effector, atol=1e-12)
    # fewer frames when a cap is given
    few = viewer.plan_animation(vis, view, fps=30, max_frames=50)
    assert len(next(iter(few.clips.values())).tracks["position"].frames) <= 52
    still = viewer.plan_animation(vis, view, fps=30, hold=0.0)
    base = {p.lower(): c for p, c in still.clips.items()}["/meshcat/ffplanner/sm/base"]
    assert len(base.tracks["position"].frames) == 181


def test_write_html_is_self_contained(tmp_path, view):
    out = viewer.write_html(view, tmp_path / "play.html")
    html = out.read_text()
    assert out.stat().st_size > 100_000
    # the hand plan says solved and misses the goal: never titled "solved"
    assert "<title>ffplanner: paper_task · seed 0 · INVALID: " in html
    assert "· solved" not in html
    assert "new MeshCat.Viewer" in html and "viewer.connect" not in html
    assert not re.search(r'src="(http|//)', html)  # no external scripts
    cmds = html_commands(html)
    paths = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert EXPECTED_PATHS <= paths
    anims = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anims) == 1 and anims[0]["options"]["play"] is True
    assert {a["path"] for a in anims[0]["animations"]} == ANIMATED


def test_failed_plan_without_controls_shows_a_still_scene(tmp_path):
    plan = hand_plan(controls=[], status="failed")
    out = viewer.write_html(plan, tmp_path / "still.html")
    cmds = html_commands(out.read_text())
    assert not [c for c in cmds if c["type"] == "set_animation"]
    assert EXPECTED_PATHS <= {c["path"] for c in cmds}


def test_overlay_titles_the_plan_and_lists_what_the_scene_draws(view):
    html = viewer.scene_html(view)
    assert '<div id="ffplanner-title">paper_task · seed 0 · INVALID: ' in html
    assert '<div id="ffplanner-info">6.00 s of motion, 4 controls</div>' in html
    goal = re.search(r'<div id="ffplanner-goal">([^<]*)</div>', html).group(1)
    # the paper task asks for rest at the goal: the goal line says so, with units
    assert "within 10 mm of (0.377, 0.114) m" in goal and "rates ≤ 0.01 rad/s" in goal
    # the goal conditions at the re-simulated end, met or missed, with their values
    from ffplanner.plans.checks import goal_report

    r = goal_report(view.scenario, view.states[-1])
    final = re.search(r'<div id="ffplanner-final">([^<]*)</div>', html).group(1)
    assert final == (f"at the end: goal error {1000 * r.goal_error:.1f} mm "
                     f"{'✓' if r.position_ok else '✗'}, max rate {r.final_max_rate:.2g} "
                     f"rad/s {'✓' if r.rate_ok else '✗'}")
    assert r.goal_error > 0.01 and "✗" in final  # the hand-made motion misses the goal
    items = re.findall(r'<li data-key="([^"]+)" data-colors="([^"]+)">', html)
    keys = [k for k, _ in items]
    assert keys == ["sm", "dem", "tree-forward", "tree-backward", "trace", "ee", "goal",
                    "obstacle"]
    colors = {k: json.loads(c.replace("&quot;", '"')) for k, c in items}
    assert colors["sm"] == [viewer.COLORS["base"], viewer.COLORS["link"]]
    assert colors["tree-forward"] == [viewer.COLORS["forward"]]
    assert colors["tree-backward"] == [viewer.COLORS["backward"]]
    assert '<div id="ffplanner-time">t = 0.00 s / 6.00 s</div>' in html
    # the overlay's script runs after the page has made `viewer` (it reads its clock)
    assert html.index("new MeshCat.Viewer") < html.index("viewer.animator")


def test_overlay_of_a_failed_plan_and_an_attitude_goal():
    plan = hand_plan(controls=[], status="failed", seed=12).to_dict()
    plan["scenario"]["goal"].update(base_attitude=1.55, attitude_tolerance=0.05)
    del plan["trees"]["backward"]
    html = viewer.scene_html(plan)
    assert '<div id="ffplanner-title">paper_task · seed 12 · failed</div>' in html
    assert "base attitude 1.55 ± 0.05 rad" in html
    assert "tree-backward" not in html and 'data-key="tree-forward"' in html


def test_overlay_marks_the_goal_conditions_met(view):
    from ffplanner.core.kinematics import end_effector

    plan = hand_plan().to_dict()
    ee = end_effector(view.dem, view.states[-1, :3])
    plan["scenario"]["goal"] = {"end_effector": [float(v) for v in ee + [0.002, 0.0]],
                                "tolerance": 0.01, "max_rate": 5.0, "base_attitude":
                                float(view.states[-1, 0]) + 2 * np.pi - 0.01,
                                "attitude_tolerance": 0.05}
    final = re.search(r'<div id="ffplanner-final">([^<]*)</div>',
                      viewer.scene_html(plan)).group(1)
    assert final.startswith("at the end: goal error 2.0 mm ✓, max rate ")
    assert final.endswith("rad/s ✓, base attitude error 0.01 rad ✓")  # compared wrapped


def test_camera_looks_straight_down_with_x_to_the_right(view):
    vis = viewer.offline_visualizer()
    viewer.build_scene(vis, view)
    node = vis.window.tree["Cameras"]["default"]["rotated"]["<object>"]
    props = {p["property"]: p["value"] for p in map(umsgpack.unpackb, node.properties)}
    # meshcat's camera frame is y-up: (x, y_r, z_r) = world (x, z, -y)
    x, up, back = props["position"]
    world = np.array([x, -back, up])
    tilt = np.degrees(np.arccos(world[2] / np.linalg.norm(world)))
    assert tilt < 0.1  # looking down the z axis at the plane of motion
    assert world[1] < 0 and abs(x) < 1e-12  # off vertical towards -y only: +y is up on screen
    assert world[2] > 0.5  # high enough to see the 0.9 m wide scene with a 40 degree view
    assert props["fov"] == 40.0


def test_cli_view_html(tmp_path, plan_file):
    out = tmp_path / "play.html"
    args = argparse.Namespace(plan=str(plan_file), html=str(out), no_block=False, port=None)
    assert cli_view(args) == 1  # the hand plan misses its goal: INVALID
    assert out.stat().st_size > 100_000


# ----------------------------------------------------------------------------- server


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_offline_html_equals_the_servers_static_html(view):
    """The in-process OfflineWindow gives what meshcat's own server gives (up to uuids)."""
    import contextlib
    import io

    import meshcat

    proc, zmq_url, _ = vserver._start_server(None)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            vis = meshcat.Visualizer(zmq_url=zmq_url)
        viewer.build_scene(vis, view)
        vis.set_animation(viewer.plan_animation(vis, view), play=True, repetitions=1)
        served = vis.static_html()
        vis.window.zmq_socket.close(linger=0)
    finally:
        proc.terminate()
        proc.wait(10)
    off = viewer.offline_visualizer()
    viewer.build_scene(off, view)
    off.set_animation(viewer.plan_animation(off, view), play=True, repetitions=1)
    offline = off.static_html()
    assert len(served) == len(offline)
    assert _strip_uuids(html_commands(served)) == _strip_uuids(html_commands(offline))


def test_cli_view_no_block_serves_on_the_port(plan_file):
    port = _free_port()
    args = argparse.Namespace(plan=str(plan_file), html=None, no_block=True, port=port)
    try:
        assert cli_view(args) == 1  # the hand plan misses its goal: INVALID
        url = f"http://127.0.0.1:{port}/static/"
        assert url in vserver._SERVERS
        with urllib.request.urlopen(url, timeout=10) as r:
            page = r.read().decode()
        assert "MeshCat.Viewer" in page and "viewer.connect" in page
        # meshcat's live page with our overlay, after the viewer is made
        assert '<div id="ffplanner-title">paper_task · seed 0 · INVALID: ' in page
        assert page.index("viewer.connect") < page.index('id="ffplanner-time"')
        assert "<title>ffplanner: paper_task · seed 0 · INVALID: " in page
        with urllib.request.urlopen(url + "main.min.js", timeout=10) as r:
            assert r.status == 200  # meshcat's own files are still served
        # the port is taken now: a second server on it is bad input
        with pytest.raises(InputError, match="--port"):
            viewer.serve(plan_file, block=False, port=port)
    finally:
        viewer.stop_server()
    assert not vserver._SERVERS


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_cli_view_blocks_until_ctrl_c_then_stops_the_server(plan_file, signame):
    """``ffplanner view plan.json`` serves until Ctrl-C (or kill), then ends its server
    and exits as every interrupted command does: one line, 130 (143), no traceback."""
    import os
    import select
    import signal
    import subprocess
    import sys
    import time

    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "ffplanner", "view", str(plan_file),
                             "--port", str(port)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    url = f"http://127.0.0.1:{port}/static/"
    try:
        deadline = time.monotonic() + 60
        err = b""
        while b"press Ctrl-C" not in err:  # the scene is sent: it now serves until stopped
            assert time.monotonic() < deadline and proc.poll() is None, err.decode()
            if select.select([proc.stderr], [], [], 1.0)[0]:
                err += os.read(proc.stderr.fileno(), 65536)
        assert url in err.decode()
        with urllib.request.urlopen(url, timeout=10) as r:
            assert r.status == 200
        time.sleep(0.5)
        assert proc.poll() is None  # still serving: it blocks
        proc.send_signal(getattr(signal, signame))
        status = proc.wait(30)
        err += proc.stderr.read()
        assert status == 128 + getattr(signal, signame), err.decode()
        said = err.decode()
        assert "Traceback" not in said, said
        assert said.count("ffplanner: interrupted (") == 1, said
    finally:
        if proc.poll() is None:  # SIGTERM first: the viewer then stops its server too
            proc.terminate()
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(10)
    with pytest.raises(OSError):
        urllib.request.urlopen(url, timeout=5)


def test_add_view_command_parses_the_documented_options(tmp_path, plan_file):
    parser = argparse.ArgumentParser(prog="ffplanner")
    add_view_command(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["view", str(plan_file), "--html", str(tmp_path / "p.html")])
    assert args.func is cli_view
    assert (args.plan, args.no_block, args.port) == (str(plan_file), False, None)
    assert args.func(args) == 1 and (tmp_path / "p.html").is_file()  # drawn, INVALID
    args = parser.parse_args(["view", "p.json", "--no-block", "--port", "7100"])
    assert (args.no_block, args.port, args.html) == (True, 7100, None)
