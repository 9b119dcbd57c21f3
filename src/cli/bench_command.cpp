// dmg bench: OMPL's Benchmark of several planners under the grid-first checker and under the
// FCL-only baseline on one problem; writes one OMPL .log per checker and prints the ratios.
// The planners are the problem file's [planner] entries (each with its parameters and display
// name, world.hpp) unless --planners replaces them; all are checked before any work.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/String.h>

#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/ompl/se2/benchmark.hpp"
#include "dmg/core/progress.hpp"
#include "planning_args.hpp"

namespace dmg::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  PlanningArgs planning;
  std::string planners = "rrtconnect,prm,kpiece,rrtstar", out = ".";
  unsigned runs = 10;
  double time = 10;
  bool json = false;
  bool runsGiven = false, timeGiven = false;  // else the problem's [benchmark] values
  bool plannersGiven = false;                 // else the problem's [planner] entries
};

/// "a,b , c" → entries of types a, b and c without parameters (checked with the others, by
/// checkPlannerEntries).
std::vector<PlannerEntry> parsePlanners(const std::string& list) {
  std::vector<PlannerEntry> entries;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) throw std::invalid_argument("--planners '" + list + "': an empty planner name");
    PlannerEntry entry;
    entry.type = name;
    entries.push_back(entry);
  }
  return entries;
}

// The build time of a cached grid is kept beside it, so that a run that loads the grid can
// still state what building it cost (the goal is stated with the build time).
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

std::string rate(double perSecond) {
  char buf[32];
  if (perSecond >= 1e6)
    std::snprintf(buf, sizeof buf, "%.2f M", perSecond / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.0f k", perSecond / 1e3);
  return buf;
}

std::string ratio(double a, double b) {
  char buf[32];
  if (!(b > 0) || !std::isfinite(a / b)) return "-";
  std::snprintf(buf, sizeof buf, "%.1fx", a / b);
  return buf;
}

int runBench(const BenchArgs& a) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Problem problem = loadProblem(a.planning.problem);
  // --planners replaces the file's [planner] entries; without either, the default list.
  const bool fromFile = !a.plannersGiven && !problem.planners.empty();
  const std::vector<PlannerEntry> planners =
      fromFile ? problem.planners : parsePlanners(a.planners);
  const std::string plannerSource = fromFile ? problem.source : "--planners";
  checkPlannerEntries(planners, plannerSource);  // before the grid is built
  const unsigned runs = a.runsGiven || problem.runCount <= 0 ? a.runs : static_cast<unsigned>(problem.runCount);
  const double limit = a.timeGiven || !(problem.timeLimit > 0) ? a.time : problem.timeLimit;
  fs::create_directories(a.out);
  const std::string stem = fs::path(a.planning.problem).stem().string();
  const std::string base = (fs::path(a.out) / (problem.name.empty() ? stem : problem.name)).string();
  const std::string gridLog = base + "-grid.log", fclLog = base + "-fcl.log";
  checkWritable(gridLog, "log");
  checkWritable(fclLog, "log");

  // The grid is cached in the output folder, never beside the problem (maps/ stays clean).
  PlanningOptions options = a.planning.options();
  const GridSpec spec = cspaceGrid(problem.bounds, options.grid);
  if (options.gridCache.empty())
    options.gridCache = defaultGridCache((fs::path(a.out) / stem).string() + ".cfg", spec);
  options.checker = CheckerKind::Grid;
  PlanningContext grid = makePlanningContext(problem, options);
  const double buildSeconds = gridBuildSeconds(grid);
  options.checker = CheckerKind::Fcl;
  PlanningContext fcl = makePlanningContext(std::move(problem), options);
  const Problem& p = grid.problem;
  // The grid is memory-mapped: touch every page now, so that the first grid run does not pay
  // the page faults (the comparison is with the grid built beforehand).
  volatile std::uint8_t sink = 0;
  for (std::size_t i = 0; i < grid.grid->classBytes(); i += 4096) sink = sink + grid.grid->classData()[i];

  Progress progress("dmg bench", 2 * planners.size() * runs);
  BenchmarkRequest request;
  request.planners = planners;
  request.plannerSource = plannerSource;
  request.runs = runs;
  request.maxTime = limit;
  if (p.memLimit > 0) request.maxMemMB = p.memLimit;  // [benchmark] mem_limit, as OMPL.app
  request.afterRun = [&progress] { progress.advance(); };
  request.parameters["grid_cell REAL"] = ompl::toString(spec.cell);
  request.parameters["grid_orientations INTEGER"] = std::to_string(spec.orientations);
  request.parameters["grid_build_seconds REAL"] = ompl::toString(buildSeconds);
  request.parameters["grid_band_fraction REAL"] = ompl::toString(grid.grid->classFractions()[1]);
  request.experiment = p.name + "_grid";
  request.parameters["grid_checker BOOLEAN"] = "1";
  const CheckerBenchmark g = runCheckerBenchmark(grid, request, gridLog);
  request.experiment = p.name + "_fcl";
  request.parameters["grid_checker BOOLEAN"] = "0";
  const CheckerBenchmark f = runCheckerBenchmark(fcl, request, fclLog);
  progress.finish();

  const std::array<double, 3> classes = grid.grid->classFractions();
  nlohmann::json s;
  s["command"] = "bench";
  s["problem"] = a.planning.problem;
  s["runs"] = runs;
  s["time_limit"] = limit;
  s["grid"] = {{"file", grid.gridPath}, {"nx", spec.nx}, {"ny", spec.ny}, {"orientations", spec.orientations},
               {"cell", spec.cell}, {"rebuilt", grid.gridRebuilt}, {"load_seconds", grid.gridSeconds},
               {"build_seconds", buildSeconds >= 0 ? nlohmann::json(buildSeconds) : nlohmann::json(nullptr)},
               {"class_bytes", grid.grid->classBytes()},
               {"free", classes[0]}, {"band", classes[1]}, {"collision", classes[2]}};
  s["logs"] = {{"grid", gridLog}, {"fcl", fclLog}};
  double worstChecks = INFINITY, worstSolve = INFINITY;
  for (std::size_t i = 0; i < planners.size(); ++i) {
    const PlannerRuns &rg = g.planners[i], &rf = f.planners[i];
    const double checks = rf.checksPerSecond() > 0 ? rg.checksPerSecond() / rf.checksPerSecond() : 0;
    const double solve = rg.medianSeconds > 0 ? rf.medianSeconds / rg.medianSeconds : 0;
    worstChecks = std::min(worstChecks, checks);
    worstSolve = std::min(worstSolve, solve);
    auto side = [](const PlannerRuns& r) {
      return nlohmann::json{{"log_name", r.logName}, {"runs", r.runs}, {"solved", r.solved},
                            {"median_solve_seconds", r.medianSeconds}, {"checks_per_second", r.checksPerSecond()},
                            {"grid_checks", r.gridChecks}, {"fcl_checks", r.fclChecks}};
    };
    s["planners"].push_back({{"planner", rg.planner},
                             {"type", planners[i].type},
                             {"grid", side(rg)},
                             {"fcl", side(rf)},
                             {"solve_ratio", solve},
                             {"checks_ratio", checks}});
  }
  if (a.json) {
    std::cout << s.dump() << "\n";
    return 0;
  }

  std::printf("dmg bench %s: %u runs per planner and checker, %g s limit, a run ends at the first exact solution\n",
              a.planning.problem.c_str(), runs, limit);
  std::printf("grid %dx%dx%d, cell %g m, %.1f MB: ", spec.nx, spec.ny, spec.orientations, spec.cell,
              grid.grid->classBytes() / 1e6);
  if (grid.gridRebuilt)
    std::printf("built in %.1f s", buildSeconds);
  else if (buildSeconds >= 0)
    std::printf("loaded in %.2f s (built in %.1f s)", grid.gridSeconds, buildSeconds);
  else
    std::printf("loaded in %.2f s (build time not recorded)", grid.gridSeconds);
  std::printf("; samples free %.1f%%, band %.1f%%, collision %.1f%%\n  %s\n\n", 100 * classes[0],
              100 * classes[1], 100 * classes[2], grid.gridPath.c_str());
  std::printf("%-11s | %21s %8s | %21s %8s | %13s | %7s\n", "", "median solve time", "", "validity checks/s",
              "", "solved", "grid");
  std::printf("%-11s | %10s %10s %8s | %10s %10s %8s | %6s %6s | %7s\n", "planner", "fcl", "grid", "fcl/grid",
              "fcl", "grid", "grid/fcl", "fcl", "grid", "to FCL");
  for (std::size_t i = 0; i < planners.size(); ++i) {
    const PlannerRuns &rg = g.planners[i], &rf = f.planners[i];
    char tf[32], tg[32], sf[16], sg[16];
    std::snprintf(tf, sizeof tf, "%.3f s", rf.medianSeconds);
    std::snprintf(tg, sizeof tg, "%.3f s", rg.medianSeconds);
    std::snprintf(sf, sizeof sf, "%u/%u", rf.solved, rf.runs);
    std::snprintf(sg, sizeof sg, "%u/%u", rg.solved, rg.runs);
    std::printf("%-11s | %10s %10s %8s | %10s %10s %8s | %6s %6s | %6.1f%%\n", rg.planner.c_str(),
                tf, tg, ratio(rf.medianSeconds, rg.medianSeconds).c_str(),
                rate(rf.checksPerSecond()).c_str(), rate(rg.checksPerSecond()).c_str(),
                ratio(rg.checksPerSecond(), rf.checksPerSecond()).c_str(), sf, sg,
                100 * rg.fclFraction());
  }
  std::printf("\ngoal: checks/s >= 20x: %s (worst %.1fx); planning >= 5x: %s (worst %.1fx)\n",
              worstChecks >= 20 ? "met" : "NOT met", worstChecks, worstSolve >= 5 ? "met" : "NOT met", worstSolve);
  std::printf("logs (%.0f s + %.0f s): %s %s\n", g.totalSeconds, f.totalSeconds, gridLog.c_str(), fclLog.c_str());
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Benchmark OMPL planners with the grid-first checker against FCL only (ompl::tools::Benchmark)");
  a->planning.add(cmd, /*withChecker=*/false, "in --out");
  CLI::Option* planners =
      cmd->add_option("--planners", a->planners,
                      "comma-separated OMPL planners, replacing the problem's [planner] "
                      "entries (default: those, else this list)")
          ->capture_default_str();
  CLI::Option* runs = cmd->add_option("--runs", a->runs, "runs per planner and checker (default: the problem's "
                                                           "run_count, else 10)")->check(CLI::Range(1u, 100000u));
  CLI::Option* time = cmd->add_option("--time", a->time, "seconds per run (default: the problem's time_limit, else 10)")
                          ->check(finiteIn(0, 1e6, true, "seconds > 0"));
  cmd->add_option("--out", a->out, "folder for the .log files and the grid cache")->capture_default_str();
  cmd->add_flag("--json", a->json, "print a one-line JSON summary instead of the table");
  cmd->callback([a, runs, time, planners, &action] {
    a->plannersGiven = planners->count() > 0;
    a->runsGiven = runs->count() > 0;
    a->timeGiven = time->count() > 0;
    action = [a] { return runBench(*a); };
  });
}

}  // namespace dmg::cli
