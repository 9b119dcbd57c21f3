"""Tests of the dmg Python module (run by ctest as python_tests; PYTHONPATH=<build>/python)."""
import gc
import math
import os

import numpy as np
import pytest

import dmg
from parallel_calls import run_in_threads

MAPS = os.environ.get("DMG_MAPS") or os.path.join(os.path.dirname(__file__), "..", "..", "maps")


def maps(*parts):
    return os.path.join(MAPS, *parts)


@pytest.fixture(scope="module")
def bugtrap():
    """The bundled bug trap with the L-shaped robot, a small grid with overlap values."""
    p = dmg.load_problem(maps("worlds", "bugtrap.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.1, orientations=72, overlap=True)
    return p, grid, dmg.Checker(grid, p.world, p.robot)


def uniform_states(bounds, n, seed, margin=1.0):
    lo = [bounds[0] - margin, bounds[1] - margin, -2 * math.pi]
    hi = [bounds[2] + margin, bounds[3] + margin, 2 * math.pi]
    return np.random.default_rng(seed).uniform(lo, hi, (n, 3))


def nearest_class(grid, classes, states):
    """Class of each state's nearest sample, by the grid's rule (cspace.hpp), computed here
    from the spec and the class array alone; 3 = outside the grid's box."""
    s = grid.spec
    fx = (states[:, 0] - s.origin[0]) / s.cell
    fy = (states[:, 1] - s.origin[1]) / s.cell
    ix, iy = np.floor(fx + 0.5).astype(np.int64), np.floor(fy + 0.5).astype(np.int64)
    j = np.floor(np.mod(states[:, 2], 2 * math.pi) / (2 * math.pi / s.orientations) + 0.5).astype(np.int64)
    j %= s.orientations
    inside = (fx >= -0.5) & (fx <= s.nx - 0.5) & (fy >= -0.5) & (fy <= s.ny - 0.5)
    out = np.full(len(states), 3, np.uint8)
    out[inside] = classes[j[inside], iy[inside].clip(0, s.ny - 1), ix[inside].clip(0, s.nx - 1)]
    return out


def check_against_scalar_and_classes(grid, checker, states):
    valid, source = checker.check(states, return_source=True)
    assert valid.dtype == np.bool_ and source.dtype == np.uint8 and valid.shape == source.shape == (len(states),)
    # The C++ GridScene::check, called once per state (the module's scalar path).
    for i, s in enumerate(states):
        assert (bool(valid[i]), int(source[i])) == checker.check_one(*s), f"state {i}: {s}"
    # Grid answers: free ⇔ valid, collision and outside ⇔ invalid; band ⇔ the exact check.
    # Ties between two samples (a state exactly half-way) have probability 0 for these states.
    cls = nearest_class(grid, grid.classes(), states)
    assert np.array_equal(source == 1, cls == 1)
    assert np.array_equal(valid[cls != 1], cls[cls != 1] == 0)
    # The test means something only if every kind of answer occurs.
    for c in range(4):
        assert (cls == c).sum() > 0, f"no state of class {c}"
    assert valid[source == 1].any() and not valid[source == 1].all()
    return valid


def test_bugtrap_answers_equal_scene(bugtrap):
    p, grid, checker = bugtrap
    check_against_scalar_and_classes(grid, checker, uniform_states(p.bounds, 50000, seed=1))


def test_maze_answers_equal_scene(tmp_path):
    p = dmg.load_problem(maps("ompl-mazes", "normal.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.1, orientations=72)
    path = str(tmp_path / "normal.dmgc")
    grid.save(path)
    loaded = dmg.load_grid(path)  # the file's answers, not the built grid's
    assert np.array_equal(loaded.classes(), grid.classes())
    checker = dmg.Checker(loaded, p.world, p.robot)
    check_against_scalar_and_classes(loaded, checker, uniform_states(p.bounds, 30000, seed=2))
    assert checker.check_one(*p.start)[0] and checker.check_one(*p.goal)[0]


def test_spec_and_arrays(bugtrap):
    p, grid, _ = bugtrap
    s = grid.spec
    assert (s.nx, s.ny, s.orientations, s.cell) == (200, 200, 72, 0.1)
    assert s.origin == pytest.approx((0.05, 0.05))
    classes, overlap = grid.classes(), grid.overlap()
    assert classes.shape == overlap.shape == (72, 200, 200)
    assert classes.dtype == np.uint8 and overlap.dtype == np.float32
    assert set(np.unique(classes)) == {0, 1, 2}
    fractions = [np.mean(classes == c) for c in range(3)]
    assert fractions == pytest.approx(grid.class_fractions(), abs=1e-12)
    # Overlap c is an area ratio in [0, 1]; free samples have c = 0 (their dilated robot
    # touches no obstacle), collision samples c > 0.
    assert overlap.min() >= 0 and overlap.max() <= 1 + 1e-5
    assert np.all(overlap[classes == 0] < 1e-5) and np.all(overlap[classes == 2] > 0)


def test_overlap_view_keeps_grid_alive_and_is_read_only():
    p = dmg.load_problem(maps("worlds", "bugtrap.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.2, orientations=16, overlap=True)
    view = grid.overlap()
    assert not view.flags.owndata  # zero-copy: the grid's memory
    again = grid.overlap()
    assert again.__array_interface__["data"][0] == view.__array_interface__["data"][0]
    total = float(view.sum(dtype=np.float64))
    classes = grid.classes()
    del grid, again
    gc.collect()
    assert float(view.sum(dtype=np.float64)) == total  # still the grid's values
    with pytest.raises(ValueError):
        view[0, 0, 0] = 1
    with pytest.raises(ValueError):
        view.flags.writeable = True
    with pytest.raises(ValueError):
        classes[0, 0, 0] = 1
    sub = view[3]  # a slice of the view is a view too, and read-only
    with pytest.raises(ValueError):
        sub[0, 0] = 1


def test_checker_keeps_grid_alive(bugtrap):
    p, _, _ = bugtrap
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.2, orientations=16)
    checker = dmg.Checker(grid, p.world, p.robot)
    states = uniform_states(p.bounds, 1000, seed=3)
    before = checker.check(states)
    del grid
    gc.collect()
    assert np.array_equal(checker.check(states), before)
    assert checker.grid.spec.orientations == 16


def test_grid_without_overlap():
    p = dmg.load_problem(maps("worlds", "bugtrap.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.5, orientations=8)
    assert not grid.has_overlap
    with pytest.raises(ValueError, match="overlap"):
        grid.overlap()


def test_state_arrays_are_checked(bugtrap):
    p, _, checker = bugtrap
    states = uniform_states(p.bounds, 100, seed=4)
    for bad in (states.astype(np.float32), states.astype(np.int64), states.astype(object)):
        with pytest.raises(ValueError, match="float64"):
            checker.check(bad)
    for bad in (states[:, :2].copy(), states.ravel(), states.reshape(1, 100, 3), np.zeros((5, 4))):
        with pytest.raises(ValueError, match=r"\(n, 3\)"):
            checker.check(bad)
    for bad in (states[::2], np.asfortranarray(states)):
        with pytest.raises(ValueError, match="contiguous"):
            checker.check(bad)
    for bad in ("not states", [[8.5, 10.0, 0.0]]):  # only NumPy arrays: pybind11's argument error
        with pytest.raises(TypeError):
            checker.check(bad)
    empty = checker.check(np.zeros((0, 3)), return_source=True)
    assert empty[0].shape == (0,) and empty[1].shape == (0,)
    assert checker.check(np.array([[8.5, 10.0, 0.0]]))[0]  # the start


def test_non_finite_states_are_invalid(bugtrap):
    p, _, checker = bugtrap
    start = p.start
    assert checker.check_one(*start)[0]
    bad = []
    for k in range(3):
        for value in (math.nan, math.inf, -math.inf):
            s = list(start)
            s[k] = value
            bad.append(s)
    for value in (1e308, -1e308, 1e19):  # far outside the grid: out of bounds, invalid
        bad += [[value, start[1], 0.0], [start[0], value, 0.0]]
    assert not checker.check(np.array(bad)).any()
    # A huge θ is still a rotation (θ mod 2π): the start turned by 2π·10^6 stays valid.
    assert checker.check(np.array([[start[0], start[1], start[2] + 2 * math.pi * 1e6]]))[0]
    assert not any(checker.check_one(*s)[0] for s in bad)


def test_threads_give_the_same_answers(bugtrap):
    p, _, checker = bugtrap
    states = uniform_states(p.bounds, 200000, seed=5)
    reference = checker.check(states, threads=1)
    def work(k):
        for _ in range(3):
            r = checker.check(states, return_source=(k % 2 == 0))
        return r

    for k, r in enumerate(run_in_threads(work, 6)):
        valid = r[0] if k % 2 == 0 else r
        assert np.array_equal(valid, reference)


def test_missing_and_bad_files(tmp_path):
    missing = str(tmp_path / "nothing.yaml")
    for load in (dmg.load_world, dmg.load_robot, dmg.load_problem, dmg.load_grid):
        with pytest.raises(FileNotFoundError, match="nothing.yaml"):
            load(missing)
        with pytest.raises(OSError):
            load(missing)
    junk = tmp_path / "junk.dmgc"
    junk.write_bytes(b"not a grid" * 100)
    with pytest.raises(ValueError, match="junk.dmgc"):
        dmg.load_grid(str(junk))
    bad_robot = tmp_path / "robot.yaml"
    bad_robot.write_text("type: polygon\npoints: [[0, 0], [1, 0]]\n")
    with pytest.raises(ValueError, match="robot.yaml"):
        dmg.load_robot(str(bad_robot))
    p = dmg.load_problem(maps("worlds", "bugtrap.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.5, orientations=8)
    with pytest.raises(OSError):
        grid.save(str(tmp_path / "no-such-dir" / "g.dmgc"))


def test_grid_for_another_scene_is_refused(bugtrap):
    p, grid, _ = bugtrap
    other = dmg.robot_from_points(np.array([[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]))
    with pytest.raises(ValueError):
        dmg.Checker(grid, p.world, other)


def test_world_from_occupancy_row_zero_at_origin():
    cells = np.zeros((2, 3), np.int8)
    cells[0, 1] = 100  # row 0, column 1: the square [11, 12] x [20, 21] with this origin
    world = dmg.world_from_occupancy(cells, 1.0, origin=(10.0, 20.0, 0.0))
    assert world.extent == pytest.approx((10.0, 20.0, 13.0, 22.0))
    assert world.area == pytest.approx(1.0)
    robot = dmg.robot_from_points(np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]), name="box")
    assert robot.area == pytest.approx(0.04) and robot.name == "box"
    grid = dmg.build_grid(world, robot, cell=0.05, orientations=8)
    checker = dmg.Checker(grid, world, robot)
    valid = checker.check(np.array([[11.5, 20.5, 0.3], [11.5, 21.5, 0.3], [10.5, 20.5, 0.0]]))
    assert valid.tolist() == [False, True, True]
    # uint8: 255 is unknown, an obstacle by default and free on request
    unknown = np.full((2, 2), 255, np.uint8)
    assert dmg.world_from_occupancy(unknown, 0.5).area == pytest.approx(1.0)
    assert dmg.world_from_occupancy(unknown, 0.5, unknown_is_obstacle=False).polygon_count == 0


def test_world_from_occupancy_errors():
    ok = np.zeros((4, 4), np.int8)
    for bad in (ok.astype(np.int16), ok.astype(np.float64), ok.astype(bool)):
        with pytest.raises(ValueError, match="int8 or uint8"):
            dmg.world_from_occupancy(bad, 0.1)
    with pytest.raises(ValueError, match="2-D"):
        dmg.world_from_occupancy(ok.ravel(), 0.1)
    with pytest.raises(ValueError, match="contiguous"):
        dmg.world_from_occupancy(ok[::-1], 0.1)
    with pytest.raises(ValueError, match="2-D"):
        dmg.world_from_occupancy(np.zeros((0,), np.int8), 0.1)
    with pytest.raises(ValueError):
        dmg.world_from_occupancy(np.zeros((0, 4), np.int8), 0.1)
    for resolution in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="resolution"):
            dmg.world_from_occupancy(ok, resolution)
    with pytest.raises(ValueError):
        dmg.world_from_occupancy(ok, 0.1, origin=(math.nan, 0.0, 0.0))
    bad = ok.copy()
    bad[2, 3] = 101
    with pytest.raises(ValueError, match="101"):
        dmg.world_from_occupancy(bad, 0.1)
    with pytest.raises(TypeError):
        dmg.world_from_occupancy(ok, 0.1, origin=(1.0, 2.0))


def test_robot_from_points_errors():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="float64"):
        dmg.robot_from_points(square.astype(np.float32))
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        dmg.robot_from_points(square.ravel())
    with pytest.raises(ValueError, match="contiguous"):
        dmg.robot_from_points(np.asfortranarray(square))
    with pytest.raises(ValueError):
        dmg.robot_from_points(square[:2].copy())  # fewer than 3 points
    with pytest.raises(ValueError):
        dmg.robot_from_points(np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]))  # edges cross
    with pytest.raises(ValueError):
        dmg.robot_from_points(np.array([[0.0, 0.0], [math.nan, 0.0], [1.0, 1.0]]))


def test_build_grid_errors(bugtrap):
    p = bugtrap[0]
    for kw, words in ((dict(orientations=0), "orientations"), (dict(cell=-1.0), "cell"),
                      (dict(cell=math.nan), "cell"), (dict(bounds=(5, 5, 1, 1)), "bounds"),
                      (dict(bounds=(0, 0, math.nan, 1)), "bounds"),
                      (dict(cell=1e-5), "samples")):  # refused before anything is allocated
        with pytest.raises(ValueError, match=words):
            dmg.build_grid(p.world, p.robot, **kw)
    for kw in (dict(threads=-1), dict(bounds=(0, 0, 1))):
        with pytest.raises(TypeError):
            dmg.build_grid(p.world, p.robot, **kw)
