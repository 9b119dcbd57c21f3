type: polygon
points: [[0, 0], [1, 0], [1, 1], [0.5, 0.4], [0, 1]]
