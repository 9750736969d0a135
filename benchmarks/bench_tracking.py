"""Closed-loop execution under model error (issue 12): the paper task, every controller.

The plan is the planner's rest-to-rest plan of ``paper_task`` (``--plan-seed``, default 1),
or ``--plan FILE``.  At each mass-and-inertia error level (``--errors``, default 5 % and
10 %) ``--trials`` robots are drawn (trial i from ``numpy.random.default_rng([seed, i])``,
start angles off by U[-0.01, 0.01] rad), and each robot is flown by every controller: the
same robots for all (a paired comparison).  The table gives, per level and controller, the
share of trials that succeed (collision-free throughout, end-effector within the tolerance
and every rate within ``max_rate`` after the settle window), the median and largest final
end-effector error, the smallest obstacle clearance, the largest final rate and the
largest torque used (share of the limit).  The funnel figure (every trial's end-effector
path, open loop against the closed-loop controllers) is drawn at the largest level.

Usage::

    python benchmarks/bench_tracking.py [--trials 100] [--write BENCHMARKS.md]
        [--figure docs/tracking_funnel.png]
"""

from __future__ import annotations

import argparse
import datetime as _dt
import platform
import shlex
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import write_section  # noqa: E402

from ffplanner.planners.rrt import plan  # noqa: E402
from ffplanner.problem.scenario import load_scenario  # noqa: E402
from ffplanner.tracking.jacobians import dynamic_conditioning  # noqa: E402
from ffplanner.tracking.reference import make_reference  # noqa: E402
from ffplanner.tracking.trials import run_trials, summarize  # noqa: E402
from ffplanner.viz.tracking_figures import funnel_figure  # noqa: E402

SECTION = "tracking"
BEGIN = f"<!-- bench:{SECTION} -->"
END = f"<!-- /bench:{SECTION} -->"
CONTROLLERS = ("open-loop", "pd", "ddp")


def the_plan(args: argparse.Namespace):
    """The plan (a file, or the planner's) and a one-line description of where it came from."""
    if args.plan is not None:
        return args.plan, f"`{args.plan}`"
    res = plan(load_scenario("paper_task"), seed=args.plan_seed)
    if not res.solved:
        raise SystemExit(f"paper_task seed {args.plan_seed}: not solved ({res.message})")
    return res, f"the planner's `paper_task` plan, seed {args.plan_seed}"


def describe(ref, origin: str, quote: str | None = None) -> str:
    """The plan's line; ``quote``: its figures as the marked snippet of
    ``benchmarks/quoted_figures.py`` (checked against the planner by tests/test_quoted.py)."""
    c = ref.plan.checks
    smallest, cond = dynamic_conditioning(ref.scenario.dem, ref.x[ref.plan_steps, :3])
    cert = c.get("certified_clearance_m")
    figures = (f"{origin}: {ref.duration:.2f} s, torques up to "
               f"{100 * ref.plan_torque_share:.0f} % of the limits, sampled clearance "
               f"{1000 * c.get('min_clearance_m', float('nan')):.1f} mm"
               + (f" (certified {1000 * cert:.1f} mm)" if cert is not None else ""))
    if quote is not None:
        figures = f"<!-- quoted:tracking-plan -->{quote}<!-- /quoted:tracking-plan -->"
    return (f"Plan: {figures}"
            + f", goal error {1000 * c.get('goal_error_m', float('nan')):.2f} mm; at its end "
            f"the generalized Jacobian's smallest singular value is {1000 * smallest:.1f} "
            f"mm/rad (condition {cond:.0f}).")


def the_quote(args: argparse.Namespace, source) -> str | None:
    """The plan's figures as quote ``tracking-plan`` when it is that quote's plan."""
    import quoted_figures as qf

    q = qf.QUOTES.get("tracking-plan")
    if q is None or args.plan is not None or args.plan_seed != q["seed"]:
        return None
    sc = load_scenario(q["scenario"])
    return qf.render("tracking-plan", {"figures": qf.figures(source, sc.model.torque_limits)})


def run(args: argparse.Namespace) -> tuple[str, dict]:
    source, origin = the_plan(args)
    ref = make_reference(source, settle=args.settle, period=args.period)
    rows = ["| model error | controller | success | collisions | median error [mm] "
            "| max error [mm] | min clearance [mm] | max final rate [rad/s] "
            "| peak torque [x limit] |", "|---|---|---|---|---|---|---|---|---|"]
    funnels, t0 = {}, time.perf_counter()
    for level in args.errors:
        results = run_trials(ref, CONTROLLERS, args.trials, level, args.state_error,
                             args.torque_noise, seed=args.seed)
        for name, outcomes in results.items():
            s = summarize(outcomes)
            rows.append(f"| {100 * level:g} % | {name} | {s['succeeded']}/{s['trials']} "
                        f"({100 * s['success_share']:.0f} %) | {s['collisions']} "
                        f"| {1000 * s['median_final_error']:.2f} "
                        f"| {1000 * s['max_final_error']:.2f} "
                        f"| {1000 * s['min_clearance_m']:.2f} | {s['max_final_rate']:.4f} "
                        f"| {s['peak_torque_share']:.2f} |")
        funnels = results
    elapsed = time.perf_counter() - t0
    cmd = "python benchmarks/" + " ".join(shlex.quote(a) for a in
                                         [Path(sys.argv[0]).name, *sys.argv[1:]])
    head = (f"{BEGIN}\n## Closed-loop execution under model error (issue 12)\n\n"
            f"`{cmd}` on {platform.node()} ({platform.processor() or platform.machine()}), "
            f"{_dt.date.today()}: {args.trials} robots per error level (seed {args.seed}), "
            f"every mass and inertia scaled by U[1-E, 1+E], start angles off by "
            f"U[-{args.state_error:g}, {args.state_error:g}] rad, torque noise "
            f"{args.torque_noise:g} N m; RK4 at 1 ms, controller period "
            f"{1000 * ref.period:g} ms, settle {ref.settle:g} s; "
            f"{elapsed:.0f} s for {len(args.errors) * len(CONTROLLERS) * args.trials} "
            f"trials."
            + (" A check run: issue 12's table is `--trials 100`." if args.trials < 100 else "")
            + f"\n\n{describe(ref, origin, the_quote(args, source))}\n\n")
    figure = ""
    if args.figure is not None:
        figure = (f"\n\n![funnel]({args.figure}) `{args.figure}`: the end-effector paths "
                  f"at {100 * args.errors[-1]:g} % error (top) and where they end (bottom; "
                  "green: success).  The PD's end points spread along an arc about the "
                  "CoM: joint feedback brings the joints to the planned angles but cannot "
                  "undo the base's different turn (docs/tracking.md).")
    return head + "\n".join(rows) + figure + f"\n{END}\n", {"ref": ref, "funnels": funnels}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--errors", type=float, nargs="+", default=[0.05, 0.1])
    ap.add_argument("--state-error", type=float, default=0.01)
    ap.add_argument("--torque-noise", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=0, help="seed of the robots")
    ap.add_argument("--plan-seed", type=int, default=1)
    ap.add_argument("--plan", default=None, help="a plan file instead of the planner's")
    ap.add_argument("--settle", type=float, default=2.0)
    ap.add_argument("--period", type=float, default=0.01)
    ap.add_argument("--figure", type=Path, default=None, help="write the funnel PNG here")
    ap.add_argument("--write", type=Path, default=None, help="replace the section in FILE")
    args = ap.parse_args(argv)
    text, data = run(args)
    print(text)
    if args.figure is not None:
        funnel_figure(data["ref"], data["funnels"], path=args.figure,
                      title=f"paper task, {args.trials} robots at "
                            f"{100 * args.errors[-1]:g} % mass and inertia error, "
                            f"{args.state_error:g} rad start error")
    if args.write is not None:
        write_section(args.write, BEGIN, END, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
