"""Checker.clearance from Python against its C++ loop, and the overhead of dmg.plan.

    PYTHONPATH=<build>/python python3 python/bench/bench_clearance.py [--n 100000] [--rounds 5]

Clearance, per problem (the polygon maze and the raster normal maze, each with a 0.1 m x 72
grid and its own robot), on 10^5 uniform states inside the bounds:
  * Python: Checker.clearance(states, threads=1), timed around the call from Python;
  * C++: Checker._clearance_loop_seconds(states), the per-state loop of GridScene::clearance
    over the same array, timed in C++ alone;
  * both threads: Checker.clearance(states) (threads as the batch pays for);
  * one call: Checker.clearance_one(x, y, theta) and clearance() of a (1, 3) array.
Plan overhead: dmg.plan(problem, grid=Grid) on the polygon maze, the wall time of the call
from Python less the solve and simplify times OMPL took (what makePlanningContext, the
start and goal checks and the result cost).
Medians over the rounds; numbers, not assertions (the machine is shared).
"""
import argparse
import os
import statistics
import time

import numpy as np

import dmg

MAPS = os.environ.get("DMG_MAPS") or os.path.join(os.path.dirname(__file__), "..", "..", "maps")


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def clearance_rows(name, n, rounds):
    p = dmg.load_problem(os.path.join(MAPS, *name.split("/")))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.1, orientations=72)
    checker = dmg.Checker(grid, p.world, p.robot)
    b = p.bounds
    states = np.random.default_rng(0).uniform([b[0], b[1], -np.pi], [b[2], b[3], np.pi], (n, 3))
    one = states[:1].copy()
    x, y, t = (float(v) for v in states[0])
    py1, cpp, both, single, batch1 = [], [], [], [], []
    for _ in range(rounds):
        py1.append(timed(lambda: checker.clearance(states, threads=1)) / n)
        cpp.append(checker._clearance_loop_seconds(states) / n)
        both.append(timed(lambda: checker.clearance(states)) / n)
        single.append(timed(lambda: [checker.clearance_one(x, y, t) for _ in range(10000)]) / 1e4)
        batch1.append(timed(lambda: [checker.clearance(one) for _ in range(10000)]) / 1e4)
    d = checker.clearance(states)
    med = statistics.median
    print(f"{name}: {n} states, {np.mean(d == 0):.1%} in collision, "
          f"{np.mean(d == checker.clearance_reach):.1%} at the reach {checker.clearance_reach:.3f} m")
    print(f"  Python clearance, 1 thread   {med(py1) * 1e6:8.3f} us/state")
    print(f"  C++ loop alone               {med(cpp) * 1e6:8.3f} us/state  "
          f"(Python / C++ = {med(py1) / med(cpp):.3f})")
    print(f"  Python clearance, threads=0  {med(both) * 1e6:8.3f} us/state")
    print(f"  clearance_one                {med(single) * 1e6:8.3f} us/call")
    print(f"  clearance of a (1, 3) array  {med(batch1) * 1e6:8.3f} us/call")


def plan_rows(rounds):
    p = dmg.load_problem(os.path.join(MAPS, "worlds", "maze.cfg"))
    grid = dmg.build_grid(p.world, p.robot, p.bounds, cell=0.1, orientations=72)
    wall, ompl, png = [], [], []
    for _ in range(rounds):
        t = time.perf_counter()
        r = dmg.plan(p, grid=grid, time=20.0)
        wall.append(time.perf_counter() - t)
        ompl.append(r.solve_seconds + r.simplify_seconds)
        png.append(timed(lambda: r.picture()))
    over = [w - o for w, o in zip(wall, ompl)]
    med = statistics.median
    print(f"plan maze.cfg (rrtconnect, Grid 0.1 m x 72): wall {med(wall) * 1e3:.2f} ms, "
          f"solve+simplify {med(ompl) * 1e3:.2f} ms, overhead {med(over) * 1e3:.2f} ms "
          f"(min {min(over) * 1e3:.2f}); picture() {med(png) * 1e3:.2f} ms")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100000)
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    print("load average %.2f %.2f %.2f" % os.getloadavg())
    for name in ("worlds/maze.cfg", "ompl-mazes/normal.cfg"):
        clearance_rows(name, a.n, a.rounds)
    plan_rows(a.rounds)
    print("load average %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
