// Motion validation at the resolution of the overlap grid.
//
// OMPL checks a motion by testing states along it (DiscreteMotionValidator): the motion is
// split into validSegmentCount() segments, each at most the space's "longest valid segment"
// = fraction × getMaximumExtent() long in the space's own distance. We pick the fraction so
// that between two consecutive checked states no point of the robot moves more than the grid's
// cell size h — the scale at which the grid resolves obstacles, so a motion check neither
// skips over an obstacle much thinner than the grid can see nor wastes checks far below it:
//  * SE2StateSpace (compound count: the larger of the R² and SO(2) counts, each segment at
//    most fraction × that component's extent): a point at radius ≤ r_max moves at most
//    fraction·(ext_R² + r_max·π) per segment, so fraction = h / (ext_R² + r_max·π).
//  * dmg::DubinsStateSpace / dmg::ReedsSheppStateSpace (count along the curve, length ≤
//    fraction × extent per segment): the reference point moves the curve length L, the heading
//    turns L/ρ, so a point moves at most L·(1 + r_max/ρ): fraction = h / ((1 + r_max/ρ)·extent).
// That is roughly h / extent, shrunk by how far rotation carries the robot's far points.
// What this promises, and what it does not: between two checked states every point of the
// robot eroded by h lies in the robot at one of them, so the eroded robot never collides along
// a validated motion; the full robot may graze an obstacle by less than h between checks
// (tests/ompl/se2/test_ompl_planning.cpp counts the dense states of a path that do:
// docs/results.md#planning). Choose h below the clearance your robot can give up.
// OMPL's own Dubins and Reeds–Shepp classes are refused: in 1.5.2 they count segments from
// the straight-line distance, not the curve (state_spaces.hpp).
#pragma once

#include <ompl/base/SpaceInformation.h>

namespace dmg {

/// The longest-valid-segment fraction described above. Throws std::invalid_argument for a
/// space that is not SE2StateSpace, dmg::DubinsStateSpace or dmg::ReedsSheppStateSpace
/// (OMPL's own Dubins/Reeds–Shepp included), or for cellSize <= 0 or robotRadius < 0.
double segmentFractionForCell(const ::ompl::base::StateSpace& space, double cellSize,
                              double robotRadius);

/// Sets si's validity-checking resolution to segmentFractionForCell() and installs a
/// DiscreteMotionValidator. Call before si->setup() (SimpleSetup::setup() does it), which is
/// when the space turns the fraction into a segment length.
void useCellMotionValidation(::ompl::base::SpaceInformation& si, double cellSize,
                             double robotRadius);

}  // namespace dmg
