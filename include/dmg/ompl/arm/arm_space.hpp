// What the arm planning stack asks of a state space, so that one validity checker, goal
// region, density sampler, planning context, solve and picture (arm_validity_checker.hpp,
// arm_sampling.hpp, arm_planning.hpp) serve every way of parametrising an arm.
//
// A space says only how its states become the arm's body and how the density-guided inverse
// kinematics, which works on the stop lattice, proposes its states:
//  * the configuration of a state (toVector / fromVector), a plain value the planning outcome
//    and the tests can hold;
//  * its posture (ArmPosture, dmg/arm/arm_body.hpp: the VGT states and the frames the links are
//    placed from) and its end frame;
//  * a lattice configuration from DensityIkSampler as a configuration of the space, a uniformly
//    random configuration (the goal region's baseline proposals), and a state outside the
//    bounds (the goal region's "nothing found yet");
//  * its motion model: the motion validator a planning setup installs, and the end frames it
//    checks along a motion (what a picture traces the tip through).
// Everything else (collision, goal frames, tolerances, sampling mixes, timing) is the stack's.
//
// The spaces: ArmStateSpace (lattice_state_space.hpp), one integer stop per module and lattice
// walks; ArmJointStateSpace (joint_angle_state_space.hpp), continuous joint angles of a revolute
// arm. A further space derives from its OMPL state space and ArmSpace<Config>, and is constructible
// from (const Arm&, const ArmBodyOptions&) for makeArmPlanningContext.
//
// ArmSpaceBase is the part that does not depend on the configuration type, for the parts of the
// stack that only move OMPL states (the density state samplers).
//
// Thread safety: every const method may be called from several threads at once (OMPL's
// planners check and sample from several threads); allocArmMotionValidator is called once,
// while a planning setup is built.
#pragma once

#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/State.h>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/arm_body.hpp"

namespace dmg {

class ArmLinkChecker;  // arm_validity_checker.hpp

class ArmSpaceBase {
 public:
  virtual ~ArmSpaceBase() = default;

  virtual const Arm& arm() const = 0;
  /// Sets `state` to a lattice configuration (one stop or VGT state per module, base first), as
  /// DensityIkSampler::sample gives them.
  virtual void stateFromStops(const std::vector<int>& stops, ::ompl::base::State* state) const = 0;
  /// Makes `state` one that satisfiesBounds() rejects (so that OMPL's planners skip it).
  virtual void setOutOfBounds(::ompl::base::State* state) const = 0;
  /// The motion validator of a planning setup on `si` (whose space is this one) with `checker`;
  /// `resolution` (m, <= 0: the link width) is ArmPlanningOptions::motionResolution, the most
  /// any link point may move between two checked configurations.
  virtual ::ompl::base::MotionValidatorPtr allocArmMotionValidator(
      const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const ArmLinkChecker> checker,
      double resolution) = 0;

 protected:
  ArmSpaceBase() = default;
  ArmSpaceBase(const ArmSpaceBase&) = default;
  ArmSpaceBase& operator=(const ArmSpaceBase&) = default;
};

/// The configuration-typed part: `Config` is what a state is as a value (std::vector<int> of
/// stops, std::vector<double> of angles).
template <class Config>
class ArmSpace : public ArmSpaceBase {
 public:
  using Configuration = Config;

  virtual Config toVector(const ::ompl::base::State* state) const = 0;
  /// Throws std::invalid_argument for a configuration that is not one of the space.
  virtual void fromVector(const Config& config, ::ompl::base::State* state) const = 0;
  /// What the arm's links are placed from (ArmBody::links(ArmPosture)).
  virtual ArmPosture posture(const Config& config) const = 0;
  /// The end frame in the arm's base frame (forward kinematics).
  virtual Pose2 endFrame(const Config& config) const = 0;
  /// A lattice configuration (DensityIkSampler's) as a configuration of this space.
  virtual Config fromStops(const std::vector<int>& stops) const = 0;
  /// A uniformly random configuration, drawn from `rng`.
  virtual Config uniformConfiguration(std::mt19937_64& rng) const = 0;
  /// The world end frames of the configurations `validator` (this space's, from
  /// allocArmMotionValidator) checks on the motion from `from` to `to`, in order; `body` places
  /// the arm. By default the end frame of `to` alone, for a validator that checks only states of
  /// the path at the space's resolution (OMPL's DiscreteMotionValidator).
  virtual std::vector<Pose2> checkedEndFrames(const ::ompl::base::MotionValidator& validator,
                                              const ArmBody& body, const Config& from,
                                              const Config& to) const {
    (void)validator;
    (void)from;
    return {body.options().base * endFrame(to)};
  }

  void stateFromStops(const std::vector<int>& stops, ::ompl::base::State* state) const final {
    fromVector(fromStops(stops), state);
  }
};

/// si's state space as an ArmSpace<Config>; throws std::invalid_argument naming `who` otherwise.
template <class Config>
const ArmSpace<Config>& armSpaceOf(const ::ompl::base::SpaceInformationPtr& si, const char* who) {
  const auto* space =
      si ? dynamic_cast<const ArmSpace<Config>*>(si->getStateSpace().get()) : nullptr;
  if (!space)
    throw std::invalid_argument(
        std::string(who) +
        ": the state space must be an arm space (ArmStateSpace, ArmJointStateSpace) of "
        "this configuration type");
  return *space;
}

}  // namespace dmg
