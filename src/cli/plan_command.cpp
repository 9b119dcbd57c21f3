// dmg plan | check: planning a problem file with OMPL, and single validity answers, with the
// grid-first checker or the FCL-only baseline.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include <ompl/util/Console.h>

#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "planning_args.hpp"

namespace dmg::cli {
namespace {

struct PlanArgs {
  PlanningArgs planning;
  std::string planner = "rrtconnect", png;
  double runtime = 5;
  bool json = false, noSimplify = false;
};

int runPlan(const PlanArgs& a) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  if (!a.png.empty()) checkWritable(a.png, "--png");
  const std::vector<std::string> known = plannerNames();
  if (std::find(known.begin(), known.end(), a.planner) == known.end())
    makePlanner(a.planner, nullptr);  // throws, naming the known planners, before any work
  PlanningContext c = a.planning.context();
  const PlanOutcome out = solvePlan(c, a.planner, a.runtime, !a.noSimplify);
  if (!a.png.empty()) drawPlan(c, out, a.png);
  nlohmann::json s;
  s["command"] = "plan";
  s["problem"] = a.planning.problem;
  s["planner"] = a.planner;
  s["checker"] = a.planning.checker;
  s["solved"] = out.solved;
  s["path_valid"] = out.pathValid;
  s["length"] = out.length;
  s["solve_seconds"] = out.solveSeconds;
  s["simplify_seconds"] = out.simplifySeconds;
  s["grid_checks"] = out.gridAnswers;
  s["fcl_checks"] = out.fclAnswers;
  s["grid_seconds"] = c.gridSeconds;
  s["grid_rebuilt"] = c.gridRebuilt;
  s["grid_file"] = c.gridPath;
  s["path"] = nlohmann::json::array();
  for (const Pose2& g : out.path) s["path"].push_back({g.x, g.y, g.theta});
  if (a.json) {
    std::cout << s.dump() << "\n";
  } else {
    if (!c.gridPath.empty())
      std::cout << "grid " << c.grid->spec().describe() << (c.gridRebuilt ? " built (" + c.gridReason + ")" : " loaded")
                << " in " << c.gridSeconds << " s: " << c.gridPath << "\n";
    std::cout << a.planner << (out.solved ? " solved" : " found no exact solution") << " in " << out.solveSeconds
              << " s (+" << out.simplifySeconds << " s simplify); checks: " << out.gridAnswers << " grid, "
              << out.fclAnswers << " fcl\n";
    if (out.solved) {
      std::cout << "path (" << out.path.size() << " states, length " << out.length << ", "
                << (out.pathValid ? "valid" : "INVALID") << "):\n";
      for (const Pose2& g : out.path) std::cout << g.x << " " << g.y << " " << g.theta << "\n";
    }
    if (!a.png.empty()) std::cout << "picture: " << a.png << "\n";
  }
  return out.solved && out.pathValid ? 0 : 2;
}

struct CheckArgs {
  PlanningArgs planning;
  std::string states;
};

int runCheck(const CheckArgs& a) {
  if (!std::ifstream(a.states)) throw std::runtime_error("states file '" + a.states + "': cannot open");
  const PlanningContext c = a.planning.context();
  std::cout << "x,y,theta,valid,source\n";
  forEachState(a.states, [&](double x, double y, double theta) {
    std::string source;
    const bool valid = c.check(x, y, theta, &source);
    std::cout << x << ',' << y << ',' << theta << ',' << (valid ? "true" : "false") << ',' << source << '\n';
  });
  return 0;
}

}  // namespace

void addPlanCommands(CLI::App& app, Action& action) {
  {
    auto a = std::make_shared<PlanArgs>();
    CLI::App* cmd = app.add_subcommand("plan", "Plan a problem with OMPL using the grid-first validity checker (or FCL only)");
    a->planning.add(cmd);
    cmd->add_option("--planner", a->planner, "OMPL planner")->capture_default_str();
    cmd->add_option("--runtime", a->runtime, "planning time limit in seconds")->capture_default_str()
        ->check(finiteIn(0, 1e6, true, "seconds > 0"));
    cmd->add_flag("--no-simplify", a->noSimplify, "keep the planner's raw path");
    cmd->add_option("--png", a->png, "write a picture of the path");
    cmd->add_flag("--json", a->json, "print a one-line JSON summary");
    cmd->callback([a, &action] { action = [a] { return runPlan(*a); }; });
  }
  {
    auto a = std::make_shared<CheckArgs>();
    CLI::App* cmd = app.add_subcommand("check", "Validity of states x,y,theta: prints x,y,theta,valid,source (grid or fcl)");
    a->planning.add(cmd);
    cmd->add_option("--states", a->states, "CSV of x,y,theta lines")->required();
    cmd->callback([a, &action] { action = [a] { return runCheck(*a); }; });
  }
}

}  // namespace dmg::cli
