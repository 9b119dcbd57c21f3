# The paper's 12-module planar binary variable-geometry-truss manipulator:
# Kyatkin & Chirikjian, "Computation of Robot Configuration and Workspaces via the Fourier
# Transform on the Discrete-Motion Group", IJRR 18(6), 1999, §4.2 (Figs. 1, 5, 6):
# l_min = 0.12, l_max = 0.2, s = 0.2; 8^12 configurations, computed as the convolution of the
# brute-force density of a 6-module half (8^6 = 262144 configurations) with itself.
# Schema: docs/formats.md (arm), include/dmg/io/arm_file.hpp.
name: vgt12
type: binary_vgt
modules: 12
l_min: 0.12
l_max: 0.2
s: 0.2
split: [6, 6]
