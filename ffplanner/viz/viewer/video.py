"""The viewer's scene as a GIF or an MP4, rendered headless with matplotlib.

Each frame is the scene seen from above (the motion is planar), drawn as the meshcat
viewer draws it and in its colours: obstacles, goal region, the trees' end-effector points,
the end-effector trace (faint: all of it; dark: so far), the space manipulator's bodies
(base orange, links blue) and its DEM, with the title (scenario, seed, status), the goal,
a legend and the time readout.  Frames are 1/``fps`` s of motion time apart; the last
frame (the final pose) is held for :data:`~ffplanner.viz.viewer.scene.HOLD_S` seconds.

Axes: x right, y up, metres, inertial frame (origin = system CoM), equal scales.
GIFs are written with Pillow (one palette for the whole clip), MP4s (H.264, yuv420p) with
the ffmpeg of the ``imageio-ffmpeg`` package.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon

from ffplanner.core.kinematics import dem_joint_positions, end_effector
from ffplanner.errors import InputError
from ffplanner.output import atomic_path
from ffplanner.plans.plan import PlanLike, Rollout, as_rollout
from ffplanner.viz.figures import goal_region
from ffplanner.viz.tree_drawing import arm_polylines, goal_discs, is_tree_scenario, leaf_traces
from ffplanner.viz.viewer.scene import (
    COLORS,
    HOLD_S,
    body_poses,
    final_summary,
    goal_summary,
    legend_entries,
    plan_title,
    sample_times,
    scene_bounds,
)

log = logging.getLogger(__name__)

__all__ = ["FRAME_SIZE", "render_frames", "write_gif", "write_mp4", "output_path"]

#: (width, height) [px] of the frames (multiples of 16, as H.264 likes)
FRAME_SIZE = (576, 576)
_DPI = 96
_MAX_FRAMES = 1500


def _c(key: str) -> str:
    return f"#{COLORS[key]:06x}"


def _legend_handles(view: Rollout) -> list:
    """Proxy artists for the figure legend, the same entries as the viewer's legend."""
    handles = []
    for key, label, colors in legend_entries(view):
        if key == "sm":
            handles.append(Patch(facecolor=_c("base"), edgecolor=_c("link"), lw=2.5,
                                 label=label))
        elif key == "dem":
            handles.append(Line2D([], [], color=_c("dem"), lw=3, marker="o", ms=3,
                                  label=label))
        elif key.startswith("tree-"):
            handles.append(Line2D([], [], color=f"#{colors[0]:06x}", marker="o", ms=4,
                                  ls="none", label=label))
        elif key == "trace":
            handles.append(Line2D([], [], color=_c("path"), lw=1.2, label=label))
        elif key == "ee":
            handles.append(Line2D([], [], color=_c("ee"), marker="o", ms=6, mec="0.3",
                                  ls="none", label=label))
        elif key == "goal":
            handles.append(Patch(facecolor=_c("goal"), alpha=0.5, label=label))
        else:
            handles.append(Patch(facecolor=_c("obstacle"), label=label))
    return handles


class _FrameRenderer:
    """One figure: the still parts drawn once, the moving ones blitted over them per frame."""

    def __init__(self, view: Rollout, size: tuple[int, int]) -> None:
        self.view = view
        w, h = size
        self.fig = Figure(figsize=(w / _DPI, h / _DPI), dpi=_DPI)
        self.canvas = FigureCanvasAgg(self.fig)
        self.fig.suptitle(plan_title(view), fontsize=12, fontweight="bold", y=0.985)
        self.fig.text(0.5, 0.945, goal_summary(view), ha="center", fontsize=7.5)
        self.fig.text(0.5, 0.922, final_summary(view), ha="center", fontsize=7.5)
        ax = self.ax = self.fig.add_axes((0.1, 0.2, 0.86, 0.69))
        self._draw_still(ax)
        self.fig.legend(handles=_legend_handles(view), loc="lower center", ncol=2,
                        fontsize=7, frameon=False, bbox_to_anchor=(0.5, 0.0))
        self._make_moving(ax)
        self.canvas.draw()
        self.background = self.canvas.copy_from_bbox(self.fig.bbox)

    def _draw_still(self, ax) -> None:
        view, sc = self.view, self.view.scenario
        for o in sc.obstacles:
            ax.add_patch(Polygon(o.polygon, closed=True, facecolor=_c("obstacle"), zorder=2))
        centre, radius = goal_region(sc)
        ax.add_patch(Circle(tuple(centre), radius, facecolor=_c("goal"), alpha=0.5,
                            edgecolor=_c("goal"), zorder=1))
        for _, c, r in goal_discs(sc)[1:]:  # a tree: the other named leaves' goals
            ax.add_patch(Circle(tuple(c), r, facecolor=_c("goal"), alpha=0.5,
                                edgecolor=_c("goal"), zorder=1))
        for name, pts in view.trees.items():
            if len(pts):
                color = f"#{COLORS.get(name, COLORS['tree_other']):06x}"
                ax.scatter(pts[:, 0], pts[:, 1], s=5, color=color, linewidths=0, alpha=0.8,
                           zorder=1, rasterized=True)
        n1 = view.model.n_bodies
        self.trace = end_effector(view.dem, view.states[:, :n1])
        ax.plot(self.trace[:, 0], self.trace[:, 1], color=_c("path"), lw=0.8, alpha=0.25,
                zorder=3)
        if is_tree_scenario(sc):  # every leaf's trace, faint
            for _, tr in leaf_traces(sc, view.states[:, :n1]):
                ax.plot(tr[:, 0], tr[:, 1], color=_c("path"), lw=0.8, alpha=0.25, zorder=3)
        ax.plot([0.0], [0.0], marker="+", color="0.3", ms=8, zorder=3)
        # equal scales: the limits take the axes' own width / height ratio
        lo, hi = scene_bounds(view)
        centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * 1.06 + 0.01
        box = ax.get_position()
        ratio = (box.width * self.fig.get_figwidth()) / (box.height * self.fig.get_figheight())
        half = np.maximum(half, [half[1] * ratio, half[0] / ratio])
        ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
        ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
        ax.set_xlabel("x [m]", fontsize=8)
        ax.set_ylabel("y [m]", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, alpha=0.5)

    def _make_moving(self, ax) -> None:
        model = self.view.model
        self.bodies = []
        for i, body in enumerate(model.bodies):
            color = _c("base") if i == 0 else _c("link")
            self.bodies.append(ax.add_patch(Polygon(body.shape, closed=True, facecolor=color,
                                                    edgecolor="0.15", lw=0.6, zorder=5,
                                                    animated=True)))
        self.dem_line, = ax.plot([], [], color=_c("dem"), lw=2.0, marker="o", ms=3, alpha=0.9,
                                 zorder=6, animated=True)
        self.done, = ax.plot([], [], color=_c("path"), lw=1.2, zorder=4, animated=True)
        self.ee, = ax.plot([], [], marker="o", ms=6, color=_c("ee"), mec="0.3", ls="none",
                           zorder=7, animated=True)
        self.clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", ha="left",
                             fontsize=10, family="monospace", zorder=8, animated=True,
                             bbox=dict(facecolor="white", alpha=0.8, edgecolor="none"))

    def frame(self, i: int, end: bool) -> np.ndarray:
        """The (H, W, 3) uint8 picture at step ``i`` (``end``: the final pose)."""
        view = self.view
        n1 = view.model.n_bodies
        q = view.states[i:i + 1, :n1]
        origins, phi, joints = body_poses(view, q)
        for b, (body, patch) in enumerate(zip(view.model.bodies, self.bodies)):
            c, s = math.cos(phi[0, b]), math.sin(phi[0, b])
            patch.set_xy(body.shape @ np.array([[c, s], [-s, c]]) + origins[0, b])
        if is_tree_scenario(view.scenario):  # each arm's joints, NaN between the arms
            arms = [pts for _, pts in arm_polylines(view.scenario, q[0])]
            J = np.vstack([np.vstack([a, [[np.nan, np.nan]]]) for a in arms])
            tips = np.array([a[-1] for a in arms])
        else:
            J = dem_joint_positions(view.dem, q[0])
            tips = J[-1:]
        self.dem_line.set_data(J[:, 0], J[:, 1])
        self.done.set_data(self.trace[:i + 1, 0], self.trace[:i + 1, 1])
        self.ee.set_data(tips[:, 0], tips[:, 1])
        T = view.duration
        t = float(view.times[i])
        self.clock.set_text(f"t = {t:5.2f} s / {T:.2f} s" + ("  (end)" if end else ""))
        self.canvas.restore_region(self.background)
        for a in (*self.bodies, self.done, self.dem_line, self.ee, self.clock):
            self.ax.draw_artist(a)
        self.canvas.blit(self.fig.bbox)
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()


def render_frames(plan: PlanLike, fps: float = 15.0, size: tuple[int, int] = FRAME_SIZE,
                  max_frames: int = _MAX_FRAMES) -> Iterator[tuple[np.ndarray, float]]:
    """The plan's frames, each (H, W, 3) uint8 with its display time [s].

    One frame per 1/``fps`` s of motion time (``fps`` lowered if more than ``max_frames``
    would be needed) plus the final state; every frame shows for 1/fps s, the last one for
    1/fps + HOLD_S.  ``size`` = (width, height) [px].
    """
    view = as_rollout(plan)
    idx, _, fps = sample_times(view, float(fps), int(max_frames))
    r = _FrameRenderer(view, size)
    for k, i in enumerate(idx):
        last = k == len(idx) - 1
        yield r.frame(int(i), end=last), 1.0 / fps + (HOLD_S if last else 0.0)


def output_path(path: str | os.PathLike, suffix: str, flag: str) -> Path:
    """``path`` as an output file ending in ``suffix`` in an existing folder, else an
    :class:`InputError` naming ``flag``."""
    from ffplanner.errors import output_file

    out = output_file(str(path), flag)
    assert out is not None
    if out.suffix.lower() != suffix:
        raise InputError(f"must end in {suffix}", source=str(out), field=flag)
    return out


def write_gif(plan: PlanLike, path: str | os.PathLike, fps: float = 15.0,
              size: tuple[int, int] = FRAME_SIZE) -> Path:
    """Write the plan's playback as an animated GIF (loops); returns its path.

    One palette (from the first frame) for every frame, so colours do not flicker.
    """
    from PIL import Image

    out = output_path(path, ".gif", "--gif")
    view = as_rollout(plan)
    frames: list = []
    durations: list[int] = []
    palette = None
    elapsed, shown = 0.0, 0  # s of clip so far; ms given to the frames so far
    for rgb, seconds in render_frames(view, fps=fps, size=size):
        img = Image.fromarray(rgb)
        if palette is None:
            palette = img.quantize(colors=255, method=Image.Quantize.MEDIANCUT)
        frames.append(img.quantize(palette=palette, dither=Image.Dither.NONE))
        # GIF delays are in 10 ms units: round the clock, not each delay, so the clip
        # keeps real time (browsers slow down delays under 20 ms)
        elapsed += seconds
        ms = max(20, 10 * int(round(100 * elapsed)) - shown)
        durations.append(ms)
        shown += ms
    with atomic_path(out) as tmp:  # whole or not at all
        frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                       duration=durations, loop=0, optimize=False, disposal=1)
    log.info("wrote %s (%d frames, %.1f MB)", out, len(frames), out.stat().st_size / 1e6)
    return out


def write_mp4(plan: PlanLike, path: str | os.PathLike, fps: float = 30.0,
              size: tuple[int, int] = FRAME_SIZE) -> Path:
    """Write the plan's playback as an H.264 MP4 at ``fps`` (the last frame repeated for
    the hold); returns its path."""
    import imageio_ffmpeg

    out = output_path(path, ".mp4", "--mp4")
    view = as_rollout(plan)
    writer = None
    count = 0
    with atomic_path(out) as tmp:  # whole or not at all
        try:
            for rgb, seconds in render_frames(view, fps=fps, size=size):
                if writer is None:
                    h, w = rgb.shape[:2]
                    writer = imageio_ffmpeg.write_frames(
                        str(tmp), (w, h), fps=fps, codec="libx264", pix_fmt_in="rgb24",
                        pix_fmt_out="yuv420p", quality=7, macro_block_size=16,
                        ffmpeg_log_level="error")
                    writer.send(None)  # start ffmpeg
                for _ in range(max(1, int(round(seconds * fps)))):
                    writer.send(np.ascontiguousarray(rgb))
                    count += 1
        finally:
            if writer is not None:
                writer.close()
    log.info("wrote %s (%d frames at %g fps, %.1f MB)", out, count, fps,
             out.stat().st_size / 1e6)
    return out

