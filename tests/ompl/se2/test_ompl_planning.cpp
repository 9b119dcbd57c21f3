// End to end: OMPL's SimpleSetup plans with RRTConnect through a polygon world using the
// FCL-only validity checker and cell-size motion validation, for SE(2) and Dubins; and
// solvePlan refuses a problem whose start or goal is invalid, naming which, before planning.
#include <gtest/gtest.h>

#include <atomic>

#include <cstdio>
#include <memory>
#include <string>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/fcl_validity_checker.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "support/random_polygons.hpp"
#include "support/world_files.hpp"

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kCell = 0.1;  // the motion-check resolution

// A 20 × 20 room split by a wall at x ∈ [9, 11] with a 3 m gap at y ∈ [14, 17], and a block.
dmg::PolygonSet wallWorld() {
  dmg::PolygonSet world = dmg::test::boxSet(9, 0, 11, 14);
  world.push_back(dmg::test::boxSet(9, 17, 11, 20).front());
  world.push_back(dmg::test::boxSet(3, 8, 6, 11).front());
  return dmg::normalize(world);
}

void plan(const std::shared_ptr<ob::SE2StateSpace>& space, const char* name) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(20.0);
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  const dmg::PolygonSet robot = dmg::test::lRobot();
  const dmg::FclCollisionChecker collision(wallWorld(), robot);
  auto checker = std::make_shared<dmg::FclValidityChecker>(setup.getSpaceInformation(), collision);
  setup.setStateValidityChecker(checker);
  dmg::useCellMotionValidation(*setup.getSpaceInformation(), kCell, collision.robotRadius());
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(3, 3);
  start->setYaw(0);
  goal->setXY(17, 3);
  goal->setYaw(0);
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const ob::PlannerStatus status = setup.solve(20.0);
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << name;
  setup.simplifySolution();
  og::PathGeometric path = setup.getSolutionPath();
  EXPECT_TRUE(path.check()) << name;  // every state and every motion, via our validators
  // Densely along the path, with the geometry directly (no counter, no bounds shortcut). A
  // discrete motion check cannot promise the full robot is free between checked states — a
  // corner may graze an obstacle by less than the resolution — but it does promise that the
  // robot eroded by the resolution is: no robot point moves more than one cell between checks,
  // so every point of the eroded robot at an intermediate state lies in the robot at a
  // checked, collision-free state.
  path.interpolate(2000);
  const dmg::FclCollisionChecker core(wallWorld(), dmg::erode(robot, kCell));
  int colliding = 0, grazing = 0;
  for (const ob::State* state : path.getStates()) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    colliding += core.inCollision(s->getX(), s->getY(), s->getYaw());
    grazing += collision.inCollision(s->getX(), s->getY(), s->getYaw());
  }
  EXPECT_EQ(colliding, 0) << name;
  std::printf("%s: %d of %zu dense states graze an obstacle by less than a cell\n", name, grazing,
              path.getStateCount());
  // The path goes through the gap: it has a state beyond the wall in y ∈ (14, 17) region.
  bool throughGap = false;
  for (const ob::State* state : path.getStates()) {
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    throughGap |= s->getX() > 9.5 && s->getX() < 10.5 && s->getY() > 14 && s->getY() < 17;
  }
  EXPECT_TRUE(throughGap) << name;
  EXPECT_GT(checker->checkCount(), 100u);
  std::printf("%s: solved, path length %.2f, %llu validity checks\n", name, path.length(),
              static_cast<unsigned long long>(checker->checkCount()));
}

TEST(OmplPlanning, RRTConnectInSE2) { plan(std::make_shared<ob::SE2StateSpace>(), "SE2"); }

TEST(OmplPlanning, RRTConnectWithDubins) {
  plan(std::make_shared<dmg::DubinsStateSpace>(1.0), "Dubins");
}

TEST(OmplPlanning, RRTConnectWithReedsShepp) {
  plan(std::make_shared<dmg::ReedsSheppStateSpace>(1.0), "Reeds-Shepp");
}

// ---- start and goal checked before planning ---------------------------------------------------

/// A 10 × 10 room with a block at [4, 6]², a disc robot of radius 0.25 and this start and goal.
std::string blockProblem(const std::string& dir, const std::string& start,
                         const std::string& goal) {
  dmg::test::writeFile(
      dir, "w.yaml",
      "bounds: [0, 0, 10, 10]\npolygons:\n  - outer: [[4, 4], [6, 4], [6, 6], [4, 6]]\n");
  dmg::test::writeFile(dir, "r.yaml", "type: circle\nradius: 0.25\n");
  return dmg::test::writeFile(dir, "block.cfg",
                              "[problem]\nrobot = r.yaml\nworld = w.yaml\n" + start + goal +
                                  "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 10\n"
                                  "volume.max.y = 10\n");
}

TEST(OmplPlanning, InvalidStartOrGoalIsNamedBeforePlanning) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string dir = dmg::test::scratchDir();
  const std::string freeStart = "start.x = 1\nstart.y = 1\n", freeGoal = "goal.x = 9\ngoal.y = 9\n";
  // Start inside the block (the robot wholly inside: only a containment test sees it), a goal
  // whose disc overlaps the block's corner by 0.05, both, and a start outside the volume.
  const std::string inside = "start.x = 5\nstart.y = 5\nstart.theta = 0.3\n";
  const std::string grazing = "goal.x = 6.2\ngoal.y = 5\n";
  struct Case {
    std::string start, goal;
    std::vector<std::string> named;
    const char* notNamed;
  };
  const std::vector<Case> cases = {
      {inside, freeGoal, {"the start (x, y, theta) = (5, 5, 0.3) collides"}, "the goal"},
      {freeStart, grazing, {"the goal (x, y, theta) = (6.2, 5, 0) collides"}, "the start"},
      {inside,
       grazing,
       {"the start (x, y, theta) = (5, 5, 0.3)", "the goal (x, y, theta) = (6.2, 5, 0)"},
       nullptr},
      {"start.x = -1\nstart.y = 5\n",
       freeGoal,
       {"the start (x, y, theta) = (-1, 5, 0) lies outside the volume",
        "inside the volume x in [0, 10], y in [0, 10]"},
       "the goal"},
  };
  for (const dmg::CheckerKind checker : {dmg::CheckerKind::Fcl, dmg::CheckerKind::Grid}) {
    dmg::PlanningOptions options;
    options.checker = checker;
    options.grid.cell = 0.25;  // coarse: the verdict is the exact checker's, not the grid's
    options.grid.orientations = 8;
    for (const Case& c : cases) {
      const std::string cfg = blockProblem(dir, c.start, c.goal);
      options.gridCache = dir + "/block.dmgc";
      dmg::PlanningContext context = dmg::makePlanningContext(dmg::loadProblem(cfg), options);
      std::vector<std::string> parts = c.named;
      parts.push_back(cfg + ":");
      dmg::test::expectErrorNaming([&] { dmg::solvePlan(context, "rrtconnect", 5.0); }, parts);
      std::string message;
      try {
        dmg::checkStartAndGoal(context);
      } catch (const std::runtime_error& e) {
        message = e.what();
      }
      EXPECT_FALSE(message.empty());
      if (c.notNamed) {  // the valid one of the two is not blamed
        EXPECT_EQ(message.find(c.notNamed), std::string::npos) << message;
      }
      // Refused before the planner ran: no state was checked.
      EXPECT_EQ(context.gridAnswers() + context.exactAnswers(), 0u) << dmg::toString(checker);
    }
    // Valid start and goal: planning goes ahead.
    dmg::PlanningContext ok =
        dmg::makePlanningContext(dmg::loadProblem(blockProblem(dir, freeStart, freeGoal)), options);
    EXPECT_NO_THROW(dmg::checkStartAndGoal(ok));
    EXPECT_TRUE(dmg::solvePlan(ok, "rrtconnect", 5.0).solved) << dmg::toString(checker);
  }
}

}  // namespace

// ---- a stop condition ends planning before its time limit -------------------------------------

// The goal sits in a walled room no motion reaches, so only the time limit or `stop` ends the
// solve. These are statements about what ended it, not about speed: a solve that returns
// before its 30 s limit was ended by the stop (OMPL's timed condition never fires early), and
// without a stop (the CLI's call) the solve runs to its limit.
TEST(OmplPlanning, AStopConditionEndsAnUnsolvablePlanEarly) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const std::string dir = dmg::test::scratchDir();
  dmg::test::writeFile(dir, "w.yaml",
                       "bounds: [0, 0, 10, 10]\npolygons:\n"
                       "  - outer: [[6, 6], [9.5, 6], [9.5, 9.5], [6, 9.5]]\n"
                       "    holes: [[[7, 7], [8.5, 7], [8.5, 8.5], [7, 8.5]]]\n");
  dmg::test::writeFile(dir, "r.yaml", "type: circle\nradius: 0.25\n");
  const std::string cfg = dmg::test::writeFile(
      dir, "room.cfg",
      "[problem]\nrobot = r.yaml\nworld = w.yaml\nstart.x = 1\nstart.y = 1\ngoal.x = 7.75\n"
      "goal.y = 7.75\nvolume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 10\n"
      "volume.max.y = 10\n");
  dmg::PlanningOptions options;
  options.grid.cell = 0.25;
  options.grid.orientations = 8;
  options.gridCache = dir + "/room.dmgc";
  dmg::PlanningContext context = dmg::makePlanningContext(dmg::loadProblem(cfg), options);
  std::atomic<int> asked{0};
  const dmg::PlanOutcome stopped = dmg::solvePlan(context, "rrtconnect", 30.0, true, [&] {
    return ++asked > 3;  // lets the planner start, then stops it
  });
  EXPECT_FALSE(stopped.solved);
  EXPECT_GT(asked.load(), 3);
  EXPECT_LT(stopped.solveSeconds, 30.0);
  const dmg::PlanOutcome unstopped = dmg::solvePlan(context, "rrtconnect", 1.0);
  EXPECT_FALSE(unstopped.solved);
  EXPECT_GE(unstopped.solveSeconds, 1.0);
}
