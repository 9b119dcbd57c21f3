"""build_grid's options (dmg cspace's, snake_case) and its progress bar (run by ctest as
python_tests; PYTHONPATH=<build>/python)."""
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import dmg

MAPS = os.environ.get("DMG_MAPS") or os.path.join(os.path.dirname(__file__), "..", "..", "maps")
BUGTRAP = os.path.join(MAPS, "worlds", "bugtrap.cfg")
SMALL = dict(cell=0.25, orientations=8)  # 80 x 80 x 8: every method builds it in milliseconds


@pytest.fixture(scope="module")
def problem():
    return dmg.load_problem(BUGTRAP)


@pytest.fixture(scope="module")
def rotate(problem):
    p = problem
    return dmg.build_grid(p.world, p.robot, p.bounds, overlap=True, method="rotate", **SMALL)


def build(p, **kw):
    args = dict(SMALL)
    args.update(kw)
    return dmg.build_grid(p.world, p.robot, p.bounds, **args)


def test_defaults(problem, rotate):
    p = problem
    g = dmg.build_grid(p.world, p.robot, p.bounds)
    assert (g.spec.nx, g.spec.ny, g.spec.orientations) == (512, 512, 144)  # cell: side / 512
    assert not g.has_overlap
    # method rotate, no rim, the worst-case margin: the same c as those passed explicitly
    d = build(p, overlap=True)
    assert np.array_equal(d.overlap(), rotate.overlap())
    explicit = build(p, overlap=True, method="rotate", nphi=0, rim=(1, 1), margin=0.0,
                     memory_limit=0.0, threads=0, progress=False)
    assert np.array_equal(explicit.overlap(), rotate.overlap())
    assert explicit.margin == d.margin


def test_methods_same_classes_and_direct_is_the_reference(problem, rotate):
    """The classes do not depend on the method (cspace.hpp); direct (the plain sum of eq. 1)
    is an independent computation of rotate's correlation: equal up to the FFT's double
    rounding (~1e-12) and the float32 storage (~6e-8 relative), so 1e-6."""
    direct = build(problem, overlap=True, method="direct")
    dmg_method = build(problem, overlap=True, method="dmg")
    assert np.array_equal(direct.classes(), rotate.classes())
    assert np.array_equal(dmg_method.classes(), rotate.classes())
    assert np.abs(direct.overlap() - rotate.overlap()).max() < 1e-6
    # dmg interpolates on polar rings: close to rotate, but not equal (so it was used)
    diff = np.abs(dmg_method.overlap() - rotate.overlap())
    assert 0 < diff.max() < 0.1
    # nphi reaches the dmg method: one polar angle per step is a coarser interpolation
    coarse = build(problem, overlap=True, method="dmg", nphi=1)
    assert not np.array_equal(coarse.overlap(), dmg_method.overlap())


def square_robot(scale=1.0):
    corners = np.array([[-0.4, -0.3], [0.4, -0.3], [0.4, 0.3], [-0.4, 0.3]])
    return dmg.robot_from_points(scale * corners)


def test_rim_weighting_against_two_plain_grids(problem):
    """c with rim (V, k) from two grids without a rim: c of the robot, c_in of the robot scaled
    by 1/k about its reference point. Weight 1 on the inner robot, V on the rim, normalised by
    the weighted area: c_rim = (V c - (V - 1) c_in / k^2) / (V - (V - 1) / k^2) (cspace.hpp).
    Tolerance 1e-5: three float32 values of FFT correlations combined."""
    V, k = 10.0, 1.25
    world, bounds = problem.world, problem.bounds
    robot, inner = square_robot(), square_robot(1 / k)
    kw = dict(overlap=True, **SMALL)
    c = dmg.build_grid(world, robot, bounds, **kw).overlap().astype(np.float64)
    c_in = dmg.build_grid(world, inner, bounds, **kw).overlap().astype(np.float64)
    rim = dmg.build_grid(world, robot, bounds, rim=(V, k), **kw)
    expected = (V * c - (V - 1) * c_in / k**2) / (V - (V - 1) / k**2)
    assert np.abs(rim.overlap() - expected).max() < 1e-5
    assert np.abs(rim.overlap() - c).max() > 0.1  # the rim changed something
    plain = dmg.build_grid(world, robot, bounds, **kw)
    assert np.array_equal(rim.classes(), plain.classes())  # classes ignore the rim


def test_margin(problem):
    p = problem
    default = build(p)
    wide = build(p, margin=1.0)
    assert wide.margin == 1.0 and default.margin < 1.0
    free0, free1 = default.classes() == 0, wide.classes() == 0
    # a wider margin dilates the free test's robot more: a free sample stays free only if it
    # was free before, and some are lost
    assert not np.any(free1 & ~free0)
    assert free1.sum() < free0.sum()
    with pytest.raises(ValueError, match=r"option 'margin'.*worst-case displacement"):
        build(p, margin=default.margin / 2)


def test_threads_and_memory_limit(problem, rotate):
    one = build(problem, overlap=True, threads=1)
    assert np.array_equal(one.overlap(), rotate.overlap())
    assert np.array_equal(one.classes(), rotate.classes())
    assert build(problem, overlap=True, memory_limit=1e6).spec.nx == 80
    # refused before anything is allocated, saying what it needs and what is allowed
    with pytest.raises(MemoryError, match=r"needs .* GiB.*allowed"):
        build(problem, overlap=True, memory_limit=1e-9)
    with pytest.raises(MemoryError):
        build(problem, memory_limit=1e-15)  # below one byte: one byte, not "no limit"


@pytest.mark.parametrize("kw, words", [
    (dict(cell=-0.1), r"option 'cell'.*\[0, 1e\+?0?6\]"),
    (dict(cell=math.nan), r"option 'cell'.*got nan"),
    (dict(cell=2e6), r"option 'cell'"),
    (dict(orientations=0), r"option 'orientations': expected 1\.\.4096"),
    (dict(orientations=4097), r"option 'orientations'"),
    (dict(method="fft"), r"method 'fft': expected dmg, rotate or direct"),
    (dict(nphi=-1), r"option 'nphi'.*\[0, 100000\]"),
    (dict(nphi=100001), r"option 'nphi'"),
    (dict(rim=(0.5, 1)), r"option 'rim' value V: expected a finite number >= 1"),
    (dict(rim=(2, 0.99)), r"option 'rim' scale k"),
    (dict(rim=(math.inf, 2)), r"option 'rim' value V"),
    (dict(rim=(1,)), r"option 'rim': expected \(V, k\)"),
    (dict(rim=(1, 2, 3)), r"option 'rim'"),
    (dict(rim="ab"), r"option 'rim'"),
    (dict(rim=("a", 1)), r"option 'rim'"),
    (dict(rim=None), r"option 'rim'"),
    (dict(margin=-1.0), r"option 'margin'.*\[0, 1e\+?0?6\]"),
    (dict(margin=math.inf), r"option 'margin'"),
    (dict(memory_limit=-1.0), r"option 'memory_limit'.*GiB"),
    (dict(memory_limit=math.nan), r"option 'memory_limit'"),
    (dict(method="direct", cell=0.02, orientations=64), r"method 'direct' would take"),
])
def test_bad_values_raise_value_error(problem, kw, words):
    with pytest.raises(ValueError, match=words):
        build(problem, **kw)


def test_bad_types(problem):
    for kw in (dict(progress=1), dict(progress="yes"), dict(method=3), dict(threads=-1)):
        with pytest.raises(TypeError):
            build(problem, **kw)
    with pytest.raises(TypeError):  # the new options are keyword-only
        dmg.build_grid(problem.world, problem.robot, problem.bounds, 0.25, 8, False, 0, "rotate")


# ---- The progress bar: the library's (core/progress.hpp), on the process's stderr (fd 2) ------

BUILD_SCRIPT = """
import sys, dmg
p = dmg.load_problem(sys.argv[1])
dmg.build_grid(p.world, p.robot, p.bounds, cell=0.25, orientations=8, progress=eval(sys.argv[2]))
print("built")
"""


def run_build(progress, stderr):
    return subprocess.run([sys.executable, "-c", BUILD_SCRIPT, BUGTRAP, progress],
                          stdout=subprocess.PIPE, stderr=stderr, timeout=120, check=True)


def run_build_on_a_terminal(progress):
    """The build in a child whose stderr is a pseudo-terminal; what it drew there."""
    import pty  # POSIX only, like the module's progress bar
    master, slave = pty.openpty()
    try:
        child = subprocess.Popen([sys.executable, "-c", BUILD_SCRIPT, BUGTRAP, progress],
                                 stdout=subprocess.PIPE, stderr=slave)
    finally:
        os.close(slave)
    drawn = b""
    while True:  # drained while the child runs, so that it can never block on the terminal
        try:
            chunk = os.read(master, 4096)
        except OSError:  # EIO: the child closed its end
            break
        if not chunk:
            break
        drawn += chunk
    os.close(master)
    out = child.communicate(timeout=120)[0]
    assert child.returncode == 0 and out.strip() == b"built"
    return drawn.decode()


def test_progress_forced_onto_a_pipe():
    r = run_build("True", subprocess.PIPE)
    err = r.stderr.decode()
    assert r.stdout.strip() == b"built"
    assert err.startswith("\rC-space rotate [")
    assert "] 100%  " in err and err.endswith("\n")


def test_progress_default_and_off_write_nothing_on_a_pipe(tmp_path):
    assert run_build("None", subprocess.PIPE).stderr == b""
    assert run_build("False", subprocess.PIPE).stderr == b""
    log = tmp_path / "stderr.txt"
    with open(log, "wb") as f:
        run_build("None", f)
    assert log.read_bytes() == b""
    with open(log, "wb") as f:
        run_build("True", f)
    assert b"] 100%  " in log.read_bytes()


def test_progress_on_a_terminal_by_default():
    drawn = run_build_on_a_terminal("None")
    assert "C-space rotate [" in drawn and "100%" in drawn
    assert run_build_on_a_terminal("False") == ""


def test_progress_is_drawn_without_the_gil(problem):
    """Another Python thread runs while a grid builds with the bar on: build_grid releases
    the GIL and the bar is drawn by the build's C++ workers."""
    ticks, done = [0], threading.Event()

    def tick():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.0005)

    p = problem
    t = threading.Thread(target=tick)
    t.start()
    try:
        time.sleep(0.01)
        before = ticks[0]
        # 512 x 512 x 32: long enough (~0.3 s) that a thread holding no GIL gets to run
        dmg.build_grid(p.world, p.robot, p.bounds, orientations=32, progress=True)
        during = ticks[0] - before
    finally:
        done.set()
        t.join()
    assert during > 0
