"""The ``ffplanner`` command line.

Exit status: 0 solved / done, 1 searched and found no path, 2 bad input (one line on
stderr, no traceback, nothing written), 130 interrupted by Ctrl-C (143 by SIGTERM; one line,
no partial file).
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import sys
from pathlib import Path

from ffplanner.errors import InputError, output_dir, output_file
from ffplanner.output import write_text

log = logging.getLogger("ffplanner")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit 2."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _cmd_dem(args: argparse.Namespace) -> int:
    from ffplanner.cli.model_tools import urdf_options
    from ffplanner.model.dem import compute_dem, format_dem_table
    from ffplanner.model.loading import load_model
    from ffplanner.model.treedem import format_tree_dem_table

    model = load_model(args.model, urdf_options=urdf_options(args))
    if model.is_tree:
        print(f"DEM of the tree {model.name}: a virtual base link at the system CoM, one "
              "DEM chain per arm, the arms coupled (docs/two-arms.md)")
        print(format_tree_dem_table(compute_dem(model), decimals=args.decimals))
        return 0
    print(f"DEM of {model.name} (eq. 1; m'_1 is arbitrary, shown as the base mass)")
    dem = compute_dem(model)
    print(format_dem_table(dem, decimals=args.decimals))
    if model.name == "uarm-e":
        print(f"note: eq. (1) gives W_3 = {dem.W[2]:.5f} m and l_c3 = {dem.lc[2]:.5f} m exactly; "
              "the paper's Table 3 prints them rounded up as 0.201 and 0.089")
    return 0


def _cmd_urdf(args: argparse.Namespace) -> int:
    from ffplanner.cli.model_tools import urdf_options
    from ffplanner.model.loading import load_model
    from ffplanner.model.urdf_write import write_urdfs

    model = load_model(args.model, urdf_options=urdf_options(args))
    for path in write_urdfs(model, output_dir(args.out_dir, "--out-dir")):
        print(path)
    return 0


_OPTION_FLAGS = ("algorithm", "metric", "integrator", "dt", "max_nodes", "time_limit")


def _run_options(args: argparse.Namespace, scenario):
    """(overrides, PlannerOptions) of ``plan`` / ``check``: scenario, --set, then flags."""
    from ffplanner.cli.support import planner_overrides

    flags = {key: getattr(args, key, None) for key in _OPTION_FLAGS}
    entry = _registered(args)
    return planner_overrides(scenario, args.set, flags, preset=getattr(args, "preset", None),
                             settings=None if entry is None else dict(entry.settings))


def _registered(args: argparse.Namespace):
    """The registry entry of ``--planner`` (None: ours with the scenario's options)."""
    name = getattr(args, "planner", None)
    if name is None:
        return None
    from ffplanner.planners.registry import get_planner

    return get_planner(name)


def _plan_baseline(args: argparse.Namespace, scenario, entry):
    """``plan --planner`` with an OMPL planner: its own budget (``--time-limit``, default
    10 s), no options of ours."""
    from ffplanner.planners.registry import Budget, solve

    ours = [f for f in _OPTION_FLAGS if f != "time_limit"]  # --time-limit: OMPL's budget
    given = [f for f in ("set", "preset", *ours) if getattr(args, f, None)]
    if given:
        raise InputError(f"{entry.name} is an {entry.family} planner: it takes no planner "
                         f"options (got --{given[0].replace('_', '-')})", field="--planner")
    budget = Budget(time_budget=args.time_limit or 10.0)
    return solve(scenario, planner=entry.name, seed=args.seed, budget=budget,
                 jobs=getattr(args, "jobs", 1))


def _cmd_check(args: argparse.Namespace) -> int:
    """Validate a scenario as ``plan`` does before searching; a summary, no search."""
    import numpy as np

    from ffplanner.cli.model_tools import urdf_options
    from ffplanner.cli.scenario_tools import check_scenario
    from ffplanner.cli.support import compile_notice
    from ffplanner.problem.scenario import load_scenario

    scenario = load_scenario(args.scenario, urdf_options=urdf_options(args))
    _, opts = _run_options(args, scenario)
    compile_notice(sys.stderr.isatty())
    for line in check_scenario(scenario, opts, np.random.default_rng(args.seed)):
        print(line)
    return 0


def _cmd_new(args: argparse.Namespace) -> int:
    """Write a commented scenario template (a copy of ``--from``); never overwrite."""
    import yaml

    from ffplanner.cli.scenario_tools import scenario_template
    from ffplanner.problem.scenario import BUILTIN_SCENARIOS, load_scenario, scenario_from_dict

    path = output_file(args.path, "SCENARIO")
    if path.exists():
        raise InputError("exists; not overwritten (choose another name, or delete it first)",
                         source=str(path))
    scenario = load_scenario(args.origin)
    origin = (f"the built-in scenario {args.origin}" if args.origin in BUILTIN_SCENARIOS
              else f"{scenario.source}")
    text = scenario_template(scenario, origin)
    # the template must load as it stands, from its new folder
    scenario_from_dict(yaml.safe_load(text), source=str(path), base_dir=path.parent)
    with open(path, "x", encoding="utf-8") as fh:
        fh.write(text)
    print(f"{path}: a copy of {origin}, every field commented; check it with "
          f"`ffplanner check {path}`")
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    import time

    from ffplanner.cli.model_tools import urdf_options
    from ffplanner.cli.support import PlanProgress, compile_notice, plural
    from ffplanner.planners.rrt import plan
    from ffplanner.problem.scenario import load_scenario

    out = output_file(args.out, "--out")
    plot = output_file(args.plot, "--plot")
    html = output_file(args.html, "--html")
    scenario = load_scenario(args.scenario, urdf_options=urdf_options(args))
    # validate before any search (bad options: exit 2, nothing written)
    from ffplanner.cli.robust import check_robust_options

    check_robust_options(args)
    entry = _registered(args)
    t0 = time.perf_counter()
    if entry is not None and entry.family != "ffplanner":
        result = _plan_baseline(args, scenario, entry)
    else:
        overrides, opts = _run_options(args, scenario)
        compile_notice(not args.quiet)
        progress = None if args.quiet or args.jobs > 1 else PlanProgress(
            opts.max_nodes, time_limit=getattr(args, "time_limit", None))
        try:
            result = plan(scenario, seed=args.seed, options=overrides, progress=progress,
                          jobs=args.jobs)
        finally:
            if progress is not None:
                progress.close()
    status = 0 if result.solved else 1
    if args.refine and result.solved:
        from ffplanner.cli.refine import refine_planned

        result, status = refine_planned(result, scenario, args)
    st = result.stats
    if "tree_nodes" in st:
        line = (f"{result.status}: {st['nodes']} nodes ({st['tree_nodes'][0]} + "
                f"{st['tree_nodes'][1]} in the last trees), {st['iterations']} iterations, "
                f"{plural(st['restarts'], 'restart')}, {st['time_s']:.2f} s")
    else:  # a baseline's search
        line = (f"{result.status} ({entry.name}): {st.get('nodes', 0)} nodes, "
                f"{st.get('time_s', 0.0):.2f} s")
    if result.solved:
        c = result.checks
        line += (f"; {len(result.controls)} controls, {result.duration:.1f} s of motion, "
                 f"goal error {c['goal_error_m'] * 1000:.2f} mm, final rate "
                 f"{c['final_max_rate']:.4f} rad/s")
        if "base_attitude_error_rad" in c:
            line += f", attitude error {c['base_attitude_error_rad']:.4f} rad"
        line += ", " + clearance_summary(c)
        if "base_attitude_range" in c:
            lo, hi = c["base_attitude_range"]
            line += f", base attitude in [{lo:.4f}, {hi:.4f}] rad"
        if "continuous" in c:
            line += f", DOP853 check {'passed' if c['continuous']['ok'] else 'FAILED'}"
    else:
        line += f": {result.message}"
    print(line)
    if args.robust is not None and result.solved:
        from ffplanner.cli.robust import robust_planned

        robust_planned(result, args)
    if out is not None:
        write_text(out, result.to_json() + "\n")  # whole or not at all
        log.info("wrote %s", out)
    if plot is not None:
        from ffplanner.viz.figures import plan_figure

        plan_figure(result.to_dict(), plot)
        log.info("wrote %s", plot)
    if html is not None:
        from ffplanner.viz.viewer import write_html

        write_html(result, html)
        log.info("wrote %s", html)
    log.debug("total %.2f s", time.perf_counter() - t0)
    return status


def _mm(value: float | None) -> str:
    return "none near (free space)" if value is None or value == float("inf") else \
        f"{value * 1000:.2f} mm"


def clearance_summary(checks: dict) -> str:
    """What each clearance of a plan is: the sampled one to the obstacles (at every
    integration step) and the certified one (a proven bound over the continuous motion,
    obstacles and self pairs, naming the pair that sets it)."""
    pair = (checks.get("continuous") or {}).get("certified_weakest_pair") or ""
    kind = "self" if pair and "obstacle" not in pair else "obstacle" if pair else ""
    where = f", set by {pair} ({kind})" if pair else ""
    return (f"obstacle clearance {_mm(checks.get('min_clearance_m'))} (sampled at every "
            f"step), certified clearance {_mm(checks.get('certified_clearance_m'))} "
            f"(obstacles and self pairs, continuous motion{where})")


def _cmd_bench(args: argparse.Namespace) -> int:
    import datetime

    from ffplanner.bench.campaign import (
        campaign_stats,
        check_db_path,
        format_table,
        run_campaign,
        stats_document,
    )
    from ffplanner.cli.support import compile_notice
    from ffplanner.problem.scenario import load_scenario

    if args.dask is not None and args.workers is not None:
        raise InputError("cannot be used with --workers (they are mutually exclusive)",
                         field="--dask")
    for seconds in args.within or []:
        if not math.isfinite(seconds) or seconds <= 0:
            raise InputError(f"must be finite and > 0 (got {seconds!r})", field="--within")
    check_db_path(args.db)  # bad input before any search, nothing written
    if args.ompl_log is not None:
        from ffplanner.bench.ompl_log import check_log_path

        check_log_path(args.ompl_log)
    scenarios = [load_scenario(name) for name in (args.scenario or [None])]
    if args.fly_through:  # each scenario beside its fly-through twin, in one run
        from ffplanner.problem.scenario import fly_through

        scenarios = [v for sc in scenarios for v in (sc, fly_through(sc))]
    names = [sc.name for sc in scenarios]
    if len(set(names)) != len(names):
        raise InputError(f"a scenario is given twice ({', '.join(names)})", field="SCENARIO")
    planners = args.planner or ["birrt"]
    compile_notice(not args.quiet)
    documents = []
    for scenario in scenarios:
        started = datetime.datetime.now()
        trials = run_campaign(scenario, planners, args.trials, db_path=args.db,
                              workers=1 if args.workers is None else args.workers,
                              max_nodes=args.max_nodes, seed0=args.seed0,
                              progress=not args.quiet, time_budget=args.time_budget,
                              time_limit=args.time_limit, cpu_limit=args.cpu_limit,
                              dask=args.dask)
        if args.ompl_log is not None:
            _write_bench_log(args, scenario, trials, started, several=len(scenarios) > 1)
        stats = campaign_stats(trials, within=sorted({*(args.within or []),
                                                      args.time_budget}))
        if args.json:
            documents.append(stats_document(scenario.name, stats, trials))
        else:
            print(f"{scenario.name}: {args.trials} trials per planner, seeds {args.seed0}.."
                  f"{args.seed0 + args.trials - 1}, budget {args.max_nodes} nodes (ours), "
                  + (f"{args.time_budget:g} s (ompl-*, fixed-base)" if args.cpu_limit is None
                     else f"{args.cpu_limit:g} s of CPU time per trial (all)"))
            # the paper's own row belongs to the paper's task only
            paper = scenario.name in ("paper_task", "paper_task-fly")
            print(format_table(stats, include_paper=paper))
            if len(scenarios) > 1:
                print()
    if args.json:
        from ffplanner.output import dumps

        print(dumps(documents[0] if len(documents) == 1 else documents, indent=2))
    return 0


def _write_bench_log(args: argparse.Namespace, scenario, trials, started, several: bool
                     ) -> None:
    """The campaign of one scenario as an OMPL benchmark log (``FILE`` or, with several
    scenarios, ``FILE`` with the scenario name before its suffix)."""
    import json
    from pathlib import Path

    from ffplanner.bench.ompl_log import write_ompl_log

    path = Path(args.ompl_log)
    if several:
        path = path.with_name(f"{path.stem}.{scenario.name}{path.suffix or '.log'}")
    planners = " ".join(dict.fromkeys(args.planner or ["birrt"]))
    write_ompl_log(path, scenario.name, trials, seed0=args.seed0, date=started,
                   setup_text=(
                       f"ffplanner bench: scenario {scenario.name} ({scenario.source})\n"
                       f"planners: {planners}\n"
                       f"{args.trials} trials per planner, seeds {args.seed0}.."
                       f"{args.seed0 + args.trials - 1}\n"
                       f"max_nodes {args.max_nodes} (ours), time_budget "
                       f"{args.time_budget:g} s (ompl-*, fixed-base)\n"
                       f"scenario planner options: "
                       f"{json.dumps(scenario.planner, sort_keys=True, default=str)}"))


def _text_file(path: str) -> None:
    """A plan file must be UTF-8 text: a binary file is a one-line error naming it."""
    from ffplanner.model.loading import read_text

    p = Path(path)
    if p.is_file():
        read_text(p)


def _cmd_plot(args: argparse.Namespace) -> int:
    from ffplanner.cli.verdicts import report_display
    from ffplanner.plans.plan import as_rollout
    from ffplanner.viz.files import save_figures

    _text_file(args.plan)
    view = as_rollout(args.plan)  # validates (one-line errors) and re-simulates, once
    for path in save_figures(view, output_dir(args.out, "--out")):
        print(path)
    return report_display(view)


def _add_check_and_new(sub, scenarios: str) -> None:
    """The ``check`` and ``new`` subcommands."""
    from ffplanner.cli.model_tools import add_urdf_options
    from ffplanner.cli.support import nonneg_int

    c = sub.add_parser("check", help="validate a scenario without planning (exit 0 or 2)")
    c.add_argument("scenario", help=f"scenario YAML or built-in name ({scenarios})")
    c.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="planner options as for `plan` (checked too)")
    c.add_argument("--preset", metavar="NAME", help="a named set of planner options, as for "
                   "`plan`")
    c.add_argument("--seed", type=nonneg_int, default=0,
                   help="seed of the inverse kinematics that roots the goal tree")
    add_urdf_options(c)
    c.set_defaults(func=_cmd_check)

    n = sub.add_parser("new", help="write a commented scenario template to start from")
    n.add_argument("path", metavar="SCENARIO.yaml", help="the file to write (never overwritten)")
    n.add_argument("--from", dest="origin", default="paper_task", metavar="SCENARIO",
                   help=f"the scenario to copy: a built-in ({scenarios}) or a file "
                   "(default: paper_task)")
    n.set_defaults(func=_cmd_new)


def _add_plan_command(sub, scenarios: str) -> None:
    """``ffplanner plan``: its arguments (docs/cli.md)."""
    from ffplanner.cli.model_tools import add_urdf_options
    from ffplanner.cli.support import nonneg_int, pos_int

    pl = sub.add_parser("plan", help="plan a torque sequence (default: the paper task)")
    pl.add_argument("scenario", nargs="?", default=None,
                    help=f"scenario YAML or built-in name ({scenarios}; default paper_task)")
    pl.add_argument("--seed", type=nonneg_int, default=0,
                    help="seed of the planner's random generator (>= 0; default 0)")
    pl.add_argument("--jobs", type=pos_int, default=1, metavar="N",
                    help="N independent searches in processes from the seed's stream; the "
                    "plan of the lowest-index one that solves (default 1)")
    pl.add_argument("--out", help="write the plan JSON here")
    pl.add_argument("--plot", help="write the trees + path figure (PNG) here")
    pl.add_argument("--html", help="write a self-contained meshcat playback HTML here")
    pl.add_argument("--algorithm", choices=None, help="birrt (default) or rrt")
    pl.add_argument("--metric", help="default or paper")
    pl.add_argument("--integrator", help="rk4 (default) or euler")
    pl.add_argument("--dt", type=float, help="integration step [s]")
    pl.add_argument("--max-nodes", dest="max_nodes", type=int, help="node budget")
    pl.add_argument("--time-limit", dest="time_limit", type=float, metavar="S",
                    help="wall-clock limit of the search [s] (default: none)")
    pl.add_argument("--set", action="append", metavar="KEY=VALUE",
                    help="any planner option, e.g. --set k=7 (repeatable)")
    pl.add_argument("--preset", metavar="NAME",
                    help="a named set of planner options under --set and the flags: paper "
                    "(the paper's algorithm as written, docs/paper-preset.md)")
    pl.add_argument("--planner", metavar="NAME",
                    help="a registered planner, as for bench (default birrt with the "
                    "scenario's options; ompl-* take no planner options)")
    pl.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    from ffplanner.cli.robust import add_plan_robust_options

    add_plan_robust_options(pl)
    from ffplanner.cli.refine import add_plan_refine_options

    add_plan_refine_options(pl)
    add_urdf_options(pl)
    pl.set_defaults(func=_cmd_plan)


def _add_bench_command(sub) -> None:
    """``ffplanner bench``: its arguments (docs/cli.md)."""
    from ffplanner.cli.support import nonneg_int
    from ffplanner.planners.registry import planner_names

    b = sub.add_parser("bench", help="a benchmark campaign of seeded trials, stored in SQLite")
    b.add_argument("scenario", nargs="*", default=None,
                   help="scenario YAMLs or built-in names, one campaign each (default: the "
                   "paper task); with several, --json prints a list of documents and "
                   "--ompl-log FILE writes FILE.<scenario>.log per scenario")
    b.add_argument("--trials", type=int, required=True, help="trials (seeds) per planner")
    b.add_argument("--planner", nargs="+", action="extend", metavar="NAME",
                   help="registered planners (repeatable; default birrt): "
                   f"{', '.join(planner_names())} (docs/cli.md)")
    b.add_argument("--workers", type=int, default=None, help="worker processes (default: 1)")
    b.add_argument("--dask", metavar="ADDRESS",
                   help="run the trials on the Dask cluster of this scheduler address, e.g. "
                   "tcp://host:8786 (not with --workers)")
    b.add_argument("--db", help="SQLite results file (resumable; finished trials are skipped)")
    b.add_argument("--json", action="store_true", help="print a JSON document of the stats")
    b.add_argument("--ompl-log", dest="ompl_log", metavar="FILE",
                   help="also write the campaign as an OMPL benchmark log (for "
                   "ompl_benchmark_statistics and Planner Arena)")
    b.add_argument("--max-nodes", dest="max_nodes", type=int, default=25000,
                   help="node budget per trial (the paper's: 25000)")
    b.add_argument("--time-budget", dest="time_budget", type=float, default=10.0,
                   help="seconds per trial of the ompl-* and fixed-base planners (ours "
                   "ignore it)")
    b.add_argument("--time-limit", dest="time_limit", type=float, metavar="S",
                   help="wall-clock cap of each trial of our planners [s] (default: none)")
    b.add_argument("--cpu-limit", dest="cpu_limit", type=float, metavar="S",
                   help="process CPU-time cap of every trial [s], independent of the "
                   "machine's load: ours beside the node budget, OMPL's in place of "
                   "--time-budget (not fixed-base; default: none)")
    b.add_argument("--fly-through", dest="fly_through", action="store_true",
                   help="also run each scenario with its goal's max_rate dropped (named "
                   "SCENARIO-fly): the fly-through criterion, side by side in one run")
    b.add_argument("--within", type=float, nargs="+", metavar="S",
                   help="also count the trials solved within these seconds (the table "
                   "always has the --time-budget column)")
    b.add_argument("--seed0", type=nonneg_int, default=0, help="first seed (>= 0)")
    b.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    b.set_defaults(func=_cmd_bench)


def build_parser() -> argparse.ArgumentParser:
    from ffplanner._version import __version__
    from ffplanner.cli.export import add_export_command
    from ffplanner.cli.model_tools import add_model_command, add_urdf_options
    from ffplanner.cli.view import add_view_command
    from ffplanner.model.loading import MODEL_NAMES
    from ffplanner.problem.scenario import BUILTIN_SCENARIOS

    models = ", ".join(MODEL_NAMES)
    scenarios = ", ".join(BUILTIN_SCENARIOS)
    p = _Parser(prog="ffplanner", description="Plan collision-free, dynamically feasible "
                "motions (torque sequences) for free-floating planar space manipulators.",
                epilog=f"built-in models: {models}; built-in scenarios: {scenarios}.  "
                "Exit status: 0 solved / done, 1 searched and found no path, 2 bad input.  "
                "`ffplanner COMMAND -h` for a command's options; docs/cli.md.")
    p.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    p.add_argument("--version", action="version", version=f"ffplanner {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    d = sub.add_parser("dem", help="print the DEM table (the paper's Table 3 for UARM-E)")
    d.add_argument("model", nargs="?", default="uarm-e",
                   help=f"model YAML, URDF or built-in name ({models}; default uarm-e)")
    d.add_argument("--decimals", type=int, default=4)
    add_urdf_options(d)
    d.set_defaults(func=_cmd_dem)

    u = sub.add_parser("urdf", help="write the SM and DEM URDFs of a model")
    u.add_argument("model", nargs="?", default="uarm-e",
                   help=f"model YAML, URDF or built-in name ({models}; default uarm-e)")
    u.add_argument("--out-dir", default=".", help="folder for <name>_sm.urdf, <name>_dem.urdf")
    add_urdf_options(u)
    u.set_defaults(func=_cmd_urdf)
    add_model_command(sub)

    _add_plan_command(sub, scenarios)
    _add_bench_command(sub)
    _add_check_and_new(sub, scenarios)

    pt = sub.add_parser("plot", help="the paper's figures (Figs. 6-9) from a plan file")
    pt.add_argument("plan")
    pt.add_argument("--out", default=".", help="folder for trees.png, path.png, timeseries.png")
    pt.set_defaults(func=_cmd_plot)

    from ffplanner.cli.refine import add_refine_command

    add_view_command(sub)
    add_export_command(sub)
    add_refine_command(sub)

    from ffplanner.cli.tasks import add_tasks_command
    add_tasks_command(sub)

    from ffplanner.cli.track import add_track_command
    add_track_command(sub)

    from ffplanner.cli.workspace import add_workspace_command
    add_workspace_command(sub, scenarios)
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); returns the exit status.

    Ctrl-C or SIGTERM at any point: one line on stderr, status 130 (143), no partial file;
    run as the ``ffplanner`` program (``argv`` None) the process then exits at once."""
    from ffplanner.cli.signals import exit_status, interrupts, report

    script = argv is None
    with interrupts() as stop:  # Ctrl-C and SIGTERM: one line, 128 + signal, no partial file
        try:
            return _main(sys.argv[1:] if argv is None else list(argv))
        except InputError as exc:
            sys.stderr.write(f"ffplanner: error: {exc}\n")
            return 2
        except KeyboardInterrupt:
            report(stop)
            if script:  # every file is already whole or removed: skip the slow teardown
                sys.stdout.flush()
                os._exit(exit_status(stop))
            return exit_status(stop)


def _main(argv: list[str]) -> int:
    parser = build_parser()
    if not [a for a in argv if a not in ("-v", "--verbose")]:
        parser.print_help()  # no command: what a user asked for, the commands
        return 0
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    # our INFO lines (what was written), not other packages' (matplotlib's font cache)
    logging.getLogger("ffplanner").setLevel(logging.DEBUG if args.verbose else logging.INFO)
    return int(args.func(args))
