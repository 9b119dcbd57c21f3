// The FCL-only state validity checker: what an OMPL.app user has today, and the baseline the
// grid checker is measured against.
//
// For state spaces derived from ompl::base::SE2StateSpace (SE2, Dubins, Reeds–Shepp, and
// dmg's subclasses of the latter two). A state is valid iff it satisfies the space's bounds
// and the robot placed at it does not collide with the obstacles (FclCollisionChecker: closed
// sets, containment included). Thread-safe: isValid() and clearance() only read shared
// geometry, and the check counter is atomic — OMPL's PRM, pRRT, CForest and GoalLazySamples
// call isValid() from several threads.
#pragma once

#include <atomic>
#include <cstdint>

#include <ompl/base/StateValidityChecker.h>

#include "dmg/ompl/se2/fcl_world.hpp"

namespace dmg {

class FclValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// Throws std::invalid_argument unless si's state space is an SE2StateSpace.
  FclValidityChecker(const ::ompl::base::SpaceInformationPtr& si, FclCollisionChecker checker);

  bool isValid(const ::ompl::base::State* state) const override;
  /// Distance between the robot and the obstacles (FclCollisionChecker::clearance), 0 for
  /// states out of bounds or in collision. Not counted as a check.
  double clearance(const ::ompl::base::State* state) const override;

  /// isValid() calls since construction or the last resetCount().
  std::uint64_t checkCount() const { return checks_.load(std::memory_order_relaxed); }
  void resetCount() { checks_.store(0, std::memory_order_relaxed); }
  const FclCollisionChecker& collisionChecker() const { return checker_; }

 private:
  FclCollisionChecker checker_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

}  // namespace dmg
