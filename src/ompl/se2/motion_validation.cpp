// Motion validation at the grid's cell size (see the header for the derivation).
#include "dmg/ompl/se2/motion_validation.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "dmg/ompl/se2/state_spaces.hpp"

#include "dmg/core/se2.hpp"

namespace dmg {

namespace ob = ::ompl::base;

namespace {

// OMPL accepts fractions in (0, 1); a cell larger than the whole space checks the ends only.
double usable(double fraction, double extent) {
  if (!(extent > 0) || !std::isfinite(extent))
    throw std::invalid_argument("segmentFractionForCell: set the space's bounds first");
  return std::min(fraction, 1.0 - 1e-6);
}
}  // namespace

double segmentFractionForCell(const ob::StateSpace& space, double cellSize, double robotRadius) {
  if (!(cellSize > 0) || !std::isfinite(cellSize))
    throw std::invalid_argument("segmentFractionForCell: the cell size must be positive");
  if (!(robotRadius >= 0) || !std::isfinite(robotRadius))
    throw std::invalid_argument("segmentFractionForCell: the robot radius must be >= 0");
  double rho = 0;
  if (const auto* d = dynamic_cast<const DubinsStateSpace*>(&space))
    rho = d->turningRadius();
  else if (const auto* r = dynamic_cast<const ReedsSheppStateSpace*>(&space))
    rho = r->turningRadius();
  else if (dynamic_cast<const ob::DubinsStateSpace*>(&space) ||
           dynamic_cast<const ob::ReedsSheppStateSpace*>(&space))
    throw std::invalid_argument(
        "segmentFractionForCell: OMPL 1.5.2's Dubins/Reeds-Shepp spaces under-count motion "
        "segments; use dmg::DubinsStateSpace / dmg::ReedsSheppStateSpace (state_spaces.hpp)");
  else if (const auto* se2 = dynamic_cast<const ob::SE2StateSpace*>(&space)) {
    const double position = se2->getSubspace(0)->getMaximumExtent();
    return usable(cellSize / (position + robotRadius * kPi), position);
  } else
    throw std::invalid_argument("segmentFractionForCell: the state space must derive from SE2StateSpace");
  const double extent = space.getMaximumExtent();
  return usable(cellSize / ((1.0 + robotRadius / rho) * extent), extent);
}

void useCellMotionValidation(ob::SpaceInformation& si, double cellSize, double robotRadius) {
  si.setStateValidityCheckingResolution(
      segmentFractionForCell(*si.getStateSpace(), cellSize, robotRadius));
  si.setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(&si));
}

}  // namespace dmg
