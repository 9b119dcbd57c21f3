"""dmg.LiveGrid: a world replaced while other threads check (run by ctest as python_tests;
PYTHONPATH=<build>/python).

Every answer is held against an exact test written here in NumPy, independent of the grid:
worlds of axis-aligned rectangles (occupancy cells), a rectangular robot, and the separating
axis theorem. A pose is valid iff it lies in the grid's box and the robot shares no area with
any rectangle. Poses within 1e-6 m of touching are left out: there the library's exact check
and this one may disagree by rounding (~1e-9 m, grid_scene.hpp).
"""
import threading

import numpy as np
import pytest

import dmg

RESOLUTION = 0.1  # m per occupancy cell; the maps are 10 m x 10 m
HALF = (0.4, 0.3)  # the robot's half length and half width
ROBOT = dmg.robot_from_points(np.array([[-HALF[0], -HALF[1]], [HALF[0], -HALF[1]],
                                        [HALF[0], HALF[1]], [-HALF[0], HALF[1]]]))
# Cell rectangles (row0, row1, col0, col1) of each world; row = y, column = x.
WORLDS = [
    [(40, 60, 20, 40), (75, 80, 10, 90)],
    [(10, 30, 60, 80), (75, 80, 10, 90), (45, 55, 45, 55)],
]
TOUCH = 1e-6


def occupancy_world(rects):
    cells = np.zeros((100, 100), np.int8)
    for r0, r1, c0, c1 in rects:
        cells[r0:r1, c0:c1] = 100
    return dmg.world_from_occupancy(cells, RESOLUTION)


def boxes(rects):
    """(x0, y0, x1, y1) in metres of each rectangle."""
    h = RESOLUTION
    return [(c0 * h, r0 * h, c1 * h, r1 * h) for r0, r1, c0, c1 in rects]


def reference(rects, states, bounds):
    """(valid, ambiguous) by the separating axis theorem: the overlap of the robot and a box
    is positive iff the projections overlap on all four axes (the box's x and y, the robot's
    u and v). depth = the smallest of the four overlaps: > 0 collides, < 0 separated."""
    x, y, th = states[:, 0], states[:, 1], states[:, 2]
    c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
    ux, uy, vx, vy = np.cos(th), np.sin(th), -np.sin(th), np.cos(th)
    a, b = HALF
    collides = np.zeros(len(states), bool)
    ambiguous = np.zeros(len(states), bool)
    for x0, y0, x1, y1 in boxes(rects):
        cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
        dx, dy = cx - x, cy - y
        depths = [
            hx + a * c + b * s - np.abs(dx),                     # the box's x axis
            hy + a * s + b * c - np.abs(dy),                     # its y axis
            a + hx * c + hy * s - np.abs(dx * ux + dy * uy),     # the robot's u
            b + hx * s + hy * c - np.abs(dx * vx + dy * vy),     # its v
        ]
        depth = np.min(depths, axis=0)
        collides |= depth > 0
        ambiguous |= np.abs(depth) < TOUCH
    x0, y0, x1, y1 = bounds
    inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
    ambiguous |= np.isclose(x, x0) | np.isclose(x, x1) | np.isclose(y, y0) | np.isclose(y, y1)
    return inside & ~collides, ambiguous


def uniform_states(n, seed):
    return np.random.default_rng(seed).uniform([-0.5, -0.5, -np.pi], [10.5, 10.5, np.pi], (n, 3))


@pytest.fixture(scope="module")
def worlds():
    return [occupancy_world(r) for r in WORLDS]


@pytest.fixture(scope="module")
def grid(worlds):
    return dmg.build_grid(worlds[0], ROBOT, cell=0.05, orientations=16)


def grid_box(grid):
    s = grid.spec
    h = s.cell
    return (s.origin[0] - h / 2, s.origin[1] - h / 2, s.origin[0] + (s.nx - 0.5) * h,
            s.origin[1] + (s.ny - 0.5) * h)


def assert_answers(valid, rects, states, bounds):
    expected, ambiguous = reference(rects, states, bounds)
    sure = ~ambiguous
    assert sure.sum() > 0.99 * len(states)
    wrong = np.flatnonzero(sure & (valid != expected))
    assert wrong.size == 0, f"{wrong.size} wrong answers, e.g. state {states[wrong[0]]}"


def test_answers_and_update_report(worlds, grid):
    live = dmg.LiveGrid(grid, worlds[0], ROBOT)
    bounds = grid_box(grid)
    states = uniform_states(20000, seed=1)
    assert live.version() == 0
    valid, source, version = live.check(states, return_source=True, return_version=True)
    assert version == 0 and valid.dtype == bool and source.dtype == np.uint8
    assert set(np.unique(source)) == {0, 1}
    assert_answers(valid, WORLDS[0], states, bounds)
    expected, _ = reference(WORLDS[0], states, bounds)
    assert expected.any() and not expected.all()

    report = live.update(worlds[1])
    assert report["version"] == 1 == live.version()
    assert report["polygons_added"] > 0 and report["polygons_removed"] > 0
    assert 0 < report["changed_samples"] <= report["recomputed_samples"] <= grid.classes().size
    for key in ("grid_seconds", "exact_seconds", "total_seconds"):
        assert report[key] >= 0
    assert report["total_seconds"] >= report["grid_seconds"]
    assert live.world().polygon_count == worlds[1].polygon_count

    valid, version = live.check(states, return_version=True)
    assert version == 1
    assert_answers(valid, WORLDS[1], states, bounds)
    assert np.array_equal(live.check(states), valid)
    # The updated grid's classes are a full rebuild's (grid_update.hpp).
    rebuilt = dmg.build_grid(worlds[1], ROBOT, cell=0.05, orientations=16)
    assert np.array_equal(live.grid().classes(), rebuilt.classes())
    first = dmg.build_grid(worlds[0], ROBOT, cell=0.05, orientations=16)
    assert np.array_equal(grid.classes(), first.classes())  # the old grid stays whole
    assert live.grid().spec.nx == grid.spec.nx


def test_the_same_world_again_changes_nothing(worlds, grid):
    live = dmg.LiveGrid(grid, worlds[0], ROBOT)
    report = live.update(worlds[0])
    assert report["version"] == 1
    assert report["changed_samples"] == 0 and report["polygons_added"] == 0
    assert np.array_equal(live.grid().classes(), grid.classes())


def test_threads_check_while_another_updates(worlds, grid):
    """Four threads check batches while a fifth alternates the two worlds. Version v is
    world v % 2 (the first scene is version 0, each update adds 1), so every batch is held
    against the world of the version it reports: one world for the whole batch."""
    live = dmg.LiveGrid(grid, worlds[0], ROBOT)
    bounds = grid_box(grid)
    states = uniform_states(4000, seed=2)
    expected = [reference(r, states, bounds) for r in WORLDS]
    sure = ~(expected[0][1] | expected[1][1])
    assert not np.array_equal(expected[0][0][sure], expected[1][0][sure])  # the worlds differ
    updates = 12
    stop = threading.Event()
    seen, failures = [], []

    def checker(threads):
        while not stop.is_set():
            valid, version = live.check(states, threads=threads, return_version=True)
            seen.append(version)
            if not np.array_equal(valid[sure], expected[version % 2][0][sure]):
                failures.append(version)

    def updater():
        try:
            for k in range(1, updates + 1):
                assert live.update(worlds[k % 2])["version"] == k
        finally:
            stop.set()

    pool = [threading.Thread(target=checker, args=(t,)) for t in (1, 1, 2, 0)]
    pool.append(threading.Thread(target=updater))
    for t in pool:
        t.start()
    for t in pool:
        t.join(timeout=300)
    assert not any(t.is_alive() for t in pool)
    assert live.version() == updates
    assert not failures, f"batches answered for another world than their version's: {failures[:5]}"
    assert len(set(seen)) > 2  # checks really ran between updates
    valid, version = live.check(states, return_version=True)
    assert version == updates and np.array_equal(valid[sure], expected[updates % 2][0][sure])


def test_errors(worlds, grid):
    with pytest.raises(ValueError, match="overlap=False"):
        dmg.LiveGrid(dmg.build_grid(worlds[0], ROBOT, cell=0.25, orientations=8, overlap=True),
                     worlds[0], ROBOT)
    with pytest.raises(ValueError, match="another map"):
        dmg.LiveGrid(grid, worlds[1], ROBOT)
    live = dmg.LiveGrid(grid, worlds[0], ROBOT)
    states = uniform_states(10, seed=3)
    with pytest.raises(ValueError, match="float64"):
        live.check(states.astype(np.float32))
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        live.check(states[:, :2].copy())
    with pytest.raises(ValueError, match="contiguous"):
        live.check(np.asfortranarray(states))
    with pytest.raises(TypeError):
        live.check(states.tolist())
    with pytest.raises(TypeError):
        live.update("not a world")
    assert live.check(np.zeros((0, 3))).shape == (0,)
    nan = np.array([[np.nan, 5.0, 0.0], [5.0, 5.0, np.inf]])
    assert not live.check(nan).any()
    assert live.version() == 0


def test_bench_hook_runs_the_same_loop(worlds, grid):
    live = dmg.LiveGrid(grid, worlds[0], ROBOT)
    states = uniform_states(5000, seed=4)
    seconds, count = dmg._bench.check_loop_cpp(live, states)
    assert seconds >= 0 and count == int(live.check(states).sum())
