"""The reorientation's compiled loop search (planners/rrt/loop_kernels.py) computes the
numpy reference's bits: path integrals of the connection on lines and circles and the
secant sizing, for a chain and for a tree (two arms); the tree's first mass-matrix row is
that of the whole matrix."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplanner.core.curvature import circle_loop
from ffplanner.core.momentum import attitude_along, attitude_gradient
from ffplanner.core.treekin import tree_mass_matrix
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model
from ffplanner.planners.rrt import loop_kernels as lk

_PHI = np.linspace(0.0, 2.0 * np.pi, 129)
_COS, _SIN = np.cos(_PHI), np.sin(_PHI)
_LINE = np.linspace(0.0, 1.0, 33)


@pytest.fixture(scope="module", params=["uarm-e", "uarm_e_2arm"])
def dem(request):
    return compute_dem(load_model(request.param))


def _n(dem) -> int:
    """Actuated joints of a chain's or a tree's DEM."""
    return len(dem.parent) - 1 if hasattr(dem, "parent") else len(dem.W) - 1


def _line_rotation(dem, a, b):
    P = a[None, :] + _LINE[:, None] * (b - a)[None, :]
    return attitude_along(dem, 0.0, P)[-1]


def _size_reference(dem, theta_s, a_s, th_goal, a_goal, entry, u, v, r0, turns, anchored,
                    lo, hi):
    """The numpy secant the kernel replaced (reorient.py before the kernels)."""
    centre = entry - r0 * u

    def miss(r):
        base = entry if anchored else centre + r * u
        rot = float(attitude_along(dem, 0.0, circle_loop(base, u, v, r, _PHI))[-1])
        pred = (theta_s + _line_rotation(dem, a_s, base) + turns * rot
                + _line_rotation(dem, base, a_goal))
        return float(pred - th_goal), rot, base

    r_a, r_b = 0.5 * r0, r0
    f_a, f_b = miss(r_a)[0], miss(r_b)[0]
    for _ in range(8):
        if abs(f_b) < 1e-4:
            break
        if f_b == f_a:
            return None
        r_a, r_b, f_a = r_b, float(np.clip(r_b - f_b * (r_b - r_a) / (f_b - f_a),
                                           0.05, 1.1 * r0)), f_b
        f_b = miss(r_b)[0]
    if abs(f_b) > 2e-3:
        return None
    _, rot, base = miss(r_b)
    loop = circle_loop(base, u, v, r_b, _PHI)
    if np.any(loop < lo + 0.01) or np.any(loop > hi - 0.01):
        return None
    return r_b, rot, base


def test_tree_gradient_is_the_first_row_of_the_mass_matrix():
    """-M_1a / M_11 from the first-row kernel equals the whole matrix's, bit for bit."""
    dem = compute_dem(load_model("uarm_e_2arm"))
    n = len(dem.parent) - 1
    Qa = np.random.default_rng(3).uniform(-2.5, 2.5, (40, n))
    M = tree_mass_matrix(dem, np.concatenate([np.zeros((40, 1)), Qa], axis=1))
    np.testing.assert_array_equal(attitude_gradient(dem, Qa), -M[:, 0, 1:] / M[:, 0, :1])


def test_path_integrals_equal_attitude_along(dem):
    """Lines and circles: the kernel's base turn is attitude_along's last value, bit for
    bit."""
    rng = np.random.default_rng(5)
    model = lk.model_tuple(dem)
    n = _n(dem)
    for _ in range(10):
        a, b, u0 = rng.uniform(-1.5, 1.5, (3, n))
        u = u0 / np.linalg.norm(u0)
        v = np.roll(u, 1) - (np.roll(u, 1) @ u) * u
        v /= np.linalg.norm(v)
        r = float(rng.uniform(0.2, 1.2))
        P, g = np.empty((33, n)), np.empty((33, n))
        got = lk.line_rotation(model, a, b, _LINE, P, g)
        ref = _line_rotation(dem, a, b)
        assert got == ref
        PC, GC = np.empty((129, n)), np.empty((129, n))
        got = lk.circle_rotation(model, a, u, v, r, _COS, _SIN, PC, GC)
        ref = attitude_along(dem, 0.0, circle_loop(a, u, v, r, _PHI))[-1]
        assert got == ref
        assert abs(ref) > 1e-6  # a circle off the origin turns the base


def test_size_loop_equals_the_numpy_secant(dem):
    """Random candidates and goal attitudes: the compiled secant finds the same radius,
    rotation and entry as the numpy one (or fails with it), and a sized loop meets the
    goal attitude within the secant's tolerance."""
    rng = np.random.default_rng(11)
    model = lk.model_tuple(dem)
    n = _n(dem)
    lo, hi = np.full(n, -2.6), np.full(n, 2.6)
    solved = 0
    for k in range(24):
        a_s, a_goal = rng.uniform(-1.0, 1.0, (2, n))
        i, j = rng.choice(n, 2, replace=False)
        ang = rng.uniform(0, 2 * np.pi)
        u, v = np.zeros(n), np.zeros(n)
        u[i], u[j] = math.cos(ang), math.sin(ang)
        v[i], v[j] = -math.sin(ang), math.cos(ang)
        v *= rng.choice([-1.0, 1.0])
        r0 = float(rng.choice([0.3, 0.55, 0.8, 1.05]))
        anchored = bool(k % 2)
        entry = a_s.copy() if anchored else a_s + rng.uniform(-0.5, 0.5, n)
        turns = int(rng.integers(1, 5))
        theta_s = float(rng.uniform(-1, 1))
        # a goal attitude some radius reaches (most of them), or any (a quarter)
        r_true = float(rng.uniform(0.6, 1.0)) * r0
        base = entry if anchored else entry - r0 * u + r_true * u
        th_goal = (theta_s + _line_rotation(dem, a_s, base) + _line_rotation(dem, base, a_goal)
                   + turns * attitude_along(dem, 0.0, circle_loop(base, u, v, r_true, _PHI))[-1])
        if k % 4 == 3:
            th_goal = theta_s + float(rng.uniform(-1.5, 1.5))
        ref = _size_reference(dem, theta_s, a_s, th_goal, a_goal, entry, u, v, r0, turns,
                              anchored, lo, hi)
        out, r, rot, base = lk.size_loop(model, theta_s, a_s, th_goal, a_goal, entry, u, v,
                                         r0, turns, anchored, lo, hi, _COS, _SIN, _LINE)
        if ref is None:
            assert out != lk.SIZE_OK
            continue
        assert out == lk.SIZE_OK
        solved += 1
        assert (r, rot) == (ref[0], ref[1])
        np.testing.assert_array_equal(base, ref[2])
        pred = (theta_s + _line_rotation(dem, a_s, base) + turns * rot
                + _line_rotation(dem, base, a_goal))
        assert abs(pred - th_goal) <= 2e-3
    assert solved >= 8  # the law is exercised, not only the failures


def _full_screen(self, loops, need):
    """The screen before it was made lazy: every circle's path integral and self-collision."""
    inside = np.all((loops >= self.lo + 0.02) & (loops <= self.hi - 0.02), axis=(1, 2))
    inside &= self.self_world.valid_paths(
        np.concatenate([np.zeros(loops.shape[:2] + (1,)), loops], axis=-1))
    return attitude_along(self.dem, 0.0, loops)[:, -1], inside


@pytest.mark.parametrize("name", ["paper_task", "two_arm_task"])
def test_lazy_screen_chooses_the_loops_of_the_full_screen(name, monkeypatch):
    """choose_loop screens only the circles that can be ranked: the loops it returns (radius,
    entry, turns, rotation) are those of screening every candidate."""
    from ffplanner.planners.rrt import PlannerOptions
    from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT
    from ffplanner.planners.rrt.reorient import ReorientSteer
    from ffplanner.problem.scenario import load_scenario

    sc = load_scenario(name)
    rrt = KinodynamicRRT(sc, PlannerOptions.from_dict(sc.planner), np.random.default_rng(0))
    reo, roots = rrt.reorient, rrt.goal_states()[:2]
    rng = np.random.default_rng(4)
    n1, found = reo.n1, 0
    for _ in range(3):
        q = np.concatenate(([rng.uniform(-3, 3)], rng.uniform(reo.lo, reo.hi)))
        for root in roots:
            lazy = reo.choose_loop(float(q[0]), q[1:n1], root[:n1])
            with monkeypatch.context() as m:
                m.setattr(ReorientSteer, "_screen", _full_screen)
                full = reo.choose_loop(float(q[0]), q[1:n1], root[:n1])
            assert [(s.radius, s.turns, s.rotation, tuple(s.base), tuple(s.v)) for s in lazy] \
                == [(s.radius, s.turns, s.rotation, tuple(s.base), tuple(s.v)) for s in full]
            found += len(lazy)
    assert found > 0
