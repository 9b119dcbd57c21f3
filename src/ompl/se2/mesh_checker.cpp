// OMPL.app's mesh–mesh collision check (see the header).
#include "dmg/ompl/se2/mesh_checker.hpp"

#include <stdexcept>

#include <fcl/fcl.h>

#include "ompl/se2/detail/fcl_mesh.hpp"

namespace dmg {

struct MeshCollisionChecker::Impl {
  std::shared_ptr<detail::FclMesh> world, robot;
};

MeshCollisionChecker::MeshCollisionChecker(const TriangleMesh& world, const TriangleMesh& robot) {
  auto impl = std::make_shared<Impl>();
  impl->robot = detail::fclMesh(robot);
  if (!impl->robot)
    throw std::invalid_argument("MeshCollisionChecker: the robot mesh has no triangle");
  impl->world = detail::fclMesh(world);
  impl_ = std::move(impl);
}

bool MeshCollisionChecker::inCollision(double x, double y, double theta) const {
  if (!impl_->world) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(impl_->robot.get(), detail::planarPose(x, y, theta), impl_->world.get(),
               fcl::Transform3d::Identity(), request, result);
  return result.isCollision();
}

std::size_t MeshCollisionChecker::worldTriangles() const {
  return impl_->world ? static_cast<std::size_t>(impl_->world->num_tris) : 0;
}
std::size_t MeshCollisionChecker::robotTriangles() const {
  return static_cast<std::size_t>(impl_->robot->num_tris);
}

}  // namespace dmg
