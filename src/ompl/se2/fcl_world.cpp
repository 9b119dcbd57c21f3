// FCL collision checking of polygon worlds (see include/dmg/ompl/se2/fcl_world.hpp for the
// method and its guarantees).
#include "dmg/ompl/se2/fcl_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcl/fcl.h>

#include "geometry/detail/obstacle_index.hpp"
#include "ompl/se2/detail/fcl_mesh.hpp"

namespace dmg {
namespace {

using Model = detail::FclMesh;

// The side walls of the prisms over the polygons (no caps: see the header), z ∈ [−1, 1].
std::shared_ptr<Model> wallModel(const PolygonSet& set) {
  return detail::fclMesh(extrude(set, -1.0, 1.0, false));
}

}  // namespace

struct FclCollisionChecker::Impl {
  std::shared_ptr<Model> world, robot;
  PolygonSet robotShape;
  std::vector<Point2> robotAnchors;  // first vertex of each robot polygon
  std::vector<Point2> robotVertices;
  double radius = 0;
  detail::ObstacleIndex index;
};

FclCollisionChecker::FclCollisionChecker(const PolygonSet& obstacles, const PolygonSet& robot) {
  detail::requireFinite(obstacles, "FclCollisionChecker: non-finite obstacle coordinate");
  detail::requireFinite(robot, "FclCollisionChecker: non-finite robot coordinate");
  auto impl = std::make_shared<Impl>();
  impl->robot = wallModel(robot);
  if (!impl->robot) throw std::invalid_argument("FclCollisionChecker: the robot has no polygon");
  impl->world = wallModel(obstacles);
  impl->robotShape = robot;
  for (const Polygon& polygon : robot) {
    if (polygon.outer.size() < 3) continue;
    impl->robotAnchors.push_back(polygon.outer.front());
    for (const Point2& p : polygon.outer) {
      impl->robotVertices.push_back(p);
      impl->radius = std::max(impl->radius, std::hypot(p.x, p.y));
    }
  }
  impl->index.build(obstacles);
  impl_ = std::move(impl);
}

bool FclCollisionChecker::inCollision(double x, double y, double theta) const {
  const Impl& m = *impl_;
  if (!m.world) return false;
  const double c = std::cos(theta), s = std::sin(theta);
  auto place = [&](Point2 p) { return Point2{x + c * p.x - s * p.y, y + s * p.x + c * p.y}; };

  // 1. A robot piece inside an obstacle (cheap: one point per robot polygon).
  for (const Point2& p : m.robotAnchors)
    if (m.index.contains(place(p))) return true;

  // 2. Crossing boundaries.
  const fcl::Transform3d tf = detail::planarPose(x, y, theta);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(m.robot.get(), tf, m.world.get(), fcl::Transform3d::Identity(), request, result);
  if (result.isCollision()) return true;

  // 3. An obstacle piece inside the robot: only polygons whose box lies in the placed robot's
  // box can be, and their anchors lie in the cells that box covers. The outer rings bound
  // the robot, so their vertices give its box.
  Box2 rb{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Point2& v : m.robotVertices) {
    const Point2 p = place(v);
    rb.minX = std::min(rb.minX, p.x);
    rb.minY = std::min(rb.minY, p.y);
    rb.maxX = std::max(rb.maxX, p.x);
    rb.maxY = std::max(rb.maxY, p.y);
  }
  int x0, x1, y0, y1;
  m.index.cellRange(rb, x0, x1, y0, y1);
  return m.index.anyAnchorIn(x0, x1, y0, y1, rb, [&](Point2 q) {
    const double dx = q.x - x, dy = q.y - y;  // into the body frame: R(−θ)(p − t)
    return detail::setContains(m.robotShape, {c * dx + s * dy, -s * dx + c * dy});
  });
}

double FclCollisionChecker::clearance(double x, double y, double theta) const {
  const Impl& m = *impl_;
  if (!m.world) return std::numeric_limits<double>::infinity();
  if (inCollision(x, y, theta)) return 0.0;
  // Disjoint closed sets: their distance is the distance between their boundaries, which
  // the wall meshes are (at z = 0 the closest points of two vertical walls are level).
  const fcl::Transform3d tf = detail::planarPose(x, y, theta);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(m.robot.get(), tf, m.world.get(), fcl::Transform3d::Identity(), request, result);
  return std::max(0.0, result.min_distance);
}

double FclCollisionChecker::robotRadius() const { return impl_->radius; }
std::size_t FclCollisionChecker::worldTriangles() const {
  return impl_->world ? static_cast<std::size_t>(impl_->world->num_tris) : 0;
}
std::size_t FclCollisionChecker::robotTriangles() const {
  return static_cast<std::size_t>(impl_->robot->num_tris);
}

}  // namespace dmg
