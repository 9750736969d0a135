"""``ffplanner view``: serve a plan's playback, or write it as HTML, GIF or MP4.

Light to import (the viewer's modules load when the command runs), so the command line can
register the subcommand without loading meshcat.
"""

from __future__ import annotations

import argparse
import logging

log = logging.getLogger(__name__)

__all__ = ["cli_view", "add_view_command"]


def cli_view(args: argparse.Namespace) -> int:
    """``ffplanner view PLAN [--html FILE] [--gif FILE] [--mp4 FILE] [--no-block] [--port N]``.

    With ``--html``, ``--gif`` or ``--mp4`` writes those files and returns without
    serving; otherwise serves on 127.0.0.1 (``--no-block``: leaves the server running in
    the background and returns).  A bad plan file or output path raises
    :class:`~ffplanner.errors.InputError` before anything is written.  Returns 0, or 1 for
    a plan that says solved and fails its verification (shown titled ``INVALID: ...``).
    """
    from ffplanner.cli.verdicts import report_display
    from ffplanner.errors import output_file
    from ffplanner.plans.plan import as_rollout

    html = output_file(getattr(args, "html", None), "--html")
    gif, mp4 = getattr(args, "gif", None), getattr(args, "mp4", None)
    if gif or mp4:
        from ffplanner.viz.viewer.video import output_path

        gif = gif and output_path(gif, ".gif", "--gif")
        mp4 = mp4 and output_path(mp4, ".mp4", "--mp4")
    view = as_rollout(args.plan)
    if view.invalid:  # said before the server blocks
        report_display(view)
    fps = getattr(args, "fps", None)
    if html or gif or mp4:
        if html:
            from ffplanner.viz.viewer.html import write_html

            write_html(view, html, fps=fps or 30.0)
        if gif or mp4:
            from ffplanner.viz.viewer.video import write_gif, write_mp4

            if gif:
                write_gif(view, gif, fps=fps or 15.0)
            if mp4:
                write_mp4(view, mp4, fps=fps or 30.0)
        return report_display(view)
    from ffplanner.viz.viewer.server import serve

    no_block = bool(getattr(args, "no_block", False))
    url = serve(view, open_browser=bool(getattr(args, "open", False)), block=not no_block,
                port=getattr(args, "port", None), fps=fps or 30.0, detach=no_block)
    log.debug("viewer served at %s", url)
    return 1 if view.invalid else 0


def add_view_command(subparsers) -> argparse.ArgumentParser:
    """Add the ``view`` subcommand (calling :func:`cli_view`) to an argparse subparsers."""
    v = subparsers.add_parser("view", help="meshcat playback of a plan file in the browser, "
                              "or its HTML, GIF or MP4")
    v.add_argument("plan", help="plan JSON written by `ffplanner plan --out`")
    v.add_argument("--html", metavar="FILE",
                   help="write one self-contained HTML file instead of serving")
    v.add_argument("--gif", metavar="FILE",
                   help="write the playback as an animated GIF (top-down, headless)")
    v.add_argument("--mp4", metavar="FILE", help="write the playback as an H.264 MP4")
    v.add_argument("--port", type=int, default=None,
                   help="web port (default: the first free one from 7000)")
    v.add_argument("--no-block", action="store_true",
                   help="start the server in the background, print its URL and return")
    v.add_argument("--open", action="store_true", help="open the page in the web browser")
    v.add_argument("--fps", type=float, default=None,
                   help="frames per second of motion time (default: 30; 15 for --gif)")
    v.set_defaults(func=cli_view)
    return v
