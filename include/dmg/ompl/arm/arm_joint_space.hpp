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
// wrapped distance, bounds, serialization and uniform / near / Gaussian samplers — and the compound's weighted
// sum of component distances is exactly the metric wanted here:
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
// π Σ_i R_i); it is a resolution bound, not an exact swept-volume check.
//
// Lattice conversions: stop k of a joint with K stops is the angle 2πk/K (wrapped to [−π, π));
// nearestStops rounds each angle to its nearest stop. At lattice angles the continuous forward
// kinematics equals Arm::forward of the stops to rounding (~1e-16; angles compared modulo 2π),
// and the validity checker gives the lattice checker's answer (the links differ by rounding
// only; equal on 10^4 random configurations in the tests).
//
// Validity (ArmJointValidityChecker): the links placed from the continuous frames — the same
// links, order, shapes and node ids as ArmBody::links — go through
// ArmValidityChecker::checkLinks (obstacles: overlap grids, FCL in their band; self-collision), so the geometry and the
// collision code are the lattice checker's. Goal (ArmJointGoalRegion) and density sampler
// (DensityArmJointStateSampler) mirror ArmGoalRegion and DensityArmStateSampler.
//
// Thread safety: the space, checker and goal region may be used from several threads at once
// (immutable geometry, atomic counters, a mutex around the goal pool, per-thread generators
// from armSamplerRng()); a sampler instance belongs to one thread, as every OMPL sampler.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/SimpleSetup.h>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_ik.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "dmg/ompl/arm/arm_sampling.hpp"
#include "dmg/ompl/arm/arm_validity_checker.hpp"
#include "dmg/io/world.hpp"

namespace dmg {

class ArmJointStateSpace : public ::ompl::base::CompoundStateSpace {
 public:
  /// Throws std::invalid_argument for an arm without joints, with a segment that is not
  /// revolute (a VGT module has no joint angle: plan it on the lattice, ArmStateSpace), or for
  /// a link width that is not finite and positive. `linkWidth` enters the levers R_i.
  explicit ArmJointStateSpace(const Arm& arm, double linkWidth = 0.01);

  const Arm& arm() const { return arm_; }
  int joints() const { return static_cast<int>(stops_.size()); }
  int stopsOf(int joint) const { return stops_[static_cast<std::size_t>(joint)]; }
  /// R_i of the header (metres).
  double lever(int joint) const { return levers_[static_cast<std::size_t>(joint)]; }
  double linkWidth() const { return width_; }

  /// The angles of a state, base first.
  std::vector<double> toVector(const ::ompl::base::State* state) const;
  /// Sets a state (angles wrapped); throws std::invalid_argument for a wrong count or a
  /// non-finite angle.
  void fromVector(const std::vector<double>& angles, ::ompl::base::State* state) const;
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

  /// The most any link point moves between two states a motion validator checks (m): sets
  /// OMPL's longest valid segment fraction to metres / getMaximumExtent(). Default: linkWidth.
  void setMotionResolution(double metres);
  double motionResolution() const { return resolution_; }
  /// ⌈distance / longest valid segment⌉ (see the header), at least 1 between distinct states.
  unsigned int validSegmentCount(const ::ompl::base::State* a, const ::ompl::base::State* b) const override;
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

/// Validity of continuous joint angles among obstacles (header). si's space must be an
/// ArmJointStateSpace; `options` and `checkerOptions` as for ArmValidityChecker (base, link
/// width, self-collision; the per-link-shape grids in front of FCL).
class ArmJointValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  ArmJointValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const PolygonSet& obstacles,
                          const ArmBodyOptions& options = {}, const ArmCheckerOptions& checkerOptions = {});

  bool isValid(const ::ompl::base::State* state) const override;
  /// The same answer for angles; `why` (optional) says what collides.
  bool check(const std::vector<double>& angles, std::string* why = nullptr) const;
  /// The placed links of the angles in the world (ArmBody::links' order, shapes and nodes).
  std::vector<ArmLink> links(const std::vector<double>& angles) const;
  /// World frames: the base, then each link's end frame.
  std::vector<Pose2> frames(const std::vector<double>& angles) const;

  /// The lattice checker whose geometry and checks this one uses (on its own ArmStateSpace).
  const ArmValidityChecker& lattice() const { return *lattice_; }
  std::uint64_t checkCount() const { return lattice_->checkCount(); }
  void resetCount() { lattice_->resetCount(); }

 private:
  const ArmJointStateSpace* space_;
  std::shared_ptr<ArmValidityChecker> lattice_;
  std::vector<ArmLink> template_;  ///< shapes, nodes, modules of the links (poses overwritten)
};

/// The end frame of continuous angles and its errors against the goal.
struct ArmJointSample {
  std::vector<double> angles;
  Pose2 frame;                  ///< world end frame
  double positionError = 0;     ///< metres
  double orientationError = 0;  ///< radians, wrapped
};

/// The goal "end frame within tolerance of g*" for continuous joint angles: ArmGoalRegion's
/// definitions (tolerances, distanceGoal = position error + weight · orientation error,
/// threshold, reachability) with the continuous forward kinematics. sampleGoal() proposes
/// density-guided lattice configurations converted to angles (GoalProposal::Density), or
/// uniformly random angles (GoalProposal::Uniform, the baseline), keeps the first valid one
/// within tolerance, and otherwise falls back as ArmGoalRegion does (a goal found before, or a
/// state outside the bounds, which planners skip).
///
/// Density proposals are lattice configurations, so their end frames are lattice end frames: a
/// tolerance tighter than the lattice's best error at the goal is never met by them (measured
/// on the bundled goal θ* = −0.8: the nearest end orientation on the 60-stop lattice is
/// 0.038 rad off, so with an orientation tolerance of 0.02 density goals fail and uniform
/// ones succeed; with 0.01 m / 0.05 rad it is the other way round).
class ArmJointGoalRegion : public ::ompl::base::GoalSampleableRegion {
 public:
  /// si's space must be an ArmJointStateSpace; `sampler` may be null only for Uniform.
  ArmJointGoalRegion(const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const DensityIkSampler> sampler,
                     const Pose2& goal, const ArmGoalOptions& options = {});

  void sampleGoal(::ompl::base::State* st) const override;
  unsigned int maxSampleCount() const override;
  double distanceGoal(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st, double* distance) const override;

  /// One batch of up to `attempts` proposals: valid angles within tolerance, or false.
  bool propose(std::vector<double>& out, std::mt19937_64& rng) const;
  ArmJointSample evaluate(const std::vector<double>& angles) const;
  bool withinTolerance(const ArmJointSample& s) const;

  const Pose2& goal() const { return goal_; }
  double orientationWeight() const { return latticeGoal_->orientationWeight(); }
  std::vector<std::vector<double>> foundGoals() const;
  std::uint64_t proposals() const { return proposals_.load(std::memory_order_relaxed); }

 private:
  const ArmJointStateSpace* space_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  /// A lattice goal region with the same goal and options: the frame-distance definitions.
  std::shared_ptr<ArmGoalRegion> latticeGoal_;
  Pose2 goal_, localGoal_;
  Pose2 base_;
  GoalProposal proposal_;
  int attempts_ = 0;
  mutable ArmGoalPool<std::vector<double>> pool_;  ///< arm_sampling.hpp
  mutable std::atomic<std::uint64_t> proposals_{0};
};

/// With probability `probability` a density-guided lattice configuration toward the goal (as
/// angles), else the space's uniform sample; near / Gaussian samples are the space's own.
class DensityArmJointStateSampler : public ::ompl::base::StateSampler {
 public:
  DensityArmJointStateSampler(const ArmJointStateSpace* space, std::shared_ptr<const DensityIkSampler> sampler,
                              const Pose2& localGoal, double probability);
  void sampleUniform(::ompl::base::State* state) override;
  void sampleUniformNear(::ompl::base::State* state, const ::ompl::base::State* near, double distance) override;
  void sampleGaussian(::ompl::base::State* state, const ::ompl::base::State* mean, double stdDev) override;

 private:
  const ArmJointStateSpace* joints_;
  ::ompl::base::StateSamplerPtr uniform_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  Pose2 localGoal_;
  double probability_;
};

/// Installs DensityArmJointStateSampler on the space (the goal in the world, `base` the arm's base).
void useDensityJointStateSampler(ArmJointStateSpace& space, std::shared_ptr<const DensityIkSampler> sampler,
                                 const Pose2& goal, const Pose2& base, double probability);

// ---- planning ------------------------------------------------------------------------------

/// A planning setup in continuous joint angles: ArmJointStateSpace, ArmJointValidityChecker,
/// OMPL's DiscreteMotionValidator at ArmPlanningOptions::motionResolution (<= 0: the link
/// width), ArmJointGoalRegion. The options are the lattice setup's (arm_planning.hpp).
struct ArmJointPlanningContext {
  Arm arm;
  World world;
  std::vector<double> start;  ///< angles
  Pose2 goal;
  ArmPlanningOptions options;
  std::shared_ptr<const DensityIkSampler> sampler;
  std::shared_ptr<ArmJointStateSpace> space;
  std::shared_ptr<::ompl::geometric::SimpleSetup> setup;
  std::shared_ptr<ArmJointValidityChecker> checker;
  std::shared_ptr<ArmJointGoalRegion> goalRegion;
};

/// Throws std::invalid_argument for a non-revolute arm or a malformed start, std::runtime_error
/// for a start that collides. `sampler` may be null only with GoalProposal::Uniform and no
/// density sampling.
ArmJointPlanningContext makeArmJointPlanningContext(const Arm& arm, const World& world,
                                                    const std::vector<double>& startAngles, const Pose2& goal,
                                                    const ArmPlanningOptions& options,
                                                    std::shared_ptr<const DensityIkSampler> sampler);

/// ArmPlanSummary's fields (arm_planning.hpp) and the path in angles.
struct ArmJointPlanOutcome : ArmPlanSummary {
  std::vector<std::vector<double>> path;   ///< waypoints (angles)
  std::vector<std::vector<double>> dense;  ///< the path at the motion validator's resolution
  ArmJointSample end;        ///< the last state and its frame errors
};

/// Plans with an OMPL planner (planning.hpp's names; "dlp" is lattice-only and refused with
/// std::invalid_argument) for up to `runtime` seconds; `simplify` shortens OMPL's path.
ArmJointPlanOutcome solveArmJointPlan(ArmJointPlanningContext& context, const std::string& planner, double runtime,
                                      bool simplify = true);

/// A PNG as drawArmPlan's: map, arm along the path (start green, end orange), tip trace, goal.
void drawArmJointPlan(const ArmJointPlanningContext& context, const ArmJointPlanOutcome& outcome,
                      const std::string& pngPath, int maxPixels = 900);

}  // namespace dmg
