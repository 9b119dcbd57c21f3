#include "dmg/ompl/se2/checker_comparison.hpp"

#include <ompl/util/String.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "dmg/core/progress.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;

std::string buildSecondsPath(const std::string& grid) { return grid + ".build-seconds"; }

double gridBuildSeconds(const PlanningContext& c) {
  if (c.gridRebuilt) {
    std::ofstream(buildSecondsPath(c.gridPath)) << c.gridSeconds << "\n";
    return c.gridSeconds;
  }
  double s = -1;
  std::ifstream in(buildSecondsPath(c.gridPath));
  return in >> s ? s : -1;
}

}  // namespace

CheckerComparison compareCheckers(const CheckerComparisonRequest& request) {
  Problem problem = request.problem;
  CheckerComparison out;
  const bool fromFile = !request.plannersFirst && !problem.planners.empty();
  out.planners = fromFile ? problem.planners : request.planners;
  const std::string plannerSource = fromFile ? problem.source : request.plannerSource;
  checkPlannerEntries(out.planners, plannerSource);  // before the grid is built
  checkStartAndGoal(problem);                        // so is this: else every run fails silently
  out.runs = request.runs > 0       ? request.runs
             : problem.runCount > 0 ? static_cast<unsigned>(problem.runCount)
                                    : 10;
  out.timeLimit = request.timeLimit > 0   ? request.timeLimit
                  : problem.timeLimit > 0 ? problem.timeLimit
                                          : 10;
  fs::create_directories(request.outDir);
  const std::string stem = fs::path(problem.source).stem().string();
  const std::string base =
      (fs::path(request.outDir) / (problem.name.empty() ? stem : problem.name)).string();
  out.gridLog = base + "-grid.log";
  out.fclLog = base + "-fcl.log";
  for (const std::string& log : {out.gridLog, out.fclLog}) {  // before the long work: probed
    if (!std::ofstream(log + ".probe", std::ios::binary | std::ios::trunc))
      throw std::runtime_error("log '" + log + "': cannot be written (does its folder exist?)");
    std::remove((log + ".probe").c_str());
  }

  // The grid is cached in the output folder, never beside the problem (maps/ stays clean).
  PlanningOptions options = request.options;
  out.spec = cspaceGrid(problem.bounds, options.grid);
  if (options.gridCache.empty()) {  // named after the inputs, so a mismatch means stale
    options.gridCache =
        defaultGridCache((fs::path(request.outDir) / stem).string() + ".cfg", out.spec);
    options.staleGrid = StaleGrid::Rebuild;
  }
  options.checker = CheckerKind::Grid;
  PlanningContext grid = makePlanningContext(problem, options);
  out.gridBuildSeconds = gridBuildSeconds(grid);
  options.checker = CheckerKind::Fcl;
  PlanningContext fcl = makePlanningContext(std::move(problem), options);
  const Problem& p = grid.problem;
  volatile std::uint8_t sink = 0;
  for (std::size_t i = 0; i < grid.grid->classBytes(); i += 4096)
    sink = sink + grid.grid->classData()[i];
  out.spec = grid.grid->spec();  // a user's grid of other options may have been used as it is
  out.gridPath = grid.gridPath;
  out.gridRebuilt = grid.gridRebuilt;
  out.gridLoadSeconds = grid.gridSeconds;
  out.classBytes = grid.grid->classBytes();
  out.classes = grid.grid->classFractions();

  Progress progress("benchmark", 2 * out.planners.size() * out.runs);
  BenchmarkRequest b;
  b.planners = out.planners;
  b.plannerSource = plannerSource;
  b.runs = out.runs;
  b.maxTime = out.timeLimit;
  if (p.memLimit > 0) b.maxMemMB = p.memLimit;  // [benchmark] mem_limit, as OMPL.app
  b.afterRun = [&progress] { progress.advance(); };
  b.parameters["grid_cell REAL"] = ompl::toString(out.spec.cell);
  b.parameters["grid_orientations INTEGER"] = std::to_string(out.spec.orientations);
  b.parameters["grid_build_seconds REAL"] = ompl::toString(out.gridBuildSeconds);
  b.parameters["grid_band_fraction REAL"] = ompl::toString(out.classes[1]);
  b.experiment = p.name + "_grid";
  b.parameters["grid_checker BOOLEAN"] = "1";
  out.grid = runCheckerBenchmark(grid, b, out.gridLog);
  b.experiment = p.name + "_fcl";
  b.parameters["grid_checker BOOLEAN"] = "0";
  out.fcl = runCheckerBenchmark(fcl, b, out.fclLog);
  progress.finish();
  for (std::size_t i = 0; i < out.planners.size(); ++i) {
    const PlannerRuns &g = out.grid.planners[i], &f = out.fcl.planners[i];
    out.solveRatios.push_back(g.medianSeconds > 0 ? f.medianSeconds / g.medianSeconds : 0);
    out.checksRatios.push_back(
        f.motionsPerSecond() > 0 ? g.motionsPerSecond() / f.motionsPerSecond() : 0);
  }
  return out;
}

std::string comparisonReport(const CheckerComparison& r, const std::string& problem) {
  std::string text;
  auto print = [&text](const char* form, auto... values) {
    char buf[512];
    std::snprintf(buf, sizeof buf, form, values...);
    text += buf;
  };
  auto format = [](const char* form, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, form, v);
    return std::string(buf);
  };
  auto rate = [&](double perSecond) {
    return perSecond >= 1e6 ? format("%.2f M", perSecond / 1e6) : format("%.0f k", perSecond / 1e3);
  };
  auto ratio = [&](double a, double b) {
    return b > 0 && std::isfinite(a / b) ? format("%.1fx", a / b) : std::string("-");
  };
  print(
      "dmg bench %s: %u runs per planner and checker, %g s limit, a run ends at the first exact "
      "solution\n",
      problem.c_str(), r.runs, r.timeLimit);
  print("grid %dx%dx%d, cell %g m, %.1f MB: ", r.spec.nx, r.spec.ny, r.spec.orientations,
        r.spec.cell, r.classBytes / 1e6);
  if (r.gridRebuilt)
    print("built in %.1f s", r.gridBuildSeconds);
  else if (r.gridBuildSeconds >= 0)
    print("loaded in %.2f s (built in %.1f s)", r.gridLoadSeconds, r.gridBuildSeconds);
  else
    print("loaded in %.2f s (build time not recorded)", r.gridLoadSeconds);
  print("; samples free %.1f%%, band %.1f%%, collision %.1f%%\n  %s\n\n", 100 * r.classes[0],
        100 * r.classes[1], 100 * r.classes[2], r.gridPath.c_str());
  print("%-11s | %21s %8s | %21s %8s | %13s | %7s\n", "", "median solve time", "",
        "motion checks/s", "", "solved", "grid's");
  print("%-11s | %10s %10s %8s | %10s %10s %8s | %6s %6s | %7s\n", "planner", "fcl", "grid",
        "fcl/grid", "fcl", "grid", "grid/fcl", "fcl", "grid", "exact");
  for (std::size_t i = 0; i < r.planners.size(); ++i) {
    const PlannerRuns &g = r.grid.planners[i], &f = r.fcl.planners[i];
    const std::string sf = std::to_string(f.solved) + "/" + std::to_string(f.runs),
                      sg = std::to_string(g.solved) + "/" + std::to_string(g.runs);
    print("%-11s | %10s %10s %8s | %10s %10s %8s | %6s %6s | %6.1f%%\n", g.planner.c_str(),
          format("%.3f s", f.medianSeconds).c_str(), format("%.3f s", g.medianSeconds).c_str(),
          ratio(f.medianSeconds, g.medianSeconds).c_str(), rate(f.motionsPerSecond()).c_str(),
          rate(g.motionsPerSecond()).c_str(),
          ratio(g.motionsPerSecond(), f.motionsPerSecond()).c_str(), sf.c_str(), sg.c_str(),
          100 * g.fclFraction());
  }
  print(
      "\nmotion checks: the grid's are swept (every placement proven free), FCL-only's sampled one "
      "cell\n"
      "apart as OMPL.app samples them; exact: the grid's state checks answered by its band's exact "
      "check\n");
  print("logs (%.0f s + %.0f s): %s %s\n", r.grid.totalSeconds, r.fcl.totalSeconds,
        r.gridLog.c_str(), r.fclLog.c_str());
  return text;
}

}  // namespace dmg
