// Planning contexts and planner names (see the header).
#include "dmg/ompl/se2/planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>

#include <ompl/geometric/PathGeometric.h>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/AnytimePathShortening.h>
#include <ompl/geometric/planners/cforest/CForest.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/pRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>

#include "dmg/core/number_list.hpp"
#include "dmg/core/planning_limits.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "ompl/se2/detail/ompl_compat.hpp"

namespace dmg {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

const char* toString(CheckerKind c) { return c == CheckerKind::Grid ? "grid" : "fcl"; }

std::vector<std::string> plannerNames() {
  std::vector<std::string> names = {"rrtconnect", "rrt",    "rrtstar", "prm",      "prmstar",
                                    "lazyprm",    "kpiece", "bkpiece", "lbkpiece", "est",
                                    "sbl",        "prrt",   "cforest", "bitstar",  "aps"};
  for (std::string& n : detail::newPlannerNames()) names.push_back(std::move(n));  // OMPL >= 2.0
  return names;
}

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  const std::vector<std::string> names = plannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("planner '" + name + "': expected one of " + known);
  }
  if (!si) throw std::invalid_argument("makePlanner: no SpaceInformation");
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "rrt") return std::make_shared<og::RRT>(si);
  if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
  if (name == "prm") return std::make_shared<og::PRM>(si);
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  if (name == "lazyprm") return std::make_shared<og::LazyPRM>(si);
  if (name == "kpiece") return std::make_shared<og::KPIECE1>(si);
  if (name == "bkpiece") return std::make_shared<og::BKPIECE1>(si);
  if (name == "lbkpiece") return std::make_shared<og::LBKPIECE1>(si);
  if (name == "est") return std::make_shared<og::EST>(si);
  if (name == "sbl") return std::make_shared<og::SBL>(si);
  if (name == "prrt") return std::make_shared<og::pRRT>(si);
  if (name == "cforest") return std::make_shared<og::CForest>(si);
  if (name == "bitstar") return std::make_shared<og::BITstar>(si);
  if (name == "aps") return std::make_shared<og::AnytimePathShortening>(si);
  return detail::makeNewPlanner(name, si);  // the rest of plannerNames(): this OMPL's own
}

ob::RealVectorBounds realVectorBounds(const Box2& box) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.minX);
  bounds.setLow(1, box.minY);
  bounds.setHigh(0, box.maxX);
  bounds.setHigh(1, box.maxY);
  return bounds;
}

CspaceOptions planningGridOptions() {
  CspaceOptions o;
  o.cellsPerSide = 1024;
  o.orientations = 144;
  o.storeOverlap = false;  // planning needs only the classes
  return o;
}

std::string defaultGridCache(const std::string& problemPath, const GridSpec& spec) {
  char suffix[64];
  std::snprintf(suffix, sizeof suffix, ".%g-%d.dmgc", spec.cell, spec.orientations);
  return problemPath + suffix;
}

namespace {

std::shared_ptr<ob::SE2StateSpace> makeSpace(const PlanningOptions& o) {
  switch (o.space) {
    case SpaceKind::Dubins: return std::make_shared<DubinsStateSpace>(o.turningRadius);
    case SpaceKind::ReedsShepp: return std::make_shared<ReedsSheppStateSpace>(o.turningRadius);
    case SpaceKind::SE2: break;
  }
  return std::make_shared<ob::SE2StateSpace>();
}

}  // namespace

PlanningContext makePlanningContext(Problem problem, const PlanningOptions& options) {
  PlanningContext c;
  c.problem = std::move(problem);
  const Problem& p = c.problem;
  auto space = makeSpace(options);
  space->setBounds(realVectorBounds(p.bounds));
  c.setup = std::make_shared<og::SimpleSetup>(space);
  const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
  const GridSpec spec = cspaceGrid(p.bounds, options.grid);
  if (options.checker == CheckerKind::Grid) {
    if (options.prebuiltGrid) {
      c.grid = options.prebuiltGrid;
      c.gridReason = "given in memory";
    } else {
      c.gridPath = options.gridCache.empty() ? defaultGridCache(p.source, spec) : options.gridCache;
      const auto start = std::chrono::steady_clock::now();
      c.grid = loadOrBuildGrid(c.gridPath, p.world, p.robot, p.bounds, options.grid, &c.gridRebuilt,
                               &c.gridReason,
                               options.gridCache.empty() ? StaleGrid::Rebuild : options.staleGrid);
      c.gridSeconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    c.gridChecker =
        std::make_shared<GridValidityChecker>(si, c.grid, p.world, p.robot, options.checkerOptions);
    c.setup->setStateValidityChecker(c.gridChecker);
    // Every placement along a motion is proven free (motion_validation.hpp), at any cell.
    useSweptMotionValidation(*si, c.gridChecker);
    // The resolution then only sets how densely PathGeometric::interpolate() samples paths.
    si->setStateValidityCheckingResolution(
        segmentFractionForCell(*space, c.grid->spec().cell, maxRadius(p.robot.shape)));
  } else {
    c.fclChecker = std::make_shared<FclValidityChecker>(
        si, FclCollisionChecker(p.world.obstacles, p.robot.shape));
    c.setup->setStateValidityChecker(c.fclChecker);
    // The baseline checks motions as OMPL.app does: sampled states, one cell of motion apart.
    useCellMotionValidation(*si, spec.cell, maxRadius(p.robot.shape));
  }
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(p.start.x, p.start.y);
  start->setYaw(wrapAngleSo2(p.start.theta));  // θ mod 2π, into OMPL's SO(2) range
  goal->setXY(p.goal.x, p.goal.y);
  goal->setYaw(wrapAngleSo2(p.goal.theta));
  c.setup->setStartAndGoalStates(start, goal);
  return c;
}

std::uint64_t PlanningContext::gridAnswers() const {
  return gridChecker ? gridChecker->gridAnswers() : 0;
}
std::uint64_t PlanningContext::exactAnswers() const {
  return gridChecker ? gridChecker->exactAnswers() : fclChecker->checkCount();
}
void PlanningContext::resetCounts() {
  if (gridChecker) gridChecker->resetCounts();
  if (fclChecker) fclChecker->resetCount();
}

bool PlanningContext::check(double x, double y, double theta, std::string* source) const {
  const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
  ob::ScopedState<ob::SE2StateSpace> s(si->getStateSpace());
  s->setXY(x, y);
  s->setYaw(wrapAngleSo2(theta));
  if (gridChecker) {
    if (!si->satisfiesBounds(s.get()) || !std::isfinite(theta)) {
      if (source) *source = "grid";
      return false;
    }
    GridValidityChecker::Source from;
    const bool valid = gridChecker->check(x, y, theta, &from);
    if (source)
      *source = from == GridValidityChecker::Source::Grid ? "grid"
                                                          : toString(gridChecker->options().band);
    return valid;
  }
  if (source) *source = "fcl";
  return fclChecker->isValid(s.get());
}

void checkStartAndGoal(const PlanningContext& context) {
  const Problem& p = context.problem;
  const FclCollisionChecker& exact = context.gridChecker ? context.gridChecker->fclChecker()
                                                         : context.fclChecker->collisionChecker();
  const ob::SpaceInformationPtr& si = context.setup->getSpaceInformation();
  std::string problems;
  for (const auto& [what, pose] :
       {std::pair<const char*, Pose2>{"start", p.start}, {"goal", p.goal}}) {
    ob::ScopedState<ob::SE2StateSpace> s(si->getStateSpace());
    s->setXY(pose.x, pose.y);
    s->setYaw(wrapAngleSo2(pose.theta));
    const char* why = !std::isfinite(pose.theta)      ? "has a heading that is not a finite number"
                      : !si->satisfiesBounds(s.get()) ? "lies outside the volume"
                      : exact.inCollision(pose)       ? "collides with an obstacle"
                                                      : nullptr;
    if (!why) continue;
    char line[320];
    std::snprintf(line, sizeof line, "%s the %s (x, y, theta) = (%s, %s, %s) %s",
                  problems.empty() ? "" : ";", what, shortestNumber(pose.x).c_str(),
                  shortestNumber(pose.y).c_str(), shortestNumber(pose.theta).c_str(), why);
    problems += line;
  }
  if (!problems.empty())
    throw std::runtime_error(p.source + ":" + problems +
                             "; expected a collision-free start and goal inside the volume x in [" +
                             shortestNumber(p.bounds.minX) + ", " + shortestNumber(p.bounds.maxX) +
                             "], y in [" + shortestNumber(p.bounds.minY) + ", " +
                             shortestNumber(p.bounds.maxY) +
                             "] (a .cfg's volume.min/max, --volume, or the map's extent; checked "
                             "exactly, before planning)");
}

void checkStartAndGoal(const Problem& problem) {
  // The same verdict from an FCL-only context: it costs one FCL world, not a grid build.
  PlanningContext c;
  c.problem = problem;
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(realVectorBounds(problem.bounds));
  c.setup = std::make_shared<og::SimpleSetup>(space);
  c.fclChecker = std::make_shared<FclValidityChecker>(
      c.setup->getSpaceInformation(),
      FclCollisionChecker(problem.world.obstacles, problem.robot.shape));
  checkStartAndGoal(c);
}

PlanOutcome solvePlan(PlanningContext& context, const std::string& plannerName, double runtime,
                      bool simplify, const std::function<bool()>& stop) {
  requirePlanningSeconds(runtime, "runtime");  // OMPL's deadline overflows beyond the maximum
  checkStartAndGoal(context);
  PlanOutcome out;
  out.planner = plannerName;
  og::SimpleSetup& setup = *context.setup;
  setup.clear();
  setup.setPlanner(makePlanner(plannerName, setup.getSpaceInformation()));
  context.resetCounts();
  const auto t0 = std::chrono::steady_clock::now();
  // With a stop: OMPL's own timed condition for `runtime` (Planner::solve(double)'s, which
  // for a second or more checks the clock on its own thread every min(runtime / 100, 0.1) s),
  // or'ed with `stop`. Without: setup.solve(runtime) itself, so `dmg plan` is unchanged.
  const ob::PlannerStatus status =
      stop
          ? setup.solve(ob::plannerOrTerminationCondition(
                runtime < 1.0
                    ? ob::timedPlannerTerminationCondition(runtime)
                    : ob::timedPlannerTerminationCondition(runtime, std::min(runtime / 100.0, 0.1)),
                ob::PlannerTerminationCondition(stop)))
          : setup.solve(runtime);
  const auto t1 = std::chrono::steady_clock::now();
  out.solveSeconds = std::chrono::duration<double>(t1 - t0).count();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (out.solved) {
    if (simplify && stop)
      setup.simplifySolution(ob::PlannerTerminationCondition(stop));  // simplifyMax, stoppable
    else if (simplify)
      setup.simplifySolution();
    out.simplifySeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    og::PathGeometric path = setup.getSolutionPath();
    out.length = path.length();
    out.pathValid = path.check();
    auto poses = [](og::PathGeometric& p) {
      std::vector<Pose2> v;
      for (const ob::State* state : p.getStates()) {
        const auto* s = state->as<ob::SE2StateSpace::StateType>();
        v.push_back(Pose2{s->getX(), s->getY(), s->getYaw()});
      }
      return v;
    };
    out.path = poses(path);
    path.interpolate();
    out.dense = poses(path);
  }
  out.gridAnswers = context.gridAnswers();
  out.exactAnswers = context.exactAnswers();
  return out;
}

}  // namespace dmg
