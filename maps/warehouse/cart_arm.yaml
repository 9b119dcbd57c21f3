# A 0.9 m x 0.6 m cart with a 0.35 m x 0.08 m arm stub sticking out of its front, off the
# centre line: non-convex. Reference point at the base's centre, heading along body x;
# the stub's tip is 0.82 m from it. Written by scripts/make-bench-maps.py.
name: cart_arm
type: polygon
points: [[-0.45, -0.3], [0.45, -0.3], [0.45, 0.1], [0.8, 0.1], [0.8, 0.18], [0.45, 0.18], [0.45, 0.3], [-0.45, 0.3]]
