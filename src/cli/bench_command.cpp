// dmg bench: OMPL's Benchmark of several planners under the grid-first checker and under the
// FCL-only baseline on one problem (dmg/ompl/se2/checker_comparison.hpp); writes one OMPL .log
// per checker and prints the ratios. The planners are the problem file's [planner] entries
// unless --planners replaces them; all are checked before any work.
#include <ompl/util/Console.h>

#include "cli_support.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/checker_comparison.hpp"

namespace dmg::cli {
namespace {

struct BenchArgs {
  PlanningArgs planning;
  std::string planners = "rrtconnect,prm,kpiece,rrtstar", out = ".";
  unsigned runs = 10;
  double time = 10;
  bool json = false;
  CLI::Option *plannersOption = nullptr, *runsOption = nullptr,
              *timeOption = nullptr;  // given, or the problem's
};

int runBench(const BenchArgs& a) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  for (const std::string& in : a.planning.inputs()) readsFile(in);
  CheckerComparisonRequest request;
  request.problem = a.planning.load();  // a .cfg, or --map --robot --start --goal [--volume]
  request.options = a.planning.options();
  request.outDir = a.out;
  for (const std::string& name : splitList(a.planners)) {  // entries without parameters
    request.planners.emplace_back().type = CLI::detail::trim_copy(name, " \t");
    if (request.planners.back().type.empty())
      throw std::invalid_argument("--planners '" + a.planners + "': an empty planner name");
  }
  request.plannerSource = "--planners";
  request.plannersFirst = a.plannersOption->count() > 0;
  request.runs = a.runsOption->count() > 0 ? a.runs : 0;
  request.timeLimit = a.timeOption->count() > 0 ? a.time : 0;
  const CheckerComparison r = compareCheckers(request);

  nlohmann::json s = {
      {"command", "bench"},
      {"problem", a.planning.name()},
      {"runs", r.runs},
      {"time_limit", r.timeLimit},
      {"grid",
       {{"file", r.gridPath},
        {"nx", r.spec.nx},
        {"ny", r.spec.ny},
        {"orientations", r.spec.orientations},
        {"cell", r.spec.cell},
        {"rebuilt", r.gridRebuilt},
        {"load_seconds", r.gridLoadSeconds},
        {"build_seconds",
         r.gridBuildSeconds >= 0 ? nlohmann::json(r.gridBuildSeconds) : nlohmann::json()},
        {"class_bytes", r.classBytes},
        {"free", r.classes[0]},
        {"band", r.classes[1]},
        {"collision", r.classes[2]}}},
      {"logs", {{"grid", r.gridLog}, {"fcl", r.fclLog}}}};
  auto side = [](const PlannerRuns& p) {
    return nlohmann::json{{"log_name", p.logName},
                          {"runs", p.runs},
                          {"solved", p.solved},
                          {"median_solve_seconds", p.medianSeconds},
                          {"checks_per_second", p.checksPerSecond()},
                          {"motion_checks", p.motionChecks},
                          {"motions_per_second", p.motionsPerSecond()},
                          {"grid_checks", p.gridChecks},
                          {"fcl_checks", p.fclChecks}};
  };
  for (std::size_t i = 0; i < r.planners.size(); ++i)
    s["planners"].push_back({{"planner", r.grid.planners[i].planner},
                             {"type", r.planners[i].type},
                             {"grid", side(r.grid.planners[i])},
                             {"fcl", side(r.fcl.planners[i])},
                             {"solve_ratio", r.solveRatios[i]},
                             {"checks_ratio", r.checksRatios[i]}});
  std::cout << (a.json ? s.dump() + "\n" : comparisonReport(r, a.planning.name()));
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = command(app, action, "bench",
                          "Benchmark OMPL planners with the grid-first checker against FCL only\n"
                          "(ompl::tools::Benchmark)",
                          a, runBench);
  a->planning.add(cmd, /*withChecker=*/false, "in --out");
  std::string known;  // this build's: OMPL >= 2.0 adds aorrtc and blitstar
  for (const std::string& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  a->plannersOption = cmd->add_option("--planners", a->planners,
                                      "comma-separated OMPL planners (" + known +
                                          "), replacing the problem's "
                                          "[planner] entries (default: those, else this list)")
                          ->capture_default_str();
  a->runsOption = cmd->add_option("--runs", a->runs,
                                  "runs per planner and checker (default: the problem's run_count, "
                                  "else 10)")
                      ->check(CLI::Range(1u, static_cast<unsigned>(kMaxBenchmarkRuns)));
  a->timeOption = cmd->add_option("--time", a->time,
                                  "seconds per run (default: the problem's time_limit, else 10)")
                      ->check(planningSeconds());
  cmd->add_option("--out", a->out, "folder for the .log files and the grid cache")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print a one-line JSON summary instead of the table");
  addForceFlag(cmd);
}

}  // namespace dmg::cli
