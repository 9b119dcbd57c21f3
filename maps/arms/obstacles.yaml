# A workcell for the 12-module binary VGT (maps/arms/vgt12.yaml) with its base at the origin.
# In its start configuration (all modules in state 0) the arm runs down to the right; the
# goal frames of the tests lie above the base, and a block on the right stands in the way
# of the direct sweep, so the arm has to curl round it. Polygon world schema: world.hpp.
name: arm_obstacles
bounds: [-2.5, -2.5, 2.5, 2.5]
polygons:
  # the block on the right
  - outer: [[1.0, -0.6], [1.4, -0.6], [1.4, 0.4], [1.0, 0.4]]
  # a post at the upper left
  - outer: [[-0.6, 0.7], [-0.4, 0.7], [-0.4, 1.0], [-0.6, 1.0]]
