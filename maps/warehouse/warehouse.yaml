# A 40 m x 25 m warehouse as map_saver writes it (254 free, 0 occupied, 205 unknown):
# 800 x 500 pixels at 0.05 m/pixel, lower-left corner at (0, 0). Nine rack rows with
# 1.2 m aisles, a 2.5 m cross-aisle, random pallets and speckle, and an unknown patch
# against the right wall (occ = 1 - 205/255 = 0.19608: between the thresholds).
# Written by scripts/make-bench-maps.py.
image: warehouse.pgm
mode: trinary
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
