// Continuous joint angles for revolute arms (see the header).
#include "dmg/ompl/arm/arm_joint_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include "ompl/arm/detail/arm_picture.hpp"
#include "ompl/arm/detail/arm_solve.hpp"
#include "dmg/core/grid.hpp"  // kTwoPi
#include "dmg/ompl/arm/arm_state_space.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace dmg {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

namespace {

/// SO2StateSpace's range [−π, π) (its satisfiesBounds and enforceBounds).
double wrapSo2(double phi) {
  double v = std::fmod(phi, kTwoPi);
  if (v < -kPi) v += kTwoPi;
  else if (v >= kPi) v -= kTwoPi;
  return v;
}

double& angleAt(ob::State* s, int joint) {
  return s->as<ob::CompoundState>()->components[joint]->as<ob::SO2StateSpace::StateType>()->value;
}
double angleAt(const ob::State* s, int joint) {
  return s->as<ob::CompoundState>()->components[joint]->as<ob::SO2StateSpace::StateType>()->value;
}

void expectCount(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw std::invalid_argument("ArmJointStateSpace: expected " + std::to_string(want) + " " + what + ", got " +
                                std::to_string(got));
}

const ArmJointStateSpace* jointSpace(const ob::SpaceInformationPtr& si, const char* who) {
  const auto* space = si ? dynamic_cast<const ArmJointStateSpace*>(si->getStateSpace().get()) : nullptr;
  if (!space) throw std::invalid_argument(std::string(who) + ": the state space must be an ArmJointStateSpace");
  return space;
}

}  // namespace

// ---- the space -----------------------------------------------------------------------------

ArmJointStateSpace::ArmJointStateSpace(const Arm& arm, double linkWidth) : arm_(arm), width_(linkWidth) {
  if (!(std::isfinite(linkWidth) && linkWidth > 0))
    throw std::invalid_argument("ArmJointStateSpace: link width must be finite and > 0");
  std::vector<double> lengths;
  for (std::size_t s = 0; s < arm.segments.size(); ++s) {
    const ArmSegment& seg = arm.segments[s];
    if (seg.type() != ArmSegment::Type::Revolute)
      throw std::invalid_argument("ArmJointStateSpace: arm '" + arm.name + "' segment " + std::to_string(s) + " is " +
                                  seg.typeName() +
                                  "; continuous joint angles need every segment revolute (a binary VGT module has "
                                  "no joint angle: plan it on the lattice)");
    for (int m = 0; m < seg.modules(); ++m) {
      stops_.push_back(seg.stops());
      lengths.push_back(seg.links()[static_cast<std::size_t>(m)]);
    }
  }
  if (stops_.empty()) throw std::invalid_argument("ArmJointStateSpace: the arm has no joints");
  levers_.assign(lengths.size(), 0.0);
  double distal = 0;
  for (std::size_t i = lengths.size(); i-- > 0;) {
    distal += lengths[i];
    levers_[i] = distal + linkWidth / 2;
  }
  for (double r : levers_) addSubspace(std::make_shared<ob::SO2StateSpace>(), r);
  lock();
  setMotionResolution(linkWidth);
}

void ArmJointStateSpace::setMotionResolution(double metres) {
  if (!(std::isfinite(metres) && metres > 0))
    throw std::invalid_argument("ArmJointStateSpace: motion resolution must be finite and > 0");
  resolution_ = metres;
  // StateSpace::setup() makes the longest valid segment getMaximumExtent() × fraction = metres.
  setLongestValidSegmentFraction(metres / getMaximumExtent());
}

unsigned int ArmJointStateSpace::validSegmentCount(const ob::State* a, const ob::State* b) const {
  // The base class's count, ⌈distance / longest valid segment⌉, with this space's lever-weighted
  // distance: not the compound's largest count over the joints taken one at a time.
  return std::max(1u, StateSpace::validSegmentCount(a, b));
}

bool ArmJointStateSpace::satisfiesBounds(const ob::State* state) const {
  // Closed [−π, π]: SO2's own test excludes π, which its interpolation can return.
  for (int j = 0; j < joints(); ++j) {
    const double v = angleAt(state, j);
    if (!(v >= -kPi && v <= kPi)) return false;
  }
  return true;
}

std::vector<double> ArmJointStateSpace::toVector(const ob::State* state) const {
  std::vector<double> v(stops_.size());
  for (int j = 0; j < joints(); ++j) v[static_cast<std::size_t>(j)] = angleAt(state, j);
  return v;
}

void ArmJointStateSpace::fromVector(const std::vector<double>& angles, ob::State* state) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  for (int j = 0; j < joints(); ++j) {
    const double a = angles[static_cast<std::size_t>(j)];
    if (!std::isfinite(a))
      throw std::invalid_argument("ArmJointStateSpace: joint " + std::to_string(j) + " angle is not finite");
    angleAt(state, j) = wrapSo2(a);
  }
}

std::vector<double> ArmJointStateSpace::anglesOf(const std::vector<int>& stops) const {
  expectCount(stops.size(), stops_.size(), "stops");
  std::vector<double> out(stops.size());
  for (std::size_t j = 0; j < stops.size(); ++j) {
    const int K = stops_[j];
    if (stops[j] < 0 || stops[j] >= K)
      throw std::invalid_argument("ArmJointStateSpace: joint " + std::to_string(j) + " stop " +
                                  std::to_string(stops[j]) + " not in [0, " + std::to_string(K) + ")");
    out[j] = wrapSo2(kTwoPi * stops[j] / K);  // the lattice's own angle expression (ArmSegment)
  }
  return out;
}

std::vector<int> ArmJointStateSpace::nearestStops(const std::vector<double>& angles) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  std::vector<int> out(angles.size());
  for (std::size_t j = 0; j < angles.size(); ++j) {
    const int K = stops_[j];
    const long k = std::lround(wrapSo2(angles[j]) * K / kTwoPi);  // in [−K/2, K/2]
    out[j] = static_cast<int>(((k % K) + K) % K);
  }
  return out;
}

std::vector<Pose2> ArmJointStateSpace::frames(const std::vector<double>& angles) const {
  expectCount(angles.size(), stops_.size(), "joint angles");
  std::vector<Pose2> f{Pose2{}};
  f.reserve(angles.size() + 1);
  std::size_t j = 0;
  for (const ArmSegment& seg : arm_.segments)
    for (int m = 0; m < seg.modules(); ++m, ++j) f.push_back(f.back() * seg.revoluteTransformAt(m, angles[j]));
  return f;
}

Pose2 ArmJointStateSpace::forward(const std::vector<double>& angles) const { return frames(angles).back(); }

// ---- validity ------------------------------------------------------------------------------

ArmJointValidityChecker::ArmJointValidityChecker(const ob::SpaceInformationPtr& si, const PolygonSet& obstacles,
                                                 const ArmBodyOptions& options,
                                                 const ArmCheckerOptions& checkerOptions)
    : ob::StateValidityChecker(si), space_(jointSpace(si, "ArmJointValidityChecker")) {
  // The lattice checker needs a SpaceInformation over the lattice; only its geometry and
  // checkLinks are used here.
  auto latticeSi = std::make_shared<ob::SpaceInformation>(std::make_shared<ArmStateSpace>(space_->arm()));
  lattice_ = std::make_shared<ArmValidityChecker>(latticeSi, obstacles, options, checkerOptions);
  template_ = lattice_->body().links(std::vector<int>(static_cast<std::size_t>(space_->joints()), 0));
}

std::vector<Pose2> ArmJointValidityChecker::frames(const std::vector<double>& angles) const {
  std::vector<Pose2> f = space_->frames(angles);
  for (Pose2& g : f) g = lattice_->body().options().base * g;  // as ArmBody::frames
  return f;
}

std::vector<ArmLink> ArmJointValidityChecker::links(const std::vector<double>& angles) const {
  const std::vector<Pose2> f = frames(angles);
  std::vector<ArmLink> out = template_;
  // A revolute link joins its joint's frame origin to the next one (ArmBody's construction).
  for (ArmLink& l : out) {
    const Pose2& g = f[static_cast<std::size_t>(l.module)];
    const Pose2& h = f[static_cast<std::size_t>(l.module) + 1];
    l.a = {g.x, g.y};
    l.b = {h.x, h.y};
    l.pose = Pose2{g.x, g.y, std::atan2(h.y - g.y, h.x - g.x)};
  }
  return out;
}

bool ArmJointValidityChecker::check(const std::vector<double>& angles, std::string* why) const {
  return lattice_->checkLinks(links(angles), -1, why);
}

bool ArmJointValidityChecker::isValid(const ob::State* state) const {
  if (!space_->satisfiesBounds(state)) return false;
  return check(space_->toVector(state));
}

// ---- goal region ---------------------------------------------------------------------------

ArmJointGoalRegion::ArmJointGoalRegion(const ob::SpaceInformationPtr& si,
                                       std::shared_ptr<const DensityIkSampler> sampler, const Pose2& goal,
                                       const ArmGoalOptions& options)
    : ob::GoalSampleableRegion(si),
      space_(jointSpace(si, "ArmJointGoalRegion")),
      sampler_(std::move(sampler)),
      goal_(goal),
      localGoal_(options.base.inverse() * goal),
      base_(options.base),
      proposal_(options.proposal) {
  auto latticeSi = std::make_shared<ob::SpaceInformation>(std::make_shared<ArmStateSpace>(space_->arm()));
  latticeGoal_ = std::make_shared<ArmGoalRegion>(latticeSi, sampler_, goal, options);  // validates the options
  attempts_ = options.attempts > 0 ? options.attempts : proposal_ == GoalProposal::Density ? 50 : 100000;
  setThreshold(latticeGoal_->getThreshold());
}

ArmJointSample ArmJointGoalRegion::evaluate(const std::vector<double>& angles) const {
  // ArmGoalRegion::evaluate's errors, of the continuous end frame.
  ArmJointSample s;
  s.angles = angles;
  s.frame = base_ * space_->forward(angles);
  s.positionError = std::hypot(s.frame.x - goal_.x, s.frame.y - goal_.y);
  s.orientationError = std::fabs(wrapAngle(s.frame.theta - goal_.theta));
  return s;
}

bool ArmJointGoalRegion::withinTolerance(const ArmJointSample& s) const {
  IkSample k;
  k.positionError = s.positionError;
  k.orientationError = s.orientationError;
  return latticeGoal_->withinTolerance(k);
}

bool ArmJointGoalRegion::propose(std::vector<double>& out, std::mt19937_64& rng) const {
  if (!canSample()) return false;
  ob::State* st = si_->allocState();
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  bool found = false;
  for (int i = 0; i < attempts_ && !found; ++i) {
    proposals_.fetch_add(1, std::memory_order_relaxed);
    std::vector<double> a(static_cast<std::size_t>(space_->joints()));
    if (proposal_ == GoalProposal::Density)
      a = space_->anglesOf(sampler_->sample(localGoal_, rng).states);
    else
      for (double& v : a) v = angle(rng);
    if (!withinTolerance(evaluate(a))) continue;  // forward kinematics before the collision check
    space_->fromVector(a, st);
    if (!si_->isValid(st)) continue;
    out = space_->toVector(st);
    found = true;
  }
  si_->freeState(st);
  if (found) pool_.add(out);
  return found;
}

void ArmJointGoalRegion::sampleGoal(ob::State* st) const {
  std::mt19937_64& rng = armSamplerRng();
  std::vector<double> a;
  if (propose(a, rng) || pool_.pick(rng, a)) {
    space_->fromVector(a, st);
    return;
  }
  // Nothing valid found yet: a state outside the bounds, which planners skip as invalid.
  for (int j = 0; j < space_->joints(); ++j) angleAt(st, j) = 4.0;
}

unsigned int ArmJointGoalRegion::maxSampleCount() const { return latticeGoal_->maxSampleCount(); }

double ArmJointGoalRegion::distanceGoal(const ob::State* st) const {
  const ArmJointSample s = evaluate(space_->toVector(st));
  return s.positionError + orientationWeight() * s.orientationError;
}

bool ArmJointGoalRegion::isSatisfied(const ob::State* st) const { return isSatisfied(st, nullptr); }

bool ArmJointGoalRegion::isSatisfied(const ob::State* st, double* distance) const {
  if (!space_->satisfiesBounds(st)) {
    if (distance) *distance = std::numeric_limits<double>::infinity();
    return false;
  }
  const ArmJointSample s = evaluate(space_->toVector(st));
  if (distance) *distance = s.positionError + orientationWeight() * s.orientationError;
  return withinTolerance(s);
}

std::vector<std::vector<double>> ArmJointGoalRegion::foundGoals() const { return pool_.all(); }

// ---- state sampler -------------------------------------------------------------------------

DensityArmJointStateSampler::DensityArmJointStateSampler(const ArmJointStateSpace* space,
                                                         std::shared_ptr<const DensityIkSampler> sampler,
                                                         const Pose2& localGoal, double probability)
    : ob::StateSampler(space),
      joints_(space),
      // The default (compound of SO2) sampler, not allocStateSampler(), which would be this one.
      uniform_(space->allocDefaultStateSampler()),
      sampler_(std::move(sampler)),
      localGoal_(localGoal),
      probability_(probability) {
  if (!sampler_) throw std::invalid_argument("DensityArmJointStateSampler: no DensityIkSampler");
  if (!(probability >= 0 && probability <= 1))
    throw std::invalid_argument("DensityArmJointStateSampler: probability must be in [0, 1]");
}

void DensityArmJointStateSampler::sampleUniform(ob::State* state) {
  if (probability_ > 0 && rng_.uniform01() < probability_)
    joints_->fromVector(joints_->anglesOf(sampler_->sample(localGoal_, armSamplerRng()).states), state);
  else
    uniform_->sampleUniform(state);
}

void DensityArmJointStateSampler::sampleUniformNear(ob::State* state, const ob::State* near, double distance) {
  uniform_->sampleUniformNear(state, near, distance);
}

void DensityArmJointStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) {
  uniform_->sampleGaussian(state, mean, stdDev);
}

void useDensityJointStateSampler(ArmJointStateSpace& space, std::shared_ptr<const DensityIkSampler> sampler,
                                 const Pose2& goal, const Pose2& base, double probability) {
  const Pose2 local = base.inverse() * goal;
  space.setStateSamplerAllocator([sampler, local, probability](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<DensityArmJointStateSampler>(s->as<ArmJointStateSpace>(), sampler, local, probability);
  });
}

// ---- planning ------------------------------------------------------------------------------

ArmJointPlanningContext makeArmJointPlanningContext(const Arm& arm, const World& world,
                                                    const std::vector<double>& startAngles, const Pose2& goal,
                                                    const ArmPlanningOptions& options,
                                                    std::shared_ptr<const DensityIkSampler> sampler) {
  ArmJointPlanningContext c;
  c.arm = arm;
  c.world = world;
  c.goal = goal;
  c.options = options;
  c.sampler = std::move(sampler);
  c.space = std::make_shared<ArmJointStateSpace>(arm, options.linkWidth);  // throws for a VGT arm
  c.space->setMotionResolution(options.motionResolution > 0 ? options.motionResolution : options.linkWidth);
  if (options.densitySamplingProbability > 0) {
    if (!c.sampler) throw std::invalid_argument("arm joint planning: density sampling needs a DensityIkSampler");
    useDensityJointStateSampler(*c.space, c.sampler, goal, options.base, options.densitySamplingProbability);
  }
  c.setup = std::make_shared<og::SimpleSetup>(c.space);
  const ob::SpaceInformationPtr si = c.setup->getSpaceInformation();
  c.checker = std::make_shared<ArmJointValidityChecker>(si, world.obstacles, armBodyOptions(options),
                                                       armCheckerOptions(options));
  c.setup->setStateValidityChecker(c.checker);
  // OMPL's default, stated: states at the space's validSegmentCount (the resolution bound).
  si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));

  ob::ScopedState<> s(c.space);
  c.space->fromVector(startAngles, s.get());  // throws for a malformed start
  c.start = c.space->toVector(s.get());
  std::string why;
  if (!c.checker->check(c.start, &why)) throw std::runtime_error("the start configuration is invalid: " + why);
  c.setup->setStartState(s);

  c.goalRegion = std::make_shared<ArmJointGoalRegion>(si, c.sampler, goal, armGoalOptions(options));
  c.setup->setGoal(c.goalRegion);
  c.setup->setup();
  return c;
}

ArmJointPlanOutcome solveArmJointPlan(ArmJointPlanningContext& context, const std::string& plannerName, double runtime,
                                      bool simplify) {
  if (plannerName == "dlp")
    throw std::invalid_argument("planner 'dlp' plans on the stop lattice; in continuous joint angles use an OMPL "
                                "planner (rrtconnect, ...)");
  ArmJointPlanOutcome out;
  out.planner = plannerName;
  detail::ArmSolution solution =
      detail::solveArmSetup(context, makePlanner(plannerName, context.setup->getSpaceInformation()), runtime,
                            simplify, out);
  if (!solution.path) return out;
  og::PathGeometric& path = *solution.path;  // non-const: OMPL 1.5 has no const getStates()
  for (const ob::State* s : path.getStates()) out.path.push_back(context.space->toVector(s));
  og::PathGeometric dense = path;
  dense.interpolate();  // validSegmentCount per segment: the states the motion validator checks
  for (const ob::State* s : dense.getStates()) out.dense.push_back(context.space->toVector(s));
  if (!out.path.empty()) out.end = context.goalRegion->evaluate(out.path.back());
  out.solved = solution.exact && out.pathValid && !out.path.empty() && context.goalRegion->withinTolerance(out.end);
  return out;
}

void drawArmJointPlan(const ArmJointPlanningContext& context, const ArmJointPlanOutcome& outcome,
                      const std::string& pngPath, int maxPixels) {
  detail::ArmPicture picture(context.arm, context.checker->lattice().body().options(), context.world, maxPixels);
  std::vector<std::vector<ArmLink>> path;
  std::vector<Point2> trace;
  for (const auto& a : outcome.dense.empty() ? std::vector<std::vector<double>>{context.start} : outcome.dense) {
    if (!outcome.dense.empty()) path.push_back(context.checker->links(a));
    const Pose2 e = context.options.base * context.space->forward(a);
    trace.push_back({e.x, e.y});
  }
  picture.drawMotion(context.checker->links(context.start), path, trace);
  picture.drawGoal(context.goal, context.arm.reach());
  picture.write(pngPath);
}

}  // namespace dmg
