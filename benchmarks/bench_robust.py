"""Robust by default (issue 23): default plans flown closed-loop on perturbed robots.

Two reports, one script:

* ``funnel``: how far executions stray from the plan — per controller, the largest body
  deviation of every trial (:mod:`ffplanner.tracking.funnel`: the largest distance of a
  body vertex from where the plan puts it, over the whole execution) and how much
  clearance the trial lost against the plan.  This sizes the planner's default
  ``clearance`` margin (docs/options.md).
* ``refine``: each plan and its refinements (``--objectives``, default ``effort`` and
  ``robust``: least effort with the clearance costs asking for 1 cm more) flown alike:
  which objective buys robustness, at what effort (the default of ``plan --refine``).
* ``targets`` (the default): plans (no extra options, unless ``--set``) of ``--seeds``
  seeds of each built-in map and of ``--tasks`` random tasks (``benchmarks/tasks100``,
  one seed each), each flown by every ``--controller`` on ``--trials`` robots at every
  ``--errors`` level (every mass and inertia scaled by U[1-E, 1+E], start angles off by
  U[-0.01, 0.01] rad; trial i of plan seed s draws its robot from
  ``default_rng([robot_seed, i])``).  The table gives planning success at rest and, per
  map, level and controller, the share of executions that succeed and how many collide.

Planning runs on a node budget and a CPU cap (``--cpu-limit``, this process's CPU time,
independent of the machine's load); ``--workers`` processes share the jobs.

Usage::

    python benchmarks/bench_robust.py targets --seeds 20 --tasks 20 --trials 20 \
        --workers 2 --write BENCHMARKS.md
    python benchmarks/bench_robust.py funnel --seeds 3 --trials 10 --set clearance=0
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import multiprocessing as mp
import platform
import shlex
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import write_section  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MAPS = ("paper_task", "paper_task_attitude", "two_obstacles", "narrow_passage")
TASKS = ROOT / "benchmarks" / "tasks100"


def parse_set(items: list[str]) -> dict:
    """``KEY=VALUE`` pairs (YAML values) as planner options."""
    import yaml

    out = {}
    for item in items or []:
        key, _, value = item.partition("=")
        out[key.strip()] = yaml.safe_load(value)
    return out


def jobs(args: argparse.Namespace) -> list[dict]:
    """One job per plan: (label, scenario, seed)."""
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    out = [{"map": m, "scenario": m, "seed": s} for m in args.maps for s in seeds]
    tasks = sorted(TASKS.glob("task_*.yaml"))[: args.tasks]
    out += [{"map": "random tasks", "scenario": str(t), "seed": 0} for t in tasks]
    return out


def _cached(job: dict, args: argparse.Namespace) -> Path | None:
    """``--plans DIR``: where the job's plan is kept (made once, flown by every later run
    with the same DIR, so a controller change is measured on the same plans)."""
    if args.plans is None:
        return None
    args.plans.mkdir(parents=True, exist_ok=True)
    return args.plans / f"{job['map'].replace(' ', '_')}_{Path(job['scenario']).stem}" \
        f"_s{job['seed']}.json"


def fly(job: dict, args: argparse.Namespace) -> dict:
    """Plan one job and fly it (mode ``refine``: its refinements too): the planning
    outcome and one record per trial."""
    from ffplanner.planners.rrt import plan
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario(job["scenario"])
    opts = {**parse_set(args.set), "cpu_limit": args.cpu_limit}
    c0 = time.process_time()
    cached = _cached(job, args)
    if cached is not None and cached.exists():  # --plans DIR: fly the plan made before
        from ffplanner.plans.plan import Plan

        res = Plan.load(cached)
    else:
        res = plan(sc, seed=job["seed"], options=opts)
        if cached is not None:
            res.save(cached, include_trees=False)
    rec = {**job, "solved": res.solved, "plan_cpu_s": time.process_time() - c0,
           "nodes": res.stats.get("nodes"), "trials": []}
    if not res.solved:
        rec["message"] = res.message
        return rec
    rec["certified_clearance_m"] = res.checks["certified_clearance_m"]
    rec["min_clearance_m"] = res.checks["min_clearance_m"]
    rec["duration_s"] = res.duration
    variants = {"plan": res}
    if args.mode == "refine":
        from ffplanner.trajopt import RefinementFailed, refine

        for objective in args.objectives:
            c1 = time.process_time()
            try:
                variants[objective] = r = refine(res, objective=objective)
            except RefinementFailed as exc:
                rec.setdefault("refined", {})[objective] = {"ok": False, "reason": exc.reason}
                continue
            st = r.stats["refine"]
            rec.setdefault("refined", {})[objective] = {
                "ok": True, "cpu_s": time.process_time() - c1,
                "effort_share": st["effort_after"] / st["effort_before"],
                "certified_clearance_m": r.checks["certified_clearance_m"]}
    for variant, result in variants.items():
        rec["trials"] += fly_plan(result, sc, job, args, variant, rec)
    return rec


def fly_plan(result, sc, job: dict, args: argparse.Namespace, variant: str, rec: dict
             ) -> list[dict]:
    """Every controller and level of ``args`` on ``result``: one record per trial."""
    from ffplanner.tracking.funnel import clearance_loss, max_body_deviation
    from ffplanner.tracking.make import make_controller
    from ffplanner.tracking.reference import make_reference
    from ffplanner.tracking.simulate import simulate_trial
    from ffplanner.tracking.trials import trial_perturbation

    ref = make_reference(result)
    n1 = sc.model.n_bodies
    out = []
    for name in args.controller:
        c1 = time.process_time()
        ctrl = make_controller(name, ref, **(parse_set(args.ddp) if name == "ddp" else {}))
        for level in args.errors:
            for i in range(args.trials):
                p = trial_perturbation(args.robot_seed + 1000 * job["seed"], i, n1, level,
                                       args.state_error)
                t = simulate_trial(ctrl, p)
                funnel = args.mode == "funnel"
                out.append({
                    "variant": variant, "controller": name, "error": level,
                    "success": t.success, "collision_free": t.collision_free,
                    "min_clearance_m": t.min_clearance, "goal_error_m": t.final_error,
                    "trial": i, "missed": t._missed(),
                    "deviation_m": max_body_deviation(ref, t) if funnel else None,
                    "loss_m": clearance_loss(ref, t) if funnel else None})
        if variant == "plan":
            rec.setdefault("fly_cpu_s", {})[name] = time.process_time() - c1
    return out


def refine_table(records: list[dict], args: argparse.Namespace) -> str:
    """Per variant (the plan, each refinement objective): refinements certified, effort
    after / before, certified clearance, executions that succeed and collide."""
    rows = ["| variant | certified | effort after / before, median | certified clearance "
            "median / min [mm] | controller | executions ok | collisions |",
            "|---|---:|---:|---:|---|---:|---:|"]
    solved = [r for r in records if r["solved"]]
    for variant in ("plan", *args.objectives):
        if variant == "plan":
            made = [{"certified_clearance_m": r["certified_clearance_m"],
                     "effort_share": 1.0} for r in solved]
        else:
            made = [r["refined"][variant] for r in solved if r["refined"][variant]["ok"]]
        cert = [1000 * m["certified_clearance_m"] for m in made]
        effort = [m["effort_share"] for m in made]
        for name in args.controller:
            ts = [t for r in solved for t in r["trials"]
                  if t["variant"] == variant and t["controller"] == name]
            ok = sum(t["success"] for t in ts)
            coll = sum(not t["collision_free"] for t in ts)
            rows.append(f"| {variant} | {len(made)}/{len(solved)} | {_q(effort, .5):.3f} "
                        f"| {_q(cert, .5):.1f} / {min(cert, default=np.nan):.1f} | {name} "
                        f"| {ok}/{len(ts)} ({100 * ok / max(len(ts), 1):.1f} %) | {coll} |")
    return "\n".join(rows)


def _run(payload):
    job, args = payload
    return fly(job, args)


def run_all(args: argparse.Namespace) -> list[dict]:
    """Every job's record (``--json FILE``: also appended to ``FILE.jsonl`` as it ends)."""
    todo = [(j, args) for j in jobs(args)]
    out = []
    if args.json is not None:
        args.json.with_suffix(".jsonl").write_text("")
    if args.workers > 1:
        with mp.get_context("spawn").Pool(args.workers) as pool:
            for rec in pool.imap_unordered(_run, todo):
                out.append(rec)
                _progress(rec, len(out), len(todo), args)
    else:
        for item in todo:
            out.append(_run(item))
            _progress(out[-1], len(out), len(todo), args)
    return out


def _progress(rec: dict, done: int, total: int, args: argparse.Namespace) -> None:
    if args.json is not None:
        with args.json.with_suffix(".jsonl").open("a") as fh:
            fh.write(json.dumps(rec) + "\n")
    ok = sum(t["success"] for t in rec["trials"])
    sys.stderr.write(f"[{done}/{total}] {rec['map']} seed {rec['seed']}: "
                     f"{'solved' if rec['solved'] else 'FAILED'}, {ok}/{len(rec['trials'])} "
                     f"executions ok\n")


def _q(values, q):
    return float(np.quantile(values, q)) if len(values) else float("nan")


def funnel_table(records: list[dict]) -> str:
    rows = ["| controller | model error | trials | body deviation median / p95 / max [mm] "
            "| clearance lost to obstacles: median / p95 / p99 / max [mm] "
            "| lost between bodies: median / p95 / max [mm] | success | collisions |",
            "|---|---|---:|---:|---:|---:|---:|---:|"]
    keys = sorted({(t["controller"], t["error"]) for r in records for t in r["trials"]})
    for name, level in keys:
        dev, lost, lost_self, ok, coll = [], [], [], 0, 0
        for r in records:
            for t in r["trials"]:
                if (t["controller"], t["error"]) != (name, level):
                    continue
                dev.append(1000 * t["deviation_m"])
                if np.isfinite(t["loss_m"]["obstacles"]):
                    lost.append(1000 * t["loss_m"]["obstacles"])
                if np.isfinite(t["loss_m"]["self"]):
                    lost_self.append(1000 * t["loss_m"]["self"])
                ok += t["success"]
                coll += not t["collision_free"]
        rows.append(f"| {name} | {100 * level:g} % | {len(dev)} | {_q(dev, .5):.2f} / "
                    f"{_q(dev, .95):.2f} / {max(dev):.2f} "
                    f"| {_q(lost, .5):.2f} / {_q(lost, .95):.2f} / {_q(lost, .99):.2f} / "
                    f"{max(lost, default=np.nan):.2f} | {_q(lost_self, .5):.2f} / "
                    f"{_q(lost_self, .95):.2f} / {max(lost_self, default=np.nan):.2f} "
                    f"| {ok}/{len(dev)} | {coll} |")
    return "\n".join(rows)


def targets_table(records: list[dict], args: argparse.Namespace) -> str:
    maps = list(dict.fromkeys(r["map"] for r in records))
    order = [m for m in (*MAPS, "random tasks") if m in maps]
    rows = ["| map | plans solved | certified clearance min / median [mm] | controller "
            "| model error | executions ok | collisions |",
            "|---|---:|---:|---|---|---:|---:|"]
    for m in order:
        recs = [r for r in records if r["map"] == m]
        solved = [r for r in recs if r["solved"]]
        cert = [1000 * r["certified_clearance_m"] for r in solved]
        head = (f"{len(solved)}/{len(recs)}", f"{min(cert):.2f} / {_q(cert, .5):.2f}"
                if cert else "—")
        for name in args.controller:
            for level in args.errors:
                ts = [t for r in solved for t in r["trials"]
                      if t["controller"] == name and t["error"] == level]
                ok = sum(t["success"] for t in ts)
                coll = sum(not t["collision_free"] for t in ts)
                share = f" ({100 * ok / len(ts):.1f} %)" if ts else ""
                rows.append(f"| {m} | {head[0]} | {head[1]} | {name} | {100 * level:g} % "
                            f"| {ok}/{len(ts)}{share} | {coll} |")
                head = ("", "")
    allr = [r for r in records]
    solved = sum(r["solved"] for r in allr)
    rows.append(f"| **all** | {solved}/{len(allr)} ({100 * solved / len(allr):.1f} %) | | "
                "| | | |")
    for name in args.controller:
        for level in args.errors:
            ts = [t for r in allr for t in r["trials"]
                  if t["controller"] == name and t["error"] == level]
            ok = sum(t["success"] for t in ts)
            coll = sum(not t["collision_free"] for t in ts)
            rows.append(f"| **all** | | | {name} | {100 * level:g} % | {ok}/{len(ts)} "
                        f"({100 * ok / max(len(ts), 1):.1f} %) | {coll} |")
    return "\n".join(rows)


def _reason(trial: dict) -> str:
    """The class of a failed execution: collision, or the goal conditions it missed."""
    missed = trial.get("missed") or []
    if not trial["collision_free"]:
        return "collision"
    kinds = [m.split()[0] + (" attitude" if m.startswith("base") else "") for m in missed]
    return " + ".join({"goal": "position", "final": "rate", "base attitude": "attitude"}
                      .get(k, k) for k in kinds) or "?"


def _label(rec: dict) -> str:
    """``seed 3`` (a built-in map) or the task file's name (a random task)."""
    return (f"seed {rec['seed']}" if rec["map"] != "random tasks"
            else Path(rec["scenario"]).stem)


def failure_table(records: list[dict]) -> str:
    """Per map and controller, why plans and executions failed (every level together)."""
    rows = ["| map | plans not solved (why) | controller | failed executions by reason |",
            "|---|---|---|---|"]
    for m in dict.fromkeys(r["map"] for r in records):
        recs = [r for r in records if r["map"] == m]
        unsolved = [r for r in recs if not r["solved"]]
        why = ", ".join(f"{_label(r)}: " + r.get("message", "").split(";")[0]
                        for r in unsolved) or "—"
        for name in dict.fromkeys(t["controller"] for r in recs for t in r["trials"]):
            counts: dict[str, int] = {}
            for r in recs:
                for t in r["trials"]:
                    if t["controller"] == name and not t["success"]:
                        key = f"{_reason(t)} at {100 * t['error']:g} % ({_label(r)})"
                        counts[key] = counts.get(key, 0) + 1
            fails = ", ".join(f"{k}: {v}" for k, v in counts.items()) or "none"
            rows.append(f"| {m} | {len(unsolved)} ({why}) | {name} | {fails} |")
            why = ""
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", nargs="?", choices=("targets", "funnel", "refine"),
                    default="targets")
    ap.add_argument("--objectives", nargs="+", default=["effort", "robust"],
                    help="mode refine: the refinement objectives compared")
    ap.add_argument("--maps", nargs="*", default=list(MAPS))
    ap.add_argument("--seeds", type=int, default=20, help="plan seeds per built-in map")
    ap.add_argument("--first-seed", type=int, default=0, help="the first plan seed")
    ap.add_argument("--tasks", type=int, default=20, help="random tasks (one seed each)")
    ap.add_argument("--trials", type=int, default=20, help="robots per plan and level")
    ap.add_argument("--errors", type=float, nargs="+", default=[0.1])
    ap.add_argument("--state-error", type=float, default=0.01)
    ap.add_argument("--controller", nargs="+", default=["ddp", "pd"])
    ap.add_argument("--robot-seed", type=int, default=0)
    ap.add_argument("--ddp", action="append", default=[], metavar="KEY=VALUE",
                    help="a DDPWeights field for the ddp controller (path_far=.inf: the "
                    "constant path cost of before issue 23's third round)")
    ap.add_argument("--cpu-limit", type=float, default=30.0,
                    help="CPU seconds per plan (besides the default node budget)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--plans", type=Path, default=None, metavar="DIR",
                    help="keep the plans here and fly the kept ones on later runs "
                    "(their planning CPU is then the load's)")
    ap.add_argument("--json", type=Path, default=None, help="write every record here")
    ap.add_argument("--write", type=Path, default=None, help="replace the section in FILE")
    ap.add_argument("--section", default=None, metavar="NAME",
                    help="the section's marker (default robust-MODE: bench:robust-targets)")
    ap.add_argument("--from", dest="sources", type=Path, nargs="+", default=None,
                    metavar="JSONL", help="no new runs: the table of these runs' records "
                    "(their --json FILE.jsonl), merged")
    args = ap.parse_args(argv)
    t0, c0 = time.perf_counter(), time.process_time()
    if args.sources:
        records = [json.loads(line) for f in args.sources
                   for line in f.read_text().splitlines() if line.strip()]
    else:
        records = run_all(args)
    wall = time.perf_counter() - t0
    cpu = sum(r["plan_cpu_s"] + sum(r.get("fly_cpu_s", {}).values()) for r in records)
    if args.json is not None:
        args.json.write_text(json.dumps(records, indent=1) + "\n")
    cmd = "python benchmarks/" + " ".join(shlex.quote(a) for a in
                                         [Path(sys.argv[0]).name, *(argv or sys.argv[1:])])
    section = args.section or f"robust-{args.mode}"
    begin, end = f"<!-- bench:{section} -->", f"<!-- /bench:{section} -->"
    table = (funnel_table(records) if args.mode == "funnel" else
             refine_table(records, args) if args.mode == "refine"
             else targets_table(records, args))
    plan_cpu = [r["plan_cpu_s"] for r in records]
    fly_cpu = [v / max(1, sum(t["controller"] == c and t["variant"] == "plan"
                              for t in r["trials"]))
               for r in records for c, v in r.get("fly_cpu_s", {}).items()]
    if args.mode == "targets":
        table += "\n\n" + failure_table(records)
    took = "" if args.sources else f"{wall:.0f} s wall, "
    text = (f"{begin}\n`{cmd}` on {platform.node()} ({platform.machine()}), "
            f"{_dt.date.today()}: {len(records)} plans, {took}{cpu:.0f} s CPU "
            f"(planning median {_q(plan_cpu, .5):.2f} s CPU per plan; flying median "
            f"{_q(fly_cpu, .5):.2f} s CPU per execution, controller set-up included)."
            f"\n\n{table}\n{end}\n")
    print(text)
    del c0
    if args.write is not None:
        write_section(args.write, begin, end, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
