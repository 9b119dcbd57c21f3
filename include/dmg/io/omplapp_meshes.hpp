// The triangle meshes OMPL.app's own collision check collides for a problem, the input of
// MeshCollisionChecker (dmg/ompl/se2/mesh_checker.hpp), the baseline dmg is compared with.
#pragma once

#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/problem.hpp"

namespace dmg {

/// The meshes OMPL.app collides for `problem`, the robot's shifted as OMPL.app shifts it:
///  * a COLLADA world or robot: its triangles (loadColladaTriangles); the robot shifted by
///    the mean of its vertices' X and Y, which is also Robot::shape's reference point;
///  * any other world or robot (ROS maps, polygon worlds, robot YAML): its polygons extruded
///    to prisms z ∈ [0, 1] with caps (extrude), as OMPL.app's planar meshes are made. A YAML
///    robot keeps its own body frame: its file says where its reference point is, and
///    moving it to the vertex mean would make it another robot than the one planned for.
struct ProblemMeshes {
  TriangleMesh world, robot;
  bool worldFromCollada = false, robotFromCollada = false;  ///< triangles read, not extruded
};
ProblemMeshes omplAppMeshes(const Problem& problem);

}  // namespace dmg
