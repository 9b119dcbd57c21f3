// MeshCollisionChecker, OMPL.app's mesh–mesh check, against Boost.Geometry's polygon
// intersection (dmg::intersects on the placed robot), and the meshes a problem gets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/omplapp_meshes.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/mesh_checker.hpp"

namespace {

using namespace dmg;

Polygon box(double x0, double y0, double x1, double y1) {
  Polygon p;
  p.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return p;
}

TEST(MeshChecker, OnlySurfacesMeet) {
  const PolygonSet obstacle = {box(4, 4, 8, 8)};
  const PolygonSet car = {box(-0.5, -0.25, 0.5, 0.25)};
  const MeshCollisionChecker prisms(extrude(obstacle, 0, 1, true), extrude(car, 0, 1, true));
  EXPECT_FALSE(prisms.inCollision(1, 1, 0.3));
  EXPECT_TRUE(prisms.inCollision(4, 6, 0.3));  // across the left wall
  // Wholly inside the obstacle: the caps share the planes z = 0 and z = 1, so they meet.
  EXPECT_TRUE(prisms.inCollision(6, 6, 0.3));
  // Without caps only walls are left, and a robot inside crosses none: OMPL.app's hole,
  // which this checker keeps (dmg's FclCollisionChecker adds containment tests for it).
  const MeshCollisionChecker walls(extrude(obstacle, 0, 1, false), extrude(car, 0, 1, false));
  EXPECT_TRUE(walls.inCollision(4, 6, 0.3));
  EXPECT_FALSE(walls.inCollision(6, 6, 0.3));
  EXPECT_EQ(walls.worldTriangles(), 8u);
  EXPECT_EQ(prisms.worldTriangles(), 8u + 4u);
}

TEST(MeshChecker, ExtrudedBundledProblemAgreesWithPolygonIntersection) {
  const Problem problem = loadProblem(std::string(DMG_SOURCE_DIR) + "/maps/worlds/bugtrap.cfg");
  const ProblemMeshes meshes = omplAppMeshes(problem);
  EXPECT_FALSE(meshes.worldFromCollada);
  EXPECT_FALSE(meshes.robotFromCollada);
  const MeshCollisionChecker checker(meshes.world, meshes.robot);
  std::mt19937_64 rng(7);
  const Box2& b = problem.bounds;
  std::uniform_real_distribution<double> x(b.minX, b.maxX), y(b.minY, b.maxY), t(-M_PI, M_PI);
  int collisions = 0, missed = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2 g{x(rng), y(rng), t(rng)};
    const bool reference = intersects(transformed(problem.robot.shape, g), problem.world.obstacles);
    const bool mesh = checker.inCollision(g.x, g.y, g.theta);
    EXPECT_FALSE(mesh && !reference)
        << "a collision the polygons do not have at " << g.x << ", " << g.y << ", " << g.theta;
    missed += reference && !mesh;
    collisions += reference;
  }
  EXPECT_GT(collisions, 100);  // the poses do reach the walls
  // The prisms' caps are coplanar, so here even containment is seen: nothing is missed.
  EXPECT_EQ(missed, 0);
}

}  // namespace
