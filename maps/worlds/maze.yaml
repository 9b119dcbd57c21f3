# A 20 m x 20 m maze of 0.4 m walls in the spirit of OMPL.app's Maze: a serpentine of five
# 3.4 m-wide rows joined by 3.4 m gaps at alternate ends, with stubs that narrow three rows
# to 1.6 m passages (three widths of the 0.5 m car). Overlapping walls are fine: the
# world is the union of the polygons.
name: maze
bounds: [0.0, 0.0, 20.0, 20.0]
polygons:
  # outer walls
  - outer: [[0.0, 0.0], [20.0, 0.0], [20.0, 0.4], [0.0, 0.4]]
  - outer: [[0.0, 19.6], [20.0, 19.6], [20.0, 20.0], [0.0, 20.0]]
  - outer: [[0.0, 0.0], [0.4, 0.0], [0.4, 20.0], [0.0, 20.0]]
  - outer: [[19.6, 0.0], [20.0, 0.0], [20.0, 20.0], [19.6, 20.0]]
  # rows: walls at y = 4, 8, 12, 16 leaving a gap at alternate ends
  - outer: [[0.0, 3.8], [16.0, 3.8], [16.0, 4.2], [0.0, 4.2]]
  - outer: [[4.0, 7.8], [20.0, 7.8], [20.0, 8.2], [4.0, 8.2]]
  - outer: [[0.0, 11.8], [16.0, 11.8], [16.0, 12.2], [0.0, 12.2]]
  - outer: [[4.0, 15.8], [20.0, 15.8], [20.0, 16.2], [4.0, 16.2]]
  # stubs
  - outer: [[9.8, 4.2], [10.2, 4.2], [10.2, 6.2], [9.8, 6.2]]
  - outer: [[7.8, 8.2], [8.2, 8.2], [8.2, 10.2], [7.8, 10.2]]
  - outer: [[11.8, 9.8], [12.2, 9.8], [12.2, 11.8], [11.8, 11.8]]
  - outer: [[9.8, 13.8], [10.2, 13.8], [10.2, 15.8], [9.8, 15.8]]
  # a pillar with a courtyard (a polygon with a hole) in the first row
  # (1.2 m passages above and below it)
  - outer: [[5.0, 1.6], [7.5, 1.6], [7.5, 2.6], [5.0, 2.6]]
    holes: [[[5.5, 1.9], [5.5, 2.3], [7.0, 2.3], [7.0, 1.9]]]
