// Motion validation for planar robots: a sound swept check on the grid, and the sampled check
// at the grid's cell size that OMPL.app users have (the FCL-only baseline).
//
// ---- SweptMotionValidator: every placement along the motion is collision-free -------------
// A motion from a to b is what the space's interpolate() follows for t ∈ [0, 1]. It is valid
// only if the robot is collision-free at every t (its sweep), and that is what this validator
// proves, at any grid cell, whatever the volume. Two arguments, both from the grid's own
// guarantees (cspace.hpp) and the exact clearance (planar_collision.hpp):
//
// 1. Voxels (SE2StateSpace). A state's nearest sample s lies in the closed box
//    |x − x_s| ≤ h/2, |y − y_s| ≤ h/2, |θ − θ_j| ≤ π/N around it, and every state g in that box
//    has robot(g) ⊂ robot(s) ⊕ m ⊂ robot(s) ⊕ margin. A Free sample's dilated robot misses the
//    obstacles, so every state in a Free box is free; every state in a Collision box collides.
//    SE(2)'s interpolation is a straight line in (x, y, θ) (θ unwrapped along the short way, as
//    OMPL's SO2 interpolation turns), so the boxes it passes through are found exactly by a 3-D
//    voxel walk (Amanatides–Woo) in order along the motion: a motion through Free boxes only is
//    valid with no further check; a Collision box makes it invalid; runs of Band boxes go to 2.
//    The walk visits each box once, so a motion costs one class lookup per box it crosses,
//    about what OMPL's sampled check spends, and the cell never decides what is skipped.
//    The outermost boxes are clamped to the grid: the grid's box covers the state bounds up to
//    1e-9 of a cell (cspaceGrid's rounding), which the build's 1e-6·(r_max + h) offset slack
//    covers.
//
// 2. Clearance sums (Band runs of SE(2) motions; whole Dubins and Reeds–Shepp motions). Let
//    D(t₁, t₂) bound how far any robot point moves between t₁ and t₂, additively in t:
//      SE(2):                |Δxy|·Δt + r_max·|Δθ|·Δt (the chord of a rotation is shorter than
//                            its arc);
//      Dubins, Reeds–Shepp:  (1 + r_max/ρ)·L·Δt, L the curve's length (the space's distance):
//                            the reference point moves at unit speed along the curve and the
//                            heading turns at most 1/ρ per metre.
//    If the clearances at t_a and t_b satisfy c_a + c_b > D(t_a, t_b), every placement between
//    them is free: a robot point p at t is within D(t_a, t) of where it was at t_a, so it is
//    outside the obstacles if D(t_a, t) < c_a; otherwise D(t, t_b) = D − D(t_a, t) ≤ D − c_a
//    < c_b and the same holds from t_b. The clearances are lower bounds L ≤ c from
//    GridValidityChecker::clearanceBound: a Free nearest sample s gives margin − disp(g, s)
//    (robot(g) ⊕ that ⊂ robot(s) ⊕ margin, which misses the obstacles; disp = |Δxy| +
//    2·r_max·|sin(Δθ/2)|), and otherwise the exact local clearance. An interval whose sum
//    falls short is halved (the midpoint asks for what its neighbours lack) until it passes,
//    until a state collides (invalid), or until D falls below the floor kMotionFloor·r_max,
//    below which the motion is called invalid: a motion that passes within about that
//    distance of an obstacle may be refused, never accepted through one. Every state asks
//    for at least the floor, so a zero-length run (a motion that stays put) passes on two
//    positive clearances. The bounds carry a relative slack of 1e-9 for rounding.
//
// What it rests on: the grid's margin argument (obstacle corners wider than 3.2e-6 rad,
// cspace.hpp) and the exact check's touching tolerance (~1e-9 m). The x–y bounds: SE(2)
// motions stay in the box between their ends; Dubins and Reeds–Shepp states are tested at
// every state the check evaluates, as OMPL's sampled check does.
// lastValid (OMPL's API): the last t up to which the motion is proven free, and its state.
//
// Thread safety: the validator holds no mutable state besides its relaxed atomic counters and
// OMPL's valid/invalid counters (plain integers, incremented atomically here:
// src/ompl/se2/detail/motion_count.hpp); the checker it asks is thread-safe.
//
// ---- The sampled check (useCellMotionValidation): the FCL-only baseline ---------------------
// OMPL checks a motion by testing states along it (DiscreteMotionValidator): the motion is
// split into validSegmentCount() segments, each at most the space's "longest valid segment"
// = fraction × getMaximumExtent() long in the space's own distance. segmentFractionForCell
// picks the fraction so that between two consecutive checked states no point of the robot
// moves more than the grid's cell size h:
//  * SE2StateSpace (compound count: the larger of the R² and SO(2) counts, each segment at
//    most fraction × that component's extent): a point at radius ≤ r_max moves at most
//    fraction·(ext_R² + r_max·π) per segment, so fraction = h / (ext_R² + r_max·π).
//  * dmg::DubinsStateSpace / dmg::ReedsSheppStateSpace (count along the curve, length ≤
//    fraction × extent per segment): the reference point moves the curve length L, the heading
//    turns L/ρ, so a point moves at most L·(1 + r_max/ρ): fraction = h / ((1 + r_max/ρ)·extent).
// That is what OMPL.app users have, and it promises less: between two checked states the full
// robot may graze an obstacle by up to h, and a cell larger than the space checks only the
// ends. The planning setup (planning.hpp) uses it only for the FCL-only baseline.
// OMPL's own Dubins and Reeds–Shepp classes are refused: in 1.5.2 they count segments from
// the straight-line distance, not the curve (state_spaces.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>

namespace dmg {

class GridValidityChecker;

/// The floor of the clearance-sum subdivision, as a fraction of the robot's radius (above).
constexpr double kMotionFloor = 1e-6;

class SweptMotionValidator : public ::ompl::base::MotionValidator {
 public:
  /// `si`'s space must be an SE2StateSpace, dmg::DubinsStateSpace or dmg::ReedsSheppStateSpace
  /// (std::invalid_argument otherwise); `checker` must answer for si's states. si is held as a
  /// plain pointer (si owns its motion validator, as with OMPL's own validators).
  SweptMotionValidator(::ompl::base::SpaceInformation* si,
                       std::shared_ptr<const GridValidityChecker> checker);

  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  /// Clearance bounds asked of the checker, and grid boxes looked up by the voxel walk, over
  /// all motion checks so far (for benchmarks; relaxed atomics).
  std::uint64_t boundQueries() const;
  std::uint64_t voxelLookups() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

/// Installs a SweptMotionValidator over `checker` in si (call before si->setup()).
void useSweptMotionValidation(::ompl::base::SpaceInformation& si,
                              std::shared_ptr<const GridValidityChecker> checker);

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
