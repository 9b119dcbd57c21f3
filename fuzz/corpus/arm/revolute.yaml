type: revolute
stops: 12
links: [0.5, 0.0, 0.25]
