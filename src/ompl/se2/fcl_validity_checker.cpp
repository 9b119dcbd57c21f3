// The FCL-only state validity checker (see the header).
#include "dmg/ompl/se2/fcl_validity_checker.hpp"

#include <stdexcept>
#include <utility>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace dmg {

namespace ob = ::ompl::base;

FclValidityChecker::FclValidityChecker(const ob::SpaceInformationPtr& si,
                                       FclCollisionChecker checker)
    : ob::StateValidityChecker(si), checker_(std::move(checker)) {
  // The casts in isValid() are static: make sure here that they are right.
  if (!si || !dynamic_cast<const ob::SE2StateSpace*>(si->getStateSpace().get()))
    throw std::invalid_argument(
        "FclValidityChecker: the state space must derive from SE2StateSpace");
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool FclValidityChecker::isValid(const ob::State* state) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  if (!si_->satisfiesBounds(state)) return false;
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return !checker_.inCollision(s->getX(), s->getY(), s->getYaw());
}

double FclValidityChecker::clearance(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) return 0.0;
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return checker_.clearance(s->getX(), s->getY(), s->getYaw());
}

}  // namespace dmg
