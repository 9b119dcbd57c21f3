segments:
  - {type: binary_vgt, modules: 2, l_min: 0.12, l_max: 0.2, s: 0.2}
  - {type: revolute, stops: 8, links: [0.2, 0.3]}
