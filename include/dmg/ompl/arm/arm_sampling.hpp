// OMPL wrappers of the density-guided inverse kinematics (arm_ik.hpp, Ebert-Uphoff & Chirikjian
// 1996): a goal region that samples configurations whose end frame reaches the goal frame, and
// state samplers biased towards such configurations.
//
// Goal frames are in the world; the sampler works in the arm's base frame, so every wrapper
// takes the arm's base pose (the ArmBodyOptions::base of the validity checker) and asks the
// sampler for base⁻¹·goal.
//
// The wrappers work in any arm state space (arm_space.hpp): the sampler's lattice
// configurations become states of the space (ArmSpace::fromStops: themselves on the lattice,
// angles in ArmJointStateSpace), and the goal's frame errors come from the space's end frame.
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

#include <ompl/base/StateSampler.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "dmg/arm/arm_ik.hpp"
#include "dmg/ompl/arm/arm_space.hpp"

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
  Pose2 base;                         ///< the arm's base frame in the world
  double positionTolerance = 0.05;    ///< metres
  double orientationTolerance = 0.1;  ///< radians
  /// Weight of orientation error in distanceGoal (metres per radian); 0 = the sampler's
  /// orientationWeight(), or reach / π without a sampler.
  double orientationWeight = 0;
  GoalProposal proposal = GoalProposal::Density;
  /// Proposals per sampleGoal() call before it falls back on a goal found earlier; 0 = 50
  /// (density) or 100000 (uniform: a proposal is one forward kinematics, and few are within
  /// tolerance, so a batch is large).
  int attempts = 0;
};

/// The goals a goal region has found so far, behind a mutex because OMPL's planners sample
/// goals from several threads: propose() adds each goal it finds, and sampleGoal() falls back
/// on a random one when a batch finds none.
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

/// A configuration, its world end frame and its errors against the goal frame.
template <class Config>
struct ArmGoalSample {
  Config config;
  Pose2 frame;                  ///< world end frame
  double positionError = 0;     ///< metres
  double orientationError = 0;  ///< radians, wrapped
};

/// The goal "end frame within tolerance of g*": isSatisfied() iff position error <=
/// positionTolerance and orientation error <= orientationTolerance (the space's forward
/// kinematics); distanceGoal() = position error + weight · orientation error. sampleGoal() returns
/// valid configurations within tolerance: it draws up to `attempts` proposals — density-guided
/// lattice configurations as configurations of the space (GoalProposal::Density), or uniformly
/// random ones (GoalProposal::Uniform, the baseline) — keeping the first valid one within
/// tolerance; when there is none it returns one found earlier at random, and when there is none
/// yet, a state outside the bounds (which OMPL's PlannerInputStates skips). canSample() is false
/// when the density sampler says the goal is unreachable.
///
/// Density proposals are lattice configurations, so in a continuous space their end frames are
/// still lattice end frames: a tolerance tighter than the lattice's best error at the goal is
/// never met by them (on the bundled goal θ* = −0.8 the nearest end orientation of the 60-stop
/// revolute lattice is 0.038 rad off, so with an orientation tolerance of 0.02 density goals
/// fail and uniform ones succeed; with 0.01 m / 0.05 rad it is the other way round).
///
/// `Config` is the space's configuration type (ArmSpace<Config>); the region is defined for
/// std::vector<int> (ArmStateSpace) and std::vector<double> (ArmJointStateSpace, and any other
/// space of real coordinates).
template <class Config>
class ArmGoalRegion : public ::ompl::base::GoalSampleableRegion {
 public:
  /// `sampler` may be null only for GoalProposal::Uniform. Throws std::invalid_argument for a
  /// space that is not an ArmSpace<Config>, negative tolerances or a missing sampler.
  ArmGoalRegion(const ::ompl::base::SpaceInformationPtr& si,
                std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                const ArmGoalOptions& options = {});

  void sampleGoal(::ompl::base::State* st) const override;
  unsigned int maxSampleCount() const override;
  double distanceGoal(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st) const override;
  bool isSatisfied(const ::ompl::base::State* st, double* distance) const override;

  /// One batch of up to `attempts` proposals: a valid configuration within tolerance, or false.
  /// Found goals join the pool.
  bool propose(Config& out, std::mt19937_64& rng) const;
  /// Frame errors of a configuration (world end frame against the goal).
  ArmGoalSample<Config> evaluate(const Config& config) const;
  bool withinTolerance(const ArmGoalSample<Config>& s) const;

  const Pose2& goal() const { return goal_; }
  const ArmGoalOptions& options() const { return options_; }
  double orientationWeight() const { return weight_; }
  std::vector<Config> foundGoals() const { return pool_.all(); }
  std::uint64_t proposals() const { return proposals_.load(std::memory_order_relaxed); }

 private:
  const ArmSpace<Config>* space_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  Pose2 goal_, localGoal_;
  ArmGoalOptions options_;
  double weight_ = 0;
  int attempts_ = 0;
  bool reachable_ = true;
  mutable ArmGoalPool<Config> pool_;
  mutable std::atomic<std::uint64_t> proposals_{0};
};

extern template class ArmGoalRegion<std::vector<int>>;
extern template class ArmGoalRegion<std::vector<double>>;

/// With probability `probability` a density-guided configuration toward the goal (as a state of
/// the space), else the space's own uniform sample; near / Gaussian samples are the space's own
/// (lattice walks on ArmStateSpace, SO2 samples on ArmJointStateSpace). For RRT-family
/// planners, which sample states (not valid states). A sampler instance belongs to one thread,
/// as every OMPL sampler; the DensityIkSampler is shared.
class DensityArmStateSampler : public ::ompl::base::StateSampler {
 public:
  /// `space` must be an arm space (ArmSpaceBase); throws std::invalid_argument otherwise, for
  /// a null sampler or a probability outside [0, 1].
  DensityArmStateSampler(const ::ompl::base::StateSpace* space,
                         std::shared_ptr<const DensityIkSampler> sampler, const Pose2& localGoal,
                         double probability);
  void sampleUniform(::ompl::base::State* state) override;
  void sampleUniformNear(::ompl::base::State* state, const ::ompl::base::State* near,
                         double distance) override;
  void sampleGaussian(::ompl::base::State* state, const ::ompl::base::State* mean,
                      double stdDev) override;

 private:
  const ArmSpaceBase* arm_;
  /// The space's default sampler, not allocStateSampler(), which may be this one.
  ::ompl::base::StateSamplerPtr uniform_;
  std::shared_ptr<const DensityIkSampler> sampler_;
  Pose2 localGoal_;
  double probability_;
};

/// DensityArmStateSampler's samples, kept when valid (up to getNrAttempts() tries). For
/// PRM-family planners, which sample valid states.
class DensityArmValidStateSampler : public ::ompl::base::ValidStateSampler {
 public:
  DensityArmValidStateSampler(const ::ompl::base::SpaceInformation* si,
                              std::shared_ptr<const DensityIkSampler> sampler,
                              const Pose2& localGoal, double probability);
  bool sample(::ompl::base::State* state) override;
  bool sampleNear(::ompl::base::State* state, const ::ompl::base::State* near,
                  double distance) override;

 private:
  DensityArmStateSampler sampler_;
};

/// Installs DensityArmStateSampler on an arm space (the goal in the world, `base` the arm's base).
void useDensityStateSampler(::ompl::base::StateSpace& space,
                            std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                            const Pose2& base, double probability);
/// Installs DensityArmValidStateSampler on the SpaceInformation of an arm space.
void useDensityValidStateSampler(::ompl::base::SpaceInformation& si,
                                 std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                                 const Pose2& base, double probability);

}  // namespace dmg
