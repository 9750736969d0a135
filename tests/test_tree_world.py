"""The collision world and the inverse kinematics of trees (two arms on one base)."""

from __future__ import annotations

import numpy as np
import pytest

from ffplanner.collision.sat import sat_collide
from ffplanner.collision.tree_world import TreeSATWorld, tree_self_pairs
from ffplanner.core.random_trees import random_tree, random_two_arm_dict
from ffplanner.core.tree_ik import solve_tree_ik
from ffplanner.core.treekin import tree_body_polygons, tree_end_effectors
from ffplanner.errors import InputError
from ffplanner.model.arm import model_from_dict
from ffplanner.model.dem import compute_dem
from ffplanner.model.loading import load_model
from ffplanner.problem.scenario import box_polygon


@pytest.fixture(scope="module")
def two_arm():
    model = load_model("uarm-e-2arm")
    return model, compute_dem(model)


def test_every_pair_not_joined_by_a_joint_is_checked(two_arm):
    model, _ = two_arm
    pairs = {tuple(p) for p in tree_self_pairs(model).tolist()}
    # base-a2, a2-a3, base-b2, b2-b3 share joints; the inter-arm pairs are all there
    assert pairs == {(0, 2), (0, 4), (1, 3), (1, 4), (2, 3), (2, 4)}
    d = model.to_dict()  # two siblings at one point are exempt
    d["bodies"][3]["mount"] = {"at": [0.15, 0.0], "angle": 0.0}
    assert (1, 3) not in {tuple(p) for p in tree_self_pairs(model_from_dict(d)).tolist()}


def _reference_valid(world: TreeSATWorld, q: np.ndarray) -> bool:
    """Limits, then SAT on the numpy-placed polygons of every body and pair."""
    if not world.within_limits(q):
        return False
    polys = tree_body_polygons(world.model, world.dem, q)
    for p in polys:
        if any(sat_collide(p, np.asarray(o)) for o in world.obstacles):
            return False
    return not any(sat_collide(polys[a], polys[b])
                   for a, b in world.self_pairs)


@pytest.mark.parametrize("which", ["two-arm", "random3", "arms2+2", "arms3+3"])
def test_the_compiled_world_agrees_with_sat_on_placed_polygons(two_arm, which):
    rng = np.random.default_rng(5)
    if which == "two-arm":
        model, dem = two_arm
    elif which.startswith("random"):
        model = random_tree(int(which[-1]), rng)
        dem = compute_dem(model)
    else:
        model = model_from_dict(random_two_arm_dict(int(which[4]), int(which[6]), rng))
        dem = compute_dem(model)
    obstacles = [box_polygon((0.3, 0.2), (0.08, 0.12), 0.3),
                 box_polygon((-0.3, -0.1), (0.1, 0.1))]
    world = TreeSATWorld(model, dem, obstacles)
    Q = np.column_stack([rng.uniform(-3, 3, 600),
                         rng.uniform(model.joint_lower * 1.1, model.joint_upper * 1.1,
                                     (600, model.n_actuated))])
    got = world.valid(Q)
    want = np.array([_reference_valid(world, q) for q in Q])
    np.testing.assert_array_equal(got, want)
    assert got.any() and not got.all()  # both outcomes occur
    paths = world.valid_paths(Q[:600].reshape(100, 6, -1))
    np.testing.assert_array_equal(paths, want.reshape(100, 6).all(axis=1))


def test_inter_arm_contact_is_a_collision(two_arm):
    model, dem = two_arm
    world = TreeSATWorld(model, dem)
    # both arms up and their tips bent toward each other: a3 and b3 cross above the base
    q = np.array([0.0, 1.5, 0.9, -1.5, -0.9])
    polys = tree_body_polygons(model, dem, q)
    assert sat_collide(polys[2], polys[4])
    assert not any(sat_collide(polys[i], polys[j]) for i, j in world.self_pairs if (i, j) != (2, 4))
    assert not world.is_valid(q)
    assert world.is_valid(np.array([0.0, 0.3, 0.4, -0.3, -0.4]))


def test_ik_per_arm_reaches_one_or_both_goals_collision_free(two_arm):
    model, dem = two_arm
    world = TreeSATWorld(model, dem, [box_polygon((0.0, 0.45), (0.1, 0.06))])
    rng = np.random.default_rng(0)
    both = {"a3": np.array([0.35, 0.15]), "b3": np.array([-0.30, -0.20])}
    Q = solve_tree_ik(model, dem, both, rng, count=5, accept=world.is_valid)
    ee = tree_end_effectors(dem, Q)
    np.testing.assert_allclose(ee[:, 0], np.tile(both["a3"], (5, 1)), atol=1e-9)
    np.testing.assert_allclose(ee[:, 1], np.tile(both["b3"], (5, 1)), atol=1e-9)
    assert world.valid(Q).all() and len({tuple(np.round(q, 6)) for q in Q}) == 5
    one = solve_tree_ik(model, dem, {"b3": both["b3"]}, rng, count=5, accept=world.is_valid,
                        base_attitude=(0.2, 0.05))
    np.testing.assert_allclose(tree_end_effectors(dem, one)[:, 1], np.tile(both["b3"], (5, 1)),
                               atol=1e-9)
    assert np.all(np.abs(one[:, 0] - 0.2) <= 0.05)
    assert np.ptp(tree_end_effectors(dem, one)[:, 0], axis=0).max() > 0.01  # a3 free
    with pytest.raises(InputError, match="out of reach"):
        solve_tree_ik(model, dem, {"a3": np.array([2.0, 0.0])}, rng)
    with pytest.raises(InputError, match="not an end-effector"):
        solve_tree_ik(model, dem, {"a2": np.array([0.2, 0.0])}, rng)


def test_coal_agrees_with_sat_on_two_arms_away_from_touching(two_arm):
    from ffplanner.collision import COAL_TOUCH_BAND, CoalWorld
    from ffplanner.collision.distance import pair_distances
    from ffplanner.core.treekin import tree_absolute_angles

    model, dem = two_arm
    obstacles = [box_polygon((0.3, 0.25), (0.08, 0.12), 0.3)]
    sat, coal = TreeSATWorld(model, dem, obstacles), CoalWorld(model, dem, obstacles)
    np.testing.assert_array_equal(coal.self_pairs, sat.self_pairs)
    rng = np.random.default_rng(11)
    Q = np.column_stack([rng.uniform(-3, 3, 400),
                         rng.uniform(model.joint_lower, model.joint_upper, (400, 4))])
    margin = pair_distances(sat, tree_absolute_angles(dem, Q)).min(axis=1)
    clear = np.abs(margin) > COAL_TOUCH_BAND
    assert clear.sum() > 300 and (margin[clear] < 0).any() and (margin[clear] > 0).any()
    np.testing.assert_array_equal(coal.valid(Q)[clear], sat.valid(Q)[clear])
    np.testing.assert_array_equal(sat.valid(Q)[clear], margin[clear] > 0)


def test_a_tree_keeps_the_self_margin_as_a_chain_does(two_arm):
    """make_sat_world's ``self_margin`` holds for a tree while planning: self pairs closer
    than it are invalid, pairs well beyond it valid, obstacles and limits unchanged."""
    from ffplanner.collision.distance import pair_distances
    from ffplanner.collision.tree_world import make_sat_world
    from ffplanner.core.treekin import tree_absolute_angles

    model, dem = two_arm
    margin = 0.02
    plain = make_sat_world(model, dem, [])
    kept = make_sat_world(model, dem, [], self_margin=margin, limit_margin=0.05)
    assert isinstance(kept, TreeSATWorld) and kept.self_margin == margin
    rng = np.random.default_rng(4)
    Q = np.column_stack([rng.uniform(-3, 3, 3000),
                         rng.uniform(model.joint_lower + 0.05, model.joint_upper - 0.05,
                                     (3000, model.n_actuated))])
    d = pair_distances(plain, tree_absolute_angles(dem, Q)).min(axis=1)
    near = (d > 0) & (d < margin)  # apart, but closer than the margin
    far = d > 2 * margin  # (the grown bodies' mitred corners reach beyond margin / 2)
    assert near.sum() >= 5 and far.sum() >= 100
    np.testing.assert_array_equal(plain.valid(Q), d > 0)
    assert not kept.valid(Q[near]).any()
    assert kept.valid(Q[far]).all()
    q = Q[far][0].copy()
    q[1] = model.joint_upper[0] - 0.01  # inside the limit, not by the limit margin
    assert plain.within_limits(q) and not kept.within_limits(q) and not kept.is_valid(q)
