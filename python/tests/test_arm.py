"""Arms from Python (python/src/arm_bindings.cpp): workspace densities, reachable sets and IK.

The references are written here in NumPy from the arms' definitions (dmg/arm/arm.hpp), never
from the library's kinematics: every configuration is enumerated, composed module by module,
and binned by segment_density.hpp's rule. Tolerances:
  * brute force: exact. The library stores float32(count * (1 / cell volume)), widened to
    float64; the reference computes the same product from its own counts.
  * convolution, small arms (the arms of tests/arm/test_convolved_density.cpp, with its
    bounds, since the computation is the same): mass within 0.2% (revolute 3+3, K = 12,
    measured 0.999) and 0.3% (VGT 3+3 at the default padding, measured 0.997, the library's
    documented goal); smoothed quadratic deviation (each slice blurred with sigma = 2 cells,
    truncated at 4 sigma, zeros outside: tests/support/smoothing.hpp's) below 7e-4 (measured
    3.1e-4) and 0.015 (measured 0.0075, the 36-degree orientation bins of C_10).
  * the paper's arms: mass within 0.3% of K^m (the documented goal; measured 0.9989 and 0.9974).
  * IK: the returned frames against NumPy's forward kinematics to 1e-9 (a sum of a few
    products); every sample kept by a tolerance lies within it by NumPy's frames.
"""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import dmg
from parallel_calls import run_in_threads

MAPS = os.environ.get("DMG_MAPS") or os.path.join(os.path.dirname(__file__), "..", "..", "maps")
EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "examples")
TAU = 2 * math.pi
TIE = 1e-9  # kBinTieTolerance, in bins


def maps(*parts):
    return os.path.join(MAPS, *parts)


# ---- the arms' definitions and their kinematics in NumPy ----------------------------------


def revolute_modules(links, stops):
    """Per joint, the (K, 3) transforms (L cos phi, L sin phi, phi), phi = 2 pi k / K."""
    phi = TAU * np.arange(stops) / stops
    return [np.stack([L * np.cos(phi), L * np.sin(phi), phi], axis=1) for L in links]


def circle_points(c0, r0, c1, r1):
    d = np.subtract(c1, c0)
    dist = math.hypot(*d)
    a = (r0 * r0 - r1 * r1 + dist * dist) / (2 * dist)
    h = math.sqrt(r0 * r0 - a * a)
    p = np.asarray(c0) + a * d / dist
    perp = np.array([-d[1], d[0]]) / dist
    return p + h * perp, p - h * perp


def cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def vgt_module(l_min, l_max, s):
    """(8, 3) transforms of one binary VGT module, from the truss geometry of arm.hpp."""
    bl, br = np.array([0.0, s / 2]), np.array([0.0, -s / 2])
    rows = []
    for state in range(8):
        q1, q2, q3 = (l_max if state >> k & 1 else l_min for k in range(3))
        tl = max(circle_points(bl, q1, br, q3), key=lambda p: p[0])  # x > 0
        side_bl = cross(br, tl, bl)
        tr = [p for p in circle_points(tl, s, br, q2) if cross(br, tl, p) * side_bl < 0][0]
        y_axis = (tl - tr) / np.linalg.norm(tl - tr)
        mid = (tl + tr) / 2
        rows.append([mid[0], mid[1], math.atan2(-y_axis[0], y_axis[1])])
    return np.array(rows)


def enumerate_frames(modules):
    """End frames (K^m, 3) of every configuration, module 0 the most significant digit."""
    g = np.zeros((1, 3))
    for t in modules:
        c, s = np.cos(g[:, 2])[:, None], np.sin(g[:, 2])[:, None]
        x = g[:, 0:1] + c * t[None, :, 0] - s * t[None, :, 1]
        y = g[:, 1:2] + s * t[None, :, 0] + c * t[None, :, 1]
        th = g[:, 2:3] + t[None, :, 2]
        g = np.stack([x.ravel(), y.ravel(), th.ravel()], axis=1)
    return g


def frames_of(modules, states):
    """End frames (n, 3) of configurations (n, m), composed from the per-module tables."""
    g = np.zeros((len(states), 3))
    for k, t in enumerate(modules):
        h = t[states[:, k]]
        c, s = np.cos(g[:, 2]), np.sin(g[:, 2])
        g = np.stack([g[:, 0] + c * h[:, 0] - s * h[:, 1], g[:, 1] + s * h[:, 0] + c * h[:, 1],
                      g[:, 2] + h[:, 2]], axis=1)
    return g


def bin_counts(frames, spec):
    """Configurations per sample (N, ny, nx) by segment_density.hpp's rule; drops outside."""
    ix = np.floor((frames[:, 0] - spec.origin[0]) / spec.cell + 0.5 + TIE).astype(np.int64)
    iy = np.floor((frames[:, 1] - spec.origin[1]) / spec.cell + 0.5 + TIE).astype(np.int64)
    j = np.mod(np.floor(frames[:, 2] * spec.orientations / TAU + 0.5 + TIE).astype(np.int64),
               spec.orientations)
    inside = (ix >= 0) & (ix < spec.nx) & (iy >= 0) & (iy < spec.ny)
    index = (j * spec.ny + iy) * spec.nx + ix
    counts = np.bincount(index[inside], minlength=spec.orientations * spec.ny * spec.nx)
    return counts.reshape(spec.orientations, spec.ny, spec.nx), int(np.count_nonzero(~inside))


def cell_volume(spec):
    return spec.cell * spec.cell * TAU / spec.orientations


def smooth_slices(a, sigma=2.0):
    """tests/support/smoothing.hpp's blur: separable Gaussian, truncated at 4 sigma, zeros
    beyond the grid, along x then y of every slice."""
    r = int(math.ceil(4 * sigma))
    k = np.exp(-0.5 * np.arange(-r, r + 1) ** 2 / sigma**2)
    k /= k.sum()

    def along(v, axis):
        out = np.zeros_like(v)
        n = v.shape[axis]
        for off, wk in zip(range(-r, r + 1), k):
            src = slice(max(0, off), n + min(0, off))
            dst = slice(max(0, -off), n - max(0, off))
            o, i = [slice(None)] * v.ndim, [slice(None)] * v.ndim
            o[axis], i[axis] = dst, src
            out[tuple(o)] += wk * v[tuple(i)]
        return out

    return along(along(a.astype(np.float64), 2), 1)


def quadratic_deviation(ref, approx):
    return float(((ref - approx) ** 2).sum() / (ref**2).sum())


# ---- arms written by the tests ------------------------------------------------------------

REVOLUTE33 = dict(links=[0.2, 0.3, 0.3, 0.2, 0.3, 0.4], stops=12, split=[3, 3])
REVOLUTE22 = dict(links=[0.3, 0.2, 0.25, 0.15], stops=12, split=[2, 2])
VGT33 = dict(modules=6, l_min=0.12, l_max=0.2, s=0.2, split=[3, 3])


def write_revolute(folder, name, d):
    p = os.path.join(folder, name + ".yaml")
    with open(p, "w") as f:
        f.write(f"name: {name}\ntype: revolute\nstops: {d['stops']}\nlinks: {d['links']}\n"
                f"split: {d['split']}\n")
    return p


def write_vgt(folder, name, d):
    p = os.path.join(folder, name + ".yaml")
    with open(p, "w") as f:
        f.write(f"name: {name}\ntype: binary_vgt\nmodules: {d['modules']}\nl_min: {d['l_min']}\n"
                f"l_max: {d['l_max']}\ns: {d['s']}\nsplit: {d['split']}\n")
    return p


def revolute_tables(d):
    return revolute_modules(d["links"], d["stops"])


def vgt_tables(d):
    return [vgt_module(d["l_min"], d["l_max"], d["s"])] * d["modules"]


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    """name -> (dmg.Arm, NumPy module tables, K^m)."""
    folder = str(tmp_path_factory.mktemp("arms"))
    out = {}
    for name, d, write, tables in [("revolute33", REVOLUTE33, write_revolute, revolute_tables),
                                   ("revolute22", REVOLUTE22, write_revolute, revolute_tables),
                                   ("vgt33", VGT33, write_vgt, vgt_tables)]:
        t = tables(d)
        out[name] = (dmg.load_arm(write(folder, name, d)), t, math.prod(len(m) for m in t))
    return out


# ---- arms ---------------------------------------------------------------------------------


def test_load_arm_describes_the_file(arms):
    arm, _, k = arms["revolute33"]
    assert arm.name == "revolute33" and arm.modules == 6 and arm.configurations == k
    assert [s["modules"] for s in arm.segments] == [3, 3]
    assert arm.segments[1] == {"type": "revolute", "modules": 3, "states": 12, "stops": 12,
                               "links": [0.2, 0.3, 0.4]}
    assert arm.reach == pytest.approx(1.7)
    v = dmg.load_arm(maps("arms", "vgt12.yaml"))
    assert v.configurations == 8.0**12 and [s["modules"] for s in v.segments] == [6, 6]
    resplit = dmg.load_arm(maps("arms", "vgt12.yaml"), split=[4, 8])
    assert [s["modules"] for s in resplit.segments] == [4, 8] and resplit.split == [4, 8]


@pytest.mark.parametrize("name", ["revolute33", "vgt33"])
def test_forward_matches_numpy(arms, name):
    arm, tables, _ = arms[name]
    rng = np.random.default_rng(3)
    states = np.stack([rng.integers(0, len(t), 500) for t in tables], axis=1)
    ref = frames_of(tables, states)
    got = arm.forward(states)
    assert got.shape == (500, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got[:, :2], ref[:, :2], atol=1e-12)
    dtheta = np.mod(got[:, 2] - ref[:, 2] + math.pi, TAU) - math.pi
    assert np.abs(dtheta).max() < 1e-12
    assert np.all((got[:, 2] >= -math.pi) & (got[:, 2] < math.pi))


# ---- workspace densities ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["revolute33", "vgt33"])
def test_brute_force_density_is_numpys_enumeration_exactly(arms, name):
    arm, tables, k = arms[name]
    w = dmg.arm_workspace(arm, method="brute", progress=False)
    s = w.spec
    assert w.density.shape == (s.orientations, s.ny, s.nx) and w.density.dtype == np.float64
    assert s.nx == s.ny and s.nx % 2 == 1 and s.cell == pytest.approx(arm.reach / 62)
    assert s.origin[0] == pytest.approx(-(s.nx // 2) * s.cell)
    assert s.orientations == (12 if name.startswith("revolute") else 10)
    counts, dropped = bin_counts(enumerate_frames(tables), s)
    assert dropped == 0 and counts.sum() == k
    ref = (counts * (1.0 / cell_volume(s))).astype(np.float32).astype(np.float64)
    np.testing.assert_array_equal(w.density, ref)
    assert w.density.sum() * cell_volume(s) == pytest.approx(k, rel=1e-6)
    assert w.mass == pytest.approx(k, rel=1e-6) and w.configurations == k and w.dropped == 0
    # support mode: exactly the bins some configuration reaches
    assert w.reach_mode == "support" and w.reach.dtype == np.bool_
    np.testing.assert_array_equal(w.reach, counts > 0)
    assert w.reachable == np.count_nonzero(counts)


def test_brute_force_on_a_finer_grid_still_matches(arms):
    arm, tables, k = arms["revolute22"]
    w = dmg.arm_workspace(arm, method="brute", cell=0.013, orientations=24, progress=False)
    assert w.spec.cell == 0.013 and w.spec.orientations == 24
    counts, _ = bin_counts(enumerate_frames(tables), w.spec)
    np.testing.assert_array_equal(
        w.density, (counts * (1.0 / cell_volume(w.spec))).astype(np.float32).astype(np.float64))
    assert w.density.sum() * cell_volume(w.spec) == pytest.approx(k, rel=1e-6)


@pytest.mark.parametrize("name, mass_tol, r_max",
                         [("revolute33", 0.002, 7e-4), ("vgt33", 0.003, 0.015)])
def test_convolution_matches_numpys_enumeration(arms, name, mass_tol, r_max):
    arm, tables, k = arms[name]
    w = dmg.arm_workspace(arm, progress=False)  # convolve, the CLI's defaults
    assert w.method == "convolve" and w.convolutions == 1 and w.reach_mode == "threshold"
    counts, _ = bin_counts(enumerate_frames(tables), w.spec)
    ref = counts / cell_volume(w.spec)
    mass = w.density.sum() * cell_volume(w.spec)
    r = quadratic_deviation(smooth_slices(ref), smooth_slices(w.density))
    print(f"{name}: mass / K^m {mass / k:.5f}, smoothed r {r:.3g}")
    assert abs(mass / k - 1) < mass_tol and mass == pytest.approx(w.mass, rel=1e-6)
    assert r < r_max
    # threshold mode: the density above 5e-3 of its maximum
    assert w.threshold == 5e-3
    np.testing.assert_array_equal(w.reach, w.density > np.float32(5e-3) * w.density.max())


@pytest.mark.parametrize("name, coverage", [("revolute33", 0.99), ("vgt33", 0.97)])
def test_boundary_mode_covers_numpys_reached_bins(arms, name, coverage):
    arm, tables, _ = arms[name]
    w = dmg.arm_workspace(arm, boundary=True, progress=False)
    assert w.reach_mode == "boundary"
    reached = bin_counts(enumerate_frames(tables), w.spec)[0] > 0
    covered = np.count_nonzero(w.reach & reached) / np.count_nonzero(reached)
    # convolved_density.hpp: >= 99% / 97% (measured 99.6% / 98.5%), a rim of extra samples
    assert covered >= coverage
    assert np.count_nonzero(w.reach & ~reached) <= 1.5 * np.count_nonzero(reached)
    assert w.reachable == np.count_nonzero(w.reach)


@pytest.mark.parametrize("file", ["revolute6.yaml", "vgt12.yaml"])
def test_paper_arms_keep_their_mass(file):
    arm = dmg.load_arm(maps("arms", file))
    w = dmg.arm_workspace(arm, progress=False)
    mass = w.density.sum() * w.cell_volume
    assert abs(mass / arm.configurations - 1) < 0.003, mass / arm.configurations
    assert w.dropped == 0 and w.configurations == arm.configurations


def test_workspace_arrays_are_read_only_and_extent_is_the_cells_box(arms):
    w = dmg.arm_workspace(arms["revolute22"][0], method="brute", progress=False)
    with pytest.raises(ValueError):
        w.density[0, 0, 0] = 1
    with pytest.raises(ValueError):
        w.reach[0, 0, 0] = True
    s = w.spec
    h = s.cell / 2
    assert w.extent == pytest.approx((s.origin[0] - h, s.origin[0] + (s.nx - 1) * s.cell + h,
                                      s.origin[1] - h, s.origin[1] + (s.ny - 1) * s.cell + h))
    assert w.extent[0] == pytest.approx(-w.extent[1])  # centred on the base


# ---- inverse kinematics -------------------------------------------------------------------


def goal_of_random_configuration(tables, seed):
    rng = np.random.default_rng(seed)
    states = np.array([[rng.integers(0, len(t)) for t in tables]])
    return frames_of(tables, states)[0]


def errors(tables, states, goal):
    f = frames_of(tables, states.astype(np.int64))
    pos = np.hypot(f[:, 0] - goal[0], f[:, 1] - goal[1])
    ang = np.abs(np.mod(f[:, 2] - goal[2] + math.pi, TAU) - math.pi)
    return f, pos, ang


@pytest.mark.parametrize("name", ["revolute33", "vgt33"])
def test_ik_samples_lie_within_the_tolerance_by_numpys_kinematics(arms, name):
    arm, tables, _ = arms[name]
    ik = dmg.IkSampler(arm, progress=False)
    tol = (0.02, 0.1)
    found = 0
    for seed in range(5):
        goal = goal_of_random_configuration(tables, 100 + seed)
        states, frames = ik.sample(goal, 50, tolerance=tol, seed=seed)
        assert states.dtype == np.int32 and states.shape[1] == arm.modules
        assert frames.shape == (len(states), 3)
        f, pos, ang = errors(tables, states, goal)
        assert np.all(pos <= tol[0] + 1e-12) and np.all(ang <= tol[1] + 1e-12)
        np.testing.assert_allclose(frames[:, :2], f[:, :2], atol=1e-9)
        assert np.all(np.abs(np.mod(frames[:, 2] - f[:, 2] + math.pi, TAU) - math.pi) < 1e-9)
        assert ik.reachable(goal, tol)
        found += len(states)
    assert found > 0  # the goals are reachable (a configuration's own frame)


def test_ik_sample_without_tolerance_returns_n_and_is_reproducible():
    # The paper's revolute arm (maps/arms/revolute6.yaml, as its file defines it): 60 stops
    # give many near answers, so the draws differ (a small arm's all hit one configuration).
    arm = dmg.load_arm(maps("arms", "revolute6.yaml"))
    assert [(s["stops"], s["links"]) for s in arm.segments] == [(60, [0.2, 0.3, 0.3]),
                                                                (60, [0.2, 0.3, 0.4])]
    tables = revolute_modules([0.2, 0.3, 0.3, 0.2, 0.3, 0.4], 60)
    ik = dmg.IkSampler(arm, progress=False)
    goal = (0.4, 0.3, 0.5)
    a, fa = ik.sample(goal, 40, seed=11)
    b, fb = ik.sample(goal, 40, seed=11)
    c, _ = ik.sample(goal, 40, seed=12)
    assert a.shape == (40, 6)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(fa, fb)
    assert not np.array_equal(a, c) and len({tuple(r) for r in a}) > 1
    assert np.all(a >= 0) and np.all(a < 60)
    f, pos, ang = errors(tables, a, goal)
    np.testing.assert_allclose(fa[:, :2], f[:, :2], atol=1e-9)
    kept, _ = ik.sample(goal, 40, tolerance=(0.005, 0.06), seed=11)
    within = a[(pos <= 0.005) & (ang <= 0.06)]
    assert 0 < len(within) < 40, len(within)  # the filter keeps some, not all
    np.testing.assert_array_equal(kept, within)  # the same draws, filtered


def test_ik_search_is_ranked_best_first(arms):
    arm, tables, _ = arms["revolute33"]
    ik = dmg.IkSampler(arm, progress=False)
    goal = goal_of_random_configuration(tables, 5)
    states, frames = ik.search(goal, samples=100, top=5, seed=2)
    assert states.shape == (5, 6)
    f, pos, ang = errors(tables, states, goal)
    np.testing.assert_allclose(frames[:, :2], f[:, :2], atol=1e-9)
    cost = pos + ik.orientation_weight * ang
    assert np.all(np.diff(cost) >= -1e-12)
    assert cost[0] < 1e-9  # the goal is a configuration's frame; the beam finds it exactly
    assert len({tuple(s) for s in states}) == 5


def test_ik_cache_beside_the_arm_file(tmp_path):
    path = write_revolute(str(tmp_path), "cached", REVOLUTE22)
    arm = dmg.load_arm(path)
    first = dmg.IkSampler(arm, cache=True, progress=False)
    assert first.cache_path.startswith(path + ".tails-") and os.path.exists(first.cache_path)
    assert not first.loaded_from_cache and first.cache_status == ""
    second = dmg.IkSampler(arm, cache=True, progress=False)
    assert second.loaded_from_cache
    goal = (0.4, 0.3, 0.5)
    np.testing.assert_array_equal(first.sample(goal, 20, seed=3)[0],
                                  second.sample(goal, 20, seed=3)[0])
    # a cache path that holds someone's file is refused, and the file kept
    mine = tmp_path / "notes.txt"
    mine.write_text("my notes\n")
    with pytest.raises(OSError, match="notes.txt"):
        dmg.IkSampler(arm, cache=mine, progress=False)
    assert mine.read_text() == "my notes\n"


def test_threads_give_the_same_answers(arms):
    """Workspaces and IK from several Python threads at once (the GIL released, the library's
    FFTW planner locked, the sampler immutable) equal the same calls made one by one."""
    arm, tables, _ = arms["revolute33"]
    ik = dmg.IkSampler(arm, progress=False)
    goal = goal_of_random_configuration(tables, 9)
    ref_w = dmg.arm_workspace(arm, progress=False).density
    ref_s = ik.sample(goal, 30, seed=5)[0]
    def work(k):
        return (dmg.arm_workspace(arm, progress=False).density if k % 2 == 0
                else ik.sample(goal, 30, seed=5)[0])

    for k, r in enumerate(run_in_threads(work, 4)):
        np.testing.assert_array_equal(r, ref_w if k % 2 == 0 else ref_s)


# ---- hostile inputs -----------------------------------------------------------------------


def test_load_arm_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.yaml"):
        dmg.load_arm(str(tmp_path / "missing.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("type: revolute\nstops: 12\nlinks: [0.2, -0.3]\n")
    with pytest.raises(ValueError, match=r"bad\.yaml.*links\[1\]"):
        dmg.load_arm(str(bad))
    typo = tmp_path / "typo.yaml"
    typo.write_text("type: revolute\nstop: 12\nlinks: [0.2]\n")
    with pytest.raises(ValueError, match="typo.yaml"):
        dmg.load_arm(str(typo))
    with pytest.raises(ValueError, match="split"):
        dmg.load_arm(maps("arms", "vgt12.yaml"), split=[5, 5])


def test_workspace_errors(arms):
    arm = arms["revolute22"][0]
    for kwargs, match in [(dict(method="fft"), "method"), (dict(cell=-1.0), "cell"),
                          (dict(cell=float("nan")), "cell"),
                          (dict(orientations=-2), "orientations"),
                          (dict(padding=1.0), "padding"), (dict(max_samples=0), "max_samples")]:
        with pytest.raises(ValueError, match=match):
            dmg.arm_workspace(arm, progress=False, **kwargs)
    # a grid beyond the counted limit is refused before it is allocated
    with pytest.raises(ValueError, match="max_samples"):
        dmg.arm_workspace(arm, cell=2e-4, progress=False)  # 9005^2 x 12 = 9.7e8 samples
    with pytest.raises(ValueError, match="max_samples"):
        dmg.arm_workspace(arm, cell=0.01, max_samples=1000, progress=False)
    with pytest.raises(ValueError, match="too small"):
        dmg.arm_workspace(arm, cell=1e-9, progress=False)  # the library's own limit
    with pytest.raises(ValueError, match="brute-force limit"):
        dmg.arm_workspace(dmg.load_arm(maps("arms", "vgt12.yaml")), method="brute", progress=False)


def test_forward_errors(arms):
    arm = arms["revolute22"][0]
    with pytest.raises(ValueError, match=r"shape \(n, 4\)"):
        arm.forward(np.zeros((3, 5), np.int64))
    with pytest.raises(ValueError, match="integer"):
        arm.forward(np.zeros((3, 4)))
    with pytest.raises(ValueError, match=r"states\[1, 2\].*\[0, 12\)"):
        arm.forward(np.array([[0, 0, 0, 0], [0, 0, 12, 0]]))
    assert arm.forward(np.zeros((0, 4), np.int32)).shape == (0, 3)


def test_ik_errors(arms):
    arm = arms["revolute22"][0]
    ik = dmg.IkSampler(arm, progress=False)
    nan = float("nan")
    for goal in [(nan, 0, 0), (0, float("inf"), 0), (0, 0, nan)]:
        with pytest.raises(ValueError, match="goal"):
            ik.sample(goal, 5)
        with pytest.raises(ValueError, match="goal"):
            ik.reachable(goal)
    for tol in [(-0.1, 0.1), (0.1, nan), (float("inf"), 0.1)]:
        with pytest.raises(ValueError, match="tolerance"):
            ik.sample((0.3, 0, 0), 5, tolerance=tol)
        with pytest.raises(ValueError, match="tolerance"):
            ik.reachable((0.3, 0, 0), tol)
    for n in [0, -1, 10**6 + 1, 10**30]:
        with pytest.raises(ValueError, match=r"n: expected a sample count in \[1, 1000000\]"):
            ik.sample((0.3, 0, 0), n)
    with pytest.raises(ValueError, match="samples"):
        ik.search((0.3, 0, 0), samples=-1)
    for top in [0, 10**30]:
        with pytest.raises(ValueError, match=r"top: expected a count in \[1, 100000\]"):
            ik.search((0.3, 0, 0), top=top)
    for seed in [-1, 2**64]:
        with pytest.raises(ValueError, match="seed"):
            ik.sample((0.3, 0, 0), 5, seed=seed)
    with pytest.raises(ValueError, match="max_samples"):
        dmg.IkSampler(arm, cell=1e-4, progress=False)  # the tail: 8005^2 x 12 samples
    with pytest.raises(ValueError, match="cell"):
        dmg.IkSampler(arm, cell=-1.0)
    with pytest.raises(TypeError, match="cache"):
        dmg.IkSampler(arm, cache=3)
    # θ is wrapped as `dmg ik --goal` does: θ and θ + 2πk are one goal
    a = ik.sample((0.3, 0.2, 0.4), 10, seed=4)[0]
    np.testing.assert_array_equal(a, ik.sample((0.3, 0.2, 0.4 + 4 * math.pi), 10, seed=4)[0])


# ---- the docs example ---------------------------------------------------------------------


def test_density_plot_example_writes_its_png(tmp_path):
    """python/examples/density_plot.py end to end (docs/python.md's example): it needs
    Matplotlib (scripts/install-deps.sh installs python3-matplotlib); without it this fails."""
    out = tmp_path / "density.png"
    env = dict(os.environ, MPLCONFIGDIR=str(tmp_path / "mpl"))
    script = os.path.join(EXAMPLES, "density_plot.py")
    run = subprocess.run([sys.executable, script, str(out), MAPS], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=240)
    assert run.returncode == 0, run.stderr
    assert "uniform states valid" in run.stdout and "revolute6: mass" in run.stdout
    import matplotlib.image

    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    img = matplotlib.image.imread(str(out))
    assert img.shape[0] >= 300 and img.shape[1] >= 600 and img.shape[2] in (3, 4)
    rgb = img[:, :, :3]
    assert rgb.std() > 0.05  # drawn, not blank
    # viridis' yellow, the densest bins at the base, is in the right half
    yellow = (rgb[:, :, 0] > 0.8) & (rgb[:, :, 1] > 0.8) & (rgb[:, :, 2] < 0.3)
    assert yellow[:, img.shape[1] // 2:].sum() > 100
