# An 18 x 18 maze with walls one or two pixels (0.1-0.2 m) thick: 450 x 450 pixels at
# 0.1 m/pixel, a 45 m x 45 m world with its lower-left corner at (0, 0).
# Written by scripts/make-bench-maps.py.
image: thin-maze.pgm
mode: trinary
resolution: 0.1
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
