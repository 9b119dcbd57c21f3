name: vgt4
type: binary_vgt
modules: 4
l_min: 0.12
l_max: 0.2
s: 0.2
split: [2, 2]
