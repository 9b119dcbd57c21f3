// The planners OMPL 2.0 adds (AORRTC, BLIT*; src/ompl/se2/detail/ompl_compat.hpp says why
// these two): built against OMPL >= 2.0, `--planner`, plannerNames() and the benchmark's
// planner entries offer them and each plans the bundled maze, under both checkers, to a path
// of valid states that the library's own motion check accepts (for BLIT* under the grid, see
// the test). Built against an older OMPL, each name is refused
// with a message listing the planners there are; nothing is skipped on either side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/config.h>
#include <ompl/util/Console.h>

#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/benchmark.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "support/world_files.hpp"

namespace {

// The names as `--planner` and a .cfg's [planner] keys take them, with OMPL's planner names.
struct NewPlanner {
  const char* name;
  const char* omplName;
};
constexpr NewPlanner kNewPlanners[] = {{"aorrtc", "AORRTC"}, {"blitstar", "BLITstar"}};

bool offered(const std::string& name) {
  const std::vector<std::string> names = dmg::plannerNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::shared_ptr<::ompl::base::SpaceInformation> scratchSpace() {
  auto space = std::make_shared<::ompl::base::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(dmg::Box2{0, 0, 1, 1}));
  return std::make_shared<::ompl::base::SpaceInformation>(space);
}

#if OMPL_VERSION_VALUE >= 2000000

TEST(NewPlanners, OfferedWithOmpl2) {
  const auto si = scratchSpace();
  for (const NewPlanner& p : kNewPlanners) {
    EXPECT_TRUE(offered(p.name)) << p.name;
    const auto planner = dmg::makePlanner(p.name, si);
    ASSERT_NE(planner, nullptr) << p.name;
    EXPECT_EQ(planner->getName(), p.omplName);  // OMPL's class, not a fallback
    // Cleared and destroyed before setup() (SimpleSetup::clear(), checkPlannerEntries): OMPL
    // 2.0.2's own AORRTC and BLIT* crash here (the SetupSafe classes of the compat header).
    planner->clear();
    dmg::PlannerEntry entry;
    entry.type = p.name;
    EXPECT_NO_THROW(dmg::checkPlannerEntries({entry}, "--planners")) << p.name;  // dmg bench
  }
  // Only the names offered: the older ones are all still there, no name twice.
  std::vector<std::string> names = dmg::plannerNames();
  EXPECT_EQ(names.size(), 15u + std::size(kNewPlanners));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

// OMPL's normal maze (maps/ompl-mazes/normal.cfg) with the car, in SE(2): each new planner,
// under the FCL-only checker and under the grid checker on a coarse grid (the grid's cell does
// not change which paths are free: the band goes to FCL). Each run ends at its first exact
// solution (AORRTC would improve its path until any deadline, and the time a first solution
// takes depends on the machine's load: a 6 s deadline failed beside the whole suite), with a
// deadline far beyond that (2 minutes).
TEST(NewPlanners, EachPlansTheBundledMaze) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const dmg::Problem problem = dmg::loadProblem(DMG_SOURCE_DIR "/maps/ompl-mazes/normal.cfg");
  const double straight =
      std::hypot(problem.goal.x - problem.start.x, problem.goal.y - problem.start.y);
  const std::string dir = dmg::test::scratchDir();
  for (const dmg::CheckerKind checker : {dmg::CheckerKind::Fcl, dmg::CheckerKind::Grid}) {
    dmg::PlanningOptions options;
    options.checker = checker;
    options.grid.cell = 0.25;
    options.grid.orientations = 16;
    options.grid.progress = false;
    options.gridCache = dir + "/maze.dmgc";
    dmg::PlanningContext context = dmg::makePlanningContext(problem, options);
    // BLIT* stops at a solution that satisfies the objective, AORRTC only on the condition below.
    auto objective = std::make_shared<::ompl::base::PathLengthOptimizationObjective>(
        context.setup->getSpaceInformation());
    objective->setCostThreshold(objective->infiniteCost());
    context.setup->setOptimizationObjective(objective);
    for (const NewPlanner& p : kNewPlanners) {
      const std::string what = std::string(p.name) + ", " + dmg::toString(checker);
      ::ompl::geometric::SimpleSetup& setup = *context.setup;
      setup.clear();
      setup.setPlanner(dmg::makePlanner(p.name, setup.getSpaceInformation()));
      context.resetCounts();
      const auto status = setup.solve(::ompl::base::plannerOrTerminationCondition(
          ::ompl::base::timedPlannerTerminationCondition(120.0),
          ::ompl::base::exactSolnPlannerTerminationCondition(setup.getProblemDefinition())));
      ASSERT_EQ(status, ::ompl::base::PlannerStatus::EXACT_SOLUTION) << what;
      dmg::PlanOutcome out;
      ::ompl::geometric::PathGeometric path = setup.getSolutionPath();
      out.length = path.length();
      out.pathValid = path.check();
      for (const ::ompl::base::State* state : path.getStates()) {
        const auto* se2 = state->as<::ompl::base::SE2StateSpace::StateType>();
        out.path.push_back(dmg::Pose2{se2->getX(), se2->getY(), se2->getYaw()});
      }
      out.gridAnswers = context.gridAnswers();
      out.exactAnswers = context.exactAnswers();
      EXPECT_EQ(context.setup->getPlanner()->getName(), p.omplName) << what;
      // Rechecked with the context's motion validator. AORRTC plans through it, so its path
      // passes under either checker. BLIT* checks its edges itself, by the states the
      // validator would sample: under FCL-only that is the validator's own check (the same
      // states, one cell of motion apart), so its path passes too; under the grid the
      // validator is the swept check, which proves what BLIT*'s samples only suggest, and may
      // refuse an edge that cuts a corner between samples (1 raw path in 10 in `dmg bench`,
      // docs/results.md#ompl-versions). What holds there is that every state of it is valid.
      const bool sampledEdges =
          std::string(p.name) == "blitstar" && checker == dmg::CheckerKind::Grid;
      if (!sampledEdges) EXPECT_TRUE(out.pathValid) << what;
      const auto& si = context.setup->getSpaceInformation();
      for (const ::ompl::base::State* s : context.setup->getSolutionPath().getStates())
        EXPECT_TRUE(si->isValid(s)) << what;
      if (sampledEdges)
        std::printf("%s: the swept check %s the path\n", what.c_str(),
                    out.pathValid ? "accepts" : "refuses");
      ASSERT_GE(out.path.size(), 2u) << what;
      EXPECT_DOUBLE_EQ(out.path.front().x, problem.start.x) << what;
      EXPECT_DOUBLE_EQ(out.path.front().y, problem.start.y) << what;
      EXPECT_DOUBLE_EQ(out.path.back().x, problem.goal.x) << what;
      EXPECT_DOUBLE_EQ(out.path.back().y, problem.goal.y) << what;
      // The walls lie across the straight line: a path through the maze is longer.
      EXPECT_GT(out.length, straight) << what;
      EXPECT_GT(out.gridAnswers + out.exactAnswers, 0u) << what;  // it asked our checker
    }
  }
}

#else  // OMPL < 2.0: the names are refused, naming the planners this build has

TEST(NewPlanners, RefusedBeforeOmpl2WithTheKnownPlanners) {
  const auto si = scratchSpace();
  const std::vector<std::string> names = dmg::plannerNames();
  EXPECT_EQ(names.size(), 15u);
  for (const NewPlanner& p : kNewPlanners) {
    EXPECT_FALSE(offered(p.name)) << p.name;
    std::string message;
    try {
      dmg::makePlanner(p.name, si);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    ASSERT_FALSE(message.empty()) << p.name << " was not refused";
    EXPECT_NE(message.find(std::string("planner '") + p.name + "': expected one of "),
              std::string::npos)
        << message;
    for (const std::string& n : names)
      EXPECT_NE(message.find(n), std::string::npos) << n << ": " << message;
    // dmg bench's check of its entries refuses it the same way, naming where it came from.
    dmg::PlannerEntry entry;
    entry.type = p.name;
    std::string bench;
    try {
      dmg::checkPlannerEntries({entry}, "--planners");
    } catch (const std::invalid_argument& e) {
      bench = e.what();
    }
    EXPECT_NE(bench.find("--planners"), std::string::npos) << bench;
    EXPECT_NE(bench.find("expected one of rrtconnect"), std::string::npos) << bench;
  }
}

#endif

}  // namespace
