// Dubins and Reeds–Shepp spaces counting motion-check segments along the curve (see the header).
#include "dmg/ompl/se2/state_spaces.hpp"

namespace dmg {

DubinsStateSpace::DubinsStateSpace(double turningRadius, bool isSymmetric)
    : ::ompl::base::DubinsStateSpace(turningRadius, isSymmetric) {}

unsigned int DubinsStateSpace::validSegmentCount(const ::ompl::base::State* state1,
                                                 const ::ompl::base::State* state2) const {
  // Skip CompoundStateSpace's per-component count: the base version uses distance().
  return ::ompl::base::StateSpace::validSegmentCount(state1, state2);
}

ReedsSheppStateSpace::ReedsSheppStateSpace(double turningRadius)
    : ::ompl::base::ReedsSheppStateSpace(turningRadius) {}

unsigned int ReedsSheppStateSpace::validSegmentCount(const ::ompl::base::State* state1,
                                                     const ::ompl::base::State* state2) const {
  return ::ompl::base::StateSpace::validSegmentCount(state1, state2);
}

}  // namespace dmg
