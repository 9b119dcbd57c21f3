name: tri
type: polygon
points: [[0.5, 0], [-0.25, 0.3], [-0.25, -0.3]]
