// The solve the lattice and the joint-angle setups share (solveArmPlan in arm_planning.cpp,
// solveArmJointPlan in arm_joint_space.cpp), so that both time, count and simplify alike.
// Private: a template over the two planning contexts, which have the same members
// (setup, checker with checkCount/resetCount, goalRegion with proposals) but no common base.
#pragma once

#include <chrono>
#include <optional>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>

#include "dmg/ompl/arm/arm_planning.hpp"

namespace dmg::detail {

struct ArmSolution {
  bool exact = false;                                  ///< PlannerStatus::EXACT_SOLUTION
  std::optional<::ompl::geometric::PathGeometric> path;  ///< none unless exact or approximate
};

/// Solves context.setup with `planner` for up to `runtime` seconds, filling out's solveSeconds,
/// checks and goalProposals (counted during the solve only) and, when there is a path, pathValid.
/// With `simplify`, an exact path is shortened by vertex reduction and shortcuts only: OMPL's
/// full simplify() (B-spline smoothing, checkAndRepair) left about one path in ten invalid in the
/// asymmetric lattice space, so a shortened path that fails its check is replaced by the
/// planner's own.
template <class Context>
ArmSolution solveArmSetup(Context& context, const ::ompl::base::PlannerPtr& planner, double runtime, bool simplify,
                          ArmPlanSummary& out) {
  namespace ob = ::ompl::base;
  namespace og = ::ompl::geometric;
  og::SimpleSetup& setup = *context.setup;
  setup.clear();
  setup.setPlanner(planner);
  context.checker->resetCount();
  const std::uint64_t proposals0 = context.goalRegion->proposals();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = setup.solve(runtime);
  out.solveSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.checks = context.checker->checkCount();
  out.goalProposals = context.goalRegion->proposals() - proposals0;
  ArmSolution solution;
  solution.exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!solution.exact && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) return solution;
  og::PathGeometric path = setup.getSolutionPath();
  if (simplify && solution.exact) {
    og::PathGeometric shorter = path;
    og::PathSimplifier simplifier(setup.getSpaceInformation());
    simplifier.reduceVertices(shorter);
    simplifier.shortcutPath(shorter);
    if (shorter.check()) path = shorter;
  }
  out.pathValid = path.check();
  solution.path = std::move(path);
  return solution;
}

}  // namespace dmg::detail
