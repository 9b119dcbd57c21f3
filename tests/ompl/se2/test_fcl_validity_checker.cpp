// The FCL-only OMPL state validity checker: bounds, answers, counter, and thread safety
// (8 threads on one checker give the answers of one thread; run under DMG_SANITIZE_THREAD).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "dmg/ompl/se2/fcl_validity_checker.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "support/random_polygons.hpp"

namespace {

namespace ob = ompl::base;
using dmg::test::kTestPi;

ob::SpaceInformationPtr makeSpace(std::shared_ptr<ob::SE2StateSpace> space, double size) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(size);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  return si;
}

dmg::FclCollisionChecker randomChecker() {
  std::mt19937_64 rng(21);
  return {dmg::test::randomWorld(rng, 40, 30.0, 0.5, 3.0), dmg::test::lRobot()};
}

void setState(ob::State* state, double x, double y, double theta) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(x, y);
  s->setYaw(theta);
}

TEST(FclValidityChecker, AnswersFromGeometryAndBounds) {
  auto si = makeSpace(std::make_shared<ob::SE2StateSpace>(), 10.0);
  // A 2 × 2 block at (4..6, 4..6), the L robot.
  auto checker = std::make_shared<dmg::FclValidityChecker>(
      si, dmg::FclCollisionChecker(dmg::test::boxSet(4, 4, 6, 6), dmg::test::lRobot()));
  si->setStateValidityChecker(checker);
  si->setup();
  ob::ScopedState<ob::SE2StateSpace> s(si);
  setState(s.get(), 5.0, 5.0, 0.3);  // on the block
  EXPECT_FALSE(si->isValid(s.get()));
  setState(s.get(), 2.0, 2.0, 0.3);  // free
  EXPECT_TRUE(si->isValid(s.get()));
  EXPECT_NEAR(checker->clearance(s.get()),
              dmg::FclCollisionChecker(dmg::test::boxSet(4, 4, 6, 6), dmg::test::lRobot())
                  .clearance(2.0, 2.0, 0.3),
              1e-12);
  EXPECT_GT(checker->clearance(s.get()), 0.5);
  setState(s.get(), 10.5, 2.0, 0.3);  // free but outside the bounds
  EXPECT_FALSE(si->isValid(s.get()));
  EXPECT_EQ(checker->clearance(s.get()), 0.0);
  setState(s.get(), 2.0, -0.01, 0.0);
  EXPECT_FALSE(si->isValid(s.get()));
  EXPECT_EQ(checker->checkCount(), 4u);
  checker->resetCount();
  EXPECT_EQ(checker->checkCount(), 0u);
  EXPECT_EQ(checker->getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
}

TEST(FclValidityChecker, WorksOnDubinsAndReedsSheppSpaces) {
  for (auto space : std::vector<std::shared_ptr<ob::SE2StateSpace>>{
           std::make_shared<dmg::DubinsStateSpace>(1.0),
           std::make_shared<dmg::ReedsSheppStateSpace>(1.0),
           std::make_shared<ob::DubinsStateSpace>(1.0)}) {
    auto si = makeSpace(space, 10.0);
    dmg::FclValidityChecker checker(
        si, dmg::FclCollisionChecker(dmg::test::boxSet(4, 4, 6, 6), dmg::test::lRobot()));
    ob::ScopedState<ob::SE2StateSpace> s(si);
    setState(s.get(), 5.0, 5.0, 0.0);
    EXPECT_FALSE(checker.isValid(s.get()));
    setState(s.get(), 1.5, 1.5, 0.0);
    EXPECT_TRUE(checker.isValid(s.get()));
  }
}

TEST(FclValidityChecker, RefusesOtherStateSpaces) {
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
  EXPECT_THROW(dmg::FclValidityChecker(si, dmg::FclCollisionChecker(dmg::test::boxSet(0, 0, 1, 1),
                                                                    dmg::test::lRobot())),
               std::invalid_argument);
}

TEST(FclValidityChecker, EightThreadsAnswerLikeOne) {
  auto si = makeSpace(std::make_shared<ob::SE2StateSpace>(), 30.0);
  auto checker = std::make_shared<dmg::FclValidityChecker>(si, randomChecker());
  si->setStateValidityChecker(checker);
  si->setup();

  // 10⁵ states: uniform in a box slightly larger than the bounds (some out of bounds).
  const int n = 100000;
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 31.0), ut(-kTestPi, kTestPi);
  std::vector<ob::State*> states(n);
  for (auto& state : states) {
    state = si->allocState();
    setState(state, u(rng), u(rng), ut(rng));
  }
  std::vector<char> reference(n);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) reference[i] = checker->isValid(states[i]);
  const double oneThread =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  long valid = 0;
  for (char r : reference) valid += r;
  EXPECT_GT(valid, n / 10);
  EXPECT_LT(valid, n * 9 / 10);

  // Each thread checks all states, starting at a different place so that threads hit
  // different parts of the geometry at the same moment.
  const int threads = 8;
  std::vector<std::vector<char>> answers(threads, std::vector<char>(n));
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int k = 0; k < n; ++k) {
        const int i = (k + t * (n / threads)) % n;
        answers[t][i] = checker->isValid(states[i]);
      }
    });
  for (auto& thread : pool) thread.join();
  const double eight = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  for (int t = 0; t < threads; ++t) {
    long differ = 0;
    for (int i = 0; i < n; ++i) differ += answers[t][i] != reference[i];
    EXPECT_EQ(differ, 0) << "thread " << t;
  }
  EXPECT_EQ(checker->checkCount(), static_cast<std::uint64_t>(n) * (threads + 1));
  std::printf(
      "isValid: one thread %.2f us per check; 8 threads %.2f us per check (wall / checks)\n",
      1e6 * oneThread / n, 1e6 * eight / (static_cast<double>(n) * threads));
  for (auto* state : states) si->freeState(state);
}

}  // namespace
