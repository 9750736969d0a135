"""One's own robot on the command line: the URDF import options of ``dem``, ``urdf``,
``plan``, ``check`` and ``model export`` (``--default-joint-limits``,
``--default-torque-limit``), and ``ffplanner model export MODEL --out FILE.yaml``: the
model file (the format of docs/model-format.md) of a URDF or any model, to read or edit."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ffplanner.errors import InputError

__all__ = ["add_urdf_options", "urdf_options", "add_model_command", "model_yaml"]


def add_urdf_options(parser: argparse.ArgumentParser) -> None:
    """``--default-joint-limits LO HI`` and ``--default-torque-limit NM``."""
    parser.add_argument("--default-joint-limits", dest="default_joint_limits", nargs=2,
                        type=float, metavar=("LO", "HI"),
                        help="a URDF model's range [rad] for joints without one (over its "
                        "ARM.urdf.yaml; docs/model-format.md)")
    parser.add_argument("--default-torque-limit", dest="default_torque_limit", type=float,
                        metavar="NM", help="a URDF model's torque limit [N m] for joints "
                        "without an effort (over its ARM.urdf.yaml)")


def urdf_options(args: argparse.Namespace) -> dict[str, Any]:
    """The URDF import options given on the command line (checked)."""
    out: dict[str, Any] = {}
    limits = getattr(args, "default_joint_limits", None)
    if limits is not None:
        lo, hi = limits
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise InputError(f"must be finite with LO < HI (got {lo:g} {hi:g})",
                             field="--default-joint-limits")
        out["default_joint_limits"] = (lo, hi)
    tmax = getattr(args, "default_torque_limit", None)
    if tmax is not None:
        if not math.isfinite(tmax) or tmax <= 0:
            raise InputError(f"must be finite and > 0 (got {tmax:g})",
                             field="--default-torque-limit")
        out["default_torque_limit"] = tmax
    return out


def model_yaml(model, origin: str) -> str:
    """The model file text of ``model`` (loads back to the same parameters)."""
    import yaml

    body = yaml.safe_dump(model.to_dict(), sort_keys=False, default_flow_style=None,
                          width=96)
    return (f"# {model.name}: exported by `ffplanner model export` from {origin}\n"
            "# (format: docs/model-format.md; shapes as polygons in body frames, metres)\n"
            + body)


def _cmd_export(args: argparse.Namespace) -> int:
    import yaml

    from ffplanner.errors import output_file
    from ffplanner.model.arm import model_from_dict
    from ffplanner.model.loading import load_model
    from ffplanner.output import write_text

    out = output_file(args.out, "--out")
    if out.exists() and not args.force:
        raise InputError("exists; not overwritten (--force to replace it)", source=str(out),
                         field="--out")
    model = load_model(args.model, urdf_options=urdf_options(args))
    text = model_yaml(model, args.model)
    again = model_from_dict(yaml.safe_load(text), source=str(out))  # loads as it stands
    assert again.to_dict() == model.to_dict()
    write_text(out, text)
    print(f"{out}: the model {model.name} ({model.n_actuated} joints) from {args.model}; "
          f"use it as `model: {out.name}` in a scenario")
    return 0


def add_model_command(subparsers) -> argparse.ArgumentParser:
    """``ffplanner model export MODEL --out FILE.yaml``."""
    m = subparsers.add_parser("model", help="model files: export a URDF (or any model) as "
                              "a model YAML")
    sub = m.add_subparsers(dest="model_command", required=True, parser_class=type(m))
    e = sub.add_parser("export", help="write the model YAML of a URDF or model")
    e.add_argument("model", help="model YAML, URDF or built-in name")
    e.add_argument("--out", required=True, metavar="FILE.yaml", help="the model file to write")
    e.add_argument("--force", action="store_true", help="replace --out if it exists")
    add_urdf_options(e)
    e.set_defaults(func=_cmd_export)
    return m
