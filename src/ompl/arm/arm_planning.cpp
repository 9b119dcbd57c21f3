// Arm planning: option mapping, planner names, the space-independent solve and the picture (see the header).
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
#include "ompl/se2/detail/ompl_compat.hpp"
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

std::vector<std::string> armPlannerNames() {
  std::vector<std::string> names{"dlp"};
  for (const std::string& n : plannerNames()) names.push_back(n);
  return names;
}

ob::PlannerPtr makeArmPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "dlp") {
    if (!si) return nullptr;  // the name alone (the header)
    if (!dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()))
      throw std::invalid_argument("planner 'dlp' plans on the stop lattice (ArmStateSpace); in continuous joint "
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

ArmSolution solveArmSetup(og::SimpleSetup& setup, ArmLinkChecker& checker, const std::string& plannerName,
                          double runtime, bool simplify, ArmPlanSummary& out) {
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
  static const char* const kNames[] = {"x", "y", "theta"};
  const std::string expected = what + " '" + text + "': expected x,y,theta (three finite numbers)";
  std::stringstream in(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);  // "nan", "inf" and overflow (inf) parse
    const std::size_t used = static_cast<std::size_t>(end - item.c_str());
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(expected);
    if (!std::isfinite(d) && v.size() < 3)
      throw std::invalid_argument(what + " '" + text + "': " + kNames[v.size()] +
                                  " is not a finite number; expected x,y,theta (three finite numbers)");
    v.push_back(d);
  }
  if (v.size() != 3 || text.back() == ',') throw std::invalid_argument(expected);
  // θ in OMPL's SO(2) range, as every angle read: θ and θ + 2πk are the same frame.
  return {v[0], v[1], wrapAngleSo2(v[2])};
}

void parseTolerance(const std::string& text, ArmPlanningOptions& options, const std::string& what) {
  const std::size_t comma = text.find(',');
  std::size_t u1 = 0, u2 = 0;
  double p = 0, a = 0;
  try {
    p = std::stod(text.substr(0, comma), &u1);
    a = std::stod(text.substr(comma + 1), &u2);
  } catch (const std::exception&) {
    u1 = std::string::npos;
  }
  // Both numbers whole (nothing after them), neither negative nor NaN.
  if (comma == std::string::npos || u1 != comma || u2 != text.size() - comma - 1 || !(p >= 0) || !(a >= 0))
    throw std::invalid_argument(what + " '" + text + "': expected P,A (metres, radians; both >= 0)");
  options.positionTolerance = p;
  options.orientationTolerance = a;
}

}  // namespace dmg
