# OMPL's demos/constraint/mazes/thick.ppm (BSD, LICENSE beside it) as a ROS map_server map.
# 450 x 450 pixels at 0.1 m/pixel: a 45 m x 45 m world with its lower-left corner at (0, 0).
image: thick.pgm
mode: trinary
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
