// Density-guided goal regions and samplers for arms (see the header).
#include "dmg/ompl/arm/arm_sampling.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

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

namespace {

const ArmStateSpace* armSpace(const ob::SpaceInformationPtr& si, const char* who) {
  const auto* space = si ? dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()) : nullptr;
  if (!space) throw std::invalid_argument(std::string(who) + ": the state space must be an ArmStateSpace");
  return space;
}

std::vector<int> uniformConfiguration(const ArmStateSpace& space, std::mt19937_64& rng) {
  std::vector<int> v(static_cast<std::size_t>(space.modules()));
  for (int m = 0; m < space.modules(); ++m)
    v[static_cast<std::size_t>(m)] = std::uniform_int_distribution<int>(0, space.statesOf(m) - 1)(rng);
  return v;
}

}  // namespace

// ---- goal region ---------------------------------------------------------------------------

ArmGoalRegion::ArmGoalRegion(const ob::SpaceInformationPtr& si, std::shared_ptr<const DensityIkSampler> sampler,
                             const Pose2& goal, const ArmGoalOptions& options)
    : ob::GoalSampleableRegion(si),
      space_(armSpace(si, "ArmGoalRegion")),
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
                                          : space_->arm().reach() / 3.14159265358979323846;
  attempts_ = options.attempts > 0 ? options.attempts : options.proposal == GoalProposal::Density ? 50 : 100000;
  setThreshold(options.positionTolerance + weight_ * options.orientationTolerance);
  // The density sampler can prove a goal unreachable; then there is nothing to sample.
  if (sampler_) reachable_ = sampler_->reachable(localGoal_, options.positionTolerance, options.orientationTolerance);
}

IkSample ArmGoalRegion::evaluate(const std::vector<int>& states) const {
  IkSample s;
  s.states = states;
  s.frame = options_.base * space_->arm().forward(states);
  s.positionError = std::hypot(s.frame.x - goal_.x, s.frame.y - goal_.y);
  s.orientationError = std::fabs(wrapAngle(s.frame.theta - goal_.theta));
  return s;
}

bool ArmGoalRegion::withinTolerance(const IkSample& s) const {
  return s.positionError <= options_.positionTolerance && s.orientationError <= options_.orientationTolerance;
}

bool ArmGoalRegion::propose(std::vector<int>& out, std::mt19937_64& rng) const {
  if (!reachable_) return false;
  ob::State* st = si_->allocState();
  bool found = false;
  for (int i = 0; i < attempts_ && !found; ++i) {
    proposals_.fetch_add(1, std::memory_order_relaxed);
    std::vector<int> c = options_.proposal == GoalProposal::Density ? sampler_->sample(localGoal_, rng).states
                                                                    : uniformConfiguration(*space_, rng);
    if (!withinTolerance(evaluate(c))) continue;  // cheap forward kinematics before the collision check
    space_->fromVector(c, st);
    if (!si_->isValid(st)) continue;
    out = std::move(c);
    found = true;
  }
  si_->freeState(st);
  if (found) pool_.add(out);
  return found;
}

void ArmGoalRegion::sampleGoal(ob::State* st) const {
  std::mt19937_64& rng = armSamplerRng();
  std::vector<int> c;
  if (propose(c, rng) || pool_.pick(rng, c)) {
    space_->fromVector(c, st);
    return;
  }
  // Nothing valid found yet: a state outside the bounds, which planners skip as invalid.
  auto* v = st->as<ArmStateSpace::StateType>()->values;
  for (int m = 0; m < space_->modules(); ++m) v[m] = -1;
}

unsigned int ArmGoalRegion::maxSampleCount() const { return reachable_ ? UINT_MAX : 0u; }

double ArmGoalRegion::distanceGoal(const ob::State* st) const {
  const IkSample s = evaluate(space_->toVector(st));
  return s.positionError + weight_ * s.orientationError;
}

bool ArmGoalRegion::isSatisfied(const ob::State* st) const { return isSatisfied(st, nullptr); }

bool ArmGoalRegion::isSatisfied(const ob::State* st, double* distance) const {
  if (!space_->satisfiesBounds(st)) {
    if (distance) *distance = std::numeric_limits<double>::infinity();
    return false;
  }
  const IkSample s = evaluate(space_->toVector(st));
  if (distance) *distance = s.positionError + weight_ * s.orientationError;
  return withinTolerance(s);
}

std::vector<std::vector<int>> ArmGoalRegion::foundGoals() const { return pool_.all(); }

// ---- state samplers ------------------------------------------------------------------------

DensityArmStateSampler::DensityArmStateSampler(const ArmStateSpace* space, std::shared_ptr<const DensityIkSampler> sampler,
                                               const Pose2& localGoal, double probability)
    : ArmUniformStateSampler(space), arm_(space), sampler_(std::move(sampler)), localGoal_(localGoal),
      probability_(probability) {
  if (!sampler_) throw std::invalid_argument("DensityArmStateSampler: no DensityIkSampler");
  if (!(probability >= 0 && probability <= 1))
    throw std::invalid_argument("DensityArmStateSampler: probability must be in [0, 1]");
}

void DensityArmStateSampler::sampleUniform(ob::State* state) {
  if (probability_ > 0 && rng_.uniform01() < probability_)
    arm_->fromVector(sampler_->sample(localGoal_, armSamplerRng()).states, state);
  else
    ArmUniformStateSampler::sampleUniform(state);
}

DensityArmValidStateSampler::DensityArmValidStateSampler(const ob::SpaceInformation* si,
                                                         std::shared_ptr<const DensityIkSampler> sampler,
                                                         const Pose2& localGoal, double probability)
    : ob::ValidStateSampler(si),
      sampler_(si->getStateSpace()->as<ArmStateSpace>(), std::move(sampler), localGoal, probability) {
  if (!dynamic_cast<const ArmStateSpace*>(si->getStateSpace().get()))
    throw std::invalid_argument("DensityArmValidStateSampler: the state space must be an ArmStateSpace");
  name_ = "density_arm";
}

bool DensityArmValidStateSampler::sample(ob::State* state) {
  for (unsigned int i = 0; i < attempts_; ++i) {
    sampler_.sampleUniform(state);
    if (si_->isValid(state)) return true;
  }
  return false;
}

bool DensityArmValidStateSampler::sampleNear(ob::State* state, const ob::State* near, double distance) {
  for (unsigned int i = 0; i < attempts_; ++i) {
    sampler_.sampleUniformNear(state, near, distance);
    if (si_->isValid(state)) return true;
  }
  return false;
}

void useDensityStateSampler(ArmStateSpace& space, std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                            const Pose2& base, double probability) {
  const Pose2 local = base.inverse() * goal;
  space.setStateSamplerAllocator([sampler, local, probability](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<DensityArmStateSampler>(s->as<ArmStateSpace>(), sampler, local, probability);
  });
}

void useDensityValidStateSampler(ob::SpaceInformation& si, std::shared_ptr<const DensityIkSampler> sampler,
                                 const Pose2& goal, const Pose2& base, double probability) {
  const Pose2 local = base.inverse() * goal;
  si.setValidStateSamplerAllocator([sampler, local, probability](const ob::SpaceInformation* s) -> ob::ValidStateSamplerPtr {
    return std::make_shared<DensityArmValidStateSampler>(s, sampler, local, probability);
  });
}

}  // namespace dmg
