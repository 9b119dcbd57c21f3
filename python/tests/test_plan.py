"""dmg.plan: planning as `dmg plan` does, checked against independent NumPy geometry.

The bundled maze (maps/worlds/maze.yaml) is made of axis-aligned rectangles and the car is a
1.0 m x 0.5 m rectangle, so a pose is free iff the placed car overlaps none of the rectangles,
which the separating-axis theorem decides exactly for convex polygons. The maze's one
polygon with a hole (a pillar with a 1.5 m x 0.4 m courtyard) is taken whole: the car, 0.5 m
wide, cannot lie inside a 0.4 m courtyard, so it meets the pillar iff it meets its outer ring.
"""
import math
import os
import pathlib
import re
import struct
import threading
import zlib

import numpy as np
import pytest

import dmg
from parallel_calls import run_in_threads

MAPS = os.environ.get("DMG_MAPS") or os.path.join(os.path.dirname(__file__), "..", "..", "maps")
CAR = np.array([[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]])
# Start and goal are matched to ~1e-12 (OMPL's goal threshold is machine epsilon on the
# space's distance; the states are copied, not recomputed).
POSE_TOL = 1e-9


def maps(*parts):
    return os.path.join(MAPS, *parts)


def maze_rectangles():
    """The outer rings of maps/worlds/maze.yaml, read here with a regular expression."""
    rects = []
    with open(maps("worlds", "maze.yaml")) as f:
        for line in f:
            m = re.match(r"\s*- outer: (\[\[.*\]\])\s*$", line)
            if m:
                pts = np.array([[float(v) for v in p.split(",")]
                                for p in re.findall(r"\[([^\[\]]+)\]", m.group(1))])
                assert pts.shape == (4, 2)
                rects.append((pts[:, 0].min(), pts[:, 1].min(), pts[:, 0].max(), pts[:, 1].max()))
    assert len(rects) == 13
    return np.array(rects)


def placed(states, body=CAR):
    """(n, k, 2): the body's vertices at each state."""
    c, s = np.cos(states[:, 2])[:, None], np.sin(states[:, 2])[:, None]
    x = body[None, :, 0] * c - body[None, :, 1] * s + states[:, 0:1]
    y = body[None, :, 0] * s + body[None, :, 1] * c + states[:, 1:2]
    return np.stack([x, y], axis=-1)


def overlaps_rect(robots, r):
    """Closed convex robots (n, k, 2) against the closed box r: SAT on the box's two axes and
    the robot's edge normals."""
    sep = (robots[..., 0].max(1) < r[0]) | (robots[..., 0].min(1) > r[2]) | \
          (robots[..., 1].max(1) < r[1]) | (robots[..., 1].min(1) > r[3])
    box = np.array([[r[0], r[1]], [r[2], r[1]], [r[2], r[3]], [r[0], r[3]]])
    edges = np.roll(robots, -1, axis=1) - robots
    normals = np.stack([-edges[..., 1], edges[..., 0]], axis=-1)  # (n, k, 2)
    pr = np.einsum("nvd,nkd->nvk", robots, normals)
    pb = np.einsum("vd,nkd->nvk", box, normals)
    sep |= np.any((pr.max(1) < pb.min(1)) | (pb.max(1) < pr.min(1)), axis=1)
    return ~sep


def in_collision(states, rects):
    robots = placed(states)
    hit = np.zeros(len(states), bool)
    for r in rects:
        hit |= overlaps_rect(robots, r)
    return hit


def angle_diff(a, b):
    return (a - b + math.pi) % (2 * math.pi) - math.pi


def se2_interpolate(path, steps):
    """Poses between consecutive states: x, y linear, theta along the shorter arc (SE(2)'s)."""
    a, b = path[:-1], path[1:]
    t = np.linspace(0, 1, steps + 1)[:-1]
    d = np.concatenate([b[:, :2] - a[:, :2], angle_diff(b[:, 2], a[:, 2])[:, None]], axis=1)
    return (a[:, None, :] + t[None, :, None] * d[:, None, :]).reshape(-1, 3)


def decode_png(path):
    """A minimal PNG reader (8-bit RGB, non-interlaced), independent of the library's libpng."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        assert zlib.crc32(kind + body) == crc
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert (depth, colour, interlace) == (8, 2, 0)
    raw = zlib.decompress(idat)
    stride = 3 * width
    out = np.zeros((height, stride), np.int32)
    prev = np.zeros(stride, np.int32)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, np.int32)
        for i in range(stride):
            left = cur[i - 3] if i >= 3 else 0
            up, ul = prev[i], (prev[i - 3] if i >= 3 else 0)
            if f == 0:
                pred = 0
            elif f == 1:
                pred = left
            elif f == 2:
                pred = up
            elif f == 3:
                pred = (left + up) // 2
            else:
                p = left + up - ul
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
            cur[i] = (line[i] + pred) & 0xFF
        out[y], prev = cur, cur
    return out.reshape(height, width, 3).astype(np.uint8)


@pytest.fixture(scope="module")
def maze():
    p = dmg.load_problem(maps("worlds", "maze.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.1, orientations=72)
    return p, grid


@pytest.fixture(scope="module")
def maze_plan(maze):
    p, grid = maze
    return dmg.plan(p, grid=grid, time=20.0)


def check_path(result, problem, rects):
    assert result.solved and result.path_valid
    for path in (result.path, result.dense):
        assert path.dtype == np.float64 and path.ndim == 2 and path.shape[1] == 3
        assert path.flags.c_contiguous
        assert np.allclose(path[0, :2], problem.start[:2], atol=POSE_TOL, rtol=0)
        assert abs(angle_diff(path[0, 2], problem.start[2])) <= POSE_TOL
        assert np.allclose(path[-1, :2], problem.goal[:2], atol=POSE_TOL, rtol=0)
        assert abs(angle_diff(path[-1, 2], problem.goal[2])) <= POSE_TOL
    assert len(result.dense) >= len(result.path) >= 2
    b = problem.bounds
    # Every state of the dense path, and 8 poses between each two, is free and inside the
    # volume by the independent test (the planner proved every placement of each motion free).
    poses = np.concatenate([se2_interpolate(result.dense, 8), result.dense[-1:]])
    assert np.all((poses[:, 0] >= b[0]) & (poses[:, 0] <= b[2]))
    assert np.all((poses[:, 1] >= b[1]) & (poses[:, 1] <= b[3]))
    assert not np.any(in_collision(poses, rects))
    # The independent test is not vacuous: it finds collisions near the path.
    jittered = poses + np.random.default_rng(0).normal(0, 0.6, poses.shape)
    assert np.any(in_collision(jittered, rects))


def test_plan_solves_the_bundled_maze(maze, maze_plan):
    p, _ = maze
    r = maze_plan
    check_path(r, p, maze_rectangles())
    assert r.planner == "rrtconnect"
    assert r.length > math.dist(p.start[:2], p.goal[:2])
    assert r.solve_seconds > 0 and r.simplify_seconds >= 0
    assert r.grid_file == "" and r.grid_seconds == 0 and not r.grid_rebuilt
    assert r.grid_checks + r.exact_checks > 0
    assert "solved" in repr(r)


def test_plan_from_map_and_robot(maze):
    p, grid = maze
    world = dmg.load_world(maps("worlds", "maze.yaml"))
    r = dmg.plan(map=maps("worlds", "maze.yaml"), robot=pathlib.Path(maps("robots", "car.yaml")),
                 start=p.start, goal=p.goal, grid=grid, time=20.0, planner="rrtconnect")
    check_path(r, p, maze_rectangles())
    assert r.problem.bounds == world.extent  # the volume defaults to the map's extent
    assert r.problem.name == "maze+car"
    r2 = dmg.plan(map=maps("worlds", "maze.yaml"), robot=maps("robots", "car.yaml"), start=p.start,
                  goal=p.goal, volume=(0.0, 0.0, 20.0, 19.0), grid=grid, time=20.0)
    assert r2.problem.bounds == (0.0, 0.0, 20.0, 19.0)
    check_path(r2, r2.problem, maze_rectangles())


def test_plan_other_planner_and_no_simplify(maze):
    p, grid = maze
    r = dmg.plan(p, grid=grid, planner="prm", time=20.0, simplify=False)
    check_path(r, p, maze_rectangles())
    assert r.planner == "prm"


def test_plan_picture_and_png(maze, maze_plan, tmp_path):
    p, grid = maze
    pic = maze_plan.picture()
    assert pic.dtype == np.uint8 and pic.shape == (900, 900, 3)  # the square volume, 900 px
    assert maze_plan.picture(max_pixels=300).shape == (300, 300, 3)
    # Start green, goal red, path red, obstacles dark, background white all occur.
    colours = {tuple(c) for c in pic.reshape(-1, 3)[::7]}
    assert (255, 255, 255) in colours and len(colours) > 10
    png = tmp_path / "plan.png"
    r = dmg.plan(p, grid=grid, time=20.0, png=str(png))
    assert r.solved
    decoded = decode_png(png)
    assert np.array_equal(decoded, r.picture())
    for bad in (0, 1, 10**6):
        with pytest.raises(ValueError, match="max_pixels"):
            r.picture(max_pixels=bad)
    with pytest.raises(FileNotFoundError, match="no-such-dir"):  # before planning
        dmg.plan(p, grid=grid, time=20.0, png=str(tmp_path / "no-such-dir" / "p.png"))
    # The library's output rule: a file that is not a PNG is not replaced.
    other = tmp_path / "notes.png"
    other.write_text("my notes")
    with pytest.raises(OSError, match="notes.png"):
        dmg.plan(p, grid=grid, time=20.0, png=other)
    assert other.read_text() == "my notes"


def test_plan_grid_file_rule(maze, tmp_path):
    p, grid = maze
    path = tmp_path / "maze.dmgc"
    grid.save(str(path))
    r = dmg.plan(p, grid=str(path), time=20.0)
    assert r.solved and r.grid_file == str(path) and not r.grid_rebuilt
    r = dmg.plan(p, grid=path, time=20.0)  # os.PathLike
    assert r.solved and r.grid_file == str(path)
    # A grid file of another map is the user's: refused, never overwritten (the CLI's --grid).
    other = dmg.load_problem(maps("worlds", "bugtrap.cfg"))
    other_path = tmp_path / "bugtrap.dmgc"
    other_grid = dmg.build_grid(other.world, other.robot, other.bounds, cell=0.2, orientations=36)
    other_grid.save(str(other_path))
    before = other_path.read_bytes()
    with pytest.raises(ValueError):
        dmg.plan(p, grid=str(other_path), time=1.0)
    assert other_path.read_bytes() == before
    # A Grid object of another map: refused by the checker.
    with pytest.raises(ValueError):
        dmg.plan(p, grid=dmg.load_grid(str(other_path)), time=1.0)
    with pytest.raises(TypeError, match="grid"):
        dmg.plan(p, grid=42, time=1.0)


def test_plan_bad_arguments(maze):
    p, grid = maze
    with pytest.raises(ValueError, match="planner 'nope': expected one of rrtconnect"):
        dmg.plan(p, grid=grid, planner="nope")
    assert "rrtconnect" in dmg.planner_names() and "prm" in dmg.planner_names()
    for t in (0.0, -1.0, math.nan, math.inf, 2e9):
        with pytest.raises(ValueError, match="time"):
            dmg.plan(p, grid=grid, time=t)
    m, car = maps("worlds", "maze.yaml"), maps("robots", "car.yaml")
    with pytest.raises(ValueError, match="collides"):  # inside the bottom wall
        dmg.plan(map=m, robot=car, start=(10.0, 0.2, 0.0), goal=p.goal, grid=grid)
    with pytest.raises(ValueError, match="goal.*outside the volume"):
        dmg.plan(map=m, robot=car, start=p.start, goal=(30.0, 2.0, 0.0), grid=grid)
    with pytest.raises(ValueError, match="outside the volume"):
        dmg.plan(map=m, robot=car, start=p.start, goal=p.goal, volume=(0.0, 0.0, 20.0, 10.0),
                 grid=grid)
    for bad in ((math.nan, 2.0, 0.0), (2.0, 2.0, math.inf), (2e9, 2.0, 0.0), (2.0, 2.0, 1e7)):
        with pytest.raises(ValueError, match="start"):
            dmg.plan(map=m, robot=car, start=bad, goal=p.goal, grid=grid)
    for vol in ((0.0, 0.0, -1.0, 20.0), (0.0, 0.0, math.nan, 20.0), (0.0, 0.0, 2e9, 20.0)):
        with pytest.raises(ValueError, match="volume"):
            dmg.plan(map=m, robot=car, start=p.start, goal=p.goal, volume=vol, grid=grid)
    with pytest.raises(ValueError, match="not both"):
        dmg.plan(p, map=m, robot=car, start=p.start, goal=p.goal)
    with pytest.raises(ValueError, match="start"):
        dmg.plan(map=m, robot=car, goal=p.goal)
    with pytest.raises(ValueError, match="map and robot"):
        dmg.plan()
    with pytest.raises(TypeError):
        dmg.plan(map=m, robot=car, start=(1.0, 2.0), goal=p.goal)
    with pytest.raises(TypeError, match="Problem"):
        dmg.plan("maze.cfg")
    with pytest.raises(FileNotFoundError):
        dmg.plan(map=maps("worlds", "no-such-map.yaml"), robot=car, start=p.start, goal=p.goal)
    with pytest.raises(FileNotFoundError):
        dmg.plan(map=m, robot=maps("robots", "no-such-robot.yaml"), start=p.start, goal=p.goal)


def test_plan_default_grid_cache_is_the_clis(tmp_path):
    """grid=None: cached beside the map and named after the robot (or beside the .cfg), by
    `dmg plan`'s rule, at the planning grid's 1024 cells along the longer side x 144."""
    m = tmp_path / "small.yaml"
    m.write_text("name: small\nbounds: [0.0, 0.0, 6.0, 6.0]\npolygons:\n"
                 "  - outer: [[2.5, 0.0], [3.5, 0.0], [3.5, 4.0], [2.5, 4.0]]\n")
    car = maps("robots", "car.yaml")
    expected = f"{m}.car.{6.0 / 1024:g}-144.dmgc"
    r = dmg.plan(map=str(m), robot=car, start=(1.0, 1.0, 0.0), goal=(5.0, 1.0, 0.0), time=20.0)
    assert r.solved and r.grid_rebuilt and r.grid_file == expected and os.path.exists(expected)
    assert r.grid_seconds > 0
    r = dmg.plan(map=str(m), robot=car, start=(1.0, 1.0, 0.0), goal=(5.0, 1.0, 0.0), time=20.0)
    assert r.solved and not r.grid_rebuilt and r.grid_file == expected
    # A .cfg: beside it (the grid of the same world, robot and bounds is copied there, so no
    # second build: it is loaded as it is).
    cfg = tmp_path / "small.cfg"
    cfg.write_text(f"[problem]\nname = small\nrobot = {car}\nworld = small.yaml\n"
                   "start.x = 1.0\nstart.y = 1.0\nstart.theta = 0.0\n"
                   "goal.x = 5.0\ngoal.y = 1.0\ngoal.theta = 0.0\n"
                   "volume.min.x = 0.0\nvolume.min.y = 0.0\nvolume.max.x = 6.0\nvolume.max.y = 6.0\n")
    beside_cfg = f"{cfg}.{6.0 / 1024:g}-144.dmgc"
    pathlib.Path(beside_cfg).write_bytes(pathlib.Path(expected).read_bytes())
    r = dmg.plan(dmg.load_problem(str(cfg)), time=20.0)
    assert r.solved and not r.grid_rebuilt and r.grid_file == beside_cfg


def write_enclosed_goal_map(folder):
    """A 10 m x 10 m world whose goal sits inside a closed ring wall: unsolvable."""
    path = folder / "enclosed.yaml"
    path.write_text("name: enclosed\nbounds: [0.0, 0.0, 10.0, 10.0]\npolygons:\n"
                    "  - outer: [[5.0, 5.0], [9.0, 5.0], [9.0, 9.0], [5.0, 9.0]]\n"
                    "    holes: [[[5.5, 5.5], [8.5, 5.5], [8.5, 8.5], [5.5, 8.5]]]\n")
    return str(path)


def test_plan_unsolvable_releases_the_gil(tmp_path):
    m, car = write_enclosed_goal_map(tmp_path), maps("robots", "car.yaml")
    world, robot = dmg.load_world(m), dmg.load_robot(car)
    grid = dmg.build_grid(world, robot, cell=0.1, orientations=36)
    out, started = {}, threading.Event()

    def run():
        started.set()
        out["r"] = dmg.plan(map=m, robot=car, start=(2.0, 2.0, 0.0), goal=(7.0, 7.0, 0.0),
                            grid=grid, time=2.0)

    t = threading.Thread(target=run)
    spins = 0
    t.start()
    started.wait()
    while t.is_alive():
        spins += 1
    t.join()
    r = out["r"]
    assert not r.solved and not r.path_valid
    assert r.path.shape == (0, 3) and r.dense.shape == (0, 3)
    assert r.picture(max_pixels=100).shape == (100, 100, 3)  # the world, start and goal
    # Planning for its whole 2 s left this thread running (~10^6 spins a second even on a
    # loaded machine). With the GIL held it would spin only until the planning thread took the
    # GIL (one switch interval, 5 ms: some 10^4 spins) and once after.
    assert spins > 100000


def test_plan_from_several_threads(maze):
    p, grid = maze
    results = run_in_threads(lambda k: dmg.plan(p, grid=grid, time=20.0), 3)
    rects = maze_rectangles()
    for r in results:
        check_path(r, p, rects)
