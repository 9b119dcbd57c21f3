// OMPL.app's mesh–mesh collision check (see the header).
#include "dmg/ompl/se2/mesh_checker.hpp"

#include <stdexcept>

#include <fcl/fcl.h>

#include "io/detail/world_detail.hpp"
#include "ompl/se2/detail/fcl_mesh.hpp"

namespace dmg {

struct MeshCollisionChecker::Impl {
  std::shared_ptr<detail::FclMesh> world, robot;
};

MeshCollisionChecker::MeshCollisionChecker(const TriangleMesh& world, const TriangleMesh& robot) {
  auto impl = std::make_shared<Impl>();
  impl->robot = detail::fclMesh(robot);
  if (!impl->robot) throw std::invalid_argument("MeshCollisionChecker: the robot mesh has no triangle");
  impl->world = detail::fclMesh(world);
  impl_ = std::move(impl);
}

bool MeshCollisionChecker::inCollision(double x, double y, double theta) const {
  if (!impl_->world) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(impl_->robot.get(), detail::planarPose(x, y, theta), impl_->world.get(), fcl::Transform3d::Identity(),
               request, result);
  return result.isCollision();
}

std::size_t MeshCollisionChecker::worldTriangles() const {
  return impl_->world ? static_cast<std::size_t>(impl_->world->num_tris) : 0;
}
std::size_t MeshCollisionChecker::robotTriangles() const { return static_cast<std::size_t>(impl_->robot->num_tris); }

ProblemMeshes omplAppMeshes(const Problem& problem) {
  ProblemMeshes m;
  m.worldFromCollada = detail::extensionOf(problem.world.source) == "dae";
  m.robotFromCollada = detail::extensionOf(problem.robot.source) == "dae";
  m.world = m.worldFromCollada ? loadColladaTriangles(problem.world.source)
                               : extrude(problem.world.obstacles, 0.0, 1.0, true);
  if (m.robotFromCollada) {
    m.robot = loadColladaTriangles(problem.robot.source);
    double sx = 0, sy = 0;
    for (const auto& v : m.robot.vertices) sx += v[0], sy += v[1];
    const double n = static_cast<double>(m.robot.vertices.size());
    for (auto& v : m.robot.vertices) v[0] -= sx / n, v[1] -= sy / n;  // z stays: OMPL.app's 2-D shift
  } else {
    m.robot = extrude(problem.robot.shape, 0.0, 1.0, true);
  }
  return m;
}

}  // namespace dmg
