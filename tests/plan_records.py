"""The plan records: seeded plans whose controls and counts must not change by accident.

Each record is a scenario, a seed and options, the status, and what the plan was: the
sha256 of its controls (every torque rounded to 1e-12 N m, then the steps), the nodes,
iterations and expansions, and the last trees' sizes.  The comparison is exact: the search
path computes the same bits on any x86-64 CPU with FMA and AVX2 (docs/determinism.md), so
the same packages give these values on an AMD EPYC and an Intel Xeon alike, and
tests/test_determinism.py plans them again under an emulated second CPU.

Re-record (after a change that is meant to change plans), from the repository root::

    python tests/plan_records.py            # prints RECORDS with the new values
    python tests/plan_records.py --json rrt narrow_passage-0   # the values, as JSON

History: the counts are those recorded on main at fcb4bb2 (the first three) and c535f5c
(the others), before the input scheme and the injected parts; the controls hashes were
re-recorded when the search path was made CPU-independent (their last bits had come from
numpy's AVX-512 loops and OpenBLAS on an Intel Xeon), and with them the counts of
narrow_passage-0 (603 nodes there: the goal's IK took another last bit of arccos).
paper_task-1 was re-recorded when the search learnt to reorient the base from forward
nodes (planners/rrt/reorienting.py): a reorientation from a node reached the goal at 665
nodes, where the plan without it took 2,365.  All eight were re-recorded when the nearest
neighbour became one compiled pass with its CVF rejections drawn lazily (another random
stream, planners/rrt/nearest.py) and the DEM kernel was unrolled (last bits): paper_task-3
no longer solves within the records' 3,000 nodes with the new draws (it is recorded as the
failure it is; the campaigns in BENCHMARKS.md measure success rates, not these records).
All eight again when plans began to keep a clearance margin by default (1 cm from obstacles
and the arm itself, 0.05 rad from joint limits: docs/options.md); fly-birrt and
state-sampling now end failed within 3,000 nodes, paper_task-3 solves; the paper preset
keeps no margin (the paper has none), so its record is the one before.  All eight again
when the expansion was compiled (planners/rrt/expansion.py): the Input Sampler draws one
integer for every joint's columns (inputs.sample_columns), another random stream:
fly-birrt solves again, state-sampling still fails within 3,000 nodes, paper-preset (no
margin) solves at 183 nodes.  paper_task-1, paper_task-3, rrt and attitude again when the
chains of loops and the loops both ways round arrived (planners/rrt/loop_chain.py, other
candidate loops and their order): all four are now solved by a reorientation from the start
within 5 nodes (one forward node, the loop, the arrival).  The same four again when the
start's loops were deferred by default (option reorient_start "defer": the search alone grows
3000 forward nodes before it reorients when the start's direct swing collides,
docs/workspace.md): all four are solved by the search alone again (251-1,150 nodes).
The arrival's and the loops' computed-torque tracking was compiled (planners/rrt/
arrive_kernels.py): its passive inverse dynamics sums in another order, so a loop plan's
torques differ in their last bits (about 3e-16 N m); the eight records held.
The passive-base inverse dynamics became one compiled kernel on the forward dynamics' own
mass and bias (core/dynamics.py ``passive_id_kernel``, chains and trees) and the base rate
the connection from the mass matrix's first row (core/momentum.py ``base_rate``): the
arrival's torque checks sum in another order, so paper_task-3's and narrow_passage-0's
controls hashes changed (their counts did not; the other six held).
"""

from __future__ import annotations

import hashlib
import json
import sys

#: case -> (scenario, fly through, seed, options, status, (controls hash, nodes,
#: iterations, expansions, [forward tree, backward tree]))
RECORDS = {
    "paper_task-1": ("paper_task", False, 1, {}, "solved",
        ("1930335ddffc7d49", 302, 191, 400, [153, 149])),
    "paper_task-3": ("paper_task", False, 3, {}, "solved",
        ("6b041b4ca4509e79", 1150, 981, 1497, [412, 330])),
    "narrow_passage-0": ("narrow_passage", False, 0, {}, "solved",
        ("2a8c2496e636089b", 873, 572, 1209, [433, 440])),
    "fly-birrt": ("paper_task", True, 2, {}, "solved",
        ("18d99b121085cb53", 1513, 934, 2004, [170, 143])),
    "rrt": ("paper_task", False, 1, {"algorithm": "rrt"}, "solved",
        ("173673058fcbae59", 251, 368, 398, [251, 0])),
    "state-sampling": ("two_obstacles", True, 4, {"sampling": "state"}, "failed",
        ("4f53cda18c2baa0c", 3001, 1735, 3651, [614, 660])),
    "paper-preset": ("paper_task", True, 1, {"preset": "paper", "max_nodes": 1500}, "solved",
        ("161c6eb4a54a2139", 183, 139, 267, [99, 84])),
    "attitude": ("paper_task_attitude", False, 0, {}, "solved",
        ("3b091e60fc367173", 365, 231, 509, [202, 163])),
}

#: every record is planned with at most this many nodes (unless its options say otherwise)
MAX_NODES = 3000


def controls_hash(controls) -> str:
    """sha256 (first 16 hex digits) of the controls: torques rounded to 1e-12 N m, steps."""
    rows = [[round(float(t), 12) for t in c.tau] + [int(c.steps)] for c in controls]
    return hashlib.sha256(json.dumps(rows).encode()).hexdigest()[:16]


def plan_record(case: str) -> tuple[str, tuple]:
    """Plan record ``case`` now: ``(status, (hash, nodes, iterations, expansions, trees))``."""
    from ffplanner.planners.rrt import plan
    from ffplanner.planners.rrt.presets import preset_options
    from ffplanner.problem.scenario import fly_through, load_scenario

    name, fly, seed, extra, _, _ = RECORDS[case]
    sc = load_scenario(name)
    sc = fly_through(sc) if fly else sc
    extra = dict(extra)
    options = {"max_nodes": MAX_NODES, **(preset_options(extra.pop("preset"))
                                          if "preset" in extra else {}), **extra}
    r = plan(sc, seed=seed, options=options)
    s = r.stats
    return r.status, (controls_hash(r.controls), s["nodes"], s["iterations"],
                      s["expansions"], list(s["tree_nodes"]))


def _print_table(cases: list[str]) -> None:
    print("RECORDS = {")
    for case in cases:
        name, fly, seed, extra, _, _ = RECORDS[case]
        status, got = plan_record(case)
        print(f"    {case!r}: ({name!r}, {fly}, {seed}, {extra!r}, {status!r},\n"
              f"        {got!r}),", flush=True)
    print("}")


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--json"]:
        cases = args[1:] or list(RECORDS)
        print(json.dumps({c: list(plan_record(c)) for c in cases}))
    else:
        _print_table(args or list(RECORDS))
