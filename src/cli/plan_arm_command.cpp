// dmg plan-arm: motion planning for a discretely actuated arm among obstacles, from a start
// configuration to a goal end-effector frame (density-guided goal sampling, arm_planning.hpp).
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <ompl/util/Console.h>

#include "cli_support.hpp"
#include "commands.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"

namespace dmg::cli {
namespace {

struct PlanArmArgs {
  std::string arm, map, start, goal, base = "0,0,0", planner = "dlp", tolerance = "0.05,0.1", png, tailCache;
  double runtime = 10, linkWidth = 0.01;
  bool json = false;
  bool continuous = false;    ///< plan in continuous joint angles (revolute arms)
  bool plannerGiven = false;  ///< --planner was on the command line
};

int runPlanArmContinuous(const PlanArmArgs& a, const Arm& arm, const World& world, const std::vector<int>& start,
                         const Pose2& goal, const ArmPlanningOptions& o,
                         const std::shared_ptr<const DensityIkSampler>& sampler);

// The outcome's report, shared by the lattice and the --continuous branch (their outcomes differ
// only in the type of the path's configurations): the common JSON fields, to which each branch
// adds its own, ...
template <class Outcome>
nlohmann::json planJson(const PlanArmArgs& a, const std::string& planner, const Pose2& goal,
                        const ArmPlanningOptions& o, bool reachable, const DensityIkSampler& sampler,
                        const Outcome& out) {
  nlohmann::json s;
  s["command"] = "plan-arm";
  s["arm"] = a.arm;
  s["map"] = a.map;
  s["planner"] = planner;
  s["goal"] = {goal.x, goal.y, goal.theta};
  s["tolerance"] = {o.positionTolerance, o.orientationTolerance};
  s["reachable"] = reachable;
  s["solved"] = out.solved;
  s["path_valid"] = out.pathValid;
  s["solve_seconds"] = out.solveSeconds;
  s["checks"] = out.checks;
  s["goal_proposals"] = out.goalProposals;
  s["tails_from_cache"] = sampler.loadedFromCache();
  s["path"] = out.path;  // stops, or with --continuous joint angles (rad); base first
  if (!out.path.empty()) {
    s["end_frame"] = {out.end.frame.x, out.end.frame.y, out.end.frame.theta};
    s["position_error"] = out.end.positionError;
    s["orientation_error"] = out.end.orientationError;
  }
  return s;
}

// ... and the printing: the JSON line with --json, else text (`title` the arm, `steps` the path's
// size). Returns the exit code: 0 solved, 2 not.
template <class Outcome>
int reportPlan(const PlanArmArgs& a, const nlohmann::json& s, const std::string& title, const std::string& planner,
               bool reachable, const Outcome& out, const std::string& steps) {
  if (a.json) {
    std::cout << s.dump() << "\n";
  } else {
    std::cout << title << "\n";
    if (!reachable) std::cout << "the goal is unreachable within the tolerance (workspace density)\n";
    std::cout << planner << (out.solved ? " reached the goal" : " did not reach the goal") << " in " << out.solveSeconds
              << " s; " << out.checks << " validity checks, " << out.goalProposals << " goal proposals\n";
    if (!out.path.empty()) {
      std::cout << "path (" << steps << ", " << (out.pathValid ? "valid" : "INVALID") << "):\n";
      for (const auto& p : out.path) {
        for (std::size_t i = 0; i < p.size(); ++i) std::cout << (i ? "," : "") << p[i];
        std::cout << "\n";
      }
      std::cout << "end frame " << out.end.frame.x << " " << out.end.frame.y << " " << out.end.frame.theta
                << " (position error " << out.end.positionError << " m, orientation error " << out.end.orientationError
                << " rad)\n";
    }
    if (!a.png.empty()) std::cout << "picture: " << a.png << "\n";
  }
  return out.solved ? 0 : 2;
}

int runPlanArm(const PlanArmArgs& a) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  if (!a.png.empty()) checkWritable(a.png, "--png");
  const std::vector<std::string> known = armPlannerNames();
  if (std::find(known.begin(), known.end(), a.planner) == known.end()) makeArmPlanner(a.planner, nullptr);  // throws
  const Pose2 goal = parsePose(a.goal, "--goal");
  const Pose2 base = parsePose(a.base, "--base");
  const std::vector<int> start = parseArmStates(a.start, "--start");
  const std::size_t comma = a.tolerance.find(',');
  double tp = 0, ta = 0;
  try {
    std::size_t u1 = 0, u2 = 0;
    if (comma == std::string::npos) throw std::invalid_argument("");
    tp = std::stod(a.tolerance.substr(0, comma), &u1);
    ta = std::stod(a.tolerance.substr(comma + 1), &u2);
    if (u1 != comma || u2 != a.tolerance.size() - comma - 1 || !(tp >= 0) || !(ta >= 0)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--tolerance '" + a.tolerance + "': expected P,A (metres, radians; both >= 0)");
  }
  const Arm arm = loadArm(a.arm);
  // Before the tail densities are computed: --continuous needs joint angles.
  if (a.continuous)
    for (const ArmSegment& seg : arm.segments)
      if (seg.type() != ArmSegment::Type::Revolute)
        throw std::invalid_argument("--continuous: arm '" + a.arm + "' has a " + seg.typeName() +
                                    " segment; continuous joint angles need a revolute arm (plan it without "
                                    "--continuous, on the lattice)");
  if (a.continuous && a.plannerGiven && a.planner == "dlp")
    throw std::invalid_argument("--planner dlp plans on the stop lattice; with --continuous use an OMPL planner "
                                "(e.g. rrtconnect)");
  const World world = loadWorld(a.map);
  IkOptions ik;
  ik.cachePath = a.tailCache.empty() ? defaultTailCachePath(a.arm, ik.cell, ik.orientations) : a.tailCache;
  auto sampler = std::make_shared<const DensityIkSampler>(arm, ik);
  ArmPlanningOptions o;
  o.base = base;
  o.linkWidth = a.linkWidth;
  o.positionTolerance = tp;
  o.orientationTolerance = ta;
  if (start.size() != static_cast<std::size_t>(arm.modules()))
    throw std::invalid_argument("--start: expected " + std::to_string(arm.modules()) + " module states for arm '" +
                                a.arm + "', got " + std::to_string(start.size()));
  if (a.continuous) return runPlanArmContinuous(a, arm, world, start, goal, o, sampler);
  ArmPlanningContext<ArmStateSpace> c = makeArmPlanningContext<ArmStateSpace>(arm, world, start, goal, o, sampler);
  const bool reachable = c.goalRegion->canSample();
  const ArmPlanOutcome<std::vector<int>> out = solveArmPlan(c, a.planner, a.runtime);
  if (!a.png.empty()) drawArmPlan(c, out, a.png);
  nlohmann::json s = planJson(a, a.planner, goal, o, reachable, *sampler, out);
  s["lattice_steps"] = out.dense.empty() ? 0 : out.dense.size() - 1;
  const std::string steps = std::to_string(out.path.size()) + " waypoints, " +
                            std::to_string(out.dense.empty() ? 0 : out.dense.size() - 1) + " lattice steps";
  return reportPlan(a, s, arm.describe(), a.planner, reachable, out, steps);
}

// --continuous: the start is given in stops (stop k = 2πk/K); the path is joint angles.
int runPlanArmContinuous(const PlanArmArgs& a, const Arm& arm, const World& world, const std::vector<int>& start,
                         const Pose2& goal, const ArmPlanningOptions& o,
                         const std::shared_ptr<const DensityIkSampler>& sampler) {
  const std::string planner = a.plannerGiven ? a.planner : "rrtconnect";
  ArmPlanningContext<ArmJointStateSpace> c = makeArmPlanningContext<ArmJointStateSpace>(arm, world, ArmJointStateSpace(arm, o.linkWidth).anglesOf(start), goal, o, sampler);
  const bool reachable = c.goalRegion->canSample();
  const ArmPlanOutcome<std::vector<double>> out = solveArmPlan(c, planner, a.runtime);
  if (!a.png.empty()) drawArmPlan(c, out, a.png);
  nlohmann::json s = planJson(a, planner, goal, o, reachable, *sampler, out);
  s["continuous"] = true;
  s["motion_resolution"] = c.space->motionResolution();
  s["interpolated_states"] = out.dense.size();
  const std::string steps = std::to_string(out.path.size()) + " waypoints in radians, " +
                            std::to_string(out.dense.size()) + " states at the motion resolution";
  return reportPlan(a, s, arm.describe() + "; continuous joint angles", planner, reachable, out, steps);
}

}  // namespace

void addPlanArmCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<PlanArmArgs>();
  CLI::App* cmd = app.add_subcommand("plan-arm", "Plan a discretely actuated arm among obstacles to a goal end-effector frame");
  cmd->add_option("--arm", a->arm, "arm .yaml (binary_vgt / revolute)")->required();
  cmd->add_option("--map", a->map, "world: polygon .yaml, ROS map .yaml or .dae")->required();
  cmd->add_option("--start", a->start, "start module states, comma-separated (e.g. 0,0,0,0,0,0,0,0,0,0,0,0)")->required();
  cmd->add_option("--goal", a->goal, "goal end-effector frame x,y,theta (world)")->required();
  cmd->add_option("--base", a->base, "the arm's base frame x,y,theta in the world")->capture_default_str();
  cmd->add_option("--planner", a->planner, "dlp (density lattice planner) or an OMPL planner (rrtconnect, ...)")
      ->capture_default_str();
  cmd->add_option("--tolerance", a->tolerance, "goal tolerance P,A: position (m), orientation (rad)")->capture_default_str();
  cmd->add_option("--runtime", a->runtime, "planning time limit in seconds")->capture_default_str()
      ->check(finiteIn(0, 1e6, true, "seconds > 0"));
  cmd->add_option("--link-width", a->linkWidth, "width of the link rectangles (m)")->capture_default_str()
      ->check(finiteIn(0, 1e3, true, "a width in metres > 0"));
  cmd->add_option("--tails", a->tailCache, "tail-density cache file (default: beside the arm file)");
  cmd->add_option("--png", a->png, "write a picture of the motion");
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
  cmd->add_flag("--continuous", a->continuous,
                "revolute arms: plan in continuous joint angles (--start in stops; planner default rrtconnect)");
  cmd->callback([a, cmd, &action] {
    a->plannerGiven = cmd->count("--planner") > 0;
    action = [a] { return runPlanArm(*a); };
  });
}

}  // namespace dmg::cli
