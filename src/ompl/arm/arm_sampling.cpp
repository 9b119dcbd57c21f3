// Density-guided goal regions and samplers for arms (see the header).
#include "dmg/ompl/arm/arm_sampling.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "dmg/core/se2.hpp"

namespace dmg {

namespace ob = ::ompl::base;

std::mt19937_64& armSamplerRng() {
  static std::atomic<std::uint64_t> counter{0};
  thread_local std::mt19937_64 rng([] {
    std::seed_seq seq{static_cast<std::uint64_t>(::ompl::RNG::getSeed()), counter.fetch_add(1) + 1};
    return std::mt19937_64(seq);
  }());
  return rng;
}

// ---- goal region ---------------------------------------------------------------------------

template <class Config>
ArmGoalRegion<Config>::ArmGoalRegion(const ob::SpaceInformationPtr& si,
                                     std::shared_ptr<const DensityIkSampler> sampler,
                                     const Pose2& goal, const ArmGoalOptions& options)
    : ob::GoalSampleableRegion(si),
      space_(&armSpaceOf<Config>(si, "ArmGoalRegion")),
      sampler_(std::move(sampler)),
      goal_(goal),
      localGoal_(options.base.inverse() * goal),
      options_(options) {
  if (!(options.positionTolerance >= 0) || !(options.orientationTolerance >= 0))
    throw std::invalid_argument("ArmGoalRegion: tolerances must be >= 0");
  if (options.proposal == GoalProposal::Density && !sampler_)
    throw std::invalid_argument("ArmGoalRegion: density proposals need a DensityIkSampler");
  weight_ = options.orientationWeight > 0 ? options.orientationWeight
            : sampler_                    ? sampler_->orientationWeight()
                                          : space_->arm().reach() / kPi;
  attempts_ = options.attempts > 0                        ? options.attempts
              : options.proposal == GoalProposal::Density ? 50
                                                          : 100000;
  setThreshold(options.positionTolerance + weight_ * options.orientationTolerance);
  // The density sampler can prove a goal unreachable; then there is nothing to sample.
  if (sampler_)
    reachable_ =
        sampler_->reachable(localGoal_, options.positionTolerance, options.orientationTolerance);
}

template <class Config>
ArmGoalSample<Config> ArmGoalRegion<Config>::evaluate(const Config& config) const {
  ArmGoalSample<Config> s;
  s.config = config;
  s.frame = options_.base * space_->endFrame(config);
  s.positionError = std::hypot(s.frame.x - goal_.x, s.frame.y - goal_.y);
  s.orientationError = std::fabs(wrapAngle(s.frame.theta - goal_.theta));
  return s;
}

template <class Config>
bool ArmGoalRegion<Config>::withinTolerance(const ArmGoalSample<Config>& s) const {
  return s.positionError <= options_.positionTolerance &&
         s.orientationError <= options_.orientationTolerance;
}

template <class Config>
bool ArmGoalRegion<Config>::propose(Config& out, std::mt19937_64& rng) const {
  if (!reachable_) return false;
  ob::State* st = si_->allocState();
  bool found = false;
  for (int i = 0; i < attempts_ && !found; ++i) {
    proposals_.fetch_add(1, std::memory_order_relaxed);
    const Config c = options_.proposal == GoalProposal::Density
                         ? space_->fromStops(sampler_->sample(localGoal_, rng).states)
                         : space_->uniformConfiguration(rng);
    if (!withinTolerance(evaluate(c)))
      continue;  // cheap forward kinematics before the collision check
    space_->fromVector(c, st);
    if (!si_->isValid(st)) continue;
    out = space_->toVector(st);  // as the state holds it (angles wrapped)
    found = true;
  }
  si_->freeState(st);
  if (found) pool_.add(out);
  return found;
}

template <class Config>
void ArmGoalRegion<Config>::sampleGoal(ob::State* st) const {
  std::mt19937_64& rng = armSamplerRng();
  Config c;
  if (propose(c, rng) || pool_.pick(rng, c)) {
    space_->fromVector(c, st);
    return;
  }
  // Nothing valid found yet: a state outside the bounds, which planners skip as invalid.
  space_->setOutOfBounds(st);
}

template <class Config>
unsigned int ArmGoalRegion<Config>::maxSampleCount() const {
  return reachable_ ? UINT_MAX : 0u;
}

template <class Config>
double ArmGoalRegion<Config>::distanceGoal(const ob::State* st) const {
  const ArmGoalSample<Config> s = evaluate(space_->toVector(st));
  return s.positionError + weight_ * s.orientationError;
}

template <class Config>
bool ArmGoalRegion<Config>::isSatisfied(const ob::State* st) const {
  return isSatisfied(st, nullptr);
}

template <class Config>
bool ArmGoalRegion<Config>::isSatisfied(const ob::State* st, double* distance) const {
  if (!si_->getStateSpace()->satisfiesBounds(st)) {
    if (distance) *distance = std::numeric_limits<double>::infinity();
    return false;
  }
  const ArmGoalSample<Config> s = evaluate(space_->toVector(st));
  if (distance) *distance = s.positionError + weight_ * s.orientationError;
  return withinTolerance(s);
}

template class ArmGoalRegion<std::vector<int>>;
template class ArmGoalRegion<std::vector<double>>;

// ---- state samplers ------------------------------------------------------------------------

namespace {
const ArmSpaceBase* armSpaceBase(const ob::StateSpace* space, const char* who) {
  const auto* arm = dynamic_cast<const ArmSpaceBase*>(space);
  if (!arm)
    throw std::invalid_argument(std::string(who) + ": the state space must be an arm space");
  return arm;
}
}  // namespace

DensityArmStateSampler::DensityArmStateSampler(const ob::StateSpace* space,
                                               std::shared_ptr<const DensityIkSampler> sampler,
                                               const Pose2& localGoal, double probability)
    : ob::StateSampler(space),
      arm_(armSpaceBase(space, "DensityArmStateSampler")),
      uniform_(space->allocDefaultStateSampler()),
      sampler_(std::move(sampler)),
      localGoal_(localGoal),
      probability_(probability) {
  if (!sampler_) throw std::invalid_argument("DensityArmStateSampler: no DensityIkSampler");
  if (!(probability >= 0 && probability <= 1))
    throw std::invalid_argument("DensityArmStateSampler: probability must be in [0, 1]");
}

void DensityArmStateSampler::sampleUniform(ob::State* state) {
  if (probability_ > 0 && rng_.uniform01() < probability_)
    arm_->stateFromStops(sampler_->sample(localGoal_, armSamplerRng()).states, state);
  else
    uniform_->sampleUniform(state);
}

void DensityArmStateSampler::sampleUniformNear(ob::State* state, const ob::State* near,
                                               double distance) {
  uniform_->sampleUniformNear(state, near, distance);
}

void DensityArmStateSampler::sampleGaussian(ob::State* state, const ob::State* mean,
                                            double stdDev) {
  uniform_->sampleGaussian(state, mean, stdDev);
}

DensityArmValidStateSampler::DensityArmValidStateSampler(
    const ob::SpaceInformation* si, std::shared_ptr<const DensityIkSampler> sampler,
    const Pose2& localGoal, double probability)
    : ob::ValidStateSampler(si),
      sampler_(si->getStateSpace().get(), std::move(sampler), localGoal, probability) {
  name_ = "density_arm";
}

bool DensityArmValidStateSampler::sample(ob::State* state) {
  for (unsigned int i = 0; i < attempts_; ++i) {
    sampler_.sampleUniform(state);
    if (si_->isValid(state)) return true;
  }
  return false;
}

bool DensityArmValidStateSampler::sampleNear(ob::State* state, const ob::State* near,
                                             double distance) {
  for (unsigned int i = 0; i < attempts_; ++i) {
    sampler_.sampleUniformNear(state, near, distance);
    if (si_->isValid(state)) return true;
  }
  return false;
}

void useDensityStateSampler(ob::StateSpace& space, std::shared_ptr<const DensityIkSampler> sampler,
                            const Pose2& goal, const Pose2& base, double probability) {
  armSpaceBase(&space, "useDensityStateSampler");  // fail here rather than in a planner thread
  const Pose2 local = base.inverse() * goal;
  space.setStateSamplerAllocator(
      [sampler, local, probability](const ob::StateSpace* s) -> ob::StateSamplerPtr {
        return std::make_shared<DensityArmStateSampler>(s, sampler, local, probability);
      });
}

void useDensityValidStateSampler(ob::SpaceInformation& si,
                                 std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                                 const Pose2& base, double probability) {
  armSpaceBase(si.getStateSpace().get(), "useDensityValidStateSampler");
  const Pose2 local = base.inverse() * goal;
  si.setValidStateSamplerAllocator(
      [sampler, local, probability](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
        return std::make_shared<DensityArmValidStateSampler>(s, sampler, local, probability);
      });
}

}  // namespace dmg
