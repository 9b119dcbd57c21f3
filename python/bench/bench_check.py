"""Batched dmg.Checker.check rates on a bundled problem, in one process (docs/python.md).

    PYTHONPATH=<build>/python python3 python/bench/bench_check.py [problem.cfg] [--n 1000000]

Prints states/s for 10^6 uniform states (all answers, and the grid answers alone) on one
thread and on all, and the cost of one call with a single state. Numbers, not assertions:
the machine may be shared.
"""
import argparse
import math
import os
import time

import numpy as np

import dmg


def best_of(repeats, f):
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    a = argparse.ArgumentParser()
    a.add_argument("problem", nargs="?", default=os.path.join(here, "..", "..", "maps", "ompl-mazes", "normal.cfg"))
    a.add_argument("--n", type=int, default=1000000)
    a.add_argument("--repeats", type=int, default=5)
    args = a.parse_args()

    p = dmg.load_problem(args.problem)
    t = time.perf_counter()
    grid = dmg.build_grid(p.world, p.robot, p.bounds)
    print(f"{p.name}: grid {grid.spec} built in {time.perf_counter() - t:.2f} s")
    checker = dmg.Checker(grid, p.world, p.robot)
    b = p.bounds
    states = np.random.default_rng(7).uniform([b[0], b[1], -math.pi], [b[2], b[3], math.pi], (args.n, 3))
    _, source = checker.check(states, return_source=True)
    grid_states = np.ascontiguousarray(states[source == 0])
    print(f"{args.n} uniform states: {np.mean(source == 0):.1%} answered by the grid")
    for threads in (1, 0):
        label = "1 thread" if threads == 1 else f"all threads ({os.cpu_count()})"
        all_s = best_of(args.repeats, lambda: checker.check(states, threads=threads))
        grid_s = best_of(args.repeats, lambda: checker.check(grid_states, threads=threads))
        print(f"  {label}: all answers {args.n / all_s / 1e6:.1f} M states/s, "
              f"grid answers {len(grid_states) / grid_s / 1e6:.1f} M states/s")
    one = np.ascontiguousarray(grid_states[:1])
    calls = 100000
    s = best_of(args.repeats, lambda: [checker.check(one) for _ in range(calls)])
    print(f"  one state per call: {s / calls * 1e6:.2f} us per call (check), ", end="")
    x, y, th = one[0]
    s = best_of(args.repeats, lambda: [checker.check_one(x, y, th) for _ in range(calls)])
    print(f"{s / calls * 1e6:.2f} us (check_one)")


if __name__ == "__main__":
    main()
