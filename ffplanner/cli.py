"""The ``ffplanner`` command line.

Exit status: 0 solved / done, 1 searched and found no path, 2 bad input (one line on
stderr, no traceback, nothing written).
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from .errors import InputError

log = logging.getLogger("ffplanner")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit 2."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _cmd_dem(args: argparse.Namespace) -> int:
    from .dem import compute_dem, format_dem_table
    from .model import load_model

    model = load_model(args.model)
    print(f"DEM of {model.name} (eq. 1; m'_1 is arbitrary, shown as the base mass)")
    print(format_dem_table(compute_dem(model), decimals=args.decimals))
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from .model import load_model
    from .urdf import write_urdfs

    model = load_model(args.model)
    out = Path(args.out_dir)
    if out.exists() and not out.is_dir():
        raise InputError("is not a directory", source=str(out), field="--out-dir")
    out.mkdir(parents=True, exist_ok=True)
    for path in write_urdfs(model, out):
        print(path)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="ffplanner", description=__doc__.splitlines()[0])
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    d = sub.add_parser("dem", help="print the DEM table (the paper's Table 3 for UARM-E)")
    d.add_argument("model", nargs="?", default="uarm-e", help="model YAML, URDF or built-in name")
    d.add_argument("--decimals", type=int, default=4)
    d.set_defaults(func=_cmd_dem)

    u = sub.add_parser("urdf", help="write the SM and DEM URDFs of a model")
    u.add_argument("model", nargs="?", default="uarm-e")
    u.add_argument("--out-dir", default=".", help="folder for <name>_sm.urdf, <name>_dem.urdf")
    u.set_defaults(func=_cmd_urdf)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    try:
        return int(args.func(args))
    except InputError as exc:
        sys.stderr.write(f"ffplanner: error: {exc}\n")
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
