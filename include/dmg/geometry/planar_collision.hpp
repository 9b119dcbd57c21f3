// The exact 2-D collision check and clearance of a planar robot among planar obstacles, on the
// geometry near the query: what answers the grid's near-collision band by default
// (dmg/ompl/se2/grid_validity_checker.hpp) and gives the motion check its clearances
// (dmg/ompl/se2/motion_validation.hpp). FCL (fcl_world.hpp) is the reference it is held to.
//
// Geometry. The obstacles' edges are indexed once, at construction, in a uniform grid
// (src/geometry/detail/obstacle_index.hpp): per cell, copies of the edges that meet it, a
// reference point with a precomputed inside/outside status, and the anchors (first vertices)
// of the obstacle polygons. A raster map's obstacles are the union of its occupied pixels
// (world.hpp), so its edges are the pixel squares' outer edges; polygon worlds and COLLADA
// meshes give their polygons' edges. A query places the robot's vertices (rotate by θ, then
// translate) and decides, for the two closed regions:
//   inCollision ⇔ a robot edge meets an obstacle edge (segment–segment, touching and collinear
//                 overlap included; only the obstacle edges listed in the cells of the robot
//                 edge's box are tried, which holds every edge that can meet it)
//              ∨ the first vertex of a robot polygon lies in the obstacles (parity of the
//                crossings from the cell's reference point)
//              ∨ the first vertex of an obstacle polygon whose box lies in the placed robot's
//                box lies in the robot (even–odd in the body frame).
// That is exact for closed sets: two closed planar regions meet iff their boundaries meet or
// one holds a point of the other, and when the boundaries do not meet each connected piece of
// one lies wholly inside or wholly outside the other, so one vertex per piece decides. The
// answer never depends on a grid's cell or orientation count: the index only prunes edges.
//
// Touching is collision. Orientation signs are computed in doubles on the placed vertices, so,
// as for FCL (fcl_world.hpp), a pose within about 1e-9 m of touching may be answered either
// way (the placement itself rounds); beyond that the answer is exact. It is held against FCL
// and against an independent truth on the bundled problems (tests/geometry/
// test_planar_collision.cpp, tests/ompl/se2/test_soundness_raw.cpp).
//
// Clearance. For disjoint closed sets the distance is the least distance between their
// boundary edges. clearance(x, y, θ, reach) searches the cells within `reach` of each robot
// edge's box: an edge listed in none of them has no point within `reach` of the robot, so the
// result is exact when it is at most `reach`, and otherwise `reach` itself, a lower bound.
// With reach = +∞ the search widens (×4) until it is exact or has covered every cell.
//
// Thread safety: built once, then only read; scratch space is per thread. Any number of
// threads may call the const members of one checker. Copies share the geometry.
#pragma once

#include <limits>
#include <memory>

#include "dmg/geometry/geometry.hpp"

namespace dmg {

class PlanarCollisionChecker {
 public:
  /// `obstacles` in world coordinates, `robot` in its body frame, both normalized sets
  /// (geometry.hpp). Throws std::invalid_argument for a robot without a polygon or
  /// non-finite coordinates; an empty obstacle set is allowed (nothing collides).
  PlanarCollisionChecker(const PolygonSet& obstacles, const PolygonSet& robot);

  /// True when the robot placed at (x, y, θ) shares a point with the obstacles.
  bool inCollision(double x, double y, double theta) const;

  /// The Euclidean distance between the placed robot and the obstacles, 0 in collision:
  /// exact when it is at most `reach`, else `reach` (see the header comment). +∞ without
  /// obstacles.
  double clearance(double x, double y, double theta,
                   double reach = std::numeric_limits<double>::infinity()) const;

  /// The robot's farthest vertex from its reference point (r_max).
  double robotRadius() const;
  /// The index's cell side (for reports and tests).
  double indexCell() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace dmg
