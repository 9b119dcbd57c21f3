// `dmg bench` as a library call: one problem benchmarked with OMPL planners under the
// grid-first checker and under the FCL-only baseline (runCheckerBenchmark), one OMPL .log each.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dmg/ompl/se2/benchmark.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg {

struct CheckerComparisonRequest {
  Problem problem;           ///< as loadProblem reads a .cfg (dmg/io/world.hpp)
  PlanningOptions options;   ///< the checker is set for each half; gridCache "": in outDir
  std::string outDir = ".";  ///< the logs <name>-grid.log and <name>-fcl.log, the grid cache
  /// Used when `plannersFirst` or the problem has no [planner] entries; `plannerSource`
  /// names them in errors ("--planners").
  std::vector<PlannerEntry> planners;
  std::string plannerSource;
  bool plannersFirst = false;
  unsigned runs = 0;     ///< per planner and checker; 0: the problem's run_count, else 10
  double timeLimit = 0;  ///< seconds per run; 0: the problem's time_limit, else 10
};

struct CheckerComparison {
  std::vector<PlannerEntry> planners;  ///< as run, in the order of the results
  unsigned runs = 0;
  double timeLimit = 0;
  GridSpec spec;
  std::string gridPath;
  bool gridRebuilt = false;
  double gridLoadSeconds = 0;    ///< this run's load or build
  double gridBuildSeconds = -1;  ///< what building the grid cost, < 0 when not recorded
  std::size_t classBytes = 0;
  std::array<double, 3> classes{};  ///< free, band, collision fractions
  std::string gridLog, fclLog;
  CheckerBenchmark grid, fcl;
  /// Per planner: FCL's median solve time over the grid's, and the grid's motion checks per
  /// second over FCL's (0 where the divisor is 0).
  std::vector<double> solveRatios, checksRatios;
};

/// Checks every planner, the start and the goal before any work (checkPlannerEntries,
/// checkStartAndGoal), then builds or loads the grid (its build time kept beside the cache as
/// <grid>.build-seconds, so that a later run which only loads it can still state it) and runs
/// the planners under both checkers, showing progress on a terminal. The grid's pages are
/// touched before the first run so that it does not pay their faults. Throws as
/// checkPlannerEntries, checkStartAndGoal and runCheckerBenchmark, and std::runtime_error
/// naming a log that cannot be written.
CheckerComparison compareCheckers(const CheckerComparisonRequest& request);

/// The comparison as a text table for people: the grid, then per planner the median solve
/// times, the motion checks per second and the solved runs under each checker with their
/// ratios, and the share of the grid checker's state checks answered by its band's exact
/// check. `problem` names the problem file.
std::string comparisonReport(const CheckerComparison& comparison, const std::string& problem);

}  // namespace dmg
