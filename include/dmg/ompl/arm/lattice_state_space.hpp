// The OMPL state space of a discretely actuated arm: one integer state per module, base first
// (the input of dmg::Arm::forward), module j in [0, statesPerModule(j)).
//
// Why a custom space and not a CompoundStateSpace of DiscreteStateSpaces: OMPL's compound
// interpolation moves every component at once, so a motion along it would switch many
// actuators together and jump across the lattice. Here a motion is a lattice walk:
//  * distance: Σ over modules of the module's lattice distance — 1 for a VGT module whose
//    state differs (any subset of its three binary actuators switches in one step), the wrapped
//    stop difference min(|a − b|, K − |a − b|) for a revolute joint with K stops;
//  * interpolate(from, to, t) takes the first round(t · distance) steps of one fixed walk from
//    `from` to `to`: modules base first, each changed completely (revolute joints one stop at a
//    time the short way round) before the next;
//  * validSegmentCount() = distance, so a motion validator sees every lattice point of a
//    motion. OMPL's DiscreteMotionValidator checks only those; the arm planning setup installs
//    ArmMotionValidator (arm_motion_validator.hpp), which also checks the continuous switching
//    motion of each step at a bounded resolution.
// The walk from b to a is not the walk from a to b reversed (hasSymmetricInterpolate() is
// false); OMPL's planners check motions in the direction the path takes them.
//
// As an ArmSpace (arm_space.hpp) a state is its configuration itself: its posture is the
// configuration with Arm::frames, its end frame Arm::forward, a density sample is already one,
// and its motion validator is ArmMotionValidator.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include <ompl/base/StateSpace.h>

#include "dmg/arm/arm.hpp"
#include "dmg/ompl/arm/arm_space.hpp"

namespace dmg {

class ArmStateSpace : public ::ompl::base::StateSpace, public ArmSpace<std::vector<int>> {
 public:
  class StateType : public ::ompl::base::State {
   public:
    int* values = nullptr;  ///< one state per module, base first
  };

  /// Throws std::invalid_argument for an arm without modules.
  explicit ArmStateSpace(const Arm& arm);
  /// The lattice does not depend on the body (makeArmPlanningContext's constructor).
  ArmStateSpace(const Arm& arm, const ArmBodyOptions& body);

  const Arm& arm() const override { return arm_; }
  int modules() const { return static_cast<int>(states_.size()); }
  int statesOf(int module) const { return states_[static_cast<std::size_t>(module)]; }
  bool wraps(int module) const { return wraps_[static_cast<std::size_t>(module)]; }

  /// Conversions; fromVector throws std::invalid_argument for a wrong size or a state out of range.
  std::vector<int> toVector(const ::ompl::base::State* state) const override;
  void fromVector(const std::vector<int>& values, ::ompl::base::State* state) const override;

  // ArmSpace (the header).
  ArmPosture posture(const std::vector<int>& values) const override;
  Pose2 endFrame(const std::vector<int>& values) const override;
  std::vector<int> fromStops(const std::vector<int>& stops) const override { return stops; }
  /// Uniform states per module.
  std::vector<int> uniformConfiguration(std::mt19937_64& rng) const override;
  /// Every module at state −1.
  void setOutOfBounds(::ompl::base::State* state) const override;
  /// With an ArmMotionValidator, the end frames of its step samples (the continuous swing of
  /// every lattice step, not straight lines between lattice points: those cut corners the arm
  /// does not); else the end frame of `to`.
  std::vector<Pose2> checkedEndFrames(const ::ompl::base::MotionValidator& validator,
                                      const ArmBody& body, const std::vector<int>& from,
                                      const std::vector<int>& to) const override;
  /// ArmMotionValidator (arm_motion_validator.hpp) at `resolution`.
  ::ompl::base::MotionValidatorPtr allocArmMotionValidator(
      const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
      double resolution) override;

  /// Lattice distance of one module between states a and b.
  int moduleDistance(int module, int a, int b) const;
  /// The whole walk from `from` to `to` as configurations (from first, to last).
  std::vector<std::vector<int>> walk(const std::vector<int>& from,
                                     const std::vector<int>& to) const;

  unsigned int getDimension() const override;
  double getMaximumExtent() const override;
  double getMeasure() const override;
  bool isDiscrete() const override { return true; }
  bool hasSymmetricInterpolate() const override { return false; }
  void enforceBounds(::ompl::base::State* state) const override;
  bool satisfiesBounds(const ::ompl::base::State* state) const override;
  void copyState(::ompl::base::State* destination,
                 const ::ompl::base::State* source) const override;
  double distance(const ::ompl::base::State* a, const ::ompl::base::State* b) const override;
  unsigned int validSegmentCount(const ::ompl::base::State* a,
                                 const ::ompl::base::State* b) const override;
  unsigned int getSerializationLength() const override;
  void serialize(void* serialization, const ::ompl::base::State* state) const override;
  void deserialize(::ompl::base::State* state, const void* serialization) const override;
  bool equalStates(const ::ompl::base::State* a, const ::ompl::base::State* b) const override;
  void interpolate(const ::ompl::base::State* from, const ::ompl::base::State* to, double t,
                   ::ompl::base::State* state) const override;
  ::ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
  ::ompl::base::State* allocState() const override;
  void freeState(::ompl::base::State* state) const override;
  void printState(const ::ompl::base::State* state, std::ostream& out) const override;
  void printSettings(std::ostream& out) const override;

  /// Moves `values` one lattice step along module `module`: a VGT module to `target`, a revolute
  /// joint one stop towards `target` the short way round. Used by the walk and the planners.
  void stepToward(int* values, int module, int target) const;

 private:
  Arm arm_;
  std::vector<int> states_;
  std::vector<bool> wraps_;  ///< revolute joints wrap around (stop K ≡ stop 0)
};

/// The uniform sampler of an ArmStateSpace: uniform states per module; "near" samples are random
/// lattice walks of at most `distance` steps (Gaussian: |N(0, stdDev)| steps).
class ArmUniformStateSampler : public ::ompl::base::StateSampler {
 public:
  explicit ArmUniformStateSampler(const ArmStateSpace* space);
  void sampleUniform(::ompl::base::State* state) override;
  void sampleUniformNear(::ompl::base::State* state, const ::ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(::ompl::base::State* state, const ::ompl::base::State* mean,
                      double stdDev) override;

 private:
  void randomWalk(::ompl::base::State* state, const ::ompl::base::State* from, int steps);
  const ArmStateSpace* arm_;
};

}  // namespace dmg
