// The x–y bounds test of an SE(2) state, shared by the grid checker and the swept motion check:
// the heading is never a bounds test, since θ is taken modulo 2π everywhere
// (grid_validity_checker.hpp), while OMPL's satisfiesBounds would refuse θ = π.
#pragma once

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace dmg::detail {

inline bool withinXY(const ::ompl::base::SpaceInformation& si, const ::ompl::base::State* state) {
  const auto* s = state->as<::ompl::base::SE2StateSpace::StateType>();
  const auto& b = si.getStateSpace()->as<::ompl::base::SE2StateSpace>()->getBounds();
  return s->getX() >= b.low[0] && s->getX() <= b.high[0] && s->getY() >= b.low[1] &&
         s->getY() <= b.high[1];
}

}  // namespace dmg::detail
