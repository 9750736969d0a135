"""GIF and MP4 export of the viewer's scene (matplotlib frames, headless)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageSequence

from ffplanner.cli import main
from ffplanner.core.kinematics import build_sm
from ffplanner.viz import viewer
from ffplanner.viz.viewer.video import FRAME_SIZE, _FrameRenderer

W, H = FRAME_SIZE


def base_mask(rgb: np.ndarray) -> np.ndarray:
    """Pixels of the base's orange (0xFF8000), not the vermillion tree (0xD55E00)."""
    r, g, b = (rgb[..., i].astype(int) for i in range(3))
    return (r > 225) & (g > 100) & (g < 160) & (b < 60)


def base_pixel(view, k: int) -> np.ndarray:
    """Where the frame renderer puts the base CoM of state k: (column, row) [px]."""
    r = _FrameRenderer(view, FRAME_SIZE)
    x, y = r.ax.transData.transform(build_sm(view.model, view.dem,
                                             view.states[k, :3]).base_position)
    return np.array([x, H - y])


@pytest.fixture(scope="module")
def gif(view, tmp_path_factory):
    return viewer.write_gif(view, tmp_path_factory.mktemp("gif") / "play.gif", fps=5)


def test_gif_frames_size_and_timing(gif, view):
    im = Image.open(gif)
    assert im.format == "GIF" and im.size == (W, H) == (576, 576)
    durations = [f.info["duration"] for f in ImageSequence.Iterator(im)]  # (seeks im)
    assert len(durations) == im.n_frames == 31  # 6 s at 5 fps, both ends
    assert durations[:-1] == [200] * 30
    assert durations[-1] == 200 + 1000 * viewer.HOLD_S  # the final pose is held
    assert im.info.get("loop") == 0


def test_gif_shows_the_base_where_build_sm_puts_it(gif, view):
    im = Image.open(gif)
    for frame_no, step in ((0, 0), (30, len(view.times) - 1)):
        im.seek(frame_no)
        rgb = np.asarray(im.convert("RGB"))
        mask = base_mask(rgb)
        assert mask.sum() > 5000, f"frame {frame_no}: no orange base ({mask.sum()} px)"
        rows, cols = np.nonzero(mask)
        centroid = np.array([cols.mean(), rows.mean()])
        # the base is a square about its CoM (a link covers a corner of it: a few px)
        np.testing.assert_allclose(centroid, base_pixel(view, step), atol=6)
    im.seek(0)
    first = np.asarray(im.convert("RGB"))
    im.seek(30)
    last = np.asarray(im.convert("RGB"))
    assert (base_mask(first) ^ base_mask(last)).sum() > 2000  # the base moved and turned


def test_mp4_frames_size_and_hold(view, tmp_path):
    import imageio_ffmpeg

    out = viewer.write_mp4(view, tmp_path / "play.mp4", fps=10)
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    assert tuple(meta["size"]) == (W, H) and meta["fps"] == pytest.approx(10)
    frames = [np.frombuffer(f, dtype=np.uint8).reshape(H, W, 3) for f in reader]
    assert len(frames) == 61 + 10  # 6 s at 10 fps, both ends, then 1 s of the final pose
    assert np.abs(frames[-1].astype(int) - frames[-10].astype(int)).mean() < 1.0  # held
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 2.0  # moved


def test_failed_plan_without_motion_is_one_frame(tmp_path):
    from test_viewer import hand_plan

    out = viewer.write_gif(hand_plan(controls=[], status="failed"), tmp_path / "still.gif")
    im = Image.open(out)
    assert im.n_frames == 1 and im.info["duration"] == pytest.approx(1000 / 15 + 1000, abs=10)


def test_cli_view_gif_and_mp4(plan_file, tmp_path):
    gif, mp4 = tmp_path / "a.gif", tmp_path / "a.mp4"
    assert main(["view", str(plan_file), "--gif", str(gif), "--mp4", str(mp4),
                 "--fps", "4"]) == 1  # drawn; the hand plan is INVALID
    assert Image.open(gif).n_frames == 25
    assert mp4.read_bytes()[4:8] == b"ftyp"  # an MP4 container


@pytest.mark.parametrize("args", [["--gif", "{tmp}/a.png"], ["--mp4", "{tmp}/a.gif"],
                                  ["--gif", "{tmp}/no/a.gif"],
                                  ["--html", "{tmp}/a.html", "--gif", "{tmp}/a.mp4"]])
def test_cli_view_bad_output_writes_nothing(plan_file, tmp_path, capsys, args):
    flags = [a.format(tmp=tmp_path) for a in args]
    assert main(["view", str(plan_file), *flags]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and ("--gif" in err[0] or "--mp4" in err[0])
    assert list(tmp_path.iterdir()) == []
