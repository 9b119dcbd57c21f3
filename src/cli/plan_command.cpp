// dmg plan | check: planning a problem file with OMPL, and single validity answers, with the
// grid-first checker or the FCL-only baseline (dmg/ompl/se2/planning.hpp).
#include <ompl/util/Console.h>

#include <algorithm>
#include <fstream>

#include "cli_support.hpp"
#include "core/detail/input_file.hpp"
#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/states_file.hpp"

namespace dmg::cli {
namespace {

struct PlanArgs {
  PlanningArgs planning;
  std::string planner = "rrtconnect", png, states;
  double runtime = 5;
  bool json = false, noSimplify = false;
};

int runPlan(const PlanArgs& a) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  for (const std::string& in : a.planning.inputs()) readsFile(in);
  if (!a.png.empty()) checkWritable(a.png, OutputKind::Png, "--png");
  if (const auto known = plannerNames();
      std::find(known.begin(), known.end(), a.planner) == known.end())
    makePlanner(a.planner, nullptr);  // throws, naming the known planners, before any work
  Problem problem = a.planning.load();
  checkStartAndGoal(problem);  // exactly, before the grid build, which can take minutes
  const PlanningOptions options = a.planning.options(problem);
  PlanningContext c = makePlanningContext(std::move(problem), options);
  const PlanOutcome out = solvePlan(c, a.planner, a.runtime, !a.noSimplify);
  if (!a.png.empty()) drawPlan(c.problem, out.dense, a.png);
  nlohmann::json s = {{"command", "plan"},
                      {"problem", a.planning.name()},
                      {"planner", a.planner},
                      {"checker", a.planning.checker},
                      {"band", a.planning.band},
                      {"solved", out.solved},
                      {"path_valid", out.pathValid},
                      {"length", out.length},
                      {"solve_seconds", out.solveSeconds},
                      {"simplify_seconds", out.simplifySeconds},
                      {"grid_checks", out.gridAnswers},
                      {"exact_checks", out.exactAnswers},
                      {"grid_seconds", c.gridSeconds},
                      {"grid_rebuilt", c.gridRebuilt},
                      {"grid_file", c.gridPath},
                      {"path", nlohmann::json::array()}};
  for (const Pose2& g : out.path) s["path"].push_back({g.x, g.y, g.theta});
  if (a.json) return printJson(s, out.solved && out.pathValid ? 0 : 2);
  if (!c.gridPath.empty())
    std::cout << "grid " << c.grid->spec().describe()
              << (c.gridRebuilt ? " built (" + c.gridReason + ")" : " loaded") << " in "
              << c.gridSeconds << " s: " << c.gridPath << "\n";
  std::cout << a.planner << (out.solved ? " solved" : " found no exact solution") << " in "
            << out.solveSeconds << " s (+" << out.simplifySeconds
            << " s simplify); checks: " << out.gridAnswers << " grid, " << out.exactAnswers
            << " exact\n";
  if (out.solved) {
    std::cout << "path (" << out.path.size() << " states, length " << out.length << ", "
              << (out.pathValid ? "valid" : "INVALID") << "):\n";
    for (const Pose2& g : out.path)
      std::cout << shortestNumber(g.x) << " " << shortestNumber(g.y) << " "
                << shortestNumber(g.theta) << "\n";
  }
  if (!a.png.empty()) std::cout << "picture: " << a.png << "\n";
  return out.solved && out.pathValid ? 0 : 2;
}

int runCheck(const PlanArgs& a) {
  // Before the grid build, which takes long; by the input rule, so a FIFO is refused, not waited
  // on.
  (void)detail::InputFile(a.states, "states file (x,y,theta CSV)");
  for (const std::string& in : a.planning.inputs()) readsFile(in);
  readsFile(a.states);
  const PlanningContext c =
      a.planning.context(false);  // after that check: building a grid takes long
  std::cout << "x,y,theta,valid,source\n";
  forEachState(a.states, [&](double x, double y, double theta) {
    std::string source;
    const bool valid = c.check(x, y, theta, &source);
    std::cout << shortestNumber(x) << ',' << shortestNumber(y) << ',' << shortestNumber(theta)
              << ',' << (valid ? "true" : "false") << ',' << source << '\n';
  });
  return 0;
}

}  // namespace

void addPlanCommands(CLI::App& app, Action& action) {
  auto p = std::make_shared<PlanArgs>();
  CLI::App* cmd = command(
      app, action, "plan",
      "Plan a problem with OMPL using the grid-first validity checker (or FCL only)", p, runPlan);
  p->planning.add(cmd);
  std::string known;  // this build's: OMPL >= 2.0 adds aorrtc and blitstar
  for (const std::string& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  cmd->add_option("--planner", p->planner, "OMPL planner: " + known)->capture_default_str();
  cmd->add_option("--runtime", p->runtime, "planning time limit in seconds")
      ->capture_default_str()
      ->check(planningSeconds());
  cmd->add_flag("--no-simplify", p->noSimplify, "keep the planner's raw path");
  cmd->add_option("--png", p->png, "write a picture of the path");
  cmd->add_flag("--json", p->json, "print a one-line JSON summary");
  addForceFlag(cmd);

  auto c = std::make_shared<PlanArgs>();
  cmd = command(app, action, "check",
                "Validity of states x,y,theta: prints x,y,theta,valid,source (grid, exact or\n"
                "fcl: the check that answered)",
                c, runCheck);
  c->planning.add(cmd, /*withChecker=*/true, kGridBesideTheInputs, /*withMap=*/true,
                  /*withPoses=*/false);
  cmd->add_option("--states", c->states, "CSV of x,y,theta lines")->required();
  addForceFlag(cmd);
}

}  // namespace dmg::cli
