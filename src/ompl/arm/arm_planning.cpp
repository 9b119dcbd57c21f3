// Arm planning contexts, planner names, outcomes and pictures (see the header).
#include "dmg/ompl/arm/arm_planning.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <ompl/geometric/PathGeometric.h>

#include "ompl/arm/detail/arm_picture.hpp"
#include "ompl/arm/detail/arm_solve.hpp"
#include "dmg/ompl/arm/density_lattice_planner.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

ArmBodyOptions armBodyOptions(const ArmPlanningOptions& options) {
  ArmBodyOptions body;
  body.base = options.base;
  body.linkWidth = options.linkWidth;
  body.selfCollision = options.selfCollision;
  return body;
}

ArmCheckerOptions armCheckerOptions(const ArmPlanningOptions& options) {
  ArmCheckerOptions grid;
  grid.useGrid = options.useGrid;
  grid.gridCell = options.gridCell;
  grid.gridOrientations = options.gridOrientations;
  return grid;
}

ArmGoalOptions armGoalOptions(const ArmPlanningOptions& options) {
  ArmGoalOptions g;
  g.base = options.base;
  g.positionTolerance = options.positionTolerance;
  g.orientationTolerance = options.orientationTolerance;
  g.proposal = options.goalProposal;
  g.attempts = options.goalAttempts;
  return g;
}

ArmPlanningContext makeArmPlanningContext(const Arm& arm, const World& world, const std::vector<int>& start,
                                          const Pose2& goal, const ArmPlanningOptions& options,
                                          std::shared_ptr<const DensityIkSampler> sampler) {
  ArmPlanningContext c;
  c.arm = arm;
  c.world = world;
  c.start = start;
  c.goal = goal;
  c.options = options;
  c.sampler = std::move(sampler);
  c.space = std::make_shared<ArmStateSpace>(arm);
  if (options.densitySamplingProbability > 0) {
    if (!c.sampler) throw std::invalid_argument("arm planning: density sampling needs a DensityIkSampler");
    useDensityStateSampler(*c.space, c.sampler, goal, options.base, options.densitySamplingProbability);
  }
  c.setup = std::make_shared<og::SimpleSetup>(c.space);
  const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
  c.checker = std::make_shared<ArmValidityChecker>(si, world.obstacles, armBodyOptions(options), armCheckerOptions(options));
  c.setup->setStateValidityChecker(c.checker);
  // The swing between lattice states too, not only the states (arm_motion_validator.hpp);
  // SpaceInformation::setup() keeps a validator set before it.
  c.motionValidator = std::make_shared<ArmMotionValidator>(si, c.checker, options.motionResolution);
  si->setMotionValidator(c.motionValidator);
  if (options.densitySamplingProbability > 0)
    useDensityValidStateSampler(*si, c.sampler, goal, options.base, options.densitySamplingProbability);

  ob::ScopedState<ArmStateSpace> s(c.space);
  c.space->fromVector(start, s.get());  // throws for a malformed start
  std::string why;
  if (!c.checker->check(start, &why)) throw std::runtime_error("the start configuration is invalid: " + why);
  c.setup->setStartState(s);

  c.goalRegion = std::make_shared<ArmGoalRegion>(si, c.sampler, goal, armGoalOptions(options));
  c.setup->setGoal(c.goalRegion);
  c.setup->setup();
  return c;
}

std::vector<std::string> armPlannerNames() {
  std::vector<std::string> names{"dlp"};
  for (const std::string& n : plannerNames()) names.push_back(n);
  return names;
}

ob::PlannerPtr makeArmPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "dlp") {
    if (!si) throw std::invalid_argument("makeArmPlanner: no SpaceInformation");
    return std::make_shared<DensityLatticePlanner>(si);
  }
  const std::vector<std::string> names = plannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : armPlannerNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("planner '" + name + "': expected one of " + known);
  }
  return makePlanner(name, si);
}

ArmPlanOutcome solveArmPlan(ArmPlanningContext& context, const std::string& plannerName, double runtime,
                            bool simplify) {
  ArmPlanOutcome out;
  out.planner = plannerName;
  // Simplify only OMPL's random paths: DLP's are already lattice paths towards the goal.
  detail::ArmSolution solution =
      detail::solveArmSetup(context, makeArmPlanner(plannerName, context.setup->getSpaceInformation()), runtime,
                            simplify && plannerName != "dlp", out);
  if (!solution.path) return out;
  og::PathGeometric& path = *solution.path;  // non-const: OMPL 1.5 has no const getStates()
  for (const ob::State* s : path.getStates()) out.path.push_back(context.space->toVector(s));
  for (std::size_t i = 0; i + 1 < out.path.size(); ++i) {
    const auto w = context.space->walk(out.path[i], out.path[i + 1]);
    out.dense.insert(out.dense.end(), w.begin() + (i == 0 ? 0 : 1), w.end());
  }
  if (out.path.size() == 1) out.dense = out.path;
  if (!out.path.empty()) out.end = context.goalRegion->evaluate(out.path.back());
  out.solved = solution.exact && out.pathValid && !out.path.empty() && context.goalRegion->withinTolerance(out.end);
  return out;
}

void drawArmPlan(const ArmPlanningContext& context, const ArmPlanOutcome& outcome, const std::string& pngPath,
                 int maxPixels) {
  const ArmBody& body = context.checker->body();
  detail::ArmPicture picture(context.arm, body.options(), context.world, maxPixels);
  std::vector<std::vector<ArmLink>> path;
  for (const auto& c : outcome.dense) path.push_back(body.links(c));
  // The tip's path through the continuous motion of every step (the configurations the motion
  // validator checks), not straight lines between lattice points: those cut corners the arm
  // does not.
  std::vector<Point2> trace;
  const auto& dense = outcome.dense.empty() ? std::vector<std::vector<int>>{context.start} : outcome.dense;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (i > 0 && context.motionValidator) {
      for (const auto& smp : context.motionValidator->stepSamples(dense[i - 1], dense[i]))
        trace.push_back({smp.frames.back().x, smp.frames.back().y});
      continue;
    }
    const Pose2 e = context.options.base * context.arm.forward(dense[i]);
    trace.push_back({e.x, e.y});
  }
  picture.drawMotion(body.links(context.start), path, trace);
  picture.drawGoal(context.goal, context.arm.reach());
  picture.write(pngPath);
}

std::vector<int> parseArmStates(const std::string& text, const std::string& what) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos)
      throw std::invalid_argument(what + " '" + text + "': expected comma-separated integers, got '" + item + "'");
    out.push_back(v);
  }
  if (out.empty() || (!text.empty() && text.back() == ','))
    throw std::invalid_argument(what + " '" + text + "': expected comma-separated integers");
  return out;
}

Pose2 parsePose(const std::string& text, const std::string& what) {
  std::stringstream in(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(d))
      throw std::invalid_argument(what + " '" + text + "': expected x,y,theta (three finite numbers)");
    v.push_back(d);
  }
  if (v.size() != 3 || text.back() == ',')
    throw std::invalid_argument(what + " '" + text + "': expected x,y,theta (three finite numbers)");
  return {v[0], v[1], v[2]};
}

}  // namespace dmg
