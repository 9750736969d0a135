"""Campaigns of seeded trials: one plan, several controllers, the same robots for each.

Trial ``i`` draws its robot from ``numpy.random.default_rng([seed, i])``, so every
controller meets the same perturbed robots (a paired comparison) and trial ``i`` does not
depend on how many trials run.  :func:`summarize` gives, per controller, the share of
trials that succeed, the median and largest final error, the smallest clearance.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ffplanner.output import dumps, finite_or_none, write_text
from ffplanner.tracking.make import make_controller
from ffplanner.tracking.perturbation import check_levels, sample_perturbation
from ffplanner.tracking.reference import Reference
from ffplanner.tracking.simulate import Trial, simulate_trial

__all__ = ["Outcome", "trial_perturbation", "run_trials", "summarize", "format_table",
           "trial_path"]

log = logging.getLogger(__name__)

#: end-effector traces are kept every this many simulation steps (for the funnel figure)
TRACE_STRIDE = 10


@dataclass(frozen=True)
class Outcome:
    """What a campaign keeps of one trial (the trajectory itself is in its trial file)."""

    index: int
    success: bool
    collision_free: bool
    final_error: float  # m (end-effector goals) or rad
    final_max_rate: float  # rad/s
    attitude_error: float | None  # rad
    min_clearance: float  # m
    peak_torque_share: float
    saturated_share: float
    trace: np.ndarray  # (K, 2) end-effector in the plan's (world) frame [m]

    @classmethod
    def of(cls, index: int, trial: Trial) -> Outcome:
        return cls(index=index, success=trial.success, collision_free=trial.collision_free,
                   final_error=trial.final_error, final_max_rate=trial.report.final_max_rate,
                   attitude_error=trial.report.attitude_error,
                   min_clearance=trial.min_clearance,
                   peak_torque_share=trial.peak_torque_share,
                   saturated_share=trial.saturated_share,
                   trace=trial.end_effector_world(TRACE_STRIDE))


def trial_perturbation(seed: int, index: int, n_bodies: int, model_error: float,
                       state_error: float = 0.0, torque_noise: float = 0.0):
    """The perturbation of trial ``index`` of a campaign seeded ``seed``."""
    rng = np.random.default_rng([seed, index])
    return sample_perturbation(rng, n_bodies, model_error, state_error, torque_noise)


def trial_path(out_dir: Path, controller: str, index: int, several: bool) -> Path:
    """``DIR/trial_000.json`` (one controller) or ``DIR/<controller>/trial_000.json``."""
    folder = out_dir / controller if several else out_dir
    return folder / f"trial_{index:03d}.json"


def run_trials(reference: Reference, controllers: Sequence[str], trials: int,
               model_error: float, state_error: float = 0.0, torque_noise: float = 0.0,
               seed: int = 0, out_dir: str | Path | None = None, source: str = "",
               controller_options: dict[str, dict[str, Any]] | None = None,
               progress: Callable[[str, int, Trial], None] | None = None
               ) -> dict[str, list[Outcome]]:
    """Run ``trials`` trials per controller on ``reference``; write trial files if
    ``out_dir``.  Returns the outcomes per controller name, in trial order."""
    if trials < 1:
        raise ValueError("trials must be >= 1")
    check_levels(model_error, state_error, torque_noise)
    n1 = reference.scenario.model.n_bodies
    perts = [trial_perturbation(seed, i, n1, model_error, state_error, torque_noise)
             for i in range(trials)]
    out = None if out_dir is None else Path(out_dir)
    several = len(controllers) > 1
    results: dict[str, list[Outcome]] = {}
    for name in controllers:
        ctrl = make_controller(name, reference, **(controller_options or {}).get(name, {}))
        rows = []
        for i, p in enumerate(perts):
            trial = simulate_trial(ctrl, p)
            rows.append(Outcome.of(i, trial))
            if out is not None:
                path = trial_path(out, name, i, several)
                path.parent.mkdir(parents=True, exist_ok=True)
                doc = trial.to_plan(source)
                doc["tracking"].update(trial=i, seed=seed, model_error=model_error,
                                       state_error=state_error)
                write_text(path, dumps(doc, indent=1) + "\n")
            if progress is not None:
                progress(name, i, trial)
        results[name] = rows
        log.debug("%s: %d/%d trials succeeded", name, sum(r.success for r in rows), trials)
    return results


def summarize(outcomes: Sequence[Outcome]) -> dict[str, Any]:
    """Share of successes, final errors, clearance, rates and torques of a set of trials."""
    err = np.array([o.final_error for o in outcomes])
    rate = np.array([o.final_max_rate for o in outcomes])
    ok = [o.success for o in outcomes]
    return {
        "trials": len(outcomes),
        "succeeded": int(sum(ok)),
        "success_share": float(np.mean(ok)),
        "collisions": int(sum(not o.collision_free for o in outcomes)),
        "median_final_error": float(np.median(err)),
        "max_final_error": float(err.max()),
        # None: no obstacles (nothing to be clear of)
        "min_clearance_m": finite_or_none(min(o.min_clearance for o in outcomes)),
        "median_final_rate": float(np.median(rate)),
        "max_final_rate": float(rate.max()),
        "peak_torque_share": float(max(o.peak_torque_share for o in outcomes)),
        "saturated_share": float(np.mean([o.saturated_share for o in outcomes])),
    }


def _mm(value: float | None) -> str:
    """A clearance [m] in mm for the table; "-" with no obstacles (None)."""
    return "-" if value is None else f"{value * 1000:.2f}"


def format_table(summaries: dict[str, dict[str, Any]], unit: str = "m") -> str:
    """The per-controller table ``track`` prints (errors in mm, or mrad for joint goals)."""
    scale, u = (1000.0, "mm") if unit == "m" else (1000.0, "mrad")
    head = (f"{'controller':<11}{'success':>9}{'collisions':>11}{'median err':>12}"
            f"{'max err':>10}{'min clear':>11}{'max rate':>10}{'peak tau':>10}")
    units = (f"{'':<11}{'':>9}{'':>11}{'(' + u + ')':>12}{'(' + u + ')':>10}{'(mm)':>11}"
             f"{'(rad/s)':>10}{'(x limit)':>10}")
    rows = [head, units, "-" * len(head)]
    for name, s in summaries.items():
        rows.append(f"{name:<11}{s['succeeded']:>4d}/{s['trials']:<4d}{s['collisions']:>11d}"
                    f"{s['median_final_error'] * scale:>12.2f}"
                    f"{s['max_final_error'] * scale:>10.2f}"
                    f"{_mm(s['min_clearance_m']):>11}{s['max_final_rate']:>10.4f}"
                    f"{s['peak_torque_share']:>10.2f}")
    return "\n".join(rows)
