// Dubins and Reeds–Shepp state spaces whose motion checks follow the curve.
//
// In OMPL 1.5.2 ompl::base::DubinsStateSpace and ReedsSheppStateSpace inherit
// validSegmentCount() from CompoundStateSpace (via SE2StateSpace): the largest count of the
// R² and SO(2) components, i.e. of the straight-line distance and the heading change. The
// curve that interpolate() follows can be much longer (a car turning around to reach a point
// behind it travels about a full circle to move a few metres), so a motion validator checks
// far too few states along it and may pass a curve through an obstacle. These subclasses
// return the base StateSpace::validSegmentCount(), which divides distance() — the curve
// length — by the longest valid segment. Use them instead of OMPL's classes.
//
// They are needed only before OMPL 1.7: from 1.7 on OMPL's own Dubins and Reeds–Shepp spaces
// count along the curve, and these subclasses give the same counts (tested on both versions,
// tests/ompl/se2/test_motion_validation.cpp), so code written against them stays correct.
#pragma once

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

namespace dmg {

class DubinsStateSpace : public ::ompl::base::DubinsStateSpace {
 public:
  explicit DubinsStateSpace(double turningRadius = 1.0, bool isSymmetric = false);
  /// ceil(curve length / longest valid segment) × the segment count factor.
  unsigned int validSegmentCount(const ::ompl::base::State* state1,
                                 const ::ompl::base::State* state2) const override;
  double turningRadius() const { return rho_; }
};

class ReedsSheppStateSpace : public ::ompl::base::ReedsSheppStateSpace {
 public:
  explicit ReedsSheppStateSpace(double turningRadius = 1.0);
  /// ceil(curve length / longest valid segment) × the segment count factor.
  unsigned int validSegmentCount(const ::ompl::base::State* state1,
                                 const ::ompl::base::State* state2) const override;
  double turningRadius() const { return rho_; }
};

}  // namespace dmg
