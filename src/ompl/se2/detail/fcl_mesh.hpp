// A TriangleMesh (geometry.hpp) as an FCL bounding-volume hierarchy: the one conversion the
// FCL checks (fcl_world.cpp) and OMPL.app's mesh check (mesh_checker.cpp) share.
#pragma once

#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "dmg/geometry/geometry.hpp"

namespace dmg::detail {

using FclMesh = fcl::BVHModel<fcl::OBBRSSd>;

/// Built once (endModel); null for a mesh without triangles, which FCL cannot model.
inline std::shared_ptr<FclMesh> fclMesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return nullptr;
  std::vector<fcl::Vector3d> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) vertices.emplace_back(v[0], v[1], v[2]);
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  auto model = std::make_shared<FclMesh>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

/// The robot's placement for a planar pose: rotation about z by theta, then (x, y, 0).
inline fcl::Transform3d planarPose(double x, double y, double theta) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(x, y, 0.0);
  tf.linear() = fcl::AngleAxisd(theta, fcl::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

}  // namespace dmg::detail
