// The main demo: plan a bundled problem with OMPL, validity from the precomputed overlap grid
// (Kyatkin & Chirikjian 1999) and an exact 2-D check in its near-collision band; motions swept.
//
//   dmg_plan_demo [--problem maps/ompl-mazes/normal.cfg] [--planner rrtconnect] [--runtime 10]
//                 [--dubins | --reedsshepp] [--map MAP --robot ROBOT] [--out demo-out]
//
// Loads the problem, loads its cached grid or builds it (progress bar on a TTY), plans,
// simplifies, prints the path and where the validity answers came from, and writes
// <out>/plan.png: the map, the path, the robot along it.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include <ompl/util/Console.h>

#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/planning.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Plan a problem with OMPL and the grid-first validity checker"};
  std::string problemPath = std::string(DMG_SOURCE_DIR) + "/maps/ompl-mazes/normal.cfg";
  std::string planner = "rrtconnect", map, robot, out = "demo-out";
  double runtime = 10, cell = 0;
  int orientations = dmg::planningGridOptions().orientations;
  bool dubins = false, reedsShepp = false, fclOnly = false;
  app.add_option("--problem", problemPath, "problem .cfg")->capture_default_str();
  app.add_option("--planner", planner, "OMPL planner (rrtconnect, prm, kpiece, rrtstar, ...)")
      ->capture_default_str();
  app.add_option("--runtime", runtime, "planning time limit, seconds")->capture_default_str();
  app.add_flag("--dubins", dubins, "Dubins car (forward only, turning radius 1 m)");
  app.add_flag("--reedsshepp", reedsShepp, "Reeds–Shepp car (turning radius 1 m)")
      ->excludes("--dubins");
  app.add_option("--map", map, "replace the problem's world (ROS map .yaml, polygon .yaml, .dae)");
  app.add_option("--robot", robot, "replace the problem's robot (.yaml or .dae)");
  app.add_option("--cell", cell, "grid cell size in metres (0: the bounds' longer side / 1024)")
      ->capture_default_str();
  app.add_option("--orientations", orientations, "grid orientations")->capture_default_str();
  app.add_flag("--fcl", fclOnly, "FCL only, no grid (the baseline)");
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    dmg::Problem problem = dmg::loadProblem(problemPath);
    if (!map.empty()) problem.world = dmg::loadWorld(map);
    if (!robot.empty()) problem.robot = dmg::loadRobot(robot);
    std::filesystem::create_directories(out);

    dmg::PlanningOptions options;
    options.space = dubins       ? dmg::SpaceKind::Dubins
                    : reedsShepp ? dmg::SpaceKind::ReedsShepp
                                 : dmg::SpaceKind::SE2;
    options.checker = fclOnly ? dmg::CheckerKind::Fcl : dmg::CheckerKind::Grid;
    options.grid.cell = cell;
    options.grid.orientations = orientations;
    options.grid.storeOverlap = false;
    if (!map.empty() || !robot.empty())
      options.gridCache = out + "/grid.dmgc";  // not the problem's cache
    dmg::PlanningContext context = dmg::makePlanningContext(std::move(problem), options);
    if (context.grid) {
      const auto f = context.grid->classFractions();
      std::cout << "grid " << context.grid->spec().describe()
                << (context.gridRebuilt ? " built" : " loaded") << " in " << context.gridSeconds
                << " s (" << context.gridPath << "): free " << 100 * f[0] << "%, band "
                << 100 * f[1] << "%, collision " << 100 * f[2] << "%\n";
    }
    const dmg::PlanOutcome result = dmg::solvePlan(context, planner, runtime);
    std::cout << planner << (result.solved ? " solved" : " found no exact solution") << " in "
              << result.solveSeconds << " s; validity answers: " << result.gridAnswers
              << " from the grid, " << result.exactAnswers << " from the band's exact check\n";
    if (!result.solved) return 2;
    std::cout << "simplified path (" << result.path.size() << " states, length " << result.length
              << (result.pathValid ? ", valid" : ", INVALID") << "):\n";
    for (const dmg::Pose2& g : result.path)
      std::cout << "  " << g.x << " " << g.y << " " << g.theta << "\n";
    dmg::drawPlan(context.problem, result.dense, out + "/plan.png");
    std::cout << "picture: " << out << "/plan.png\n";
    return result.pathValid ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "dmg_plan_demo: " << e.what() << "\n";
    return 1;
  }
}
