// Continuous joint angles for revolute arms, with the K-stop lattice kept for the densities.
//
// A revolute arm's joints are physically continuous; the lattice (ArmStateSpace, 2πk/K per
// joint) is what the workspace densities and the density-guided inverse kinematics are
// computed on. This space plans in the continuous angles and uses the lattice only where the
// densities are needed: density-guided goal and state samples are lattice configurations,
// converted to angles (anglesOf).
//
// The space (ArmJointStateSpace): one relative joint angle per joint, base first, in
// [−π, π) (SO2's range), wrapping. It is an OMPL CompoundStateSpace of SO2StateSpaces rather
// than a custom space because SO2 already gives what is needed — short-way interpolation,
// wrapped distance, bounds, serialization and uniform / near / Gaussian samplers — and the
// compound's weighted sum of component distances is exactly the metric wanted here:
//
//   d(a, b) = Σ_i R_i · |a_i − b_i|_wrapped,   R_i = Σ_{j >= i} L_j + w/2,
//
// R_i the lever of joint i: no point of links i.. (rectangles of width w) is farther than R_i
// from joint i. A weighted sum of metrics is a metric. Two overrides: validSegmentCount — the
// compound's is the largest count over its components (each SO2 alone), which ignores the
// levers; here it is ⌈d(a, b) / resolution⌉ (see below) — and satisfiesBounds, closed at π.
//
// Why d bounds the motion: a point p of links i.. moves with velocity Σ_i φ̇_i × (p − o_i)
// (o_i joint i's position, φ̇_i its relative rate), of size <= Σ_i R_i |φ̇_i|. Along the
// interpolation from a to b every joint turns at a constant rate |a_i − b_i|_wrapped, so
// between the parameters t and t + δt no link point travels — along its path, not just the
// chord — more than d(a, b) · δt. OMPL's DiscreteMotionValidator checks the states at t = j / n,
// n = validSegmentCount = ⌈d / resolution⌉, so no link point moves more than `resolution`
// (by default the link width w) between two checked states. This is the "longest valid
// segment" of OMPL, set as the fraction resolution / getMaximumExtent() (maximum extent
// π Σ_i R_i). It spaces the states of a path's dense form (ArmPlanOutcome::dense) and what
// validSegmentCount tells OMPL; it is not what decides a motion's validity any more: a link
// could still cut an obstacle corner between two states at the resolution.
//
// The motion validator (allocArmMotionValidator) is ArmJointMotionValidator
// (arm_motion_validator.hpp): every configuration of OMPL's interpolation between the two
// states is proven free of the obstacles and of self-collision by clearance sums, with the
// speed bound above per link (V_m = Σ_{i <= m} |δ_i|·(Σ_{k=i}^{m-1} L_k + ρ_m)) and, for a
// pair, the relative speed of the later link in the earlier one's frame.
//
// Lattice conversions: stop k of a joint with K stops is the angle 2πk/K (wrapped to [−π, π));
// nearestStops rounds each angle to its nearest stop. At lattice angles the continuous forward
// kinematics equals Arm::forward of the stops to rounding (~1e-16; angles compared modulo 2π),
// and the validity checker gives the lattice checker's answer (the links differ by rounding
// only; equal on 10^4 random configurations in the tests).
//
// As an ArmSpace (arm_space.hpp) the stack plans it like the lattice: its posture is the
// continuous frames (no VGT states: every segment is revolute), so ArmValidityChecker places the
// same links, order, shapes and node ids as on the lattice and runs the same checks on them; a
// density sample is converted by anglesOf, a uniform configuration is uniformly random angles;
// its motion validator is ArmJointMotionValidator (the sweep above); the planning options'
// motion resolution sets the spacing of the dense path.
//
// Thread safety: const methods may be used from several threads at once (immutable geometry);
// setMotionResolution is for before planning.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include <ompl/base/StateSpace.h>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_body.hpp"
#include "dmg/ompl/arm/arm_space.hpp"

namespace dmg {

class ArmJointStateSpace : public ::ompl::base::CompoundStateSpace,
                           public ArmSpace<std::vector<double>> {
 public:
  /// Throws std::invalid_argument for an arm without joints, with a segment that is not
  /// revolute (a VGT module has no joint angle: plan it on the lattice, ArmStateSpace), or for
  /// a link width that is not finite and positive. `linkWidth` enters the levers R_i.
  explicit ArmJointStateSpace(const Arm& arm, double linkWidth = 0.01);
  /// The body's link width (makeArmPlanningContext's constructor).
  ArmJointStateSpace(const Arm& arm, const ArmBodyOptions& body);

  const Arm& arm() const override { return arm_; }
  int joints() const { return static_cast<int>(stops_.size()); }
  int stopsOf(int joint) const { return stops_[static_cast<std::size_t>(joint)]; }
  /// R_i of the header (metres).
  double lever(int joint) const { return levers_[static_cast<std::size_t>(joint)]; }
  double linkWidth() const { return width_; }

  /// The angles of a state, base first.
  std::vector<double> toVector(const ::ompl::base::State* state) const override;
  /// Sets a state (angles wrapped); throws std::invalid_argument for a wrong count or a
  /// non-finite angle.
  void fromVector(const std::vector<double>& angles, ::ompl::base::State* state) const override;
  /// Stop k ↔ 2πk/K wrapped to [−π, π); throws std::invalid_argument for a wrong count or a
  /// stop outside [0, K).
  std::vector<double> anglesOf(const std::vector<int>& stops) const;
  /// The nearest stop of each angle (any finite angle; a tie rounds away from zero).
  std::vector<int> nearestStops(const std::vector<double>& angles) const;

  /// Forward kinematics in the arm's base frame: joints() + 1 frames, the base (identity) and
  /// the end frame of each link; joint i turns by angles[i], then link i translates L_i
  /// (ArmSegment::revoluteTransformAt). θ is the unwrapped sum of the angles.
  std::vector<Pose2> frames(const std::vector<double>& angles) const;
  Pose2 forward(const std::vector<double>& angles) const;

  // ArmSpace (the header).
  /// No VGT states (zeros, not read) and frames(angles).
  ArmPosture posture(const std::vector<double>& angles) const override;
  Pose2 endFrame(const std::vector<double>& angles) const override { return forward(angles); }
  std::vector<double> fromStops(const std::vector<int>& stops) const override {
    return anglesOf(stops);
  }
  /// Uniformly random angles in [−π, π).
  std::vector<double> uniformConfiguration(std::mt19937_64& rng) const override;
  /// Every angle 4 (outside [−π, π]).
  void setOutOfBounds(::ompl::base::State* state) const override;
  /// Sets the motion resolution (`resolution`, <= 0: the link width: the dense path's spacing)
  /// and returns an ArmJointMotionValidator over `checker` (the sweep of the header). Throws
  /// std::invalid_argument when the checker's link width is not this space's (the levers R_i
  /// would not bound its links).
  ::ompl::base::MotionValidatorPtr allocArmMotionValidator(
      const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
      double resolution) override;

  /// The most any link point moves between two states a motion validator checks (m): sets
  /// OMPL's longest valid segment fraction to metres / getMaximumExtent(). Default: linkWidth.
  void setMotionResolution(double metres);
  double motionResolution() const { return resolution_; }
  /// ⌈distance / longest valid segment⌉ (see the header), at least 1 between distinct states.
  unsigned int validSegmentCount(const ::ompl::base::State* a,
                                 const ::ompl::base::State* b) const override;
  /// Every angle in the closed [−π, π] (SO2's own test excludes π, which its interpolation
  /// can return).
  bool satisfiesBounds(const ::ompl::base::State* state) const override;

 private:
  Arm arm_;
  double width_;
  double resolution_ = 0;
  std::vector<int> stops_;
  std::vector<double> levers_;
};

}  // namespace dmg
