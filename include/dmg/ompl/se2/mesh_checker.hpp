// OMPL.app's own collision check of a planar rigid body, kept as a baseline to compare with
// (bench/bench_validity.cpp; the meshes from dmg/io/omplapp_meshes.hpp): FCL mesh–mesh collision of
// the robot's and the world's triangle meshes, nothing else.
//
// What OMPL.app does (omplapp's FCLMethodWrapper and RigidBodyGeometry): both meshes become
// fcl::BVHModel<fcl::OBBRSSd>, built once; the robot's triangles are shifted by its vertex
// mean — in X and Y only for 2-D problems, OMPL.app zeroes the shift's z; the robot is placed
// by a rotation about z by theta and the translation (x, y, 0); fcl::collide with a default
// request decides. Only surfaces meet in that test, so a robot whose surface crosses none of
// the world's (a robot wholly inside a closed obstacle mesh, say) is free: this checker keeps
// that behaviour on purpose. dmg's exact check is FclCollisionChecker (fcl_world.hpp).
//
// Thread safety: the models are built once and only read; each call has its own request and
// result. Copies share the models.
#pragma once

#include <cstddef>
#include <memory>

#include "dmg/geometry/geometry.hpp"

namespace dmg {

class MeshCollisionChecker {
 public:
  /// `world` in world coordinates, `robot` in the frame the poses place (already shifted).
  /// An empty world collides with nothing; throws std::invalid_argument for a robot without
  /// triangles.
  MeshCollisionChecker(const TriangleMesh& world, const TriangleMesh& robot);

  /// True when fcl::collide reports a contact for the robot placed at (x, y, theta).
  bool inCollision(double x, double y, double theta) const;

  std::size_t worldTriangles() const;
  std::size_t robotTriangles() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace dmg
