// A planning problem from a map and a robot (dmg/io/map_problem.hpp), as `dmg plan --map` and
// the Python module's plan() make it: name, source, poses, the volume's default and the bounds
// every argument is held to, each refusal naming the argument as its caller calls it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/io/map_problem.hpp"
#include "support/expect_invalid.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectInvalid;

struct Files {
  std::string map, robot;
};

Files files() {
  const std::string dir = test::scratchDir();
  return {test::writeFile(
              dir, "room.yaml",
              "bounds: [-10, -5, 10, 5]\npolygons:\n  - outer: [[1, 1], [2, 1], [2, 2], [1, 2]]\n"),
          test::writeFile(dir, "disc.yaml", "type: circle\nradius: 0.25\n")};
}

TEST(MapProblem, NamesSourcePosesAndTheMapsExtent) {
  const Files f = files();
  const Problem p =
      mapPlanningProblem(f.map, f.robot, Pose2{-5, 0, 4.0}, Pose2{5, 0, -1}, std::nullopt);
  EXPECT_EQ(p.name, "room+disc");
  EXPECT_EQ(p.source, f.map);
  EXPECT_EQ(p.start.theta, 4.0);  // as given, not wrapped (the planner wraps)
  EXPECT_EQ(p.goal.x, 5.0);
  EXPECT_EQ(p.bounds.minX, p.world.extent.minX);
  EXPECT_EQ(p.bounds.maxY, p.world.extent.maxY);
  EXPECT_EQ(p.bounds.minX, -10.0);  // the file's bounds, independently of how the reader got them
  EXPECT_EQ(p.bounds.maxY, 5.0);
  const Problem v = mapPlanningProblem(f.map, f.robot, Pose2{}, Pose2{}, Box2{-1, -2, 3, 4});
  EXPECT_EQ(v.bounds.minY, -2.0);
  EXPECT_EQ(v.bounds.maxX, 3.0);
  EXPECT_EQ(mapGridCacheStem(f.map, f.robot), f.map + ".disc");
}

TEST(MapProblem, EveryArgumentIsBoundedAndNamed) {
  const Files f = files();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(
      [&] {
        mapPlanningProblem(f.map, f.robot, Pose2{nan, 0, 0}, Pose2{}, std::nullopt);
      },
      {"--start", "1e9 m", "nan"});
  expectInvalid(
      [&] {
        mapPlanningProblem(f.map, f.robot, Pose2{}, Pose2{0, 2e9, 0}, std::nullopt);
      },
      {"--goal", "2e+09"});
  expectInvalid(
      [&] {
        mapPlanningProblem(f.map, f.robot, Pose2{}, Pose2{0, 0, 1e7}, std::nullopt);
      },
      {"--goal", "1e6 rad"});
  expectInvalid(
      [&] {
        mapPlanningProblem(f.map, f.robot, Pose2{}, Pose2{}, Box2{1, 0, 1, 2});
      },
      {"--volume", "min_x < max_x"});
  expectInvalid(
      [&] {
        mapPlanningProblem(f.map, f.robot, Pose2{}, Pose2{}, Box2{0, 0, 1, 2e9});
      },
      {"--volume", "1e9 m"});
  const MapProblemNames python{"start", "goal", "volume"};
  try {
    mapPlanningProblem(f.map, f.robot, Pose2{0, 0, 0}, Pose2{0, 0, -2e6}, std::nullopt, python);
    FAIL() << "a goal heading of -2e6 rad was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("goal: expected", 0), 0u) << e.what();
  }
  // A bad pose is refused before the map is read: a missing map does not hide it.
  expectInvalid(
      [&] {
        mapPlanningProblem("/no/such/map.yaml", f.robot, Pose2{nan, 0, 0}, Pose2{}, std::nullopt);
      },
      {"--start"});
}

}  // namespace
}  // namespace dmg
