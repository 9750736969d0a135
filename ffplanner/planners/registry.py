"""The planner registry: every planner by name, shared by ``plan``, ``bench`` and the API.

An entry (:class:`PlannerEntry`) names a planner of one *family* and its settings:

* ``ffplanner`` — our kinodynamic RRT (:func:`ffplanner.planners.rrt.plan`); the settings are
  :class:`~ffplanner.planners.rrt.PlannerOptions` on top of the scenario's ``planner:`` block
  (``birrt``, ``rrt``, the paper's algorithm ``birrt-paper`` / ``rrt-paper``, ...);
* ``ompl`` — OMPL's control planners on the same problem (:mod:`ffplanner.planners.ompl`);
* ``fixed-base`` — OMPL's geometric RRTConnect with the base held, executed on the free
  base (a baseline that shows why the base must be planned).

:func:`solve` runs any of them; :func:`register_planner` adds one (e.g. an ablation
variant), after which ``bench`` and :func:`solve` know it by name.  Entries are plain
frozen data, so they travel to worker processes and Dask workers as they are.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

from ffplanner.errors import InputError

__all__ = ["PlannerEntry", "Budget", "register_planner", "unregister_planner", "get_planner",
           "planner_names",
           "solve", "FAMILIES", "SettingsView"]

FAMILIES = ("ffplanner", "ompl", "fixed-base")

#: keys of the baselines' settings (never planner options of ours)
BASELINE_KEYS = ("ompl", "setup", "fixed_base", "time_budget", "cpu_limit")


@dataclass(frozen=True)
class Budget:
    """What one run may spend: ``max_nodes`` (ours), a wall-clock ``time_limit`` [s] (ours;
    None: none), a process-CPU ``cpu_limit`` [s] (ours and OMPL's control planners; None:
    none) and OMPL's wall-clock ``time_budget`` [s] (used when there is no CPU cap)."""

    max_nodes: int = 25000
    time_limit: float | None = None
    cpu_limit: float | None = None
    time_budget: float = 10.0


@dataclass(frozen=True)
class PlannerEntry:
    """A registered planner: ``name``, ``family`` (:data:`FAMILIES`), ``settings`` and a
    one-line ``summary``."""

    name: str
    family: str
    settings: Mapping[str, Any] = field(default_factory=dict)
    summary: str = ""

    def __post_init__(self) -> None:
        if self.family not in FAMILIES:
            raise ValueError(f"unknown planner family {self.family!r} (known: {FAMILIES})")

    def options(self, budget: Budget = Budget()) -> dict[str, Any]:
        """The run's options: the settings with the budget (stored with every bench
        trial; a stored trial with other options is never mixed with a new one)."""
        settings = dict(self.settings)
        if self.family == "fixed-base":
            if budget.cpu_limit is not None:
                raise InputError("has no CPU cap for fixed-base (run it without --cpu-limit)",
                                 field="--cpu-limit")
            return {**settings, "time_budget": budget.time_budget}
        if self.family == "ompl":
            cap = ({"time_budget": budget.time_budget} if budget.cpu_limit is None
                   else {"cpu_limit": float(budget.cpu_limit)})
            return {**settings, **cap}
        capped: dict[str, Any] = {"max_nodes": budget.max_nodes}
        if budget.time_limit is not None:
            capped["time_limit"] = float(budget.time_limit)
        if budget.cpu_limit is not None:
            capped["cpu_limit"] = float(budget.cpu_limit)
        return {**settings, **capped}

    def check(self, scenario, options: Mapping[str, Any]) -> None:
        """Validate the run before any search: our options on the scenario's block, the
        baselines' package and problem (one-line :class:`InputError`)."""
        from ffplanner.planners.rrt import PlannerOptions

        if self.family == "fixed-base" and scenario.model.is_tree:
            raise InputError(f"{self.name}: serial chains only, not a tree (two arms); use "
                             "birrt, rrt or an ompl-* planner", field="--planner")

        ours = {k: v for k, v in options.items() if k not in BASELINE_KEYS}
        PlannerOptions.from_dict({**scenario.planner, **ours},
                                 source=f"{scenario.source}: planner {self.name}")
        if self.family != "ffplanner":
            try:
                import ompl  # noqa: F401
            except ImportError:
                raise InputError("needs the ompl package (pip install ompl)",
                                 field="--planner") from None
        if self.family == "fixed-base":  # start and goal usable with the base held fixed
            from ffplanner.planners.fixed_base import FixedBaseProblem

            FixedBaseProblem(scenario, options["fixed_base"])

    def run(self, scenario, seed: int, options: Mapping[str, Any], progress=None,
            parts=None, jobs: int = 1):
        """One run with ``options`` (from :meth:`options`; ``parts`` ours only): a
        :class:`~ffplanner.plans.plan.Plan`; ``jobs`` parallel searches (ours only:
        :mod:`ffplanner.planners.rrt.parallel`)."""
        if self.family == "ffplanner":
            from ffplanner.planners.rrt import plan

            return plan(scenario, seed=seed, options=dict(options), progress=progress,
                        parts=parts, jobs=jobs)
        if parts is not None:
            raise InputError(f"takes no parts (it is an {self.family} planner; parts swap "
                             "the pieces of our planners)", field="parts")
        if jobs != 1:
            raise InputError(f"runs one search (it is an {self.family} planner): no jobs",
                             field="--jobs")
        if self.family == "ompl":
            return _run_ompl(scenario, options, seed)
        from ffplanner.planners.fixed_base import solve_fixed_base

        return solve_fixed_base(scenario, seed=seed, time_budget=options["time_budget"],
                                planner=options["fixed_base"])


def _run_ompl(scenario, options: Mapping[str, Any], seed: int):
    """An OMPL run: the scenario's dt, steps, max_speed, integrator and (fair setup) goal
    bias and metric weights, OMPL's search."""
    from ffplanner.planners.ompl import solve_ompl
    from ffplanner.planners.rrt import PlannerOptions

    opts = PlannerOptions.from_dict(scenario.planner, source=scenario.source)
    return solve_ompl(scenario, options["ompl"], seed=seed,
                      time_budget=options.get("time_budget"), cpu_limit=options.get("cpu_limit"),
                      dt=opts.dt, steps=opts.steps, max_speed=opts.max_speed,
                      integrator=opts.integrator, setup=options.get("setup", "basic"),
                      goal_bias=opts.goal_bias, velocity_weight=opts.velocity_weight,
                      attitude_weight=opts.attitude_weight)


_REGISTRY: dict[str, PlannerEntry] = {}


def register_planner(entry: PlannerEntry, replace: bool = False) -> PlannerEntry:
    """Add ``entry`` to the registry (``replace`` an existing name, else ValueError)."""
    if entry.name in _REGISTRY and not replace:
        raise ValueError(f"planner {entry.name!r} is already registered")
    _REGISTRY[entry.name] = entry
    return entry


def unregister_planner(name: str) -> PlannerEntry:
    """Remove the entry called ``name`` (KeyError if there is none); returns it."""
    return _REGISTRY.pop(name)


def get_planner(name: str) -> PlannerEntry:
    """The entry called ``name``; an unknown name is a one-line :class:`InputError`."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise InputError(f"unknown planner {name!r} (known: {', '.join(_REGISTRY)})",
                         field="--planner") from None


def planner_names() -> list[str]:
    return list(_REGISTRY)


class SettingsView(Mapping):
    """name -> settings of every registered planner (read-only, live)."""

    def __getitem__(self, name: str) -> dict[str, Any]:
        return dict(_REGISTRY[name].settings)

    def __iter__(self) -> Iterator[str]:
        return iter(list(_REGISTRY))

    def __len__(self) -> int:
        return len(_REGISTRY)


def solve(scenario=None, planner: str = "birrt", seed: int = 0, budget: Budget = Budget(),
          options: Mapping[str, Any] | None = None, progress=None, parts=None,
          jobs: int = 1):
    """Plan ``scenario`` (a Scenario, a file, a built-in name, None: the paper task) with
    the registered ``planner`` within ``budget`` (what :func:`ffplanner.plan` calls);
    ``options`` (a mapping or a :class:`~ffplanner.problem.options.PlannerOptions`; ours
    only) override the entry's settings, ``parts`` (ours only) swap the planner's parts
    (:func:`ffplanner.planners.rrt.plan`).  Every solved plan, whatever the planner, has
    passed the same re-simulation, DOP853 check and clearance certificate.  ``jobs`` > 1
    runs that many independent searches of ours in processes (the lowest-index solver's
    plan)."""
    from ffplanner.problem.options import PlannerOptions
    from ffplanner.problem.scenario import Scenario, load_scenario

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    entry = get_planner(planner)
    opts = entry.options(budget)
    if isinstance(options, PlannerOptions):  # all of it but the budget's caps
        options = {k: v for k, v in options.to_dict().items()
                   if k not in ("max_nodes", "time_limit", "cpu_limit")}
    if options or parts is not None:
        if entry.family != "ffplanner":
            what = "planner options" if options else "parts"
            raise InputError(f"takes no {what} (it is an {entry.family} planner)",
                             field="options" if options else "parts")
        opts = {**opts, **(options or {})}
    entry.check(scenario, opts)
    result = entry.run(scenario, seed, opts, progress, parts=parts, jobs=jobs)
    result.seed = seed
    return result


def _builtin() -> None:
    from ffplanner.planners.rrt.presets import preset_options

    paper = preset_options("paper")
    ours = [
        ("birrt", {}, "our bidirectional kinodynamic RRT (Algorithm 2 with our extras)"),
        ("rrt", {"algorithm": "rrt"}, "our forward kinodynamic RRT (Algorithm 1, extras)"),
        ("birrt-paper", paper, "the paper's Algorithm 2 as written (docs/paper-preset.md)"),
        ("rrt-paper", {**paper, "algorithm": "rrt"}, "the paper's Algorithm 1 as written"),
        ("birrt-eq45", {"metric": "paper"}, "ours with only the paper's metric eq. 4-5"),
        ("rrt-eq45", {"algorithm": "rrt", "metric": "paper"}, "rrt with the eq. 4-5 metric"),
    ]
    for name, settings, summary in ours:
        register_planner(PlannerEntry(name, "ffplanner", settings, summary))
    for planner in ("RRT", "KPIECE1", "EST"):
        register_planner(PlannerEntry(
            f"ompl-{planner}", "ompl", {"ompl": planner, "setup": "fair"},
            f"OMPL's control {planner}, fair setup (goal samples, SO(2), docs/ompl-fair.md)"))
    for planner in ("RRT", "KPIECE1", "EST"):
        register_planner(PlannerEntry(
            f"ompl-{planner}-v1", "ompl", {"ompl": planner, "setup": "basic"},
            f"OMPL's control {planner}, first setup (no goal samples, edge ends only)"))
    register_planner(PlannerEntry(
        "fixed-base", "fixed-base", {"fixed_base": "RRTConnect"},
        "OMPL's geometric RRTConnect with the base held, executed on the free base"))


_builtin()
