// Exact collision checks of a planar robot among planar obstacles with FCL: the reference that
// the grid's near-collision band falls back on (docs/conventions.md §4), and on its own the
// FCL-only baseline that OMPL.app users have.
//
// Geometry. Every polygon (all rings, holes included) is extruded to a prism z ∈ [−1, 1] and
// only its side walls become FCL triangles (two per edge, fcl::BVHModel<fcl::OBBRSSd>); the
// caps are not triangulated. Mesh–mesh collide sees only crossing walls, so a robot wholly
// inside an obstacle (the hole in OMPL.app's checks, docs/omplapp-files.md) or an obstacle
// wholly inside the robot would be missed. They are not, because two closed planar regions
// intersect iff their boundaries intersect or one contains a point of the other:
//   inCollision = walls collide (FCL)
//              || a vertex of some robot polygon lies in the obstacles (point-in-polygon on a
//                 uniform grid of obstacle edges: O(edges in one cell) per vertex)
//              || an obstacle polygon whose box lies in the placed robot's box has a vertex in
//                 the robot (same grid, indexed by each polygon's first vertex).
// One vertex per polygon suffices: when no walls cross, each connected piece of one set lies
// wholly inside or wholly outside the other.
//
// What "collision" means: the robot and the obstacles are closed sets, so touching counts as
// collision. Where it can tell, the check errs towards collision: the point tests count a
// point on an edge as inside, and FCL 0.7's triangle test reports exactly touching walls
// (collinear edges, a vertex on an edge, corner on corner) as colliding while a gap of 1e-12
// is free (tests/ompl/se2/test_fcl_world.cpp, NearTouching). That is not guaranteed for every
// exactly touching pose (floating-point rounding of the placed robot decides), so poses within
// about 1e-9 of touching may be answered either way; beyond that the answer is exact (compared with
// Boost.Geometry on 10⁵ random poses). The grid checker treats touching as band anyway.
//
// Thread safety: the FCL models and the index are built once and never modified; each call
// makes its own fcl::CollisionRequest/Result (and DistanceRequest/Result), so any number of
// threads may call inCollision() and clearance() on one checker concurrently. Copies share
// the geometry.
#pragma once

#include <memory>

#include "dmg/geometry/geometry.hpp"

namespace dmg {

class FclCollisionChecker {
 public:
  /// `obstacles` in world coordinates, `robot` in its body frame (reference point at the
  /// origin), both as in geometry.hpp (normalized sets). Throws std::invalid_argument for an
  /// empty robot or non-finite coordinates. An empty obstacle set is allowed (nothing collides).
  FclCollisionChecker(const PolygonSet& obstacles, const PolygonSet& robot);

  /// True when the robot placed at (x, y, theta) (rotate by theta about the origin, then
  /// translate) shares a point with the obstacles. See the header comment for touching.
  bool inCollision(double x, double y, double theta) const;
  bool inCollision(const Pose2& g) const { return inCollision(g.x, g.y, g.theta); }

  /// The Euclidean distance between the placed robot and the obstacles (0 when in collision),
  /// from fcl::distance on the wall meshes: exact up to floating point, but several times the
  /// cost of inCollision(). +infinity when there are no obstacles.
  double clearance(double x, double y, double theta) const;

  /// The robot's farthest vertex from its reference point (r_max).
  double robotRadius() const;
  /// Triangles in the world and robot wall meshes (for reports).
  std::size_t worldTriangles() const;
  std::size_t robotTriangles() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace dmg
