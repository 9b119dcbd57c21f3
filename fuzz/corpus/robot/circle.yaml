type: circle
radius: 0.3
