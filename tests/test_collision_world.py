"""The arm's world check: SATWorld vs CoalWorld vs PinocchioCollisionWorld, maps, set-up errors.

Tolerance band: the exact answer for a configuration is decided by its *margin*, the exact
signed distance (> 0 apart, <= 0 touching or overlapping) minimised over every checked
pair (each body vs each obstacle, the non-adjacent body pairs), computed here independently
of all three backends.  SAT is exact up to rounding; Coal (GJK/EPA, tolerance and security
margin 1e-9 m) may decide either way when ``|margin| <= COAL_TOUCH_BAND = 1e-7`` m.  Those
configurations are excluded from the agreement assertions explicitly and counted; outside
the band all three backends must agree on every configuration.
"""

from __future__ import annotations

import logging
import math
import textwrap
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest

from ffplanner.collision import (
    BROAD_PHASE_MIN_OBSTACLES,
    COAL_TOUCH_BAND,
    CoalWorld,
    PinocchioCollisionWorld,
    SATWorld,
    sm_configurations,
    validate_convex_polygon,
)
from ffplanner.collision.random_maps import cluttered_map as random_cluttered_map
from ffplanner.core.kinematics import sm_body_frames
from ffplanner.core.pinocchio_models import sm_geometry_models, sm_pin_model, sm_state_from_dem
from ffplanner.errors import InputError
from ffplanner.problem.scenario import load_scenario, scenario_from_dict

log = logging.getLogger(__name__)

N_CONFIGS = 10_000
BAND = COAL_TOUCH_BAND

# --------------------------------------------------------------------------------------------
# Maps and an independent exact signed distance
# --------------------------------------------------------------------------------------------


def cluttered_map(seed: int = 2024, n: int = 18) -> list[np.ndarray]:
    """The package's seeded cluttered map, each obstacle checked convex."""
    out = random_cluttered_map(seed, n)
    for p in out:
        validate_convex_polygon(p)
    return out


def _normals(P: np.ndarray) -> np.ndarray:
    e = np.roll(P, -1, axis=-2) - P
    n = np.stack([e[..., 1], -e[..., 0]], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _vertex_edge(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Min distance from the vertices of P (K, Vp, 2) to the edges of Q (K, Vq, 2)."""
    ab = np.roll(Q, -1, axis=-2) - Q
    ap = P[:, :, None, :] - Q[:, None, :, :]
    t = np.clip((ap * ab[:, None]).sum(-1) / (ab * ab).sum(-1)[:, None], 0.0, 1.0)
    diff = ap - t[..., None] * ab[:, None]
    return np.sqrt((diff**2).sum(-1)).min(axis=(1, 2))


def signed_distance_batch(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Exact signed distance of convex CCW polygons, batched: A (K, Va, 2), B (K, Vb, 2).

    > 0: the Euclidean distance; <= 0: minus the penetration depth (largest gap over the
    edge normals of both, which for convex polygons is the minimum translation distance).
    """
    N = np.concatenate([_normals(A), _normals(B)], axis=1)
    pa = np.einsum("kvd,kmd->kvm", A, N)
    pb = np.einsum("kvd,kmd->kvm", B, N)
    gap = np.maximum(pb.min(1) - pa.max(1), pa.min(1) - pb.max(1)).max(-1)
    apart = np.minimum(_vertex_edge(A, B), _vertex_edge(B, A))
    return np.where(gap > 0, apart, gap)


def world_polygons(model, dem, Q: np.ndarray) -> np.ndarray:
    """Body polygons (K, n+1, V, 2) [m], inertial frame (all UARM-E bodies are 4-gons)."""
    origins, phi = sm_body_frames(model, dem, Q)
    shapes = np.stack([b.shape for b in model.bodies])  # (n+1, V, 2)
    c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
    x, y = shapes[None, ..., 0], shapes[None, ..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1) + origins[:, :, None, :]


def margins(model, dem, obstacles, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact (obstacle margin, self margin) [m] per configuration of Q (K, n+1)."""
    P = world_polygons(model, dem, Q)
    K, n1 = P.shape[:2]
    obst = np.full(K, np.inf)
    for o in obstacles:
        O = np.broadcast_to(o, (K, *o.shape))
        for i in range(n1):
            obst = np.minimum(obst, signed_distance_batch(P[:, i], O))
    selfm = np.full(K, np.inf)
    for a in range(n1):
        for b in range(a + 2, n1):
            selfm = np.minimum(selfm, signed_distance_batch(P[:, a], P[:, b]))
    return obst, selfm


def random_configs(rng: np.random.Generator, k: int, joint_span: float = 2.7) -> np.ndarray:
    """Base attitude in [-pi, pi], joints in [-span, span] (limits +-2.5: ~14 % outside)."""
    return np.column_stack([rng.uniform(-math.pi, math.pi, k),
                            rng.uniform(-joint_span, joint_span, (k, 2))])


# --------------------------------------------------------------------------------------------
# Fixtures
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper():
    return load_scenario("paper_task")


@pytest.fixture(scope="module")
def clutter():
    return cluttered_map()


def _worlds(model, dem, obstacles) -> dict:
    return {
        "sat": SATWorld(model, dem, obstacles),
        "coal": CoalWorld(model, dem, obstacles),  # broad phase automatic
        "coal-pairs": CoalWorld(model, dem, obstacles, broad_phase=False),
        "coal-bp": CoalWorld(model, dem, obstacles, broad_phase=True),
        "coal-robust": CoalWorld(model, dem, obstacles, broad_phase=False, robust=True),
        "coal-robust-bp": CoalWorld(model, dem, obstacles, broad_phase=True, robust=True),
        "pin": PinocchioCollisionWorld(model, dem, obstacles),
        "pin-bp": PinocchioCollisionWorld(model, dem, obstacles, broad_phase=True),
    }


def _compare(worlds: dict, Q: np.ndarray, margin: np.ndarray, limits: np.ndarray) -> dict:
    """Validity from every world; assert agreement outside the band; return the counts."""
    exact = limits & (margin > 0)
    band = limits & (np.abs(margin) <= BAND)
    res = {name: w.valid(Q) for name, w in worlds.items()}
    counts = {"configs": len(Q), "in_band": int(band.sum()), "valid": int(exact.sum())}
    # SAT is exact up to rounding
    sure = ~limits | (np.abs(margin) > 1e-12)
    np.testing.assert_array_equal(res["sat"][sure], exact[sure])
    for name, v in res.items():
        dis = v != res["sat"]
        outside = np.flatnonzero(dis & ~band)
        assert outside.size == 0, (name, outside[:5], margin[outside[:5]])
        counts[f"disagree_{name}"] = int(dis.sum())
        counts[f"conservative_{name}"] = int((dis & ~v).sum())
        if dis.any():
            counts[f"max_margin_{name}"] = float(np.abs(margin[dis]).max())
    return counts


# --------------------------------------------------------------------------------------------
# Cross-checks
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("which", ["paper", "cluttered"])
def test_cross_check_10000_random_configurations(uarm, uarm_dem, paper, clutter, which):
    """SAT, Coal (pairs / broad phase) and Pinocchio agree on 10,000 seeded configurations."""
    obstacles = paper.obstacle_polygons if which == "paper" else clutter
    if which == "cluttered":
        assert 15 <= len(obstacles) <= 20 and len(obstacles) >= BROAD_PHASE_MIN_OBSTACLES
    worlds = _worlds(uarm, uarm_dem, obstacles)
    assert worlds["coal"].broad_phase == (which == "cluttered")
    Q = random_configs(np.random.default_rng(11), N_CONFIGS)
    limits = worlds["sat"].within_limits(Q)
    obst, selfm = margins(uarm, uarm_dem, obstacles, Q)
    margin = np.minimum(obst, selfm)
    counts = _compare(worlds, Q, margin, limits)
    log.info("cross-check %s map: %s", which, counts)
    # a sample that exercises every outcome
    n_lim = int((~limits).sum())
    n_obst = int((limits & (obst <= 0)).sum())
    n_self = int((limits & (selfm <= 0)).sum())
    assert 500 < n_lim < 2500 and n_self > 200
    assert counts["valid"] > 0.2 * N_CONFIGS
    if which == "cluttered":
        assert n_obst > 0.2 * N_CONFIGS
        assert counts["valid"] < 0.8 * N_CONFIGS
    else:
        assert n_obst > 50


def test_cross_check_near_contact_band(uarm, uarm_dem, clutter):
    """Configurations bisected onto contact then pushed ~1e-9..1e-3 m off it: outside the
    1e-7 m band the backends agree; inside it disagreements are counted (and allowed)."""
    sat = SATWorld(uarm, uarm_dem, clutter)
    rng = np.random.default_rng(5)
    Q = random_configs(rng, 6000, joint_span=2.5)
    ok = sat.valid(Q)
    good, bad = Q[ok][:700], Q[~ok][:700]
    lo, hi = np.zeros(len(good)), np.ones(len(good))
    for _ in range(55):  # bisection on the segment good -> bad, SAT decides
        mid = 0.5 * (lo + hi)
        v = sat.valid(good + mid[:, None] * (bad - good))
        lo, hi = np.where(v, mid, lo), np.where(v, hi, mid)
    step = np.linalg.norm(bad - good, axis=1)
    off = rng.choice([-1.0, 1.0], (3, len(good))) * 10.0 ** rng.uniform(-8, -2.5, (3, len(good)))
    t = np.concatenate([lo, hi, *[lo + off_k / np.maximum(step, 1e-3) for off_k in off]])
    base = np.concatenate([good] * 5)
    delta = np.concatenate([bad - good] * 5)
    Qc = base + t[:, None] * delta
    worlds = _worlds(uarm, uarm_dem, clutter)
    limits = worlds["sat"].within_limits(Qc)
    margin = np.minimum(*margins(uarm, uarm_dem, clutter, Qc))
    counts = _compare(worlds, Qc, margin, limits)
    log.info("near-contact: %s", counts)
    assert counts["in_band"] > 1000  # the bisected points and the smallest offsets
    assert int((np.abs(margin) > BAND).sum()) > 1000  # and plenty of decided ones
    for name in ("coal", "coal-pairs", "coal-bp", "coal-robust", "coal-robust-bp", "pin",
                 "pin-bp"):
        # inside the band Coal errs on the safe side: "collision" where SAT says "free"
        assert counts[f"conservative_{name}"] == counts[f"disagree_{name}"], name


def test_valid_paths_agree(uarm, uarm_dem, clutter):
    worlds = _worlds(uarm, uarm_dem, clutter)
    rng = np.random.default_rng(8)
    start = random_configs(rng, 150, joint_span=2.6)
    Q = start[:, None, :] + np.linspace(0, 1, 12)[None, :, None] * rng.normal(0, 0.3, (150, 1, 3))
    ref = worlds["sat"].valid_paths(Q)
    assert 10 < ref.sum() < 140
    np.testing.assert_array_equal(ref, worlds["sat"].valid(Q).all(axis=1))
    for name, w in worlds.items():
        np.testing.assert_array_equal(w.valid_paths(Q), ref, err_msg=name)


def test_clearance_agrees(uarm, uarm_dem, clutter):
    """Coal and Pinocchio minimum distances match the exact one and SATWorld.clearance."""
    worlds = _worlds(uarm, uarm_dem, clutter)
    del worlds["sat"]
    sat = SATWorld(uarm, uarm_dem, clutter)
    Q = random_configs(np.random.default_rng(21), 400, joint_span=2.5)
    obst, _ = margins(uarm, uarm_dem, clutter, Q)
    apart = np.flatnonzero(obst > BAND)[:120]
    hit = np.flatnonzero(obst < -BAND)[:40]
    assert len(apart) == 120 and len(hit) == 40
    for k in apart:
        assert sat.clearance(Q[k]) == pytest.approx(obst[k], abs=1e-12)
        for name, w in worlds.items():
            assert w.clearance(Q[k]) == pytest.approx(obst[k], abs=1e-8), name
            assert w.signed_clearance(Q[k]) == pytest.approx(obst[k], abs=1e-8), name
    for k in hit:
        assert sat.clearance(Q[k]) == 0.0
        for name, w in worlds.items():
            assert w.clearance(Q[k]) == 0.0, name
            assert w.signed_clearance(Q[k]) < 0.0, name
    for w in (CoalWorld(uarm, uarm_dem, []), PinocchioCollisionWorld(uarm, uarm_dem, [])):
        assert w.clearance(Q[0]) == math.inf


def test_self_clearance(uarm, uarm_dem):
    w = CoalWorld(uarm, uarm_dem, [])
    Q = random_configs(np.random.default_rng(4), 60, joint_span=2.5)
    _, selfm = margins(uarm, uarm_dem, [], Q)
    for q, d in zip(Q, selfm):
        got = w.self_clearance(q)
        if d > 0:
            assert got == pytest.approx(d, abs=1e-8)
        else:
            assert got <= BAND


# --------------------------------------------------------------------------------------------
# Joint limits first, self-collision
# --------------------------------------------------------------------------------------------


def test_joint_limits_checked_before_geometry(uarm, uarm_dem, paper, monkeypatch):
    obstacles = paper.obstacle_polygons
    worlds = _worlds(uarm, uarm_dem, obstacles)
    inside = np.array([[0.3, 2.5, -2.5], [0.0, -2.5, 0.0], [0.0, 0.0, 2.5], [1.0, 1.0, 1.0]])
    outside = np.array([[0.3, 2.5 + 1e-12, -1.0], [0.0, 0.0, -2.5 - 1e-9], [0.0, -3.0, 3.0],
                        [0.0, 2.6, 2.2]])
    assert not worlds["sat"].within_limits(outside).any()
    free = np.minimum(*margins(uarm, uarm_dem, obstacles, outside[:2])) > 0
    assert free.all()  # geometrically free: only the limits make these invalid
    for name, w in worlds.items():
        assert not w.valid(outside).any(), name
        assert not any(w.is_valid(q) for q in outside), name
        # the limit itself is allowed (strict inequality)
        exp = np.minimum(*margins(uarm, uarm_dem, obstacles, inside)) > 0
        np.testing.assert_array_equal(w.valid(inside), exp, err_msg=name)

    def boom(*_args, **_kw):
        raise AssertionError("geometry queried for a configuration outside the limits")

    for cls, meth in ((CoalWorld, "_free"), (PinocchioCollisionWorld, "_free"),
                      (PinocchioCollisionWorld, "_collides_pin")):
        monkeypatch.setattr(cls, meth, boom)
    for name in ("coal", "coal-pairs", "coal-robust-bp", "pin", "pin-bp"):
        w = worlds[name]
        assert not w.valid(outside).any()
        assert not any(w.is_valid(q) for q in outside)
        assert not w.valid_paths(outside[None]).any()


@pytest.mark.parametrize("q", [(0.0, 2.5, 2.2), (0.7, 2.4, 2.3), (-2.0, -2.5, -2.2),
                               (0.0, 2.5, 0.5)])
def test_self_collision_folded_arm(uarm, uarm_dem, q):
    """Folding the arm brings link3 onto the base: invalid with no obstacle at all."""
    q = np.array(q)
    _, selfm = margins(uarm, uarm_dem, [], q[None])
    assert selfm[0] < -1e-3
    for name, w in _worlds(uarm, uarm_dem, []).items():
        assert not w.is_valid(q), name
        assert not w.valid(q[None])[0], name
    from ffplanner.planners.rrt.kinodynamic import collision_report

    assert "self-collision of 'base' and 'link3'" in collision_report(
        SATWorld(uarm, uarm_dem, []), q)
    unfolded = np.array([q[0], 0.3, 0.2])
    for name, w in _worlds(uarm, uarm_dem, []).items():
        assert w.is_valid(unfolded), name


def test_adjacent_bodies_not_checked(uarm, uarm_dem):
    """Adjacent bodies overlap at their shared joint: never a self-collision."""
    q = np.array([0.0, 2.5, -2.5])  # link2 folded over the base, link3 back along link2
    for name, w in _worlds(uarm, uarm_dem, []).items():
        np.testing.assert_array_equal(w.self_pairs, [[0, 2]])
        assert w.is_valid(q) == (np.minimum(*margins(uarm, uarm_dem, [], q[None]))[0] > 0), name


# --------------------------------------------------------------------------------------------
# Geometry: body polygons vs Pinocchio's placements of the URDF collision boxes
# --------------------------------------------------------------------------------------------


def test_body_polygons_equal_pinocchio_box_placements(uarm, uarm_dem):
    """SATWorld.body_polygons == the SM URDF collision boxes placed by
    pin.updateGeometryPlacements (UARM-E's bodies are rectangles: exact)."""
    pm = sm_pin_model(uarm)
    pd = pm.createData()
    _, gm = sm_geometry_models(uarm, pm)
    gd = gm.createData()
    sat = SATWorld(uarm, uarm_dem, [])
    pw = PinocchioCollisionWorld(uarm, uarm_dem, [])
    signs = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    Q = random_configs(np.random.default_rng(3), 200, joint_span=3.0)
    Q[:, 0] = np.random.default_rng(4).uniform(-8, 8, 200)  # any base attitude
    qpins = sm_configurations(uarm, uarm_dem, Q)
    for q, qpin in zip(Q, qpins):
        q_pin, _ = sm_state_from_dem(uarm, uarm_dem, q, np.zeros(3))
        np.testing.assert_allclose(qpin, q_pin, atol=1e-15)
        pin.updateGeometryPlacements(pm, pd, gm, gd, q_pin)
        polys = sat.body_polygons(q)
        for body, poly in zip(uarm.bodies, polys):
            g = gm.getGeometryId(f"{body.name}_0")
            obj = gm.geometryObjects[g]
            assert isinstance(obj.geometry, coal.Box)
            half = np.asarray(obj.geometry.halfSide)
            M = gd.oMg[g]
            R, t = np.asarray(M.rotation), np.asarray(M.translation)
            np.testing.assert_allclose(R[2], [0, 0, 1], atol=1e-15)  # planar: about z only
            assert abs(t[2]) < 1e-15
            corners = np.column_stack([signs * half[:2], np.zeros(4)]) @ R.T + t
            np.testing.assert_allclose(corners[:, :2], poly, atol=1e-12)
        for a, b in zip(pw.body_box_polygons(q), polys):
            np.testing.assert_allclose(a, b, atol=1e-12)


def test_obstacle_geometry_objects(uarm, uarm_dem, clutter):
    """Rectangles become coal.Box objects, other polygons coal.Convex prisms; pairs are
    robot-vs-obstacle plus the non-adjacent self pair, none obstacle-vs-obstacle."""
    pw = PinocchioCollisionWorld(uarm, uarm_dem, clutter)
    assert pw.obstacle_kinds == ["box", "convex"] * 9
    gm, gd = pw.geom_model, pw.geom_data
    assert gm.ngeoms == 3 + 18
    assert len(gm.collisionPairs) == 3 * 18 + 1
    robot = set(pw.body_geometry_ids)
    for cp in gm.collisionPairs:
        assert cp.first in robot or cp.second in robot
    pin.updateGeometryPlacements(pw.pin_model, pw.pin_data, gm, gd,
                                 pw.sm_configuration(np.zeros(3)))
    for gid, poly, kind in zip(pw.obstacle_geometry_ids, clutter, pw.obstacle_kinds):
        obj = gm.geometryObjects[gid]
        assert obj.parentJoint == 0
        if kind == "box":
            half = np.asarray(obj.geometry.halfSide)
            M = gd.oMg[gid]
            signs = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
            corners = (np.column_stack([signs * half[:2], np.zeros(4)]) @ np.asarray(M.rotation).T
                       + np.asarray(M.translation))[:, :2]
            np.testing.assert_allclose(corners, poly, atol=1e-14)
    for req in gd.collisionRequests:
        assert req.security_margin > 0  # touching counts as collision


def test_touching_counts_as_collision(uarm, uarm_dem):
    """An obstacle sharing an edge with the base (exactly touching) collides in every world;
    moved 1e-6 m away it does not."""
    q = np.array([0.0, 1.2, 0.6])
    base = SATWorld(uarm, uarm_dem, []).body_polygons(q)[0]  # axis-aligned square
    x0 = base[:, 0].min()
    y0, y1 = base[:, 1].min(), base[:, 1].max()
    for gap, expect in ((0.0, False), (1e-6, True)):
        ob = np.array([[x0 - 0.05 - gap, y0], [x0 - gap, y0], [x0 - gap, y1],
                       [x0 - 0.05 - gap, y1]])
        for name, w in _worlds(uarm, uarm_dem, [ob]).items():
            assert w.is_valid(q) is expect, (name, gap)


# --------------------------------------------------------------------------------------------
# Maps from scenario files: one-line errors naming the file and the obstacle
# --------------------------------------------------------------------------------------------

GOOD_BOX = "- box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}"


def _write(tmp_path: Path, obstacle_yaml: str, name: str = "bad_map.yaml") -> Path:
    text = textwrap.dedent("""\
        model: uarm-e
        start: {q: [0.0, 1.2, 0.6]}
        goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}
        obstacles:
        """) + "".join(f"  {line}\n" for line in (GOOD_BOX, obstacle_yaml))
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize(
    "obstacle, words",
    [
        ("- polygon: [[0.0, 0.5], [0.1, 0.5], [0.05, 0.52], [0.1, 0.6], [0.0, 0.6]]",
         "not convex"),
        ("- polygon: [[0.0, 0.5], [0.0, 0.6], [0.1, 0.6], [0.1, 0.5]]", "clockwise"),
        ("- polygon: [[0.0, 0.5], [0.1, .nan], [0.1, 0.6]]", "finite"),
        ("- polygon: [[0.0, 0.5], [.inf, 0.5], [0.1, 0.6]]", "finite"),
        ("- polygon: [[0.0, 0.5], [0.1, 0.55], [0.2, 0.6]]", "zero area"),
        ("- polygon: [[0.0, 0.5], [0.1, 0.5]]", "at least 3"),
        ("- polygon: [[0, 0.5], [0.1, 0.5], [0.1, 0.6], [0, 0.6], [0.05, 0.62], [-0.01, 0.55]]",
         "not convex"),
        ("- box: {center: [0.3, 0.3], size: [0.0, 0.05]}", "sizes must be > 0"),
        ("- box: {center: [0.3, 0.3], size: [0.05, -0.01]}", "sizes must be > 0"),
        ("- box: {center: [.nan, 0.3], size: [0.05, 0.05]}", "finite"),
        ("- box: {center: [0.3, 0.3], size: [0.05, 0.05], angle: .nan}", "finite"),
        ("- box: {center: [0.3, 0.3]}", "missing"),
        ("- circle: {center: [0.3, 0.3], radius: 0.1}", "unknown obstacle kind"),
    ],
)
def test_bad_map_one_line_error(tmp_path, obstacle, words):
    path = _write(tmp_path, obstacle)
    with pytest.raises(InputError) as exc:
        load_scenario(path)
    msg = str(exc.value)
    assert "\n" not in msg
    assert msg.startswith(str(path))
    assert "obstacles[1]" in msg and "obstacles[0]" not in msg
    assert words in msg, msg


def test_good_map_loads(tmp_path):
    path = _write(tmp_path, "- polygon: [[0.0, 0.5], [0.1, 0.5], [0.1, 0.6], [0.0, 0.6]]")
    sc = load_scenario(path)
    assert [o.label for o in sc.obstacles] == ["obstacle 0 (box)", "obstacle 1 (polygon)"]
    for w in (SATWorld(sc.model, sc.dem, sc.obstacle_polygons),
              CoalWorld(sc.model, sc.dem, sc.obstacles),
              PinocchioCollisionWorld(sc.model, sc.dem, sc.obstacles)):
        assert w.is_valid(sc.start_q)
    assert PinocchioCollisionWorld(sc.model, sc.dem, sc.obstacles).obstacle_kinds == [
        "box", "box"]


# --------------------------------------------------------------------------------------------
# Start / goal in collision: a clear error from plan() before any search
# --------------------------------------------------------------------------------------------


def _scenario(start_q, goal, obstacles):
    data = {"model": "uarm-e", "start": {"q": list(start_q)}, "goal": goal,
            "obstacles": obstacles}
    return scenario_from_dict(data, source="collide.yaml")


def _box_on(poly: np.ndarray, size: float = 0.03) -> dict:
    c = poly.mean(axis=0)
    return {"box": {"center": [float(c[0]), float(c[1])], "size": [size, size]}}


@pytest.fixture
def no_search(monkeypatch):
    from ffplanner.planners.rrt.kinodynamic import KinodynamicRRT

    def boom(*_a, **_k):
        raise AssertionError("the search started")

    monkeypatch.setattr(KinodynamicRRT, "new_tree", boom)


def _plan_error(scenario) -> str:
    from ffplanner.planners.rrt import plan

    with pytest.raises(InputError) as exc:
        plan(scenario, seed=0)
    msg = str(exc.value)
    assert "\n" not in msg and msg.startswith("collide.yaml")
    return msg


def test_start_in_collision_with_obstacle(uarm, uarm_dem, no_search):
    q0 = np.array([0.0, 1.2, 0.6])
    link3 = SATWorld(uarm, uarm_dem, []).body_polygons(q0)[2]
    sc = _scenario(q0, {"end_effector": [0.3766, 0.1142], "tolerance": 0.01},
                   [{"box": {"center": [0.9, 0.9], "size": [0.05, 0.05]}}, _box_on(link3)])
    assert not CoalWorld(uarm, uarm_dem, sc.obstacles).is_valid(q0)
    msg = _plan_error(sc)
    assert "start.q" in msg and "start configuration is invalid" in msg
    assert "body 'link3' collides with obstacle 1" in msg


def test_start_self_collision(uarm, uarm_dem, no_search):
    sc = _scenario([0.0, 2.5, 2.2],
                   {"end_effector": [0.3766, 0.1142], "tolerance": 0.01}, [])
    msg = _plan_error(sc)
    assert "start.q" in msg and "self-collision of 'base' and 'link3'" in msg


def test_goal_configuration_in_collision(uarm, uarm_dem, no_search):
    qg = np.array([0.0, -1.0, 0.5])
    link3 = SATWorld(uarm, uarm_dem, []).body_polygons(qg)[2]
    sc = _scenario([0.0, 1.2, 0.6], {"q": qg.tolist(), "q_tolerance": 0.05},
                   [_box_on(link3, 0.02)])
    assert SATWorld(uarm, uarm_dem, sc.obstacle_polygons).is_valid(sc.start_q)
    msg = _plan_error(sc)
    assert "goal.q" in msg and "goal configuration is invalid" in msg
    assert "body 'link3' collides with obstacle 0" in msg


def test_goal_end_effector_inside_obstacle(uarm, uarm_dem, no_search):
    sc = _scenario([0.0, 1.2, 0.6],
                   {"end_effector": [0.3766, 0.1142], "tolerance": 0.01},
                   [{"box": {"center": [0.3766, 0.1142], "size": [0.06, 0.06]}}])
    msg = _plan_error(sc)
    assert "goal.end_effector" in msg and "collision-free" in msg
