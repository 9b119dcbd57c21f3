# A non-convex L within a 1.0 m x 0.6 m box: a 1.0 x 0.25 bar along body x and a
# 0.25 x 0.6 bar up its left end. Reference point at the box's centre.
name: lshape
type: polygon
points: [[-0.5, -0.3], [0.5, -0.3], [0.5, -0.05], [-0.25, -0.05], [-0.25, 0.3], [-0.5, 0.3]]
