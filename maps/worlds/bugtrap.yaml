# A bug trap in the spirit of OMPL.app's BugTrap: an 8 m x 8 m enclosure of 0.5 m walls whose
# only opening is a 2.0 m x 3.0 m channel through the right wall, its lips reaching 2.5 m
# into the cavity. One non-convex polygon, traced once around.
name: bugtrap
bounds: [0.0, 0.0, 20.0, 20.0]
polygons:
  - outer: [[6.0, 6.0], [14.0, 6.0], [14.0, 9.0], [11.0, 9.0], [11.0, 8.5], [13.5, 8.5],
            [13.5, 6.5], [6.5, 6.5], [6.5, 13.5], [13.5, 13.5], [13.5, 11.5], [11.0, 11.5],
            [11.0, 11.0], [14.0, 11.0], [14.0, 14.0], [6.0, 14.0]]
  # a few loose obstacles outside
  - outer: [[16.0, 3.0], [18.0, 3.0], [18.0, 5.0], [16.0, 5.0]]
  - outer: [[2.0, 15.0], [4.5, 16.0], [3.0, 18.0]]
