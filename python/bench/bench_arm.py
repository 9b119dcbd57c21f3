"""Arm workspaces and IK from Python against `dmg workspace` / `dmg ik` on the same arms.

    PYTHONPATH=<build>/python python3 python/bench/bench_arm.py --dmg <build>/dmg
        [--maps maps] [--rounds 5] [--threads 0]

For the bundled paper arms (maps/arms/revolute6.yaml, vgt12.yaml) at the CLI's defaults:
  * dmg.arm_workspace(arm) (convolve; and boundary=True) timed around the call from Python
    (the library's work, the float32 -> float64 copy and the bool reach array), and the
    library's own seconds (brute force + convolution) it reports;
  * `dmg workspace --arm A -o W.npy --json [--boundary]` run as a process: its wall time
    (start-up, the same library calls, writing the .npy files) and the JSON's seconds;
  * dmg.IkSampler(arm) (no cache) and sample(goal, 1000): the time per sample, against
    `dmg ik --no-cache --samples 1000 --json`'s per_sample.
Each CLI run is a fresh process, whose first transform pays what the first Python call in a
process pays (printed apart). Rounds interleave Python and the CLI; the lines give medians (a
shared machine's load hits both alike). Numbers, not assertions.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy  # noqa: F401  (before any timing: the module imports NumPy on its first array)

import dmg


def median(v):
    return statistics.median(v)


def cli_json(cmd):
    t = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if run.returncode not in (0, 3):
        raise SystemExit(f"{' '.join(cmd)} failed: {run.stderr}")
    return json.loads(run.stdout), wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dmg", required=True, help="the dmg CLI binary of the same build")
    ap.add_argument("--maps", default=os.path.join(os.path.dirname(__file__), "..", "..", "maps"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()
    print("load average %.2f %.2f %.2f" % os.getloadavg())
    tmp = tempfile.mkdtemp(prefix="bench_arm_")
    for file in ("revolute6.yaml", "vgt12.yaml"):
        path = os.path.join(a.maps, "arms", file)
        arm = dmg.load_arm(path)
        for boundary in (False, True):
            py_wall, py_lib, cli_wall, cli_lib, cli_total = [], [], [], [], []
            for _ in range(a.rounds):
                t = time.perf_counter()
                w = dmg.arm_workspace(arm, boundary=boundary, threads=a.threads, progress=False)
                py_wall.append(time.perf_counter() - t)
                py_lib.append(w.brute_force_seconds + w.convolution_seconds)
                cmd = [a.dmg, "workspace", "--arm", path, "-o", os.path.join(tmp, "w.npy"),
                       "--json", "--force"] + (["--boundary"] if boundary else [])
                j, wall = cli_json(cmd)
                cli_wall.append(wall)
                cli_lib.append(j["seconds"]["brute_force"] + j["seconds"]["convolution"])
                cli_total.append(j["seconds"]["total"])
            print(f"{arm.name} {'boundary' if boundary else 'density '} on {w.spec}: Python "
                  f"{median(py_wall) * 1e3:.0f} ms, first call {py_wall[0] * 1e3:.0f} ms (library "
                  f"{median(py_lib) * 1e3:.0f} ms); CLI process {median(cli_wall) * 1e3:.0f} ms "
                  f"(library {median(cli_lib) * 1e3:.0f} ms, JSON total "
                  f"{median(cli_total) * 1e3:.0f} ms)")
        goal = (0.5, 0.5, 0.3)
        py_per, cli_per, tails = [], [], []
        for _ in range(a.rounds):
            t = time.perf_counter()
            ik = dmg.IkSampler(arm, threads=a.threads, progress=False)
            tails.append(time.perf_counter() - t)
            t = time.perf_counter()
            ik.sample(goal, 1000, seed=1)
            py_per.append((time.perf_counter() - t) / 1000)
            j, _ = cli_json([a.dmg, "ik", "--arm", path, "--goal", "0.5,0.5,0.3",
                             "--samples", "1000", "--no-cache", "--json"])
            cli_per.append(j["seconds"]["per_sample"])
        print(f"{arm.name} IK: tails {median(tails) * 1e3:.0f} ms; per sample Python "
              f"{median(py_per) * 1e6:.0f} us, CLI {median(cli_per) * 1e6:.0f} us")


if __name__ == "__main__":
    main()
