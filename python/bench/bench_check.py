"""Batched checks from Python against the same loop in C++, in one process (docs/python.md).

    PYTHONPATH=<build>/python python3 python/bench/bench_check.py [problem.cfg] [--n 1000000]
        [--rounds 7]

On a bundled problem's default grid (the normal maze, 512 x 512 x 144, classes only) and
10^6 uniform states, on one thread:
  * Python: dmg.Checker.check(states, threads=1) and dmg.LiveGrid.check(states, threads=1),
    timed around the call from Python (argument checks, the output array, the GIL release);
  * C++: dmg._bench.check_loop_cpp(live, states), the per-state loop those calls run
    (batch_check.hpp's checkRows) over the same array and the same grid, timed in C++ alone.
for all the states and for the states the grid answers alone (the issue's goals: >= 10^7
grid answers/s on one core, within 1.5x of the C++ loop; one call with one state <= 2 us).
The rounds interleave the measures (the order turns each round) and the table gives medians,
so that a load change on a shared machine hits all of them alike. Numbers, not assertions.
"""
import argparse
import math
import os
import statistics
import time

import numpy as np

import dmg

GOAL_RATE = 1e7      # grid answers per second on one core
GOAL_RATIO = 1.5     # Python time / C++ time
GOAL_ONE_CALL = 2.0  # us per call with a single state


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def load():
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    a = argparse.ArgumentParser()
    a.add_argument("problem", nargs="?",
                   default=os.path.join(here, "..", "..", "maps", "ompl-mazes", "normal.cfg"))
    a.add_argument("--n", type=int, default=1000000)
    a.add_argument("--rounds", type=int, default=7)
    a.add_argument("--calls", type=int, default=100000, help="single-state calls per round")
    args = a.parse_args()

    p = dmg.load_problem(args.problem)
    t = time.perf_counter()
    grid = dmg.build_grid(p.world, p.robot, p.bounds)
    print(f"{p.name}: grid {grid.spec} built in {time.perf_counter() - t:.2f} s; {load()}")
    checker = dmg.Checker(grid, p.world, p.robot)
    live = dmg.LiveGrid(grid, p.world, p.robot)  # the same grid object: the same memory
    b = p.bounds
    rng = np.random.default_rng(7)
    states = rng.uniform([b[0], b[1], -math.pi], [b[2], b[3], math.pi], (args.n, 3))
    valid, source = checker.check(states, return_source=True)
    grid_states = np.ascontiguousarray(states[source == 0])
    print(f"{args.n} uniform states: {np.mean(source == 0):.1%} answered by the grid")
    for s in (states, grid_states):  # the three give the same answers
        count = int(checker.check(s).sum())
        assert count == int(live.check(s).sum()) == dmg._bench.check_loop_cpp(live, s)[1]

    sets = {"all answers": states, "grid answers": grid_states}
    measures = {
        "Checker.check": lambda s: timed(lambda: checker.check(s, threads=1)),
        "LiveGrid.check": lambda s: timed(lambda: live.check(s, threads=1)),
        "C++ loop": lambda s: dmg._bench.check_loop_cpp(live, s)[0],
    }
    one = np.ascontiguousarray(grid_states[:1])
    x, y, th = one[0]
    calls = args.calls
    singles = {
        "Checker.check(one state)": lambda: [checker.check(one) for _ in range(calls)],
        "Checker.check_one(x, y, theta)":
            lambda: [checker.check_one(x, y, th) for _ in range(calls)],
        "LiveGrid.check(one state)": lambda: [live.check(one) for _ in range(calls)],
    }
    times = {(k, m): [] for k in sets for m in measures}
    single_times = {k: [] for k in singles}
    names = list(measures)
    for r in range(args.rounds):
        order = names[r % len(names):] + names[:r % len(names)]
        for k, s in sets.items():
            for m in order:
                times[(k, m)].append(measures[m](s))
        for k, f in singles.items():
            single_times[k].append(timed(f) / calls * 1e6)
    med = {key: statistics.median(v) for key, v in times.items()}

    print(f"\nmedians of {args.rounds} interleaved rounds, one thread; {load()}")
    print("| states | measure | seconds | M states/s | / C++ loop |")
    print("|---|---|---|---|---|")
    for k, s in sets.items():
        cpp = med[(k, "C++ loop")]
        for m in measures:
            sec = med[(k, m)]
            print(f"| {k} ({len(s)}) | {m} | {sec:.5f} | {len(s) / sec / 1e6:.1f} "
                  f"| {sec / cpp:.3f} |")
    # The ratio of each round's pair too: its spread says how much the load moved.
    for k in sets:
        ratios = [py / cpp for py, cpp in zip(times[(k, "Checker.check")], times[(k, "C++ loop")])]
        print(f"{k}: Checker.check / C++ loop per round: min {min(ratios):.3f}, "
              f"median {statistics.median(ratios):.3f}, max {max(ratios):.3f}")
    print(f"\n| one call with a single state | us per call (median of {args.rounds} x {calls}) |")
    print("|---|---|")
    for k, v in single_times.items():
        print(f"| {k} | {statistics.median(v):.3f} |")

    rate = len(grid_states) / med[("grid answers", "Checker.check")]
    ratio = med[("grid answers", "Checker.check")] / med[("grid answers", "C++ loop")]
    single = statistics.median(single_times["Checker.check(one state)"])
    print("\ngoals (grid answers, one thread):")
    print(f"  rate  {rate / 1e6:.1f} M states/s  (goal >= {GOAL_RATE / 1e6:.0f}): "
          f"{'met' if rate >= GOAL_RATE else 'MISSED'}")
    print(f"  ratio {ratio:.3f} x the C++ loop (goal <= {GOAL_RATIO}): "
          f"{'met' if ratio <= GOAL_RATIO else 'MISSED'}")
    print(f"  one state {single:.3f} us per call (goal <= {GOAL_ONE_CALL}): "
          f"{'met' if single <= GOAL_ONE_CALL else 'MISSED'}")

    all_s = statistics.median(timed(lambda: checker.check(states)) for _ in range(args.rounds))
    print(f"\nall threads ({os.cpu_count()}), Checker.check(states): {args.n / all_s / 1e6:.1f} M "
          f"states/s (median of {args.rounds}); {load()}")


if __name__ == "__main__":
    main()
