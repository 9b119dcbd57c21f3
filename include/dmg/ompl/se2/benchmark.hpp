// Benchmarking OMPL planners under one validity checker with ompl::tools::Benchmark: the
// library part of `dmg bench`, which runs this once for the grid-first checker and
// once for the FCL-only baseline on the same problem.
//
// One Benchmark per checker, each on its own PlanningContext, so that each checker is
// installed in its SpaceInformation exactly as a user installs it (no switching wrapper in
// the measured path), and each .log is a complete OMPL experiment. Planner names carry the
// checker ("RRTConnect_grid", "RRTConnect_fcl"; a problem file's display name replaces the
// planner's own: "APS4_grid"): ompl_benchmark_statistics.py keys its
// plannerConfigs table by name and settings, so without the suffix the two logs merged into
// one database would pool the two checkers' runs.
//
// What is measured:
//  * Every planner stops at its first exact solution: the problem's objective is path length
//    with an infinite cost threshold, set on the ProblemDefinition before any planner is set
//    up. Without it RRT* would always run to the time limit (solve-time ratio 1 whatever the
//    checker), and PRM's behaviour would depend on whether RRT* was set up before it (RRT*
//    stores its default objective in the shared ProblemDefinition). Planners that ignore the
//    threshold (OMPL 2.0's AORRTC) are also stopped by a termination condition that ends at
//    the first exact solution the ProblemDefinition holds.
//  * Our columns in each run of the .log (besides OMPL's own), during the planner's solve()
//    (not Benchmark's simplification and path checks afterwards): the state validity checks
//    answered by the grid and by an exact check, those per second of solve(), and the motion
//    checks. Compare checkers by motion checks per second: the grid checker's motions are
//    proven by the swept check (motion_validation.hpp), which asks no isValid(), while the
//    FCL-only baseline's sampled motion check asks one per sampled state.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "dmg/ompl/se2/planning.hpp"

namespace dmg {

/// The run properties dmg adds, as they appear in the .log (name and type).
inline constexpr const char* kGridChecksColumn = "grid checks INTEGER";
inline constexpr const char* kFclChecksColumn = "fcl checks INTEGER";
inline constexpr const char* kChecksPerSecondColumn = "checks per second REAL";
inline constexpr const char* kMotionChecksColumn = "motion checks INTEGER";

/// The planner of a problem file's [planner] entry (world.hpp), its parameters applied
/// through its ParamSet (`params().setParam(key, value)`, as OMPL.app's benchmark does) and
/// its display name, when it has one, set as its name. Throws std::invalid_argument naming
/// `source` (the .cfg, or "--planners" for entries of the command line), the line, the key
/// and the planner for a type makePlanner() cannot make, a parameter the planner does not
/// have (listing those it has) or a value it refuses.
::ompl::base::PlannerPtr makeConfiguredPlanner(const PlannerEntry& entry,
                                               const ::ompl::base::SpaceInformationPtr& si,
                                               const std::string& source);
/// makeConfiguredPlanner() for every entry on a scratch SE(2) space: the checks above before
/// any work (a grid build, a first benchmark). Throws as it does, and for an empty list.
void checkPlannerEntries(const std::vector<PlannerEntry>& entries, const std::string& source);

/// The label of an entry in reports: its display name, else its type.
std::string plannerLabel(const PlannerEntry& entry);

struct BenchmarkRequest {
  /// The planners, each entry once, in this order (two entries of one type with different
  /// parameters are two planners); `plannerSource` names them in errors.
  std::vector<PlannerEntry> planners;
  std::string plannerSource;
  unsigned runs = 10;      ///< per planner
  double maxTime = 10;     ///< seconds per run
  double maxMemMB = 4096;  ///< per run, as ompl::tools::Benchmark counts it
  std::string experiment;  ///< the .log's experiment name
  /// Experiment properties for the .log: "name TYPE" (one word, TYPE REAL, INTEGER or
  /// BOOLEAN) → value.
  std::map<std::string, std::string> parameters;
  std::function<void()> afterRun;  ///< called after every run (progress)
};

/// One planner's runs under one checker, read back from the recorded experiment (the .log's
/// numbers).
struct PlannerRuns {
  std::string planner;  ///< plannerLabel() of the entry: "rrtconnect", "APS4"
  std::string logName;  ///< in the .log: "geometric_RRTConnect_grid", "geometric_APS4_grid"
  unsigned runs = 0, solved = 0;
  double medianSeconds = 0;  ///< Benchmark's "time" over all runs; unsolved runs count at the limit
  double solveSeconds = 0;   ///< "time" summed over the runs
  std::uint64_t gridChecks = 0,
                fclChecks = 0;     ///< state checks during solve(), summed over the runs
  std::uint64_t motionChecks = 0;  ///< motion checks during solve(), summed
  double checksPerSecond() const {
    return solveSeconds > 0 ? (gridChecks + fclChecks) / solveSeconds : 0;
  }
  double motionsPerSecond() const { return solveSeconds > 0 ? motionChecks / solveSeconds : 0; }
  /// Share of state checks answered by an exact check (1 for the FCL-only checker).
  double fclFraction() const {
    const double all = static_cast<double>(gridChecks + fclChecks);
    return all > 0 ? fclChecks / all : 0;
  }
};

struct CheckerBenchmark {
  CheckerKind checker = CheckerKind::Grid;
  std::string logPath;
  std::vector<PlannerRuns> planners;
  double totalSeconds = 0;
};

/// Runs the request's planners on `context` (its checker is the one measured) and writes the
/// experiment to `logPath` in OMPL's benchmark log format. Throws std::invalid_argument as
/// makeConfiguredPlanner() and std::runtime_error when the log cannot be written.
CheckerBenchmark runCheckerBenchmark(PlanningContext& context, const BenchmarkRequest& request,
                                     const std::string& logPath);

}  // namespace dmg
