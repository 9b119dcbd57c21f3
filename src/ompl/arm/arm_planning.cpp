// Arm planning: option mapping, planner names, the space-independent solve and the picture (see the
// header).
#include "dmg/ompl/arm/arm_planning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include "dmg/core/planning_limits.hpp"
#include "dmg/ompl/arm/density_lattice_planner.hpp"
#include "dmg/ompl/se2/planning.hpp"
#include "ompl/se2/detail/ompl_compat.hpp"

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

std::vector<std::string> armPlannerNames() {
  std::vector<std::string> names{"dlp"};
  for (const std::string& n : plannerNames()) names.push_back(n);
  return names;
}

ob::PlannerPtr makeArmPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "dlp") {
    if (!si) return nullptr;  // the name alone (the header)
    if (!dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()))
      throw std::invalid_argument(
          "planner 'dlp' plans on the stop lattice (ArmStateSpace); in continuous joint "
          "angles use an OMPL planner (rrtconnect, ...)");
    return std::make_shared<DensityLatticePlanner>(si);
  }
  const std::vector<std::string> names = plannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : armPlannerNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("planner '" + name + "': expected one of " + known);
  }
  return si ? makePlanner(name, si) : nullptr;
}

ArmSolution solveArmSetup(og::SimpleSetup& setup, ArmLinkChecker& checker,
                          const std::string& plannerName, double runtime, bool simplify,
                          ArmPlanSummary& out) {
  requirePlanningSeconds(runtime, "runtime");  // OMPL's deadline overflows beyond the maximum
  out.planner = plannerName;
  const ob::PlannerPtr planner = makeArmPlanner(plannerName, setup.getSpaceInformation());
  // Simplify only OMPL's random paths: DLP's are already lattice paths towards the goal.
  simplify = simplify && plannerName != "dlp";
  setup.clear();
  setup.setPlanner(planner);
  checker.resetCount();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = setup.solve(runtime);
  out.solveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.checks = checker.checkCount();
  ArmSolution solution;
  solution.exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!solution.exact && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) return solution;
  og::PathGeometric path = setup.getSolutionPath();
  if (simplify && solution.exact) {
    og::PathGeometric shorter = path;
    og::PathSimplifier simplifier(setup.getSpaceInformation());
    simplifier.reduceVertices(shorter);
    detail::shortcutPath(simplifier, shorter);
    if (shorter.check()) path = shorter;
  }
  out.pathValid = path.check();
  solution.path = std::move(path);
  return solution;
}

std::vector<int> parseArmStates(const std::string& text, const std::string& what) {
  return parseIntegerList(text, {what, "comma-separated integers (the module states s0,s1,...)"});
}

void parseTolerance(const std::string& text, ArmPlanningOptions& options, const std::string& what) {
  const PoseTolerance t = parsePoseTolerance(text, what);
  options.positionTolerance = t.position;
  options.orientationTolerance = t.orientation;
}

}  // namespace dmg
