// Shared objects used from 8 threads give the answers of one thread: the SE(2) grid-first
// validity checker and its swept motion check, the density IK sampler, and the density-guided state
// samplers of the lattice and joint-angle arm spaces (one sampler per thread, as OMPL gives each
// planner thread its own, over a shared DensityIkSampler and checker). OMPL's parallel planners
// (pRRT, PRM, CForest) call these concurrently. scripts/check-tsan.sh runs this test under
// ThreadSanitizer, which also reports any data race the comparisons cannot see.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/arm/arm_ik.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/arm/arm_planning.hpp"
#include "dmg/ompl/arm/arm_sampling.hpp"
#include "dmg/ompl/arm/joint_angle_state_space.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/planning.hpp"

namespace {

namespace ob = ::ompl::base;

constexpr int kThreads = 8;
const std::string kMaps = std::string(DMG_SOURCE_DIR) + "/maps/";
// The arm planning tests' goal frame (below the block on the right of obstacles.yaml) and a
// revolute start that is free (straight along x would pass through the block).
const dmg::Pose2 kArmGoal{1.0, -1.3, -0.8};
const std::vector<int> kRevoluteStart{15, 0, 0, 0, 0, 0};

template <class Body>
void inThreads(Body body) {
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back(body, t);
  for (std::thread& t : threads) t.join();
}

std::shared_ptr<const dmg::DensityIkSampler> revoluteSampler() {
  static const auto sampler = [] {
    dmg::IkOptions o;
    o.cachePath = std::string(DMG_BINARY_DIR) + "/test_thread_safety_revolute6.tails";
    o.progress = false;
    return std::make_shared<const dmg::DensityIkSampler>(
        dmg::loadArm(kMaps + "arms/revolute6.yaml"), o);
  }();
  return sampler;
}

dmg::World armObstacles() { return dmg::loadWorld(kMaps + "arms/obstacles.yaml"); }

/// The bug trap's grid at a coarse cell, so that the band (answered by the exact check) is a
/// good share of the states.
std::shared_ptr<const dmg::OverlapGrid> coarseGrid(const dmg::Problem& p) {
  dmg::CspaceOptions o;
  o.cell = 0.1;
  o.orientations = 36;
  o.storeOverlap = false;
  o.progress = false;
  o.threads = 2;
  return std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(p.world, p.robot, p.bounds, o));
}

TEST(ThreadSafety, GridValidityCheckerGivesTheAnswersOfOneThread) {
  const dmg::Problem p = dmg::loadProblem(kMaps + "worlds/bugtrap.cfg");
  auto grid = coarseGrid(p);
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(p.bounds));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const dmg::GridValidityChecker checker(si, grid, p.world, p.robot);

  // Uniform states, and states next to the walls of the trap, where the band sends them to the
  // exact check.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(p.bounds.minX, p.bounds.maxX),
      y(p.bounds.minY, p.bounds.maxY), theta(-3.14159, 3.14159), near(-0.4, 0.4);
  std::vector<std::array<double, 3>> poses;
  for (int i = 0; i < 3000; ++i) poses.push_back({x(rng), y(rng), theta(rng)});
  for (const dmg::Point2& v : p.world.obstacles.front().outer)
    for (int i = 0; i < 100; ++i) poses.push_back({v.x + near(rng), v.y + near(rng), theta(rng)});

  auto answers = [&](std::size_t first) {
    std::vector<std::pair<bool, dmg::GridValidityChecker::Source>> out(poses.size());
    ob::State* s = space->allocState();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const std::size_t i = (first + k) % poses.size();
      auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      se2->setXY(poses[i][0], poses[i][1]);
      se2->setYaw(poses[i][2]);
      const bool valid = checker.isValid(s);
      dmg::GridValidityChecker::Source source{};
      EXPECT_EQ(checker.check(poses[i][0], poses[i][1], poses[i][2], &source), valid);
      out[i] = {valid, source};
    }
    space->freeState(s);
    return out;
  };
  const auto one = answers(0);
  std::vector<std::vector<std::pair<bool, dmg::GridValidityChecker::Source>>> many(kThreads);
  inThreads([&](int t) {
    many[static_cast<std::size_t>(t)] =
        answers(poses.size() * static_cast<std::size_t>(t) / kThreads);
  });
  for (int t = 0; t < kThreads; ++t)
    EXPECT_EQ(many[static_cast<std::size_t>(t)], one) << "thread " << t;

  // The atomic counters lose no answer: two per state (isValid and check) in 1 + 8 runs.
  EXPECT_EQ(checker.gridAnswers() + checker.exactAnswers(), 2u * poses.size() * (1 + kThreads));
  std::size_t fcl = 0;
  for (const auto& a : one) fcl += a.second == dmg::GridValidityChecker::Source::Exact;
  EXPECT_GT(fcl, 0u) << "no state reached the exact check: the test would not exercise the band";
}

// The swept motion check and clearance over one shared checker and validator: motions (with
// their lastValid fraction) and clearances from 8 threads equal those of one thread. The
// motions run along the trap's walls, so the band's exact clearances are exercised.
TEST(ThreadSafety, SweptMotionValidatorGivesTheAnswersOfOneThread) {
  const dmg::Problem p = dmg::loadProblem(kMaps + "worlds/bugtrap.cfg");
  auto grid = coarseGrid(p);
  auto space = std::make_shared<ob::SE2StateSpace>();
  space->setBounds(dmg::realVectorBounds(p.bounds));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto checker = std::make_shared<dmg::GridValidityChecker>(si, grid, p.world, p.robot);
  si->setStateValidityChecker(checker);
  dmg::useSweptMotionValidation(*si, checker);
  si->setup();
  const ob::MotionValidator& validator = *si->getMotionValidator();

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> near(-0.6, 0.6), theta(-3.14159, 3.14159);
  std::vector<std::array<double, 6>> motions;
  const dmg::Ring& wall = p.world.obstacles.front().outer;
  for (int i = 0; i < 400; ++i) {
    const dmg::Point2 v = wall[static_cast<std::size_t>(i) % wall.size()];
    motions.push_back({v.x + near(rng), v.y + near(rng), theta(rng), v.x + near(rng),
                       v.y + near(rng), theta(rng)});
  }
  struct Answer {
    bool valid;
    double lastValid, clearance;
    bool operator==(const Answer& o) const {
      return valid == o.valid && lastValid == o.lastValid && clearance == o.clearance;
    }
  };
  auto answers = [&](std::size_t first) {
    std::vector<Answer> out(motions.size());
    ob::State *a = space->allocState(), *b = space->allocState(), *last = space->allocState();
    for (std::size_t k = 0; k < motions.size(); ++k) {
      const std::size_t i = (first + k) % motions.size();
      const auto& m = motions[i];
      a->as<ob::SE2StateSpace::StateType>()->setXY(m[0], m[1]);
      a->as<ob::SE2StateSpace::StateType>()->setYaw(m[2]);
      b->as<ob::SE2StateSpace::StateType>()->setXY(m[3], m[4]);
      b->as<ob::SE2StateSpace::StateType>()->setYaw(m[5]);
      std::pair<ob::State*, double> lastValid{last, -1.0};
      const bool valid = validator.checkMotion(a, b, lastValid);
      out[i] = {valid, valid ? 1.0 : lastValid.second, checker->clearance(a)};
    }
    for (ob::State* st : {a, b, last}) space->freeState(st);
    return out;
  };
  const auto one = answers(0);
  std::vector<std::vector<Answer>> many(kThreads);
  inThreads([&](int t) {
    many[static_cast<std::size_t>(t)] =
        answers(motions.size() * static_cast<std::size_t>(t) / kThreads);
  });
  for (int t = 0; t < kThreads; ++t)
    EXPECT_TRUE(many[static_cast<std::size_t>(t)] == one) << "thread " << t;
  std::size_t valid = 0;
  for (const Answer& a : one) valid += a.valid;
  EXPECT_GT(valid, 0u);
  EXPECT_LT(valid, one.size());
  const auto* swept = dynamic_cast<const dmg::SweptMotionValidator*>(&validator);
  ASSERT_NE(swept, nullptr);
  EXPECT_GT(swept->boundQueries(), 0u) << "no motion reached the band's clearances";
}

TEST(ThreadSafety, DensityIkSamplerGivesTheSamplesOfOneThread) {
  const auto sampler = revoluteSampler();
  const std::vector<dmg::Pose2> goals = {
      kArmGoal, {0.5, 0.8, 1.0}, {-1.2, 0.3, 2.5}, {0.9, 0.0, 0.0}};
  constexpr int kSeeds = 64;
  auto run = [&](int seed) {
    std::mt19937_64 rng(500 + seed);
    return sampler->sample(goals[static_cast<std::size_t>(seed) % goals.size()], rng).states;
  };
  std::vector<std::vector<int>> one(kSeeds), many(kSeeds);
  for (int i = 0; i < kSeeds; ++i) one[static_cast<std::size_t>(i)] = run(i);
  inThreads([&](int t) {
    for (int i = t; i < kSeeds; i += kThreads) many[static_cast<std::size_t>(i)] = run(i);
  });
  EXPECT_EQ(many, one);
}

TEST(ThreadSafety, LatticeDensitySamplersShareTheirSamplerAndChecker) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto sampler = revoluteSampler();
  const dmg::ArmPlanningContext<dmg::ArmStateSpace> c =
      dmg::makeArmPlanningContext<dmg::ArmStateSpace>(dmg::loadArm(kMaps + "arms/revolute6.yaml"),
                                                      armObstacles(), kRevoluteStart, kArmGoal, {},
                                                      sampler);
  const dmg::ArmStateSpace& space = *c.space;
  const ob::SpaceInformation* si = c.setup->getSpaceInformation().get();
  // Per thread: states from DensityArmStateSampler with the checker's answer, and states from
  // DensityArmValidStateSampler (valid by contract when sample() succeeds).
  std::vector<std::vector<std::pair<std::vector<int>, bool>>> states(kThreads);
  std::vector<std::vector<std::vector<int>>> valid(kThreads);
  inThreads([&](int t) {
    dmg::DensityArmStateSampler stateSampler(&space, sampler, kArmGoal, 0.5);
    dmg::DensityArmValidStateSampler validSampler(si, sampler, kArmGoal, 0.5);
    ob::State* st = space.allocState();
    for (int i = 0; i < 100; ++i) {
      stateSampler.sampleUniform(st);
      states[static_cast<std::size_t>(t)].emplace_back(space.toVector(st), c.checker->isValid(st));
    }
    for (int i = 0; i < 20; ++i)
      if (validSampler.sample(st)) valid[static_cast<std::size_t>(t)].push_back(space.toVector(st));
    space.freeState(st);
  });
  ob::State* st = space.allocState();
  std::size_t validCount = 0;
  for (int t = 0; t < kThreads; ++t) {
    for (const auto& [config, answer] : states[static_cast<std::size_t>(t)]) {
      space.fromVector(config, st);
      EXPECT_EQ(c.checker->isValid(st), answer) << "thread " << t;
    }
    for (const auto& config : valid[static_cast<std::size_t>(t)]) {
      space.fromVector(config, st);
      EXPECT_TRUE(c.checker->isValid(st)) << "thread " << t;
      ++validCount;
    }
  }
  space.freeState(st);
  EXPECT_GT(validCount, 0u);
}

TEST(ThreadSafety, JointDensitySamplersShareTheirSamplerAndChecker) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto sampler = revoluteSampler();
  const dmg::Arm arm = dmg::loadArm(kMaps + "arms/revolute6.yaml");
  const dmg::ArmJointStateSpace angles(arm);
  const dmg::ArmPlanningContext<dmg::ArmJointStateSpace> c =
      dmg::makeArmPlanningContext<dmg::ArmJointStateSpace>(
          arm, armObstacles(), angles.anglesOf(kRevoluteStart), kArmGoal, {}, sampler);
  const dmg::ArmJointStateSpace& space = *c.space;
  std::vector<std::vector<std::pair<std::vector<double>, bool>>> states(kThreads);
  inThreads([&](int t) {
    dmg::DensityArmStateSampler jointSampler(&space, sampler, kArmGoal, 0.5);
    ob::State* st = space.allocState();
    ob::State* near = space.allocState();
    for (int i = 0; i < 100; ++i) {
      jointSampler.sampleUniform(st);
      states[static_cast<std::size_t>(t)].emplace_back(space.toVector(st), c.checker->isValid(st));
      jointSampler.sampleUniformNear(near, st, 0.3);
      states[static_cast<std::size_t>(t)].emplace_back(space.toVector(near),
                                                       c.checker->isValid(near));
    }
    space.freeState(near);
    space.freeState(st);
  });
  ob::State* st = space.allocState();
  for (int t = 0; t < kThreads; ++t)
    for (const auto& [config, answer] : states[static_cast<std::size_t>(t)]) {
      space.fromVector(config, st);
      EXPECT_EQ(c.checker->isValid(st), answer) << "thread " << t;
    }
  space.freeState(st);
}

}  // namespace
