// Replanning while the map changes: the warehouse's cart plans, a pallet is dropped on its path
// (then moved, then moved again), the grid follows each edit (LiveGrid: only the samples the
// pallet can reach are recomputed, the classes equal a rebuild's), and the cart replans.
//
//   dmg_replan_demo [--problem maps/warehouse/warehouse.cfg] [--runtime 5] [--moves 3] [--out
//   replan-out]
//
// Prints, per frame, the update's time (grid and the band's exact checkers), whether the
// previous path is still valid in the new world, and the replan's time; writes
// <out>/frame-<k>.png (the map, the pallet, the path, the cart along it). Exits 2 when a
// plan fails or the pallet finds no free spot on the path.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/live_grid.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

dmg::Polygon square(double cx, double cy, double half) {
  dmg::Polygon p;
  p.outer = {{cx - half, cy - half},
             {cx + half, cy - half},
             {cx + half, cy + half},
             {cx - half, cy + half}};
  return p;
}

/// A 1 m pallet on the path near `fraction` of its length: the first waypoint from there on
/// where the pallet touches no obstacle and leaves the start and the goal free.
bool palletOnPath(const og::PathGeometric& path, double fraction, const dmg::Problem& p,
                  dmg::Polygon& pallet) {
  const std::size_t n = path.getStateCount();
  for (std::size_t i = static_cast<std::size_t>(fraction * (n - 1)); i + 1 < n; ++i) {
    const auto* s = path.getState(i)->as<ob::SE2StateSpace::StateType>();
    const dmg::Polygon candidate = square(s->getX(), s->getY(), 0.5);
    const double clearStart = std::hypot(s->getX() - p.start.x, s->getY() - p.start.y);
    const double clearGoal = std::hypot(s->getX() - p.goal.x, s->getY() - p.goal.y);
    if (clearStart > 3 && clearGoal > 3 && !dmg::intersects({candidate}, p.world.obstacles)) {
      pallet = candidate;
      return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Replan while the map changes: a pallet dropped on the path, the grid updated, a new plan"};
  std::string problemPath = std::string(DMG_SOURCE_DIR) + "/maps/warehouse/warehouse.cfg",
              out = "replan-out";
  double runtime = 5;
  int moves = 3;
  app.add_option("--problem", problemPath, "problem .cfg")->capture_default_str();
  app.add_option("--runtime", runtime, "seconds per plan")->capture_default_str();
  app.add_option("--moves", moves, "how many times the pallet is placed")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    dmg::Problem problem = dmg::loadProblem(problemPath);
    std::filesystem::create_directories(out);
    const dmg::World base = problem.world;
    const dmg::CspaceOptions gridOptions = dmg::planningGridOptions();
    const std::string cache =
        out + "/grid" + dmg::defaultGridCache("", dmg::cspaceGrid(problem.bounds, gridOptions));
    bool rebuilt = false;
    auto start = std::chrono::steady_clock::now();
    const auto grid =
        dmg::loadOrBuildGrid(cache, base, problem.robot, problem.bounds, gridOptions, &rebuilt);
    const double gridSeconds = secondsSince(start);
    std::cout << "grid " << grid->spec().describe() << (rebuilt ? " built" : " loaded") << " in "
              << gridSeconds << " s (" << cache << ")\n";
    auto live = std::make_shared<dmg::LiveGrid>(grid, base, problem.robot);

    auto space = std::make_shared<ob::SE2StateSpace>();
    space->setBounds(dmg::realVectorBounds(problem.bounds));
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto checker = std::make_shared<dmg::GridValidityChecker>(si, live);
    si->setStateValidityChecker(checker);
    dmg::useSweptMotionValidation(*si, checker);
    si->setup();
    og::SimpleSetup ss(si);
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    ob::ScopedState<ob::SE2StateSpace> from(space), to(space);
    from->setXY(problem.start.x, problem.start.y), from->setYaw(problem.start.theta);
    to->setXY(problem.goal.x, problem.goal.y), to->setYaw(problem.goal.theta);
    ss.setStartAndGoalStates(from, to);

    std::printf("\n%-6s %-28s %10s %10s %10s %12s %10s %10s\n", "frame", "edit", "grid ms",
                "exact ms", "update ms", "old path", "replan s", "length");
    og::PathGeometric path(si);
    for (int k = 0; k <= moves; ++k) {
      std::string edit = "the warehouse as read";
      double gridMs = 0, exactMs = 0, updateMs = 0;
      const char* oldPath = "-";
      if (k > 0) {
        dmg::Polygon pallet;
        if (!palletOnPath(path, 0.25 + 0.5 * (k - 1) / std::max(1, moves - 1), problem, pallet)) {
          std::cout << "no free spot for the pallet on the path; stopping\n";
          return 2;
        }
        dmg::World next = base;  // the pallet moves: only the new spot is in the map
        next.obstacles.push_back(pallet);
        const dmg::LiveGrid::UpdateReport r = live->update(next);
        problem.world = next;
        gridMs = 1e3 * r.gridSeconds, exactMs = 1e3 * r.exactSeconds,
        updateMs = 1e3 * r.totalSeconds;
        char what[64];
        std::snprintf(what, sizeof what, "pallet at (%.1f, %.1f)",
                      0.5 * (pallet.outer[0].x + pallet.outer[2].x),
                      0.5 * (pallet.outer[0].y + pallet.outer[2].y));
        edit = what;
        oldPath = path.check() ? "still valid" : "blocked";
      }
      ss.clear();
      start = std::chrono::steady_clock::now();
      const ob::PlannerStatus status = ss.solve(runtime);
      const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION;
      if (solved) ss.simplifySolution();
      const double planSeconds = secondsSince(start);
      std::printf("%-6d %-28s %10.1f %10.1f %10.1f %12s %10.3f %10.2f\n", k, edit.c_str(), gridMs,
                  exactMs, updateMs, oldPath, planSeconds,
                  solved ? ss.getSolutionPath().length() : 0.0);
      if (!solved) {
        std::cout << "no path within " << runtime << " s; stopping\n";
        return 2;
      }
      path = ss.getSolutionPath();
      og::PathGeometric dense = path;
      dense.interpolate();
      std::vector<dmg::Pose2> poses;
      for (const ob::State* s : dense.getStates()) {
        const auto* q = s->as<ob::SE2StateSpace::StateType>();
        poses.push_back({q->getX(), q->getY(), q->getYaw()});
      }
      dmg::drawPlan(problem, poses, out + "/frame-" + std::to_string(k) + ".png");
    }
    std::cout << "\nframes: " << out << "/frame-<k>.png; answers: " << checker->gridAnswers()
              << " from the grid, " << checker->exactAnswers() << " exact\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
