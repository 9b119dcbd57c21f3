// Motion validation at the grid's cell size, and Dubins/Reeds–Shepp spaces that count motion
// segments along the curve (OMPL 1.5.2 counts them from the straight-line distance).
#include <gtest/gtest.h>

#include <utility>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/config.h>

#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "support/random_polygons.hpp"

namespace {

namespace ob = ompl::base;
using dmg::test::kTestPi;

template <class Space>
std::shared_ptr<Space> bounded(std::shared_ptr<Space> space, double size) {
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(size);
  space->setBounds(bounds);
  return space;
}

void setState(ob::State* state, double x, double y, double theta) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(x, y);
  s->setYaw(theta);
}

// What OMPL's own space counts for a curved motion, against ours (the curve length over the
// longest valid segment). Before 1.7 it follows the straight chord and the heading change,
// not the curve, and undercounts; from 1.7 on it counts along the curve, as ours does.
void expectOmplCount(unsigned ours, unsigned theirs) {
#if OMPL_VERSION_VALUE >= 1007000
  EXPECT_EQ(ours, theirs);
#else
  EXPECT_GT(ours, 3 * theirs);
#endif
}

// Segment counts for a motion that turns around: from (10, 10, 0) to a point 1 m behind,
// facing the same way. The Dubins curve is a loop of length ~ 2πρ + more; the straight-line
// distance is 1 m.
template <class Ours, class Theirs>
std::pair<double, unsigned> compareCounts(const char* name) {
  auto ours = bounded(std::make_shared<Ours>(2.0), 20.0);
  auto theirs = bounded(std::make_shared<Theirs>(2.0), 20.0);
  for (ob::StateSpace* s :
       {static_cast<ob::StateSpace*>(ours.get()), static_cast<ob::StateSpace*>(theirs.get())}) {
    s->setLongestValidSegmentFraction(0.01);
    s->setup();
  }
  ob::State* a = ours->allocState();
  ob::State* b = ours->allocState();
  setState(a, 10.0, 10.0, 0.0);
  setState(b, 9.0, 10.0, 0.0);
  const double length = ours->distance(a, b);
  EXPECT_DOUBLE_EQ(length, theirs->distance(a, b));
  const unsigned oursCount = ours->validSegmentCount(a, b);
  const unsigned theirsCount = theirs->validSegmentCount(a, b);
  const double segment = ours->getLongestValidSegmentLength();
  EXPECT_EQ(oursCount, static_cast<unsigned>(std::ceil(length / segment)));
  std::printf(
      "%s: curve length %.3f, segment %.4f: %u segments along the curve, OMPL %d.%d.%d %u\n", name,
      length, segment, oursCount, OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION,
      theirsCount);
  EXPECT_GT(length, 4.0);
  expectOmplCount(oursCount, theirsCount);
  ours->freeState(a);
  ours->freeState(b);
  return {length, oursCount};
}

TEST(StateSpaces, DubinsCountsSegmentsAlongTheCurve) {
  const auto [length, count] = compareCounts<dmg::DubinsStateSpace, ob::DubinsStateSpace>("Dubins");
  // README's example: turning around to a point 1 m behind is a 13.57 m curve, checked in 46
  // segments of 0.30 m (1% of the 20 m space's extent; OMPL 1.5.2 counts 4).
  EXPECT_NEAR(length, 13.566, 1e-3);
  EXPECT_EQ(count, 46u);
}

TEST(StateSpaces, ReedsSheppCountsSegmentsAlongTheCurve) {
  // Reeds–Shepp can reverse: make it turn to face backwards instead, which forces a curve.
  auto ours = bounded(std::make_shared<dmg::ReedsSheppStateSpace>(2.0), 20.0);
  auto theirs = bounded(std::make_shared<ob::ReedsSheppStateSpace>(2.0), 20.0);
  ours->setLongestValidSegmentFraction(0.01);
  theirs->setLongestValidSegmentFraction(0.01);
  ours->setup();
  theirs->setup();
  ob::State* a = ours->allocState();
  ob::State* b = ours->allocState();
  setState(a, 10.0, 10.0, 0.0);
  setState(b, 10.0, 11.0, 0.0);  // 1 m sideways: a parallel-parking manoeuvre
  const double length = ours->distance(a, b);
  const unsigned oursCount = ours->validSegmentCount(a, b),
                 theirsCount = theirs->validSegmentCount(a, b);
  EXPECT_EQ(oursCount,
            static_cast<unsigned>(std::ceil(length / ours->getLongestValidSegmentLength())));
  std::printf("Reeds-Shepp: curve length %.3f: %u segments along the curve, OMPL %d.%d.%d %u\n",
              length, oursCount, OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION,
              theirsCount);
  EXPECT_GT(length, 3.0);
  expectOmplCount(oursCount, theirsCount);
  ours->freeState(a);
  ours->freeState(b);
}

// Largest displacement of any robot vertex between consecutive states that a
// DiscreteMotionValidator would check, over random motions.
double maxStepDisplacement(const ob::StateSpace& space, const dmg::PolygonSet& robot, int motions) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 20.0), ut(-kTestPi, kTestPi);
  ob::State *a = space.allocState(), *b = space.allocState(), *p = space.allocState(),
            *q = space.allocState();
  double worst = 0;
  for (int m = 0; m < motions; ++m) {
    setState(a, u(rng), u(rng), ut(rng));
    setState(b, u(rng), u(rng), ut(rng));
    const unsigned n = space.validSegmentCount(a, b);
    space.copyState(p, a);
    for (unsigned j = 1; j <= n; ++j) {
      space.interpolate(a, b, static_cast<double>(j) / n, q);
      const auto* s = p->as<ob::SE2StateSpace::StateType>();
      const auto* t = q->as<ob::SE2StateSpace::StateType>();
      for (const auto& polygon : robot)
        for (const auto& v : polygon.outer) {
          const double x0 = s->getX() + std::cos(s->getYaw()) * v.x - std::sin(s->getYaw()) * v.y;
          const double y0 = s->getY() + std::sin(s->getYaw()) * v.x + std::cos(s->getYaw()) * v.y;
          const double x1 = t->getX() + std::cos(t->getYaw()) * v.x - std::sin(t->getYaw()) * v.y;
          const double y1 = t->getY() + std::sin(t->getYaw()) * v.x + std::cos(t->getYaw()) * v.y;
          worst = std::max(worst, std::hypot(x1 - x0, y1 - y0));
        }
      space.copyState(p, q);
    }
  }
  for (ob::State* s : {a, b, p, q}) space.freeState(s);
  return worst;
}

TEST(MotionValidation, NoRobotPointMovesMoreThanACellBetweenChecks) {
  const dmg::PolygonSet robot = dmg::test::combRobot();
  double rmax = 0;
  for (const auto& polygon : robot)
    for (const auto& v : polygon.outer) rmax = std::max(rmax, std::hypot(v.x, v.y));
  const double cell = 0.1;
  for (auto space : std::vector<std::shared_ptr<ob::SE2StateSpace>>{
           std::make_shared<ob::SE2StateSpace>(), std::make_shared<dmg::DubinsStateSpace>(1.5),
           std::make_shared<dmg::ReedsSheppStateSpace>(1.5)}) {
    bounded(space, 20.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State*) { return true; });
    dmg::useCellMotionValidation(*si, cell, rmax);
    si->setup();
    EXPECT_NE(dynamic_cast<ob::DiscreteMotionValidator*>(si->getMotionValidator().get()), nullptr);
    EXPECT_DOUBLE_EQ(si->getStateValidityCheckingResolution(),
                     dmg::segmentFractionForCell(*space, cell, rmax));
    const double worst = maxStepDisplacement(*space, robot, 300);
    std::printf("%s: fraction %.3g, longest segment %.4f, max vertex step %.4f (cell %.2f)\n",
                space->getName().c_str(), si->getStateValidityCheckingResolution(),
                space->getLongestValidSegmentLength(), worst, cell);
    EXPECT_LE(worst, cell * (1 + 1e-9));
    // Not wastefully fine either: within a factor 3 of the cell.
    EXPECT_GT(worst, cell / 3);
  }
}

TEST(MotionValidation, RefusesSpacesThatCountWrongly) {
  auto dubins = bounded(std::make_shared<ob::DubinsStateSpace>(1.0), 10.0);
  auto rs = bounded(std::make_shared<ob::ReedsSheppStateSpace>(1.0), 10.0);
  EXPECT_THROW(dmg::segmentFractionForCell(*dubins, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(dmg::segmentFractionForCell(*rs, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(dmg::segmentFractionForCell(ob::RealVectorStateSpace(2), 0.1, 1.0),
               std::invalid_argument);
  auto se2 = bounded(std::make_shared<ob::SE2StateSpace>(), 10.0);
  EXPECT_THROW(dmg::segmentFractionForCell(*se2, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(dmg::segmentFractionForCell(*se2, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(dmg::segmentFractionForCell(ob::SE2StateSpace(), 0.1, 1.0),
               std::invalid_argument);  // no bounds
  // A cell larger than the space: the fraction stays below 1 as OMPL requires.
  EXPECT_LT(dmg::segmentFractionForCell(*se2, 1000.0, 0.0), 1.0);
}

}  // namespace
