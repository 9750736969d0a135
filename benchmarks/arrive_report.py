"""BENCHMARKS.md's *arrive and stop* section from finished ``ffplanner bench`` results.

    ffplanner bench paper_task paper_task_attitude --fly-through --trials 100 \
        --planner birrt --time-limit 30 --workers 2 --db benchmarks/results/arrive.sqlite
    ffplanner bench two_obstacles narrow_passage --fly-through --trials 50 \
        --planner birrt --time-limit 30 --workers 2 --db benchmarks/results/arrive.sqlite
    python benchmarks/arrive_report.py --db benchmarks/results/arrive.sqlite \
        --write BENCHMARKS.md

Reads the stored trials (nothing runs): per map and planner, the rest-to-rest campaign
beside its fly-through twin (``<map>-fly``, the same task with ``max_rate`` dropped, run in
the same command), and the issue's targets measured against the table.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import report_main  # noqa: E402

from ffplanner.bench.campaign import campaign_stats  # noqa: E402

BEGIN, END = "<!-- bench:arrive -->", "<!-- /bench:arrive -->"
#: map -> solved wanted (of 100 / of 50)
WANTED = {"paper_task": 0.99, "paper_task_attitude": 0.95, "two_obstacles": 0.96,
          "narrow_passage": 0.96}


def _f(v, k: float = 1.0, d: int = 2) -> str:
    return "—" if v is None else f"{v * k:.{d}f}"


def section(rows: list[dict]) -> str:
    maps = [m for m in WANTED if any(r["scenario"] == m for r in rows)]
    lines = [BEGIN, "## Arrive and stop: rest-to-rest plans with a certified clearance",
             "",
             "Made by (from the repository root; 2 trials at a time on this 2-core machine, "
             "node budget 25,000 and a 30 s wall-clock cap per trial):", "", "```sh",
             "ffplanner bench paper_task paper_task_attitude --fly-through --trials 100 \\",
             "    --planner birrt --time-limit 30 --workers 2 \\",
             "    --db benchmarks/results/arrive.sqlite",
             "ffplanner bench two_obstacles narrow_passage --fly-through --trials 50 \\",
             "    --planner birrt --time-limit 30 --workers 2 \\",
             "    --db benchmarks/results/arrive.sqlite",
             "python benchmarks/arrive_report.py --db benchmarks/results/arrive.sqlite "
             "--write BENCHMARKS.md", "```", "",
             "*rest*: the built-in map (goal `max_rate: 0.01`; the attitude task also "
             "`base_attitude: 1.55 +- 0.05`); *fly*: the same map with `max_rate` dropped "
             "(`--fly-through`), run in the same command.  Every solved plan passed the "
             "forward re-simulation, the DOP853 re-simulation and a positive clearance "
             "certificate.  Times are wall-clock planning times over all trials; rate: the "
             "largest DEM rate at the end; cert: the certified continuous-time clearance.  "
             "The second command was interrupted once (after 39 two_obstacles trials: the "
             "results file was replaced under it) and resumed; the resumed trials ran the "
             "n-link input scheme merged meanwhile, which gives the same two-joint plans "
             "(tests/test_input_scaling.py).", ""]
    header = ("| map | goal | planner | solved | median s | p90 s | CPU s median | "
              "ratio rest / fly (wall, CPU) | final rate med / max [rad/s] | "
              "goal err med [mm] | att err med [mrad] | cert med / min [mm] |")
    lines += [header, "|---" * 12 + "|"]
    targets = []
    for m in maps:
        rest = campaign_stats([r for r in rows if r["scenario"] == m])
        fly = campaign_stats([r for r in rows if r["scenario"] == f"{m}-fly"])
        for planner, s in rest.items():
            f = fly.get(planner)
            ratio = (s["time_s_median"] / f["time_s_median"]
                     if f and f["time_s_median"] else None)
            cpu_ratio = (s["cpu_s_median"] / f["cpu_s_median"]
                         if f and f.get("cpu_s_median") else None)
            for label, st, rat in (("rest", s, ratio), ("fly", f, None)):
                if st is None:
                    continue
                lines.append(
                    f"| {m} | {label} | `{planner}` | {st['solved']} / {st['trials']} | "
                    f"{_f(st['time_s_median'])} | {_f(st['time_s_p90'])} | "
                    f"{_f(st.get('cpu_s_median'))} | "
                    f"{f'{rat:.2f}, {cpu_ratio:.2f}' if rat is not None else ''} | "
                    f"{_f(st['final_max_rate_median'], 1, 4)} / "
                    f"{_f(st['final_max_rate_max'], 1, 4)} | "
                    f"{_f(st['goal_error_m_median'], 1e3)} | "
                    f"{_f(st['attitude_error_rad_median'], 1e3, 1)} | "
                    f"{_f(st['certified_clearance_m_median'], 1e3)} / "
                    f"{_f(st['certified_clearance_m_min'], 1e3, 4)} |")
            need = round(WANTED[m] * s["trials"])
            targets.append(f"| {m} | `{planner}` | solved at rest >= {need} of {s['trials']}"
                           f" | {s['solved']} | **{'met' if s['solved'] >= need else 'missed'}"
                           "** |")
            if ratio is not None:
                targets.append(f"| {m} | `{planner}` | median time at rest <= 1.5 x fly-through"
                               f" | {ratio:.2f} x | **{'met' if ratio <= 1.5 else 'missed'}** |")
    failed = [r for r in rows if r["status"] != "solved"]
    capped = [r for r in failed if r["time_s"] >= 29.9]
    lines += ["", f"Unsolved trials: {len(failed)}, of which {len(capped)} stopped at the 30 s "
              "wall-clock cap (their CPU time: "
              f"{min((r['cpu_s'] for r in capped), default=0):.1f}-"
              f"{max((r['cpu_s'] for r in capped), default=0):.1f} s; the machine was shared "
              "with other jobs during the campaign, so the wall clock ran 2-3x the CPU time "
              "— compare the CPU column) and none ran out of nodes."
              if len(capped) == len(failed) else
              f"Unsolved trials: {len(failed)} ({len(capped)} at the 30 s cap)."]
    lines += ["", "### The issue's targets", "",
              "| map | planner | target | measured | |", "|---|---|---|---|---|", *targets,
              "", END]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    return report_main(__doc__, Path("benchmarks/results/arrive.sqlite"), section, BEGIN, END,
                       argv)


if __name__ == "__main__":
    raise SystemExit(main())
