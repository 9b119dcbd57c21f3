"""The dmg Python module in one run (docs/python.md): a map and a robot, their C-space grid,
a batched validity check, and an arm's workspace density drawn with Matplotlib.

    PYTHONPATH=build/python python3 python/examples/density_plot.py [out.png [maps folder]]

Writes out.png (default density.png): left, the grid's slice at theta = 0 with the checked
states; right, the density of the paper's revolute arm summed over theta (log scale) on its
reachable set.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import dmg

out = sys.argv[1] if len(sys.argv) > 1 else "density.png"
here = os.path.dirname(os.path.abspath(__file__))
maps = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "..", "maps")

# A map, a robot, their grid and a batched check.
world = dmg.load_world(os.path.join(maps, "worlds", "bugtrap.yaml"))
robot = dmg.load_robot(os.path.join(maps, "robots", "lshape.yaml"))
grid = dmg.build_grid(world, robot, cell=0.1, orientations=72)
checker = dmg.Checker(grid, world, robot)
x0, y0, x1, y1 = world.extent
states = np.random.default_rng(0).uniform([x0, y0, -np.pi], [x1, y1, np.pi], (2000, 3))
valid = checker.check(states)  # bool (n,)
print(f"{grid.spec}: {valid.mean():.1%} of {len(states)} uniform states valid")

# An arm's workspace density: (N, ny, nx), axis 0 the orientation.
arm = dmg.load_arm(os.path.join(maps, "arms", "revolute6.yaml"))
w = dmg.arm_workspace(arm)  # by convolution, on the CLI's default grid
print(f"{arm.name}: mass {w.mass:.4g} of {arm.configurations:.4g} configurations, "
      f"{w.reachable} reachable samples ({w.reach_mode})")
# Summed over theta (per m^2), drawn where the arm reaches (the convolution leaves noise of
# either sign elsewhere, about 1e-4 of the maximum).
planar = w.density.sum(axis=0) * (2 * np.pi / w.spec.orientations)
planar = np.where(w.reach.any(axis=0), np.clip(planar, 0, None), np.nan)

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 5))
s = grid.spec
free = grid.classes()[0] == 0  # theta = 0 slice, (ny, nx)
left.imshow(free, origin="lower", cmap="gray",
            extent=(s.origin[0] - s.cell / 2, s.origin[0] + (s.nx - 0.5) * s.cell,
                    s.origin[1] - s.cell / 2, s.origin[1] + (s.ny - 0.5) * s.cell))
left.scatter(states[valid, 0], states[valid, 1], s=2, c="tab:green", label="valid")
left.scatter(states[~valid, 0], states[~valid, 1], s=2, c="tab:red", label="invalid")
left.set_title(f"{robot.name} in {os.path.basename(world.source)}: free at theta = 0")
left.legend(loc="upper left")
img = right.imshow(np.log10(planar + 1.0), origin="lower", extent=w.extent, cmap="viridis")
right.set_title(f"{arm.name}: log10(1 + density summed over theta)")
right.set_xlabel("x (m)")
right.set_ylabel("y (m)")
fig.colorbar(img, ax=right, label="log10(1 + configurations per m^2)")
fig.tight_layout()
fig.savefig(out, dpi=80)
print(f"wrote {out}")
