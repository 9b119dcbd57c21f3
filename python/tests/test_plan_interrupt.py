"""dmg.plan and Ctrl-C: a plan on the main thread stops on SIGINT and raises KeyboardInterrupt;
a plan on another thread is not watched and runs as before. (Plans on the main thread that are
not interrupted, the watched path, are test_plan.py's.)

The interrupted plan runs in a child python, so that the signal reaches no one else. Its
problem is unsolvable (the goal inside a closed ring wall), so only the signal can end it
before its 30 s limit; the bound on the time to exit is a liveness bound, generous for a
loaded machine, not a speed claim.
"""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import dmg
from test_plan import maps, write_enclosed_goal_map

CHILD = textwrap.dedent("""
    import sys
    import dmg
    m, car = sys.argv[1], sys.argv[2]
    grid = dmg.build_grid(dmg.load_world(m), dmg.load_robot(car), cell=0.1, orientations=36)
    print("planning", flush=True)
    try:
        dmg.plan(map=m, robot=car, start=(2.0, 2.0, 0.0), goal=(7.0, 7.0, 0.0), grid=grid,
                 time=30.0, planner=sys.argv[3])
    except KeyboardInterrupt:
        print("interrupted in plan", flush=True)  # raised by plan(), not between statements
        raise
    print("returned", flush=True)
""")
PLAN_LIMIT = 30.0
EXIT_BOUND = 10.0  # seconds from SIGINT to exit: far below PLAN_LIMIT


def interrupt_child(tmp_path, planner):
    m, car = write_enclosed_goal_map(tmp_path), maps("robots", "car.yaml")
    child = subprocess.Popen([sys.executable, "-c", CHILD, m, car, planner],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    try:
        assert child.stdout.readline() == "planning\n"
        time.sleep(0.5)  # into OMPL's solve: the grid is built, the check is quick
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=EXIT_BOUND)
        took = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    return child.returncode, out, err, took


def test_sigint_stops_plan_with_keyboard_interrupt(tmp_path):
    code, out, err, took = interrupt_child(tmp_path, "rrtconnect")
    assert "KeyboardInterrupt" in err, err
    assert "interrupted in plan" in out and "returned" not in out
    assert code != 0
    assert took < EXIT_BOUND < PLAN_LIMIT


def test_sigint_stops_a_multithreaded_planner(tmp_path):
    # pRRT evaluates the stop condition on its own worker threads only.
    code, out, err, took = interrupt_child(tmp_path, "prrt")
    assert "KeyboardInterrupt" in err, err
    assert "interrupted in plan" in out and "returned" not in out and code != 0
    assert took < EXIT_BOUND < PLAN_LIMIT


def test_plan_on_worker_thread_runs_to_its_limit(tmp_path):
    # Not on the main thread, plan() is not watched for signals: it ends at its time limit,
    # not solved (unsolvable), without an exception.
    m, car = write_enclosed_goal_map(tmp_path), maps("robots", "car.yaml")
    grid = dmg.build_grid(dmg.load_world(m), dmg.load_robot(car), cell=0.1, orientations=36)
    out = {}

    def run():
        try:
            out["r"] = dmg.plan(map=m, robot=car, start=(2.0, 2.0, 0.0), goal=(7.0, 7.0, 0.0),
                                grid=grid, time=1.0)
        except BaseException as e:  # noqa: B902 -- the test reports any exception
            out["e"] = e

    t = threading.Thread(target=run)
    t.start()
    t.join()
    assert "e" not in out, out.get("e")
    r = out["r"]
    assert not r.solved and r.path.shape == (0, 3)
    assert r.solve_seconds >= 1.0  # its whole limit: nothing stopped it early

