# The paper's six-link discretely actuated planar revolute manipulator:
# Kyatkin & Chirikjian, "Computation of Robot Configuration and Workspaces via the Fourier
# Transform on the Discrete-Motion Group", IJRR 18(6), 1999, §4.3 (Figs. 2, 9, 10):
# 60 stops per joint; lower half L = 0.2, 0.3, 0.3 (eq. 19), upper half 0.2, 0.3, 0.4; each
# half (60^3 = 216000 configurations) by brute force, the whole arm by convolution on a
# 256 x 256 x 60 grid. Schema: docs/formats.md (arm), include/dmg/io/arm_file.hpp.
name: revolute6
type: revolute
stops: 60
links: [0.2, 0.3, 0.3, 0.2, 0.3, 0.4]
split: [3, 3]
