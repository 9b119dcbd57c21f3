"""Checker.clearance and world_from_polygons, against independent NumPy geometry.

The reference: for a convex robot and convex (rectangle) obstacles, the placed robot and an
obstacle overlap (closed sets) iff no edge normal of either separates them (the separating-
axis theorem); when they are disjoint their distance is the least distance from a vertex of
one to an edge of the other. The obstacles' union is at distance min over the obstacles.
Areas are the shoelace formula.
"""
import math

import numpy as np
import pytest

import dmg
from parallel_calls import run_in_threads

# Tolerance of clearance against the NumPy reference, metres. Both sides place the robot in
# doubles (~1e-15 m at these 20 m coordinates), the union snaps vertices to 2^-51 of the
# extent (~1e-14 m, geometry.hpp), and a distance taken as the root of a squared one loses
# ~1e-13 m² / (2d) near contact. 1e-9 m is above all of these for the states drawn here and is
# the library's own touching tolerance (planar_collision.hpp).
TOL = 1e-9

CAR = np.array([[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]])
PENTAGON = np.array([[0.4, 0.0], [0.1, 0.35], [-0.3, 0.2], [-0.3, -0.2], [0.1, -0.35]])


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=np.float64)


def shoelace(ring):
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def placed(body, state):
    c, s = math.cos(state[2]), math.sin(state[2])
    return body @ np.array([[c, s], [-s, c]]) + state[:2]


def overlap(a, b):
    """Convex polygons a, b (k, 2), closed: True iff they share a point (SAT)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        pa, pb = a @ normals.T, b @ normals.T
        if np.any((pa.max(axis=0) < pb.min(axis=0)) | (pb.max(axis=0) < pa.min(axis=0))):
            return False
    return True


def point_segment_distance(p, a, b):
    """Distances from points p (n, 2) to the segments a[i]-b[i] (m, 2): (n, m)."""
    ab = b - a
    t = ((p[:, None, :] - a[None]) * ab[None]).sum(-1) / (ab * ab).sum(-1)[None]
    q = a[None] + np.clip(t, 0, 1)[..., None] * ab[None]
    return np.linalg.norm(p[:, None, :] - q, axis=-1)


def polygon_distance(a, b):
    if overlap(a, b):
        return 0.0
    d1 = point_segment_distance(a, b, np.roll(b, -1, axis=0)).min()
    d2 = point_segment_distance(b, a, np.roll(a, -1, axis=0)).min()
    return min(d1, d2)


def reference_clearance(body, rects, state):
    robot = placed(body, state)
    return min(polygon_distance(robot, r) for r in rects)


def random_rects(rng, count, size=20.0):
    out = []
    for _ in range(count):
        x, y = rng.uniform(1, size - 3, 2)
        w, h = rng.uniform(0.2, 2.5, 2)
        out.append(rect(x, y, x + w, y + h))
    return out


@pytest.fixture(scope="module", params=["car", "pentagon"])
def scene(request):
    """Random rectangles (overlaps allowed: the world is their union) and a convex robot."""
    rng = np.random.default_rng(7)
    rects = random_rects(rng, 25)
    world = dmg.world_from_polygons(rects, bounds=(0.0, 0.0, 20.0, 20.0))
    body = CAR if request.param == "car" else PENTAGON
    robot = dmg.robot_from_points(body, name=request.param)
    grid = dmg.build_grid(world, robot, cell=0.1, orientations=36)
    return rects, body, world, robot, dmg.Checker(grid, world, robot)


def random_states(n, seed, lo=0.0, hi=20.0):
    return np.random.default_rng(seed).uniform([lo, lo, -math.pi], [hi, hi, math.pi], (n, 3))


def test_clearance_matches_independent_polygon_distance(scene):
    rects, body, _, _, checker = scene
    states = random_states(1500, 1)
    exact = checker.clearance(states, reach=math.inf)
    capped = checker.clearance(states)
    assert exact.dtype == np.float64 and exact.shape == (len(states),)
    ref = np.array([reference_clearance(body, rects, s) for s in states])
    assert np.all(exact >= 0)
    assert np.max(np.abs(exact - ref)) <= TOL
    # In collision: exactly 0, on both sides.
    assert np.array_equal(exact == 0, ref == 0)
    # The default reach caps the distance: exact below it, the reach itself above.
    reach = checker.clearance_reach
    assert reach == pytest.approx(2 * max(np.linalg.norm(body, axis=1)), rel=1e-9)
    assert np.max(np.abs(capped - np.minimum(ref, reach))) <= TOL
    # A smaller reach caps lower; the answers stay exact below it.
    small = checker.clearance(states, reach=0.3)
    assert np.max(np.abs(small - np.minimum(ref, 0.3))) <= TOL
    # The test means something: collisions, capped and uncapped distances all occur.
    assert np.sum(ref == 0) > 100 and np.sum(ref > reach) > 100
    assert np.sum((ref > 0) & (ref < reach)) > 100


def test_clearance_is_the_cpp_value_state_by_state(scene):
    _, _, _, _, checker = scene
    states = random_states(400, 2)
    batch = checker.clearance(states)
    batch_inf = checker.clearance(states, reach=math.inf)
    for i, s in enumerate(states):
        assert batch[i] == checker.clearance_one(*s), f"state {i}"
        assert batch_inf[i] == checker.clearance_one(*s, reach=math.inf), f"state {i}"


def test_clearance_agrees_with_check(scene):
    _, _, _, _, checker = scene
    states = random_states(5000, 3, lo=0.5, hi=19.5)  # inside the grid's box
    d = checker.clearance(states)
    valid = checker.check(states)
    # Valid ⇔ positive clearance, except within the touching tolerance.
    near = d < TOL
    assert np.array_equal(valid[~near], d[~near] > 0)
    assert not np.any(valid & (d == 0))


def test_clearance_outside_grid_is_geometric(scene):
    _, _, _, _, checker = scene
    s = np.array([[-50.0, -50.0, 0.3]])
    assert not checker.check(s)[0]  # outside the grid: invalid
    assert checker.clearance(s)[0] == checker.clearance_reach  # but far from every obstacle


def test_clearance_threads_and_split(scene):
    _, _, _, _, checker = scene
    states = random_states(20000, 4)
    one = checker.clearance(states, threads=1)
    assert np.array_equal(one, checker.clearance(states))
    assert np.array_equal(one, checker.clearance(states, threads=2))
    for r in run_in_threads(lambda k: checker.clearance(states), 4):
        assert np.array_equal(r, one)


def test_clearance_hostile_inputs(scene):
    _, _, _, _, checker = scene
    good = random_states(10, 5)
    for bad in (good.astype(np.float32), good.astype(np.int64), good[:, :2].copy(), good.ravel(),
                np.zeros((4, 3, 1)), np.asfortranarray(good), good[::2], good.T):
        with pytest.raises(ValueError):
            checker.clearance(bad)
    with pytest.raises(ValueError, match="ascontiguousarray"):
        checker.clearance(good[::2])
    with pytest.raises(TypeError):
        checker.clearance(good.tolist())
    empty = checker.clearance(np.zeros((0, 3)))
    assert empty.shape == (0,) and empty.dtype == np.float64
    weird = np.array([[np.nan, 5, 0], [5, np.inf, 0], [5, 5, np.nan], [5, 5, -np.inf]])
    assert np.array_equal(checker.clearance(weird), np.zeros(4))
    assert np.array_equal(checker.clearance(weird, reach=math.inf), np.zeros(4))
    for reach in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="reach"):
            checker.clearance(good, reach=reach)


def test_clearance_without_obstacles_is_infinite():
    world = dmg.world_from_polygons([], bounds=(0.0, 0.0, 10.0, 10.0))
    robot = dmg.robot_from_points(CAR)
    checker = dmg.Checker(dmg.build_grid(world, robot, cell=0.5, orientations=8), world, robot)
    states = random_states(5, 6, 1, 9)
    assert np.all(np.isinf(checker.clearance(states, reach=math.inf)))
    assert np.all(np.isinf(checker.clearance(states)))  # the reach caps only a found distance


# ---- world_from_polygons ------------------------------------------------------------------

def test_polygons_area_and_extent_against_shoelace():
    rng = np.random.default_rng(11)
    rings, holes_area, total = [], 0.0, 0.0
    # Disjoint convex polygons, one per 5 m cell, random orientation; every other one a hole.
    polygons = []
    for i in range(4):
        for j in range(4):
            # k >= 4 vertices in their own sectors (gaps <= 1.5 * 2pi/k): the centre lies
            # at least cos(1.18) = 0.38 m inside, so the 0.4 m square hole fits.
            k = int(rng.integers(4, 10))
            angles = 2 * math.pi * (np.arange(k) + rng.uniform(-0.25, 0.25, k)) / k
            r = rng.uniform(1.0, 2.2, k)
            ring = np.stack([5 * i + 2.5 + r * np.cos(angles), 5 * j + 2.5 + r * np.sin(angles)],
                            axis=1)
            if rng.integers(2):
                ring = ring[::-1].copy()  # clockwise: normalised, same area
            total += shoelace(ring)
            rings.append(ring)
            if (i + j) % 2:
                hole = rect(5 * i + 2.3, 5 * j + 2.3, 5 * i + 2.7, 5 * j + 2.7)
                holes_area += shoelace(hole)
                polygons.append([ring, hole])
            else:
                polygons.append(ring)
    world = dmg.world_from_polygons(polygons)
    # The union snaps to 2^-51 of the extent (geometry.hpp): relative 1e-12 is generous.
    assert world.area == pytest.approx(total - holes_area, rel=1e-12)
    pts = np.concatenate(rings)
    assert world.extent == pytest.approx((*pts.min(axis=0), *pts.max(axis=0)), abs=1e-12)
    assert world.polygon_count == 16
    assert world.source == "polygons"
    bounded = dmg.world_from_polygons(polygons, bounds=(-1.0, -2.0, 30.0, 40.0))
    assert bounded.extent == (-1.0, -2.0, 30.0, 40.0)
    assert bounded.area == world.area


def test_polygons_overlaps_are_united():
    world = dmg.world_from_polygons([rect(0, 0, 2, 1), rect(1, 0, 3, 1)])
    assert world.area == pytest.approx(3.0, rel=1e-12)
    assert world.polygon_count == 1


def test_polygons_self_crossing_ring_is_the_union_of_its_lobes():
    # shapes.hpp: an obstacle ring that crosses itself is read as the union of its lobes (a
    # robot outline that does is refused).
    bowtie = np.array([[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]])
    world = dmg.world_from_polygons([bowtie])
    lobe = shoelace(np.array([[0, 0], [1, 1], [0, 2.0]]))
    assert world.area == pytest.approx(2 * lobe, rel=1e-12)
    with pytest.raises(ValueError, match="cross"):
        dmg.robot_from_points(bowtie)


def test_polygons_hostile_inputs():
    good = rect(0, 0, 1, 1)
    cases = [
        ([good.astype(np.float32)], "float64"),
        ([good[:, :1].copy()], r"\(k, 2\)"),
        ([np.zeros((4, 2, 1))], r"\(k, 2\)"),
        ([np.asfortranarray(np.ones((4, 2)))], "contiguous"),
        ([good[::2]], "contiguous"),
        ([good.tolist()], r"polygons\[0\]\[0\]"),
        ([[good, "hole"]], r"polygons\[0\]\[1\]"),
        ([3.0], r"polygons\[0\]"),
        ([[]], "empty"),
        (good, "list of polygons"),
        ([good[:2].copy()], "at least 3 points"),
        ([np.array([[0, 0], [1, np.nan], [1, 1.0]])], "finite"),
        ([np.array([[0, 0], [1, np.inf], [1, 1.0]])], "finite"),
        ([np.array([[0, 0], [1e12, 0], [1, 1.0]])], "1e9|invalid polygons"),
        ([[good, np.array([[0, 0], [np.nan, 0], [1, 1.0]])]], r"holes\[0\]"),
        ([], "bounds"),
    ]
    for polygons, message in cases:
        with pytest.raises(ValueError, match=message):
            dmg.world_from_polygons(polygons)
    for bounds in ((1.0, 0.0, 0.0, 1.0), (0.0, 0.0, math.nan, 1.0), (0.0, 0.0, math.inf, 1.0)):
        with pytest.raises(ValueError, match="bounds"):
            dmg.world_from_polygons([good], bounds=bounds)
    with pytest.raises(TypeError):
        dmg.world_from_polygons(5)
