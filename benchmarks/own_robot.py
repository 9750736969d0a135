"""One's own robot: example-robot-data's arms planned at rest, Table 1 scaled to the robot
(``scale_inputs``, the default) beside the limits as given, side by side in one run.

    python benchmarks/own_robot.py [--seeds 5]
    # per robot and setting: solved, median nodes / iterations / restarts, median CPU [s]

The robots (URDFs as shipped, on the UARM-E base): double_pendulum.urdf with 0.05 N m
(light links: 2.4 times as agile as the UARM-E) and with 0.005 N m (weak: scale 1, the
same plans either way), asr_twodof's TwoDofs.urdf with its own 30 N m efforts (a scale
of 8e-4).  The task: from q = (0, 0.3, 0.6) rad at rest to the end-effector at
(0.376, -0.128) m at rest, past one box; the default budget (25,000 nodes).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

TASK = """\
model: {{urdf: {urdf}, default_joint_limits: [-2.5, 2.5], default_torque_limit: {tmax}}}
start: {{q: [0.0, 0.3, 0.6]}}
goal: {{end_effector: [{gx}, {gy}], tolerance: 0.01, max_rate: 0.01}}
obstacles:
  - box: {{center: [0.45, 0.05], size: [0.05, 0.05], angle: 0.0}}
"""


def robots_dir() -> Path:
    import example_robot_data

    return Path(example_robot_data.getModelPath("double_pendulum_description/urdf"))


def scenarios(folder: Path) -> dict[str, Path]:
    root = robots_dir()
    dp = root / "double_pendulum_description/urdf/double_pendulum.urdf"
    two = root / "asr_twodof_description/urdf/TwoDofs.urdf"
    out = {}
    for name, urdf, tmax, goal in (("double_pendulum 0.05 N m", dp, 0.05, (0.376, -0.128)),
                                   ("double_pendulum 0.005 N m", dp, 0.005, (0.376, -0.128)),
                                   ("TwoDofs 30 N m (its own)", two, 1.0, None)):
        if goal is None:  # TwoDofs: a goal it reaches (its own links are shorter)
            goal = _reachable(urdf)
        path = folder / (name.split()[0] + f"_{tmax:g}.yaml")
        path.write_text(TASK.format(urdf=urdf, tmax=tmax, gx=goal[0], gy=goal[1]))
        out[name] = path
    return out


def _reachable(urdf: Path) -> tuple[float, float]:
    import numpy as np

    from ffplanner.core.kinematics import end_effector
    from ffplanner.model.dem import compute_dem
    from ffplanner.model.urdf_read import model_from_urdf

    m = model_from_urdf(urdf, default_joint_limits=(-2.5, 2.5))
    x, y = end_effector(compute_dem(m), np.array([0.0, -1.2, 1.0]))
    return round(float(x), 4), round(float(y), 4)


def main() -> int:
    from ffplanner.planners.rrt import plan
    from ffplanner.problem.scenario import load_scenario

    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        plan("paper_task_attitude", seed=1, options={"max_nodes": 2000})  # warm-up
        print(f"{'robot':<27}{'scale':>7}{'inputs':>8}{'solved':>8}{'nodes':>8}"
              f"{'iters':>8}{'restarts':>9}{'CPU s':>8}")
        for name, path in scenarios(Path(tmp)).items():
            sc = load_scenario(path)
            for scaled in (True, False):
                rows = []
                for seed in range(args.seeds):
                    c0 = time.process_time()
                    r = plan(sc, seed=seed, options={"scale_inputs": scaled})
                    rows.append((r.solved, r.stats["nodes"], r.stats["iterations"],
                                 r.stats["restarts"], time.process_time() - c0))
                from ffplanner.planners.rrt.inputs import input_scale

                s = input_scale(sc.dem, sc.model.torque_limits) if scaled else 1.0
                med = [statistics.median(c) for c in list(zip(*rows))[1:]]
                print(f"{name:<27}{s:>7.3g}{'scaled' if scaled else 'as is':>8}"
                      f"{sum(r[0] for r in rows):>5}/{len(rows):<2}{med[0]:>8.0f}"
                      f"{med[1]:>8.0f}{med[2]:>9.0f}{med[3]:>8.1f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
