// OMPL wrappers of the density-guided inverse kinematics (arm_ik.hpp, Ebert-Uphoff & Chirikjian
// 1996): a goal region that samples configurations whose end frame reaches the goal frame, and
// state samplers biased towards such configurations.
//
// Goal frames are in the world; the sampler works in the arm's base frame, so every wrapper
// takes the arm's base pose (the ArmBodyOptions::base of the validity checker) and asks the
// sampler for base⁻¹·goal.
//
// Thread safety: every wrapper may be used from several threads at once. Random numbers come
// from a thread_local std::mt19937_64 per thread (seeded from OMPL's seed and a counter), the
// pool of goals found so far is guarded by a mutex, counters are atomic.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "dmg/arm/arm_ik.hpp"
#include "dmg/ompl/arm/arm_state_space.hpp"

namespace dmg {

/// This thread's generator for the arm samplers (seeded once per thread from
/// ompl::RNG::getSeed() and a process-wide counter, so runs with a fixed OMPL seed repeat).
std::mt19937_64& armSamplerRng();

/// How ArmGoalRegion proposes goal configurations.
enum class GoalProposal {
  Density,  ///< DensityIkSampler::sample toward the goal (the method)
  Uniform,  ///< uniformly random configurations, kept when they are within tolerance (the baseline)
};

struct ArmGoalOptions {
  Pose2 base;                          ///< the arm's base frame in the world
  double positionTolerance = 0.05;     ///< metres
  double orientationTolerance = 0.1;   ///< radians
  /// Weight of orientation error in distanceGoal (metres per radian); 0 = the sampler's
  /// orientationWeight(), or reach / π without a sampler.
  double orientationWeight = 0;
  GoalProposal proposal = GoalProposal::Density;
  /// Proposals per sampleGoal() call before it falls back on a goal found earlier; 0 = 50
  /// (density) or 100000 (uniform: a proposal costs one forward kinematics, ~0.3 µs).
  int attempts = 0;
};

/// The goals a goal region has found so far (ArmGoalRegion's configurations, ArmJointGoalRegion's
/// angles), behind a mutex because OMPL's planners sample goals from several threads: propose()
/// adds each goal it finds, and sampleGoal() falls back on a random one when a batch finds none.
template <class Config>
class ArmGoalPool {
 public:
  void add(const Config& goal) {
    std::lock_guard<std::mutex> lock(mutex_);
    goals_.push_back(goal);
  }
  /// A uniformly random goal found so far into `out`; false (rng untouched) while there is none.
  bool pick(std::mt19937_64& rng, Config& out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (goals_.empty()) return false;
    out = goals_[std::uniform_int_distribution<std::size_t>(0, goals_.size() - 1)(rng)];
    return true;
  }
  std::vector<Config> all() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return goals_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Config> goals_;
};

/// The goal "end frame within tolerance of g*": isSatisfied() iff position error <= positionTolerance
/// and orientation error <= orientationTolerance (forward kinematics); distanceGoal() = position
/// error + weight · orientation error. sampleGoal() returns valid configurations within tolerance:
/// it draws up to `attempts` proposals; when none is valid and within tolerance it returns one
/// found earlier at random, and when there is none yet, a state outside the bounds (which OMPL's
/// PlannerInputStates skips). canSample() is false when the density sampler says the goal is
/// unreachable.
class ArmGoalRegion : public ::ompl::base::GoalSampleableRegion {
 public:
  /// `sampler` may be null only for GoalProposal::Uniform. Throws std::invalid_argument for a
  /// space that is not an ArmStateSpace, negative tolerances or a missing sampler.
  ArmGoalRegion(const ::ompl::base::SpaceInformationPtr& si, std::shared_ptr<const DensityIkSampler> sampler,
                const Pose2& goal, const ArmGoalOptions& options = {});

  void sampleGoal(::ompl::base::State* st) const override;
  unsigned int maxSampleCount() const override;
  double distanceGoal(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st, double* distance) const override;

  /// One batch of up to `attempts` proposals: a valid configuration within tolerance, or false.
  /// Found goals join the pool.
  bool propose(std::vector<int>& out, std::mt19937_64& rng) const;
  /// Frame errors of a configuration (world end frame against the goal).
  IkSample evaluate(const std::vector<int>& states) const;
  bool withinTolerance(const IkSample& s) const;

  const Pose2& goal() const { return goal_; }
  const ArmGoalOptions& options() const { return options_; }
  double orientationWeight() const { return weight_; }
  std::vector<std::vector<int>> foundGoals() const;
  std::uint64_t proposals() const { return proposals_.load(std::memory_order_relaxed); }

 private:
  const ArmStateSpace* space_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  Pose2 goal_, localGoal_;
  ArmGoalOptions options_;
  double weight_ = 0;
  int attempts_ = 0;
  bool reachable_ = true;
  mutable ArmGoalPool<std::vector<int>> pool_;
  mutable std::atomic<std::uint64_t> proposals_{0};
};

/// With probability `probability` a density-guided configuration toward the goal, else uniform;
/// near/Gaussian samples are the uniform sampler's lattice walks. For RRT-family planners, which
/// sample states (not valid states).
class DensityArmStateSampler : public ArmUniformStateSampler {
 public:
  DensityArmStateSampler(const ArmStateSpace* space, std::shared_ptr<const DensityIkSampler> sampler,
                         const Pose2& localGoal, double probability);
  void sampleUniform(::ompl::base::State* state) override;

 private:
  const ArmStateSpace* arm_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  Pose2 localGoal_;
  double probability_;
};

/// DensityArmStateSampler's samples, kept when valid (up to getNrAttempts() tries).
class DensityArmValidStateSampler : public ::ompl::base::ValidStateSampler {
 public:
  DensityArmValidStateSampler(const ::ompl::base::SpaceInformation* si, std::shared_ptr<const DensityIkSampler> sampler,
                              const Pose2& localGoal, double probability);
  bool sample(::ompl::base::State* state) override;
  bool sampleNear(::ompl::base::State* state, const ::ompl::base::State* near, double distance) override;

 private:
  DensityArmStateSampler sampler_;
};

/// Installs DensityArmStateSampler on the space (the goal in the world, `base` the arm's base).
void useDensityStateSampler(ArmStateSpace& space, std::shared_ptr<const DensityIkSampler> sampler,
                            const Pose2& goal, const Pose2& base, double probability);
/// Installs DensityArmValidStateSampler on the SpaceInformation.
void useDensityValidStateSampler(::ompl::base::SpaceInformation& si, std::shared_ptr<const DensityIkSampler> sampler,
                                 const Pose2& goal, const Pose2& base, double probability);

}  // namespace dmg
