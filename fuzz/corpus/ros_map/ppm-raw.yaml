image: map.ppm
mode: raw
resolution: 2
origin: [10, -10, 0]
negate: false
occupied_thresh: 0.5
free_thresh: 0.5
