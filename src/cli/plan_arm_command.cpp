// dmg plan-arm: motion planning for a discretely actuated arm among obstacles, from a start
// configuration to a goal end-effector frame (density-guided goal sampling, arm_planning.hpp),
// on the stop lattice or, with --continuous, in joint angles. One planning stack serves both
// (the space is a template argument), so this file is the options and the printing.
#include <ompl/util/Console.h>

#include "cli_support.hpp"
#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"

namespace dmg::cli {
namespace {

struct PlanArmArgs {
  std::string arm, map, start, goal, base = "0,0,0", planner, tolerance = "0.05,0.1", png,
                                     tailCache;
  double runtime = 10, linkWidth = 0.01;
  bool json = false, continuous = false;  ///< continuous: plan in joint angles (revolute arms)
};

// Plans in `Space` from the start in stops (stop k = 2πk/K in joint angles) and prints the
// outcome: a JSON line with --json, else text. Returns the exit code: 0 solved, 2 not.
template <class Space>
int plan(const PlanArmArgs& a, const Arm& arm, const World& world, const std::vector<int>& stops,
         const Pose2& goal, const ArmPlanningOptions& o,
         const std::shared_ptr<const DensityIkSampler>& sampler) {
  auto c = makeArmPlanningContext<Space>(arm, world, Space(arm, armBodyOptions(o)).fromStops(stops),
                                         goal, o, sampler);
  const bool reachable = c.goalRegion->canSample();
  const auto out = solveArmPlan(c, a.planner, a.runtime);
  if (!a.png.empty()) {
    const ArmPlanDrawing d = armPlanDrawing(c, out);
    drawArmMotion(c.checker->body(), c.world, d.start, d.path, d.trace, c.goal, a.png);
  }
  const std::size_t states = out.dense.size();  // lattice: steps + 1
  const auto& e = out.end;
  nlohmann::json s = {{"command", "plan-arm"},
                      {"arm", a.arm},
                      {"map", a.map},
                      {"planner", a.planner},
                      {"goal", {goal.x, goal.y, goal.theta}},
                      {"tolerance", {o.positionTolerance, o.orientationTolerance}},
                      {"reachable", reachable},
                      {"solved", out.solved},
                      {"path_valid", out.pathValid},
                      {"solve_seconds", out.solveSeconds},
                      {"checks", out.checks},
                      {"goal_proposals", out.goalProposals},
                      {"tails_from_cache", sampler->loadedFromCache()},
                      {"path", out.path}};  // stops, or radians
  if (!out.path.empty())
    s.update({{"end_frame", {e.frame.x, e.frame.y, e.frame.theta}},
              {"position_error", e.positionError},
              {"orientation_error", e.orientationError}});
  if (a.continuous)  // the resolution the joint space takes
                     // (ArmJointStateSpace::allocArmMotionValidator)
    s.update({{"continuous", true},
              {"motion_resolution", o.motionResolution > 0 ? o.motionResolution : o.linkWidth},
              {"interpolated_states", states}});
  else
    s["lattice_steps"] = states ? states - 1 : 0;
  if (a.json) return printJson(s, out.solved ? 0 : 2);
  std::cout << arm.describe() << (a.continuous ? "; continuous joint angles\n" : "\n")
            << (reachable ? ""
                          : "the goal is unreachable within the tolerance (workspace density)\n");
  printArmPlan(std::cout, out);
  if (!a.png.empty()) std::cout << "picture: " << a.png << "\n";
  return out.solved ? 0 : 2;
}

int runPlanArm(const PlanArmArgs& args) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  PlanArmArgs a = args;
  if (a.planner.empty())
    a.planner = a.continuous ? "rrtconnect" : "dlp";  // dlp plans on the lattice only
  readsFile(a.arm);
  readsFile(a.map);
  if (!a.png.empty()) checkWritable(a.png, OutputKind::Png, "--png");
  makeArmPlanner(a.planner, nullptr);  // throws for an unknown name, before any long work
  ArmPlanningOptions o;
  const Pose2 goal = parsePose(a.goal, "--goal");
  o.base = parsePose(a.base, "--base");
  o.linkWidth = a.linkWidth;
  std::vector<int> start = parseArmStates(a.start, "--start");
  parseTolerance(a.tolerance, o, "--tolerance");
  const Arm arm = loadArm(a.arm);
  if (a.continuous) {  // before the tail densities are computed: the joint space holds revolute
                       // arms only
    naming("--continuous", [&] { ArmJointStateSpace(arm, armBodyOptions(o)); });
    if (a.planner == "dlp")
      throw std::invalid_argument(
          "--planner dlp plans on the stop lattice; with --continuous use an OMPL planner "
          "(e.g. rrtconnect)");
  }
  const World world = loadWorld(a.map);
  if (start.size() != static_cast<std::size_t>(arm.modules()))
    throw std::invalid_argument("--start: expected " + std::to_string(arm.modules()) +
                                " module states for arm '" + a.arm + "', got " +
                                std::to_string(start.size()));
  // A revolute joint's stop s is the angle 2πs/K, so s and s + mK are one angle and read as
  // the stop in [0, K), as every angle read is wrapped; a VGT module's states are no angle.
  const ArmStateSpace lattice(arm);
  for (int j = 0; j < lattice.modules(); ++j)
    if (lattice.wraps(j)) {
      const int k = lattice.statesOf(j);
      start[j] = wrapIndex(start[j], k);
    }
  IkOptions ik;
  ik.cachePath =
      a.tailCache.empty() ? defaultTailCachePath(a.arm, ik.cell, ik.orientations) : a.tailCache;
  detail::checkCachePath(ik.cachePath, OutputKind::TailCache,
                         "--tails");  // never rebuilt over a user's file
  auto sampler = std::make_shared<const DensityIkSampler>(arm, ik);
  return a.continuous ? plan<ArmJointStateSpace>(a, arm, world, start, goal, o, sampler)
                      : plan<ArmStateSpace>(a, arm, world, start, goal, o, sampler);
}

}  // namespace

void addPlanArmCommand(CLI::App& app, Action& action) {
  auto a = std::make_shared<PlanArmArgs>();
  CLI::App* cmd = command(
      app, action, "plan-arm",
      "Plan a discretely actuated arm among obstacles to a goal end-effector frame", a, runPlanArm);
  cmd->add_option("--arm", a->arm, "arm .yaml (binary_vgt / revolute)")->required();
  cmd->add_option("--map", a->map, "world: polygon .yaml, ROS map .yaml or .dae")->required();
  cmd->add_option("--start", a->start,
                  "start module states, comma-separated (e.g. 0,0,0,0,0,0,0,0,0,0,0,0; a revolute "
                  "stop modulo K)")
      ->required();
  cmd->add_option("--goal", a->goal, "goal end-effector frame x,y,theta (world)")->required();
  cmd->add_option("--base", a->base, "the arm's base frame x,y,theta in the world")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner,
                  "dlp (density lattice planner; the default on the lattice) or an OMPL "
                  "planner (rrtconnect, the default with --continuous, ...)");
  cmd->add_option("--tolerance", a->tolerance,
                  "goal tolerance P,A: position (m), orientation (rad)")
      ->capture_default_str();
  cmd->add_option("--runtime", a->runtime, "planning time limit in seconds")
      ->capture_default_str()
      ->check(planningSeconds());
  cmd->add_option("--link-width", a->linkWidth, "width of the link rectangles (m)")
      ->capture_default_str()
      ->check(finiteIn(0, 1e3, true, "a width in metres"));
  cmd->add_option("--tails", a->tailCache,
                  "tail-density cache file (default: beside the arm file)");
  cmd->add_option("--png", a->png, "write a picture of the motion");
  addForceFlag(cmd);
  cmd->add_flag("--json", a->json, "print a one-line JSON summary");
  cmd->add_flag("--continuous", a->continuous,
                "revolute arms: plan in continuous joint angles (--start in stops; planner default "
                "rrtconnect)");
}

}  // namespace dmg::cli
