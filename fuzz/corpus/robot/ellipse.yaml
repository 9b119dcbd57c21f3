type: ellipse
a: 0.6
b: 0.2
name: ellipse
