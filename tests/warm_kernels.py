"""Compile the package's numba kernels into numba's cache before the test workers start.

Each xdist worker would otherwise compile every kernel family it meets, and the two
workers meet the same ones at the same time (a cold cache cost the default test line about
580 s of CPU, most of it the unrolled step kernels of ``core.dem_unrolled`` compiled in both
workers, some twice).  ``conftest.pytest_configure`` runs this file in two processes
(``python tests/warm_kernels.py 0`` and ``... 1``) in the controller, before the workers
exist; each compiles one half of the families below into the cache, with the argument types
the package's own call sites use (the public calls where they are cheap), so the workers
load them.  A warm cache costs the two processes a few seconds (they only load).

The halves are balanced by measured compile CPU (the step kernels of 7, 4 and 2 bodies
against those of 6, 5 and 3) and the kernels that call every step kernel come last in
each half, when the other half's are in the cache.  numba's index updates are locked
(``ffplanner.core.jit``), so the two processes may save signatures of one kernel at once.
Nothing here asserts: a family that fails to warm is compiled by the workers as before.
``python tests/warm_kernels.py 0 --times`` prints each family's CPU seconds.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def _chain(n: int):
    """Arrays W, lc, m, I of an n-body chain (values irrelevant: compilation only)."""
    return (np.full(n, 0.5), np.full(n, 0.25), np.linspace(5.0, 1.0, n),
            np.linspace(0.5, 0.05, n))


def _step(n: int) -> None:
    """``dem_unrolled.step_n`` with the signature of ``integrators.dem_step``'s callers."""
    from ffplanner.core import dem_unrolled

    B = 2
    X = np.zeros((B, 2 * n))
    TAU = np.zeros((B, n))
    rows = np.arange(B)
    getattr(dem_unrolled, f"step_{n}")(X, TAU, rows, B, *_chain(n), 0.001, 1,
                                       np.zeros((B, 4, 2 * n)))


def _generic() -> None:
    """The loop kernel of chains longer than the unrolled ones."""
    from ffplanner.core.integrators import _step_generic, step_scratch

    n, B = 8, 2
    K, XT, ACC, work = step_scratch(B, n)
    _step_generic(np.zeros((B, 2 * n)), np.zeros((B, n)), np.arange(B), B, *_chain(n), 0.001,
                  1, K, XT, ACC, work)


def _propagate() -> None:
    """``BatchPropagator`` (every step kernel) and the forward dynamics kernel."""
    from ffplanner.core.dynamics import DEMDynamics
    from ffplanner.core.integrators import BatchPropagator
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("paper_task")
    prop = BatchPropagator(sc.dem)
    prop.propagate(sc.start_state, np.zeros((2, 2)), 2)
    prop.propagate(np.stack([sc.start_state] * 2), np.zeros((2, 2)), 2)
    DEMDynamics(sc.dem).forward_dynamics(sc.start_q, np.zeros(3), np.zeros(2))


def _search() -> None:
    """A small search of the paper task (expansion, world, nearest, inputs, arrival)."""
    import ffplanner

    sc = ffplanner.load_scenario("paper_task")
    ffplanner.plan(sc, planner="birrt", seed=0, budget=ffplanner.Budget(max_nodes=400))


def _arrival() -> None:
    """The compiled arrival tracking (``arrive_kernels.track_chain``)."""
    from ffplanner.core.integrators import BatchPropagator
    from ffplanner.planners.rrt.arrive_kernels import track_chain
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("paper_task")
    prop = BatchPropagator(sc.dem)
    K, steps = 2, 2
    x = np.array(sc.start_state, dtype=np.float64)
    traj = np.empty((1 + K * steps, len(x)))
    track_chain(x, np.zeros((K, 3, 2)), 0, 1, steps, float(prop.dt), prop._code,
                np.ones(2), 4.0, 4.0, 0.01, prop._W, prop._lc, prop._m, prop._I,
                np.empty((K, 2)), traj)


def _verify() -> None:
    """The verification's kernels: DOP853, the clearance certificate, the pair and polygon
    distances (on a short motion of the paper task)."""
    from ffplanner.collision.certificate import certify_clearance
    from ffplanner.collision.tree_world import make_sat_world
    from ffplanner.collision.world import min_clearance
    from ffplanner.core.dop853 import dop853_controls
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("paper_task")
    taus = np.full((2, 2), 0.01)
    traj = dop853_controls(sc.dem, sc.start_state, taus, np.array([3, 3]), 0.01)
    world = make_sat_world(sc.model, sc.dem, sc.obstacle_polygons)
    certify_clearance(world, traj, 0.01, np.repeat(taus, 3, axis=0))
    min_clearance(world, traj[:, :3])


def _tree() -> None:
    """The tree kernels: a small search of the two-arm task."""
    import ffplanner

    sc = ffplanner.load_scenario("two_arm_task")
    ffplanner.plan(sc, planner="birrt", seed=0, budget=ffplanner.Budget(max_nodes=200))


def _refine() -> None:
    """The refinement's step and cost kernels."""
    from ffplanner.problem.scenario import load_scenario
    from ffplanner.trajopt.problem import ProblemSpec, build_problem

    sc = load_scenario("paper_task")
    spec = ProblemSpec(scenario=sc, dt=0.005, integrator="rk4", substeps=2, nodes=3,
                       samples=10, margin=0.01, self_margin=0.005, max_speed=2.0)
    model = build_problem(spec, sc.start_state).running
    data = model.createData()
    u = np.zeros(2)
    model.calc(data, sc.start_state, u)
    model.calcDiff(data, sc.start_state, u)


def _geometry() -> None:
    """Momentum, SAT batches, pair distances, polygon distances."""
    from ffplanner.collision.polydist import polygon_distance, polygon_distances
    from ffplanner.collision.sat import any_collision_grouped, pack_polygons, sat_collide_batch
    from ffplanner.core.momentum import attitude_along, attitude_gradient
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario("paper_task")
    qa = np.zeros((3, 2))
    attitude_gradient(sc.dem, qa)
    attitude_along(sc.dem, 0.0, qa)
    sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    polygon_distance(sq, sq + 2.0)
    polygon_distances(np.stack([sq, sq + 3.0]), sq)
    va, ca = pack_polygons([sq, sq + 3.0])
    vb, cb = pack_polygons([sq + 0.5, sq])
    sat_collide_batch(va, ca, vb, cb)
    any_collision_grouped(va, ca, np.array([0, 1, 2]), vb, cb)


#: the two halves, each in its order (the callers of every step kernel last)
PARTS = (
    (("step 7", lambda: _step(7)), ("step 4", lambda: _step(4)), ("step 2", lambda: _step(2)),
     ("refine", _refine), ("geometry", _geometry), ("arrival", _arrival),
     ("search", _search)),
    (("step 6", lambda: _step(6)), ("step 5", lambda: _step(5)), ("step 3", lambda: _step(3)),
     ("generic", _generic), ("tree", _tree), ("propagate", _propagate), ("verify", _verify)),
)


def main(argv: list[str]) -> int:
    part = int(argv[0])
    times = "--times" in argv
    for name, family in PARTS[part]:
        t = time.process_time()
        try:
            family()
        except Exception as e:  # noqa: BLE001 - the workers compile it then
            print(f"warm_kernels: {name}: {e!r}", file=sys.stderr)
        if times:
            print(f"{time.process_time() - t:7.1f} s  {name}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
