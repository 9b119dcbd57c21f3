// Continuous joint angles for revolute arms (joint_angle_state_space.hpp), planned by the one arm
// planning stack (arm_planning.hpp): the lattice conversions and
// forward kinematics against Arm::forward, the space's metric and its motion bound against
// link displacements measured here, validity against an exact reference sharing no code with
// the library (tests/support/arm_reference.hpp) and against the lattice checker, the density-guided
// goal region and sampler, planning with RRTConnect among the bundled obstacles, and the
// `dmg plan-arm --continuous` command with its refusal of VGT arms.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "dmg/core/grid.hpp"  // kTwoPi
#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"
#include "support/arm_reference.hpp"
#include "support/cli_run.hpp"

namespace {

namespace ob = ::ompl::base;
namespace armref = dmg::test::armref;

const std::string kArms = std::string(DMG_SOURCE_DIR) + "/maps/arms/";
// The lattice planning tests' goal (tests/ompl/arm/test_arm_planning.cpp), below the block on the
// right.
const dmg::Pose2 kGoal{1.0, -1.3, -0.8};
// The revolute arm's start: straight up (joint 0 at stop 15 of 60). Straight along x (all
// stops 0) it would pass through the block.
const std::vector<int> kStartStops{15, 0, 0, 0, 0, 0};

dmg::Arm revolute() { return dmg::loadArm(kArms + "revolute6.yaml"); }
dmg::World obstacles() { return dmg::loadWorld(kArms + "obstacles.yaml"); }

std::shared_ptr<const dmg::DensityIkSampler> revoluteSampler() {
  static const auto sampler = [] {
    dmg::IkOptions o;
    o.cachePath = std::string(DMG_BINARY_DIR) + "/test_joint_angle_state_space_revolute6.tails";
    o.progress = false;
    return std::make_shared<const dmg::DensityIkSampler>(revolute(), o);
  }();
  return sampler;
}

dmg::ArmPlanningContext<dmg::ArmJointStateSpace> jointContext(
    const dmg::ArmPlanningOptions& o = {}) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const dmg::ArmJointStateSpace space(revolute());
  return dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(
      revolute(), obstacles(), space.anglesOf(kStartStops), kGoal, o, revoluteSampler());
}

std::vector<int> randomStops(const dmg::ArmJointStateSpace& s, std::mt19937_64& rng) {
  std::vector<int> v(static_cast<std::size_t>(s.joints()));
  for (int j = 0; j < s.joints(); ++j)
    v[static_cast<std::size_t>(j)] = static_cast<int>(rng() % s.stopsOf(j));
  return v;
}

std::vector<double> randomAngles(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& a : v) a = u(rng);
  return v;
}

// Forward kinematics written out here: link i points along the sum of the first i + 1 angles.
dmg::Pose2 referenceForward(const dmg::Arm& arm, const std::vector<double>& angles) {
  double x = 0, y = 0, th = 0;
  std::size_t j = 0;
  for (const dmg::ArmSegment& seg : arm.segments)
    for (double L : seg.links()) {
      th += angles[j++];
      x += L * std::cos(th);
      y += L * std::sin(th);
    }
  return {x, y, th};
}

// The largest displacement of any link point between two configurations: each link moves
// rigidly (an affine map of its points), so the largest is at a corner of its rectangle.
double maxLinkDisplacement(const std::vector<dmg::ArmLink>& a, const std::vector<dmg::ArmLink>& b,
                           double w) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (double u : {0.0, 1.0})
      for (double v : {-w / 2, w / 2}) {
        auto corner = [&](const dmg::ArmLink& l) {
          const double len = std::hypot(l.b.x - l.a.x, l.b.y - l.a.y);
          const double c = std::cos(l.pose.theta), s = std::sin(l.pose.theta);
          return std::array<double, 2>{l.a.x + u * len * c - v * s, l.a.y + u * len * s + v * c};
        };
        const auto p = corner(a[i]), q = corner(b[i]);
        worst = std::max(worst, std::hypot(p[0] - q[0], p[1] - q[1]));
      }
  return worst;
}

// ---- the space -----------------------------------------------------------------------------

TEST(ArmJointStateSpace, ForwardKinematicsAtLatticeAnglesIsArmForward) {
  // revolute6 and a two-segment arm with different stop counts per segment.
  dmg::Arm mixed;
  mixed.name = "mixed";
  mixed.segments.push_back(dmg::ArmSegment::revolute({0.3, 0.25}, 12));
  mixed.segments.push_back(dmg::ArmSegment::revolute({0.2, 0.0, 0.15}, 7));
  for (const dmg::Arm& arm : {revolute(), mixed}) {
    const dmg::ArmJointStateSpace space(arm);
    std::mt19937_64 rng(3);
    for (int t = 0; t < 2000; ++t) {
      const auto stops = randomStops(space, rng);
      const auto angles = space.anglesOf(stops);
      const auto f = space.frames(angles), g = arm.frames(stops);
      ASSERT_EQ(f.size(), g.size());
      for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_NEAR(f[i].x, g[i].x, 1e-12) << arm.name << " frame " << i;
        EXPECT_NEAR(f[i].y, g[i].y, 1e-12) << arm.name << " frame " << i;
        EXPECT_NEAR(dmg::wrapAngle(f[i].theta - g[i].theta), 0.0, 1e-12)
            << arm.name << " frame " << i;
      }
      const dmg::Pose2 e = space.forward(angles), r = referenceForward(arm, angles);
      EXPECT_NEAR(e.x, r.x, 1e-12);
      EXPECT_NEAR(e.y, r.y, 1e-12);
      EXPECT_EQ(space.nearestStops(angles), stops);
    }
  }
}

TEST(ArmJointStateSpace, LatticeConversions) {
  const dmg::ArmJointStateSpace space(revolute());
  EXPECT_EQ(space.joints(), 6);
  EXPECT_EQ(space.getDimension(), 6u);
  const auto a = space.anglesOf({0, 15, 30, 45, 59, 1});
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], M_PI / 2);
  EXPECT_NEAR(std::fabs(a[2]), M_PI, 1e-15);  // ±π: 2π·30/60 rounds just below π
  EXPECT_NEAR(a[3], -M_PI / 2, 1e-15);
  EXPECT_NEAR(a[4], -dmg::kTwoPi / 60, 1e-15);
  // Nearest stops of perturbed angles, with wrapping (any finite angle).
  const double stop = dmg::kTwoPi / 60;
  const std::vector<double> near{0.4 * stop,         -0.4 * stop,  M_PI - 0.1 * stop,
                                 -M_PI + 0.1 * stop, 7 * M_PI / 2, -0.6 * stop};
  EXPECT_EQ(space.nearestStops(near), (std::vector<int>{0, 0, 30, 30, 45, 59}));
  EXPECT_THROW(space.anglesOf({0, 0, 0, 0, 0, 60}), std::invalid_argument);
  EXPECT_THROW(space.anglesOf({0, 0, 0}), std::invalid_argument);
  ob::State* s = space.allocState();
  EXPECT_THROW(space.fromVector({0, 0, 0, 0, 0, NAN}, s), std::invalid_argument);
  space.fromVector({0, 1, 2, 3, 4, -7}, s);  // wrapped into [−π, π)
  const auto v = space.toVector(s);
  EXPECT_NEAR(v[4], 4 - dmg::kTwoPi, 1e-15);
  EXPECT_NEAR(v[5], -7 + dmg::kTwoPi, 1e-15);
  EXPECT_TRUE(space.satisfiesBounds(s));
  space.freeState(s);
  // Levers: the distal length from each joint plus half the link width.
  EXPECT_NEAR(space.lever(0), 1.7 + 0.005, 1e-12);
  EXPECT_NEAR(space.lever(5), 0.4 + 0.005, 1e-12);
}

TEST(ArmJointStateSpace, InterpolationWrapsTheShortWay) {
  auto space = std::make_shared<dmg::ArmJointStateSpace>(revolute());
  ob::ScopedState<> a(space), b(space), m(space);
  space->fromVector({3.0, -3.0, 0.1, 0, 0, 0}, a.get());
  space->fromVector({-3.0, 3.0, -0.1, 0, 0, 0}, b.get());
  space->interpolate(a.get(), b.get(), 0.5, m.get());
  const auto v = space->toVector(m.get());
  // Joints 0 and 1 pass through ±π (0.28 rad the short way), not through 0 (6 rad).
  EXPECT_NEAR(std::fabs(v[0]), M_PI, 1e-12);
  EXPECT_NEAR(std::fabs(v[1]), M_PI, 1e-12);
  EXPECT_NEAR(v[2], 0.0, 1e-12);
  EXPECT_TRUE(space->satisfiesBounds(m.get()));
  const double gap = dmg::kTwoPi - 6.0;
  const double expected = (space->lever(0) + space->lever(1)) * gap + space->lever(2) * 0.2;
  EXPECT_NEAR(space->distance(a.get(), b.get()), expected, 1e-12);
  for (double t : {0.25, 0.75}) {
    space->interpolate(a.get(), b.get(), t, m.get());
    EXPECT_GT(std::fabs(space->toVector(m.get())[0]), 3.0) << t;
  }
}

TEST(ArmJointStateSpace, DistanceIsAMetric) {
  auto space = std::make_shared<dmg::ArmJointStateSpace>(revolute());
  std::mt19937_64 rng(5);
  ob::ScopedState<> a(space), b(space), c(space);
  for (int t = 0; t < 5000; ++t) {
    space->fromVector(randomAngles(6, rng), a.get());
    space->fromVector(randomAngles(6, rng), b.get());
    space->fromVector(randomAngles(6, rng), c.get());
    const double ab = space->distance(a.get(), b.get()), bc = space->distance(b.get(), c.get());
    const double ac = space->distance(a.get(), c.get());
    EXPECT_LE(ac, ab + bc + 1e-12);
    EXPECT_DOUBLE_EQ(ab, space->distance(b.get(), a.get()));
    EXPECT_GT(ab, 0.0);
    EXPECT_LE(ab, space->getMaximumExtent() + 1e-12);
    EXPECT_EQ(space->distance(a.get(), a.get()), 0.0);
  }
}

// The header's claim: the distance bounds every link point's displacement, so the states a
// DiscreteMotionValidator checks are within the resolution of each other.
TEST(ArmJointStateSpace, DistanceBoundsLinkDisplacementAndSetsTheResolution) {
  dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
  const auto& space = c.space;
  const double w = c.options.linkWidth;
  EXPECT_DOUBLE_EQ(space->motionResolution(), w);
  EXPECT_NEAR(space->getLongestValidSegmentLength(), w, 1e-15);
  std::mt19937_64 rng(9);
  ob::ScopedState<> a(space), b(space), p(space), q(space);
  double tightest = 0;
  for (int t = 0; t < 300; ++t) {
    const auto va = randomAngles(6, rng);
    auto vb = randomAngles(6, rng);
    if (t % 2) {  // short motions too, of one or two joints
      vb = va;
      vb[rng() % 6] += 0.3;
      vb[rng() % 6] -= 0.05;
    }
    space->fromVector(va, a.get());
    space->fromVector(vb, b.get());
    const double d = space->distance(a.get(), b.get());
    const double moved = maxLinkDisplacement(c.checker->links(space->toVector(a.get())),
                                             c.checker->links(space->toVector(b.get())), w);
    EXPECT_LE(moved, d + 1e-12);
    tightest = std::max(tightest, moved / d);
    const unsigned n = space->validSegmentCount(a.get(), b.get());
    EXPECT_EQ(n, static_cast<unsigned>(std::ceil(d / w)));
    space->copyState(p.get(), a.get());
    for (unsigned j = 1; j <= n; ++j) {
      space->interpolate(a.get(), b.get(), static_cast<double>(j) / n, q.get());
      const double step = maxLinkDisplacement(c.checker->links(space->toVector(p.get())),
                                              c.checker->links(space->toVector(q.get())), w);
      ASSERT_LE(step, w + 1e-12) << "trial " << t << " step " << j << " of " << n;
      space->copyState(p.get(), q.get());
    }
  }
  // Not vacuous: some motions come within a factor 2 of the bound.
  EXPECT_GT(tightest, 0.5);
}

TEST(ArmJointStateSpace, RefusesArmsThatAreNotRevolute) {
  const dmg::Arm vgt = dmg::loadArm(kArms + "vgt12.yaml");
  try {
    dmg::ArmJointStateSpace space(vgt);
    FAIL() << "a VGT arm was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("binary_vgt"), std::string::npos) << m;
    EXPECT_NE(m.find("revolute"), std::string::npos) << m;
  }
  dmg::Arm mixed;
  mixed.name = "mixed";
  mixed.segments.push_back(dmg::ArmSegment::revolute({0.3, 0.25}, 12));
  mixed.segments.push_back(dmg::ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2));
  EXPECT_THROW(dmg::ArmJointStateSpace{mixed}, std::invalid_argument);
  EXPECT_THROW(dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(
                   vgt, obstacles(), std::vector<double>(12, 0.0), kGoal, {}, nullptr),
               std::invalid_argument);
  EXPECT_THROW(dmg::ArmJointStateSpace(revolute(), 0.0), std::invalid_argument);
}

// ---- validity ------------------------------------------------------------------------------

TEST(ArmJointValidityChecker, AgreesWithAnExactReferenceOnAndOffTheLattice) {
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
  // The reference shares no code with the library (tests/support/arm_reference.hpp): its own
  // reading of the two files, forward kinematics and exact polygon tests.
  const armref::RevoluteArm reference(kArms + "revolute6.yaml");
  const std::vector<armref::Ring> refObstacles = armref::readObstacles(kArms + "obstacles.yaml");
  const double w = c.options.linkWidth;
  // The lattice setup (its own ArmStateSpace over the same checker code, so not independent):
  // the joint space must give the lattice's answers at lattice angles.
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> lattice =
      dmg::makeArmPlanningContext<dmg::ArmStateSpace>(revolute(), obstacles(), kStartStops, kGoal,
                                                      {}, revoluteSampler());
  std::mt19937_64 rng(17);
  int valid = 0, obstacle = 0, self = 0, differ = 0, differLattice = 0;
  for (int t = 0; t < 10000; ++t) {
    const auto stops = randomStops(*c.space, rng);
    const armref::Verdict v = reference.check(reference.anglesOf(stops), refObstacles, w);
    const bool got = c.checker->check(c.space->anglesOf(stops));
    const bool latticeAnswer = lattice.checker->check(stops);
    differ += v.valid() != got;
    differLattice += latticeAnswer != got;
    if ((v.valid() != got || latticeAnswer != got) && differ + differLattice <= 5) {
      std::string why, whyLattice;
      c.checker->check(c.space->anglesOf(stops), &why);
      lattice.checker->check(stops, &whyLattice);
      std::string at;
      for (int k : stops) at += std::to_string(k) + " ";
      ADD_FAILURE() << "stops " << at << ": reference " << (v.valid() ? "valid" : "invalid")
                    << (v.obstacle ? " (obstacle)" : "") << (v.self ? " (self)" : "")
                    << ", joint space " << (got ? "valid" : "invalid: " + why) << ", lattice "
                    << (latticeAnswer ? "valid" : "invalid: " + whyLattice);
    }
    valid += v.valid();
    obstacle += v.obstacle;
    self += !v.obstacle && v.self;
  }
  EXPECT_EQ(differ, 0) << "lattice angles: the joint space's checker against the exact reference";
  EXPECT_EQ(differLattice, 0)
      << "lattice angles: the joint space's checker against the lattice checker";
  // All three answers occur, so the comparison means something.
  EXPECT_GT(valid, 1000);
  EXPECT_GT(obstacle, 200);  // the two obstacles are small: ~4%
  EXPECT_GT(self, 1000);
  std::printf(
      "[ info ] 10^4 lattice configurations (reference): %d valid, %d hit obstacles, %d "
      "self-collide only\n",
      valid, obstacle, self);
  // Off the lattice: uniform angles, where no lattice table can hide a bug of the continuous
  // kinematics.
  int offValid = 0, offObstacle = 0, offSelf = 0, offDiffer = 0;
  for (int t = 0; t < 10000; ++t) {
    const std::vector<double> a = randomAngles(c.space->joints(), rng);
    const armref::Verdict v = reference.check(a, refObstacles, w);
    offDiffer += v.valid() != c.checker->check(a);
    offValid += v.valid();
    offObstacle += v.obstacle;
    offSelf += !v.obstacle && v.self;
  }
  EXPECT_EQ(offDiffer, 0)
      << "uniform angles: the joint space's checker against the exact reference";
  EXPECT_GT(offValid, 1000);
  EXPECT_GT(offObstacle, 200);
  EXPECT_GT(offSelf, 1000);
  std::printf(
      "[ info ] 10^4 uniform angle vectors (reference): %d valid, %d hit obstacles, %d "
      "self-collide only\n",
      offValid, offObstacle, offSelf);
  // Through OMPL states too, and off the lattice the same links are produced.
  ob::ScopedState<> s(c.space);
  c.space->fromVector(c.start, s.get());
  EXPECT_TRUE(c.checker->isValid(s.get()));
  const auto links = c.checker->links(c.start);
  const auto ref = lattice.checker->body().links(kStartStops);
  ASSERT_EQ(links.size(), ref.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    EXPECT_EQ(links[i].nodes, ref[i].nodes);
    EXPECT_EQ(links[i].shape, ref[i].shape);
    EXPECT_NEAR(links[i].b.x, ref[i].b.x, 1e-12);
    EXPECT_NEAR(links[i].b.y, ref[i].b.y, 1e-12);
  }
  // Straight along x the arm passes through the block; the reason is named.
  std::string why;
  EXPECT_FALSE(c.checker->check(std::vector<double>(6, 0.0), &why));
  EXPECT_NE(why.find("obstacle"), std::string::npos) << why;
  EXPECT_THROW(
      dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(
          revolute(), obstacles(), std::vector<double>(6, 0.0), kGoal, {}, revoluteSampler()),
      std::runtime_error);
}

// ---- goal and samplers ---------------------------------------------------------------------

void expectWithinTolerance(const dmg::ArmPlanningContext<dmg::ArmJointStateSpace>& c,
                           const std::vector<double>& angles) {
  const dmg::Pose2 end =
      c.options.base * referenceForward(c.arm, angles);  // forward kinematics here
  EXPECT_LE(std::hypot(end.x - kGoal.x, end.y - kGoal.y), c.options.positionTolerance);
  EXPECT_LE(std::fabs(dmg::wrapAngle(end.theta - kGoal.theta)), c.options.orientationTolerance);
  EXPECT_TRUE(c.checker->check(angles));
}

TEST(ArmJointGoalRegion, DensitySamplesLieWithinTheTolerance) {
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
  EXPECT_TRUE(c.goalRegion->canSample());
  ob::ScopedState<> s(c.space);
  for (int i = 0; i < 20; ++i) {
    c.goalRegion->sampleGoal(s.get());
    ASSERT_TRUE(c.space->satisfiesBounds(s.get()));
    double d = -1;
    EXPECT_TRUE(c.goalRegion->isSatisfied(s.get(), &d));
    EXPECT_LE(d, c.goalRegion->getThreshold());
    EXPECT_DOUBLE_EQ(d, c.goalRegion->distanceGoal(s.get()));
    const auto a = c.space->toVector(s.get());
    expectWithinTolerance(c, a);
    // Density samples are lattice configurations.
    const auto back = c.space->anglesOf(c.space->nearestStops(a));
    for (std::size_t j = 0; j < a.size(); ++j)
      EXPECT_NEAR(dmg::wrapAngle(a[j] - back[j]), 0.0, 1e-12);
  }
  ob::ScopedState<> start(c.space);
  c.space->fromVector(c.start, start.get());
  EXPECT_FALSE(c.goalRegion->isSatisfied(start.get()));
  EXPECT_GT(c.goalRegion->distanceGoal(start.get()), 0.5);
  // The definitions are ArmGoalRegion's: weight reach/π from the sampler, threshold P + w·A.
  EXPECT_DOUBLE_EQ(c.goalRegion->orientationWeight(), revoluteSampler()->orientationWeight());
  EXPECT_DOUBLE_EQ(c.goalRegion->getThreshold(), 0.05 + c.goalRegion->orientationWeight() * 0.1);
}

TEST(ArmJointGoalRegion, UniformProposalsAndUnreachableGoals) {
  // Both outcomes of a batch of uniform proposals, each every run: one proposal in ~6.5·10^5 is
  // within tolerance (ArmJointGoalRegion.UniformProposalRateIsAsDocumented), so a batch of 50
  // almost never finds one (probability 7e-5 per batch; the seed is fixed) and one of 10^7
  // almost always does (misses with probability e^-15).
  {
    dmg::ArmPlanningOptions o;
    o.goalProposal = dmg::GoalProposal::Uniform;
    o.goalAttempts = 50;
    const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext(o);
    ob::ScopedState<> s(c.space);
    dmg::armSamplerRng().seed(3);
    for (int i = 0; i < 5; ++i) c.goalRegion->sampleGoal(s.get());
    // None found: every batch drew all its proposals and the sample is out of bounds.
    EXPECT_EQ(c.goalRegion->proposals(), 5u * 50u);
    EXPECT_FALSE(c.space->satisfiesBounds(s.get()));
    EXPECT_FALSE(c.goalRegion->isSatisfied(s.get()));
    EXPECT_TRUE(c.goalRegion->foundGoals().empty());
  }
  {
    dmg::ArmPlanningOptions o;
    o.goalProposal = dmg::GoalProposal::Uniform;
    o.goalAttempts = 10000000;
    const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext(o);
    ob::ScopedState<> s(c.space);
    dmg::armSamplerRng().seed(4);
    c.goalRegion->sampleGoal(s.get());
    // Found: a valid configuration within tolerance, the batch stopped at it.
    ASSERT_TRUE(c.space->satisfiesBounds(s.get()));
    expectWithinTolerance(c, c.space->toVector(s.get()));
    EXPECT_TRUE(c.goalRegion->isSatisfied(s.get()));
    EXPECT_TRUE(c.checker->isValid(s.get()));
    EXPECT_LT(c.goalRegion->proposals(), 10000000u);
    EXPECT_EQ(c.goalRegion->foundGoals().size(), 1u);
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto far = dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(
      revolute(), obstacles(), jointContext().start, dmg::Pose2{5, 5, 0}, {}, revoluteSampler());
  EXPECT_FALSE(far.goalRegion->canSample());
}

// docs/results.md quotes the rate of uniform joint-angle proposals within the bundled goal's
// tolerance. Counted here with the region's own evaluate/withinTolerance (the planner's test),
// importance-sampled on the end orientation, which is what makes such a proposal rare: for
// fixed a_1..a_5, a_6 ↦ θ_end = Σa is a measure-preserving bijection of the circle, so drawing
// θ_end uniformly in the window W = [θ* − 0.1, θ* + 0.1] (every hit's orientation is in W)
// and a_6 = θ_end − Σ_{i<6} a_i gives P(hit) = |W|/2π · P(hit | θ_end ∈ W), a rate 2π/|W|
// ≈ 31 times the uniform one on the same draws. Measured: 100 hits in n = 2·10^6 such draws,
// one in 6.3·10^5 uniform proposals; plain uniform draws gave 17 hits in 1.2·10^7, one in
// 7.1·10^5; together kRate = one in 6.5·10^5. The count is binomial: it must lie within 5σ
// of its mean at kRate (97, σ ≈ 9.8), i.e. in [48, 146].
TEST(ArmJointGoalRegion, UniformProposalRateIsAsDocumented) {
  constexpr double kRate = 1 / 6.5e5;  // the documented rate (docs/results.md)
  dmg::ArmPlanningOptions o;
  o.goalProposal = dmg::GoalProposal::Uniform;
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext(o);
  const long n = 2000000;
  const double window = 2 * o.orientationTolerance, boost = dmg::kTwoPi / window;
  const double p = kRate * boost, mean = n * p, sigma = std::sqrt(mean * (1 - p));
  std::atomic<long> hits{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 2; ++t)
    pool.emplace_back([&, t] {
      std::mt19937_64 rng(900 + t);
      std::uniform_real_distribution<double> u(-0.5, 0.5);
      long k = 0;
      for (long i = 0; i < n / 2; ++i) {
        std::vector<double> a = c.space->uniformConfiguration(rng);
        double sum = 0;
        for (std::size_t j = 0; j + 1 < a.size(); ++j) sum += a[j];
        a.back() = dmg::wrapAngle(kGoal.theta + window * u(rng) - sum);
        k += c.goalRegion->withinTolerance(c.goalRegion->evaluate(a));
      }
      hits += k;
    });
  for (std::thread& t : pool) t.join();
  const double rate = static_cast<double>(hits.load()) / static_cast<double>(n) / boost;
  std::printf(
      "[ info ] uniform proposals within tolerance: %ld of %ld orientation-window draws, one in "
      "%.3g "
      "uniform proposals (documented: one in %.3g)\n",
      hits.load(), n, 1 / std::max(rate, 1e-300), 1 / kRate);
  EXPECT_GE(hits.load(), mean - 5 * sigma);
  EXPECT_LE(hits.load(), mean + 5 * sigma);
}

TEST(ArmJointGoalRegion, EightThreadsSampleAndCheckConcurrently) {
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
  // A lattice checker of the same arm, map and options, for the lattice answers.
  const auto lattice = dmg::makeArmPlanningContext<dmg::ArmStateSpace>(
      revolute(), obstacles(), kStartStops, kGoal, {}, revoluteSampler());
  std::atomic<int> bad{0}, total{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      ob::State* s = c.space->allocState();
      std::mt19937_64 rng(100 + t);
      for (int i = 0; i < 4; ++i) {
        c.goalRegion->sampleGoal(s);
        ++total;
        if (!c.space->satisfiesBounds(s) || !c.goalRegion->isSatisfied(s) || !c.checker->isValid(s))
          ++bad;
        const auto stops = randomStops(*c.space, rng);
        if (c.checker->check(c.space->anglesOf(stops)) != lattice.checker->check(stops)) ++bad;
      }
      c.space->freeState(s);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(total.load(), 32);
  EXPECT_EQ(bad.load(), 0);
  EXPECT_GE(c.goalRegion->foundGoals().size(), 1u);
}

TEST(DensityArmJointStateSampler, MixesDensityAndUniformSamples) {
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
  dmg::DensityArmStateSampler all(c.space.get(), revoluteSampler(), kGoal, 1.0);
  dmg::DensityArmStateSampler none(c.space.get(), revoluteSampler(), kGoal, 0.0);
  ob::ScopedState<> s(c.space), n(c.space);
  int nearAll = 0, nearNone = 0;
  for (int i = 0; i < 40; ++i) {
    all.sampleUniform(s.get());
    EXPECT_TRUE(c.space->satisfiesBounds(s.get()));
    nearAll += c.goalRegion->distanceGoal(s.get()) < 0.2;
    none.sampleUniform(s.get());
    nearNone += c.goalRegion->distanceGoal(s.get()) < 0.2;
    // Near samples stay near (the space's own sampler).
    all.sampleUniformNear(n.get(), s.get(), 0.5);
    EXPECT_TRUE(c.space->satisfiesBounds(n.get()));
  }
  EXPECT_GE(nearAll, 28);
  EXPECT_LE(nearNone, 3);
  EXPECT_THROW(dmg::DensityArmStateSampler(c.space.get(), nullptr, kGoal, 0.5),
               std::invalid_argument);
  EXPECT_THROW(dmg::DensityArmStateSampler(c.space.get(), revoluteSampler(), kGoal, 1.5),
               std::invalid_argument);
}

// ---- planning ------------------------------------------------------------------------------

// Every state of the path at the validator's resolution is valid and within the resolution of
// the next; the path starts at the start and ends within tolerance of the goal.
void expectGoodPath(const dmg::ArmPlanningContext<dmg::ArmJointStateSpace>& c,
                    const dmg::ArmPlanOutcome<std::vector<double>>& out) {
  ASSERT_FALSE(out.dense.empty());
  EXPECT_TRUE(out.pathValid);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(out.dense.front()[j], c.start[j], 1e-12);
  const double w = c.space->motionResolution();
  for (std::size_t i = 0; i < out.dense.size(); ++i) {
    ASSERT_TRUE(c.checker->check(out.dense[i])) << "state " << i << " of " << out.dense.size();
    if (i > 0) {
      const double moved = maxLinkDisplacement(c.checker->links(out.dense[i - 1]),
                                               c.checker->links(out.dense[i]), c.options.linkWidth);
      ASSERT_LE(moved, w + 1e-12) << "state " << i;
    }
  }
  expectWithinTolerance(c, out.dense.back());
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

TEST(ArmJointPlanning, RrtConnectWithDensityGoalsReachesTheGoalFrame) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  int reached = 0;
  std::vector<double> seconds;
  for (int run = 0; run < 10; ++run) {
    ompl::RNG::setSeed(4100 + run);
    dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext();
    const dmg::ArmPlanOutcome<std::vector<double>> out = dmg::solveArmPlan(c, "rrtconnect", 10.0);
    if (!out.solved) continue;
    ++reached;
    seconds.push_back(out.solveSeconds);
    expectGoodPath(c, out);
  }
  EXPECT_GE(reached, 8);
  std::printf("[ info ] density goals: %d/10 reached, median %.3f s\n", reached, median(seconds));
}

// The baseline, measured and reported: uniformly random angles kept when within tolerance.
// On this goal about one proposal in 6.5·10^5 is (asserted in
// ArmJointGoalRegion.UniformProposalRateIsAsDocumented), so it is slower, not hopeless.
TEST(ArmJointPlanning, UniformGoalBaselineIsMeasured) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  int reached = 0;
  std::vector<double> seconds, proposals;
  for (int run = 0; run < 10; ++run) {
    ompl::RNG::setSeed(5100 + run);
    dmg::ArmPlanningOptions o;
    o.goalProposal = dmg::GoalProposal::Uniform;
    dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext(o);
    const dmg::ArmPlanOutcome<std::vector<double>> out = dmg::solveArmPlan(c, "rrtconnect", 5.0);
    proposals.push_back(static_cast<double>(out.goalProposals));
    // Holds whether or not the baseline reaches the goal: the planner asked the region for goals.
    EXPECT_GT(out.goalProposals, 0u);
    if (!out.solved) continue;
    ++reached;
    seconds.push_back(out.solveSeconds);
    expectGoodPath(c, out);
  }
  std::printf("[ info ] uniform goals: %d/10 reached, median %.3f s, median %.0f goal proposals\n",
              reached, median(seconds), median(proposals));
}

TEST(ArmJointPlanning, DensityStateSamplingAndRefusedPlanners) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  dmg::ArmPlanningOptions o;
  o.densitySamplingProbability = 0.2;
  dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c = jointContext(o);
  const dmg::ArmPlanOutcome<std::vector<double>> out = dmg::solveArmPlan(c, "rrtconnect", 10.0);
  ASSERT_TRUE(out.solved);
  expectGoodPath(c, out);
  EXPECT_THROW(dmg::solveArmPlan(c, "dlp", 1.0), std::invalid_argument);
  EXPECT_THROW(dmg::solveArmPlan(c, "nope", 1.0), std::invalid_argument);
}

// ---- the command line ----------------------------------------------------------------------

std::string planArgs(const std::string& dir, const std::string& arm, const std::string& start,
                     const std::string& extra) {
  return "plan-arm --arm " + dmg::test::quoted(kArms + arm) + " --map " +
         dmg::test::quoted(kArms + "obstacles.yaml") + " --start " + start +
         " --goal=1.0,-1.3,-0.8 --tails " + dmg::test::quoted(dir + "tails.dmgt") + " " + extra;
}

TEST(PlanArmContinuousCli, ReachesTheGoalFrameInJointAngles) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_joint_");
  const std::string png = dmg::test::quoted(dir + "a.png");
  const auto r = dmg::test::runDmg(
      dir, planArgs(dir, "revolute6.yaml", "15,0,0,0,0,0", "--continuous --json --png " + png));
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["continuous"].get<bool>());
  EXPECT_EQ(j["planner"], "rrtconnect");
  std::vector<double> last;
  for (const auto& v : j["path"].back()) last.push_back(v.get<double>());
  ASSERT_EQ(last.size(), 6u);
  const dmg::Pose2 end = referenceForward(revolute(), last);
  EXPECT_LE(std::hypot(end.x - 1.0, end.y + 1.3), 0.05 + 1e-9);
  EXPECT_LE(std::abs(dmg::wrapAngle(end.theta + 0.8)), 0.1 + 1e-9);
}

TEST(PlanArmContinuousCli, VgtArmsAndTheLatticePlannerAreRefusedClearly) {
  const std::string dir = dmg::test::testDir("dmg_plan_arm_joint_");
  auto r = dmg::test::runDmg(
      dir, planArgs(dir, "vgt12.yaml", "0,0,0,0,0,0,0,0,0,0,0,0", "--continuous"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--continuous"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("binary_vgt"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("revolute arm"), std::string::npos) << r.err;
  r = dmg::test::runDmg(
      dir, planArgs(dir, "revolute6.yaml", "15,0,0,0,0,0", "--continuous --planner dlp"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("dlp"), std::string::npos) << r.err;
}

}  // namespace
