#!/usr/bin/env python3
"""Writes the two benchmark problems of maps/warehouse/ and maps/thin-maze/.

    python3 scripts/make-bench-maps.py [--out MAPS_DIR]      (default: the repository's maps/)

Both are ROS map_server maps (PGM P5 + YAML, as map_saver writes them: 254 free, 0 occupied,
205 unknown, occupied_thresh 0.65, free_thresh 0.196) with an OMPL.app-style .cfg problem:

  warehouse/  a 40 m x 25 m warehouse at 0.05 m/pixel (800 x 500): nine rack rows with 1.2 m
              aisles between them and a 2.5 m cross-aisle through their middle, the rows as a
              lidar sees them (a back mesh, uprights, pallet loads with gaps, empty slots),
              pallets dropped at random in the main aisles, single-pixel speckle, and an
              unknown (grey, 205) patch that was never scanned (unknown is an obstacle by
              default). The robot (cart_arm.yaml) is a 0.9 m x 0.6 m base with a thin arm stub
              sticking out of its front: non-convex. Start and goal lie in aisles far apart, so
              a plan leaves one aisle, goes around rack rows and enters the other; the robot
              (0.82 m from its reference point to the stub's tip) cannot turn round in an aisle.
  thin-maze/  a 45 m x 45 m maze at 0.1 m/pixel (450 x 450) with walls one or two pixels thick,
              18 x 18 cells about 2.3 m wide, a perfect maze with some walls knocked out so
              that it has loops; the bundled car (../robots/car.yaml) plans from the
              bottom-left cell to the top-right one.

Deterministic: a fixed seed and the script's own generator (splitmix64), so the same files come
out with every Python 3. Python's standard library only. The script checks before writing that
the start and goal poses leave every obstacle pixel at least half a pixel's diagonal away (the
planner's check is exact; this is a guard against a layout mistake) and that the maze's cells
are connected.
"""

import argparse
import math
import os
import sys

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


class SplitMix64:
    """The splitmix64 generator: the same numbers on every platform and Python version."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFFFFFFFFFF

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
        return z ^ (z >> 31)

    def uniform(self, a=0.0, b=1.0):
        return a + (b - a) * ((self.next() >> 11) / float(1 << 53))

    def below(self, n):
        return self.next() % n  # n is tiny: the modulo bias is far below 2^-50

    def shuffle(self, items):
        for i in range(len(items) - 1, 0, -1):
            j = self.below(i + 1)
            items[i], items[j] = items[j], items[i]


class Raster:
    """A map image in world coordinates: pixel (col, row), row 0 at the top, covers
    x in [col, col + 1) * res and y in [(h - 1 - row), (h - row)) * res (origin (0, 0))."""

    def __init__(self, width, height, res):
        self.w, self.h, self.res = width, height, res
        self.px = bytearray([FREE]) * (width * height)

    def set(self, col, row, value):
        if 0 <= col < self.w and 0 <= row < self.h:
            self.px[row * self.w + col] = value

    def get(self, col, row):
        return self.px[row * self.w + col]

    def cols(self, x0, x1):
        """The columns whose centres lie in [x0, x1)."""
        return range(max(0, math.ceil(x0 / self.res - 0.5)), min(self.w, math.ceil(x1 / self.res - 0.5)))

    def rows(self, y0, y1):
        """The rows whose centres lie in [y0, y1) (y up)."""
        j0 = max(0, math.ceil(y0 / self.res - 0.5))
        j1 = min(self.h, math.ceil(y1 / self.res - 0.5))
        return [self.h - 1 - j for j in range(j0, j1)]

    def centre(self, col, row):
        return (col + 0.5) * self.res, (self.h - 1 - row + 0.5) * self.res

    def fill_box(self, x0, y0, x1, y1, value=OCCUPIED):
        for row in self.rows(y0, y1):
            for col in self.cols(x0, x1):
                self.set(col, row, value)

    def fill_polygon(self, pts, value=OCCUPIED):
        """Every pixel whose centre lies inside the polygon (even-odd)."""
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        for row in self.rows(min(ys), max(ys)):
            for col in self.cols(min(xs), max(xs)):
                if inside(pts, self.centre(col, row)):
                    self.set(col, row, value)

    def write_pgm(self, path, comment):
        with open(path, "wb") as f:
            f.write(b"P5\n# " + comment.encode() + b"\n")
            f.write(b"%d %d\n255\n" % (self.w, self.h))
            f.write(bytes(self.px))


def inside(pts, p):
    x, y = p
    c = False
    n = len(pts)
    for i in range(n):
        (ax, ay), (bx, by) = pts[i], pts[(i + 1) % n]
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            c = not c
    return c


def segment_distance(p, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def placed(points, pose):
    x, y, t = pose
    c, s = math.cos(t), math.sin(t)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in points]


def clearance_ok(raster, points, pose):
    """No obstacle pixel (anything but FREE) has its centre inside the placed robot or within
    half a pixel diagonal of its boundary: then no obstacle pixel meets the robot."""
    poly = placed(points, pose)
    margin = raster.res * math.sqrt(0.5) * 1.01
    xs = [p[0] for p in poly]
    ys = [p[1] for p in poly]
    for row in raster.rows(min(ys) - margin, max(ys) + margin):
        for col in raster.cols(min(xs) - margin, max(xs) + margin):
            if raster.get(col, row) == FREE:
                continue
            c = raster.centre(col, row)
            if inside(poly, c) or min(segment_distance(c, poly[i], poly[(i + 1) % len(poly)])
                                      for i in range(len(poly))) < margin:
                return False
    return True


def write_text(path, text):
    with open(path, "w", newline="\n") as f:
        f.write(text)


def map_yaml(image, res, note):
    return (f"{note}"
            f"image: {image}\n"
            "mode: trinary\n"
            f"resolution: {res}\n"
            "origin: [0.0, 0.0, 0.0]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n")


def cfg_text(note, name, robot, world, start, goal, size):
    return (f"{note}"
            "[problem]\n"
            f"name = {name}\n"
            f"robot = {robot}\n"
            f"world = {world}\n"
            f"start.x = {start[0]}\n"
            f"start.y = {start[1]}\n"
            f"start.theta = {start[2]}\n"
            f"goal.x = {goal[0]}\n"
            f"goal.y = {goal[1]}\n"
            f"goal.theta = {goal[2]}\n"
            "volume.min.x = 0.0\n"
            "volume.min.y = 0.0\n"
            f"volume.max.x = {size[0]}\n"
            f"volume.max.y = {size[1]}\n"
            "\n"
            "[benchmark]\n"
            "time_limit = 20.0\n"
            "run_count = 10\n"
            "\n"
            "[planner]\n"
            "rrtconnect =\n"
            "prm =\n")


# ---- the warehouse -------------------------------------------------------------------------

W_RES = 0.05
W_SIZE = (40.0, 25.0)
# The robot: a 0.9 m x 0.6 m base (reference point at its centre, heading along body x) with a
# 0.35 m x 0.08 m arm stub sticking out of its front, off the centre line.
CART_ARM = [(-0.45, -0.3), (0.45, -0.3), (0.45, 0.1), (0.8, 0.1), (0.8, 0.18), (0.45, 0.18),
            (0.45, 0.3), (-0.45, 0.3)]
WALL = 0.2                       # outer walls
RACK_X = (6.0, 34.0)             # the rack rows' extent along x
BREAK_X = (19.0, 21.5)           # the cross-aisle through every row
RACK_Y0, RACK_DEPTH, AISLE = 3.0, 1.0, 1.2
RACK_ROWS = 9
BAY = 2.8                        # upright spacing along a row
W_START = (10.0, RACK_Y0 + RACK_DEPTH + AISLE / 2, 0.0)                    # aisle 0, left half
W_GOAL = (30.0, RACK_Y0 + 6 * (RACK_DEPTH + AISLE) + RACK_DEPTH + AISLE / 2, math.pi)  # aisle 6


def rack_row(r, rng, y0):
    """One rack row from y0 to y0 + RACK_DEPTH: back mesh, uprights, pallet loads."""
    y1 = y0 + RACK_DEPTH
    mid = 0.5 * (y0 + y1)
    for xa, xb in ((RACK_X[0], BREAK_X[0]), (BREAK_X[1], RACK_X[1])):
        r.fill_box(xa, mid - 0.05, xb, mid + 0.05)                         # back-to-back mesh
        bays = max(1, round((xb - xa) / BAY))
        step = (xb - xa) / bays
        for k in range(bays + 1):                                           # uprights, both faces
            x = min(xa + k * step, xb - 0.1)
            r.fill_box(x, y0, x + 0.1, y0 + 0.1)
            r.fill_box(x, y1 - 0.1, x + 0.1, y1)
        for k in range(bays):
            for face in (0, 1):                                             # two loads per side
                for slot in (0, 1):
                    if rng.uniform() < 0.18:
                        continue                                            # an empty slot
                    sx0 = xa + k * step + 0.15 + slot * (step - 0.2) / 2 + rng.uniform(-0.04, 0.04)
                    sx1 = sx0 + (step - 0.2) / 2 - 0.15 + rng.uniform(-0.04, 0.04)
                    if face == 0:
                        r.fill_box(sx0, y0 + rng.uniform(0.0, 0.06), sx1, mid - 0.05)
                    else:
                        r.fill_box(sx0, mid + 0.05, sx1, y1 - rng.uniform(0.0, 0.06))


def free_zones():
    """Where random pallets and speckle may go: the main aisles away from the rack ends, the
    cross-aisle and the start and goal."""
    return [(WALL + 0.1, WALL + 0.1, RACK_X[0] - 1.6, W_SIZE[1] - WALL - 0.1),        # left
            (RACK_X[1] + 1.6, WALL + 0.1, W_SIZE[0] - WALL - 0.1, W_SIZE[1] - WALL - 0.1),  # right
            (RACK_X[0], WALL + 0.1, RACK_X[1], WALL + 0.9),                          # front wall
            (RACK_X[0], W_SIZE[1] - WALL - 0.9, RACK_X[1], W_SIZE[1] - WALL - 0.1)]   # back wall


def make_warehouse(out):
    rng = SplitMix64(0x5741524548534531)
    w = round(W_SIZE[0] / W_RES)
    h = round(W_SIZE[1] / W_RES)
    r = Raster(w, h, W_RES)
    r.fill_box(0, 0, W_SIZE[0], WALL)
    r.fill_box(0, W_SIZE[1] - WALL, W_SIZE[0], W_SIZE[1])
    r.fill_box(0, 0, WALL, W_SIZE[1])
    r.fill_box(W_SIZE[0] - WALL, 0, W_SIZE[0], W_SIZE[1])
    for k in range(RACK_ROWS):
        rack_row(r, rng, RACK_Y0 + k * (RACK_DEPTH + AISLE))
    # Pallets (1.2 m x 0.8 m, any orientation) in the main aisles, against nothing in particular.
    zones = free_zones()
    placed_pallets = 0
    while placed_pallets < 14:
        z = zones[rng.below(len(zones))]
        cx, cy = rng.uniform(z[0] + 0.7, z[2] - 0.7), rng.uniform(z[1] + 0.7, z[3] - 0.7)
        if z[3] - z[1] < 1.5:  # along the front or back wall: lie flat against it
            cy = 0.5 * (z[1] + z[3])
            t = rng.uniform(-0.15, 0.15)
        else:
            t = rng.uniform(0, math.pi)
        if z[3] - z[1] < 1.5:
            pts = placed([(-0.6, -0.35), (0.6, -0.35), (0.6, 0.35), (-0.6, 0.35)], (cx, cy, t))
        else:
            pts = placed([(-0.6, -0.4), (0.6, -0.4), (0.6, 0.4), (-0.6, 0.4)], (cx, cy, t))
        r.fill_polygon(pts)
        placed_pallets += 1
    # Speckle: single occupied pixels (lidar noise, a cable, a table leg) in the main aisles.
    for _ in range(60):
        z = zones[rng.below(2)]
        c = r.cols(rng.uniform(z[0], z[2]), W_SIZE[0])[0]
        row = r.rows(rng.uniform(z[1], z[3]), W_SIZE[1])[0]
        r.set(c, row, OCCUPIED)
    # The unknown patch: a ragged blob against the right wall, never scanned.
    cx, cy, ax, ay = 38.6, 15.5, 2.0, 2.4
    for row in r.rows(cy - ay - 0.3, cy + ay + 0.3):
        for col in r.cols(cx - ax - 0.3, W_SIZE[0] - WALL):
            x, y = r.centre(col, row)
            rho = math.hypot((x - cx) / ax, (y - cy) / ay)
            wobble = 0.08 * math.sin(7 * math.atan2(y - cy, x - cx)) + rng.uniform(-0.03, 0.03)
            if rho < 1 + wobble and r.get(col, row) == FREE:
                r.set(col, row, UNKNOWN)
    for name, pose in (("start", W_START), ("goal", W_GOAL)):
        if not clearance_ok(r, CART_ARM, pose):
            sys.exit(f"warehouse: the {name} pose {pose} is too close to an obstacle pixel")

    folder = os.path.join(out, "warehouse")
    os.makedirs(folder, exist_ok=True)
    r.write_pgm(os.path.join(folder, "warehouse.pgm"),
                "warehouse, 800 x 500 at 0.05 m/px, written by scripts/make-bench-maps.py")
    write_text(os.path.join(folder, "warehouse.yaml"), map_yaml("warehouse.pgm", W_RES, (
        "# A 40 m x 25 m warehouse as map_saver writes it (254 free, 0 occupied, 205 unknown):\n"
        "# 800 x 500 pixels at 0.05 m/pixel, lower-left corner at (0, 0). Nine rack rows with\n"
        "# 1.2 m aisles, a 2.5 m cross-aisle, random pallets and speckle, and an unknown patch\n"
        "# against the right wall (occ = 1 - 205/255 = 0.19608: between the thresholds).\n"
        "# Written by scripts/make-bench-maps.py.\n")))
    points = ", ".join(f"[{x}, {y}]" for x, y in CART_ARM)
    write_text(os.path.join(folder, "cart_arm.yaml"), (
        "# A 0.9 m x 0.6 m cart with a 0.35 m x 0.08 m arm stub sticking out of its front, off the\n"
        "# centre line: non-convex. Reference point at the base's centre, heading along body x;\n"
        "# the stub's tip is 0.82 m from it. Written by scripts/make-bench-maps.py.\n"
        "name: cart_arm\n"
        "type: polygon\n"
        f"points: [{points}]\n"))
    write_text(os.path.join(folder, "warehouse.cfg"), cfg_text(
        "; A warehouse (warehouse.yaml) with a non-convex cart (cart_arm.yaml): from the first aisle\n"
        "; (between rack rows 1 and 2) to the seventh, around the rack rows. The robot cannot turn\n"
        "; round inside a 1.2 m aisle. Written by scripts/make-bench-maps.py.\n",
        "warehouse", "cart_arm.yaml", "warehouse.yaml",
        (W_START[0], round(W_START[1], 6), 0.0), (W_GOAL[0], round(W_GOAL[1], 6), 3.14159265358979),
        W_SIZE))


# ---- the thin-walled maze ------------------------------------------------------------------

M_RES = 0.1
M_PIXELS = 450
M_CELLS = 18
CAR = [(-0.5, -0.25), (0.5, -0.25), (0.5, 0.25), (-0.5, 0.25)]


def make_thin_maze(out):
    rng = SplitMix64(0x5448494E4D415A45)
    n = M_CELLS
    # Lattice lines (pixels) of the cell boundaries; the last wall ends at the image's edge.
    lines = [round(k * (M_PIXELS - 2) / n) for k in range(n + 1)]
    # Walls: east[i][j] between cells (i, j) and (i + 1, j), north[i][j] between (i, j) and
    # (i, j + 1); cells (i, j) with i along x, j along y (up). A recursive-backtracker maze.
    east = [[True] * n for _ in range(n)]
    north = [[True] * n for _ in range(n)]
    seen = [[False] * n for _ in range(n)]
    stack = [(0, 0)]
    seen[0][0] = True
    while stack:
        i, j = stack[-1]
        nbrs = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= i + di < n and 0 <= j + dj < n and not seen[i + di][j + dj]]
        if not nbrs:
            stack.pop()
            continue
        a, b = nbrs[rng.below(len(nbrs))]
        if a != i:
            east[min(a, i)][j] = False
        else:
            north[i][min(b, j)] = False
        seen[a][b] = True
        stack.append((a, b))
    # Loops: knock out one interior wall in ten.
    interior = [("e", i, j) for i in range(n - 1) for j in range(n) if east[i][j]] + \
               [("n", i, j) for i in range(n) for j in range(n - 1) if north[i][j]]
    rng.shuffle(interior)
    for kind, i, j in interior[:len(interior) // 10]:
        (east if kind == "e" else north)[i][j] = False

    r = Raster(M_PIXELS, M_PIXELS, M_RES)

    def wall(x0, x1, y0, y1):  # pixel index ranges along x and y (y up), inclusive
        for y in range(y0, y1 + 1):
            for x in range(x0, x1 + 1):
                r.set(x, M_PIXELS - 1 - y, OCCUPIED)

    def thickness():
        return 1 + rng.below(2)

    # The outer walls, two pixels, and the inner ones, one or two pixels (chosen per wall).
    wall(0, 1, 0, M_PIXELS - 1)
    wall(M_PIXELS - 2, M_PIXELS - 1, 0, M_PIXELS - 1)
    wall(0, M_PIXELS - 1, 0, 1)
    wall(0, M_PIXELS - 1, M_PIXELS - 2, M_PIXELS - 1)
    for i in range(n - 1):
        for j in range(n):
            if east[i][j]:
                t = thickness()
                wall(lines[i + 1], lines[i + 1] + t - 1, lines[j], lines[j + 1] + 1)
    for i in range(n):
        for j in range(n - 1):
            if north[i][j]:
                t = thickness()
                wall(lines[i], lines[i + 1] + 1, lines[j + 1], lines[j + 1] + t - 1)

    # Connected (a spanning tree plus loops): every cell reached from (0, 0).
    reach = {(0, 0)}
    todo = [(0, 0)]
    while todo:
        i, j = todo.pop()
        for a, b, open_ in ((i + 1, j, i < n - 1 and not east[i][j]), (i - 1, j, i > 0 and not east[i - 1][j]),
                            (i, j + 1, j < n - 1 and not north[i][j]), (i, j - 1, j > 0 and not north[i][j - 1])):
            if open_ and (a, b) not in reach:
                reach.add((a, b))
                todo.append((a, b))
    if len(reach) != n * n:
        sys.exit("thin-maze: the maze is not connected")

    def cell_centre(i, j):
        return (round(0.5 * (lines[i] + 2 + lines[i + 1]) * M_RES, 2),
                round(0.5 * (lines[j] + 2 + lines[j + 1]) * M_RES, 2))

    sx, sy = cell_centre(0, 0)
    gx, gy = cell_centre(n - 1, n - 1)
    start, goal = (sx, sy, 0.0), (gx, gy, 0.0)
    for name, pose in (("start", start), ("goal", goal)):
        if not clearance_ok(r, CAR, pose):
            sys.exit(f"thin-maze: the {name} pose {pose} is too close to an obstacle pixel")

    folder = os.path.join(out, "thin-maze")
    os.makedirs(folder, exist_ok=True)
    r.write_pgm(os.path.join(folder, "thin-maze.pgm"),
                "thin-walled maze, 450 x 450 at 0.1 m/px, written by scripts/make-bench-maps.py")
    write_text(os.path.join(folder, "thin-maze.yaml"), map_yaml("thin-maze.pgm", M_RES, (
        "# An 18 x 18 maze with walls one or two pixels (0.1-0.2 m) thick: 450 x 450 pixels at\n"
        "# 0.1 m/pixel, a 45 m x 45 m world with its lower-left corner at (0, 0).\n"
        "# Written by scripts/make-bench-maps.py.\n")))
    write_text(os.path.join(folder, "thin-maze.cfg"), cfg_text(
        "; A maze with walls one or two pixels thick (thin-maze.yaml) and the bundled 1.0 m x 0.5 m\n"
        "; car: from the centre of the bottom-left cell to that of the top-right one.\n"
        "; Written by scripts/make-bench-maps.py.\n",
        "thin_maze", "../robots/car.yaml", "thin-maze.yaml", start, goal, (45.0, 45.0)))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "maps"), help="the maps folder to write into")
    args = ap.parse_args()
    make_warehouse(args.out)
    make_thin_maze(args.out)


if __name__ == "__main__":
    main()
