// The swept motion check (SweptMotionValidator) against a dense resampling judged by
// Boost.Geometry (dmg::intersects on the placed polygons: no code shared with the grid, the
// voxel walk or the 2-D exact check). The truth samples every motion every 1 cm of
// translation and 0.2° of heading (curve length and turn for Dubins and Reeds–Shepp).
//  * Random motions, cells 0.25–5 m, SE(2), Dubins and Reeds–Shepp: no accepted motion has a
//    colliding resampled state; lastValid of a refused motion is followed by free states only;
//    and the check is not vacuous (it accepts most motions the truth finds free).
//  * A long shortcut grazing a convex corner, overlapping it by 1e-3 and 1e-5 m: refused at
//    every cell (OMPL's sampled check at one cell per step passes it at the coarse cells);
//    missing it by 1e-3 m: accepted.
//  * A volume of ±10⁶ m around a 1 m obstacle: a motion through it is refused, one beside it
//    accepted (the cell, ~30 km here, never turns a motion into a check of its ends).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "dmg/cspace/cspace.hpp"
#include "dmg/ompl/se2/grid_validity_checker.hpp"
#include "dmg/ompl/se2/motion_validation.hpp"
#include "dmg/ompl/se2/state_spaces.hpp"
#include "support/random_polygons.hpp"

namespace {

namespace ob = ompl::base;
using dmg::test::kTestPi;

struct Scene {
  ob::SpaceInformationPtr si;
  std::shared_ptr<dmg::GridValidityChecker> checker;
  dmg::World world;
  dmg::Robot robot;
};

enum class Space { SE2, Dubins, ReedsShepp };
const char* name(Space s) {
  return s == Space::SE2 ? "SE2" : s == Space::Dubins ? "Dubins" : "ReedsShepp";
}

Scene makeScene(const dmg::PolygonSet& obstacles, const dmg::PolygonSet& robot,
                const dmg::Box2& bounds, double cell, int orientations, Space kind) {
  Scene s;
  s.world.obstacles = obstacles;
  s.world.extent = bounds;
  s.world.source = "test world";
  s.robot.shape = robot;
  s.robot.source = "test robot";
  std::shared_ptr<ob::SE2StateSpace> space;
  if (kind == Space::Dubins)
    space = std::make_shared<dmg::DubinsStateSpace>(1.5);
  else if (kind == Space::ReedsShepp)
    space = std::make_shared<dmg::ReedsSheppStateSpace>(1.5);
  else
    space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, bounds.minX), b.setLow(1, bounds.minY), b.setHigh(0, bounds.maxX),
      b.setHigh(1, bounds.maxY);
  space->setBounds(b);
  s.si = std::make_shared<ob::SpaceInformation>(space);
  dmg::CspaceOptions options;
  options.cell = cell;
  options.orientations = orientations;
  options.storeOverlap = false;
  options.progress = false;
  auto grid = std::make_shared<const dmg::OverlapGrid>(
      dmg::buildOverlapGrid(s.world, s.robot, bounds, options));
  s.checker = std::make_shared<dmg::GridValidityChecker>(s.si, grid, s.world, s.robot);
  s.si->setStateValidityChecker(s.checker);
  dmg::useSweptMotionValidation(*s.si, s.checker);
  s.si->setup();
  return s;
}

// The truth: Boost.Geometry on the placed polygons.
bool collides(const Scene& s, const ob::State* state) {
  const auto* st = state->as<ob::SE2StateSpace::StateType>();
  return dmg::intersects(dmg::transformed(s.robot.shape, {st->getX(), st->getY(), st->getYaw()}),
                         s.world.obstacles);
}

bool outOfBounds(const Scene& s, const ob::State* state) {
  const auto* st = state->as<ob::SE2StateSpace::StateType>();
  const auto& b = s.si->getStateSpace()->as<ob::SE2StateSpace>()->getBounds();
  return st->getX() < b.low[0] || st->getX() > b.high[0] || st->getY() < b.low[1] ||
         st->getY() > b.high[1];
}

// Resampled states of [0, upTo] of the motion that collide (1 cm, 0.2°), and, with
// `countBounds`, also those outside the x–y bounds (Dubins and Reeds–Shepp curves can leave
// the box between the states a check evaluates: motion_validation.hpp).
int collidingSamples(const Scene& s, const ob::State* a, const ob::State* b, double upTo = 1.0,
                     bool countBounds = false) {
  const auto* sa = a->as<ob::SE2StateSpace::StateType>();
  const auto* sb = b->as<ob::SE2StateSpace::StateType>();
  const double length = s.si->distance(a, b);  // curve length (Dubins, RS) or |Δxy| + |Δθ| (SE2)
  double turn = std::abs(sb->getYaw() - sa->getYaw());
  if (turn > kTestPi) turn = 2 * kTestPi - turn;
  const bool se2 = !dynamic_cast<const dmg::DubinsStateSpace*>(s.si->getStateSpace().get()) &&
                   !dynamic_cast<const dmg::ReedsSheppStateSpace*>(s.si->getStateSpace().get());
  const double rotation = se2 ? turn : length / 1.5;  // a curve's heading turns ≤ L/ρ
  const int n = static_cast<int>(
                    std::ceil(upTo * std::max(length / 0.01, rotation / (0.2 * kTestPi / 180)))) +
                1;
  ob::State* q = s.si->allocState();
  int hits = 0;
  for (int k = 0; k <= n; ++k) {
    s.si->getStateSpace()->interpolate(a, b, upTo * k / n, q);
    hits += collides(s, q) || (countBounds && outOfBounds(s, q));
  }
  s.si->freeState(q);
  return hits;
}

void setState(ob::State* state, double x, double y, double theta) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(x, y);
  s->setYaw(theta);
}

TEST(SweptMotion, NoAcceptedMotionCollidesAtAnyCell) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::mt19937_64 rng(7);
  const dmg::PolygonSet world = dmg::test::randomWorld(rng, 10, 20.0, 0.5, 2.0);
  const dmg::PolygonSet robot = dmg::normalize(
      {{{{-0.6, -0.3}, {0.6, -0.3}, {0.6, 0.3}, {0.1, 0.3}, {0.1, 0.05}, {-0.6, 0.05}}, {}}});
  const dmg::Box2 bounds{0, 0, 20, 20};
  for (Space kind : {Space::SE2, Space::Dubins, Space::ReedsShepp})
    for (double cell : {0.25, 0.5, 1.0, 2.0, 5.0}) {
      SCOPED_TRACE(std::string(name(kind)) + " cell " + std::to_string(cell));
      const Scene s = makeScene(world, robot, bounds, cell, 36, kind);
      std::uniform_real_distribution<double> u(0.0, 20.0), ut(-kTestPi, kTestPi), step(-4.0, 4.0);
      ob::State *a = s.si->allocState(), *b = s.si->allocState(), *last = s.si->allocState();
      int accepted = 0, freeByTruth = 0, acceptedFree = 0, refused = 0;
      for (int m = 0; m < 60; ++m) {
        do setState(a, u(rng), u(rng), ut(rng));
        while (collides(s, a));
        const auto* sa = a->as<ob::SE2StateSpace::StateType>();
        do
          setState(b, std::clamp(sa->getX() + step(rng), 0.0, 20.0),
                   std::clamp(sa->getY() + step(rng), 0.0, 20.0), ut(rng));
        while (collides(s, b));
        std::pair<ob::State*, double> lastValid{last, -1.0};
        const bool ok = s.si->getMotionValidator()->checkMotion(a, b, lastValid);
        const int hits = collidingSamples(s, a, b);
        const bool free = collidingSamples(s, a, b, 1.0, true) == 0;
        freeByTruth += free;
        if (ok) {
          ++accepted;
          acceptedFree += free;
          EXPECT_EQ(hits, 0) << "accepted motion collides at " << hits << " resampled states";
        } else {
          ++refused;
          ASSERT_GE(lastValid.second, 0.0);
          ASSERT_LE(lastValid.second, 1.0);
          EXPECT_EQ(collidingSamples(s, a, b, lastValid.second), 0)
              << "lastValid " << lastValid.second;
        }
      }
      std::printf("%s cell %.2f: %d accepted, %d refused, %d free by the truth (in bounds)\n",
                  name(kind), cell, accepted, refused, freeByTruth);
      EXPECT_GE(acceptedFree, freeByTruth * 8 / 10)
          << "refuses too many motions the truth finds free";
      EXPECT_GT(refused, 0);
      for (ob::State* st : {a, b, last}) s.si->freeState(st);
    }
}

// A 0.2 m square robot's top-right corner runs along a 28 m diagonal past the bottom-left
// corner (5, 5) of a 1 m block, at signed distance `miss` (negative: it cuts the corner).
bool grazeAccepted(double cell, double miss, bool sampledBaseline) {
  const dmg::PolygonSet block = dmg::test::boxSet(5, 5, 6, 6);
  const dmg::PolygonSet robot = dmg::test::boxSet(-0.1, -0.1, 0.1, 0.1);
  const Scene s = makeScene(block, robot, {-10, -10, 20, 20}, cell, 72, Space::SE2);
  if (sampledBaseline) {
    dmg::useCellMotionValidation(*s.si, cell, std::hypot(0.1, 0.1));
    s.si->setup();
  }
  const double r = 1 / std::sqrt(2.0);
  auto vertexAt = [&](double along, ob::State* st) {  // the robot's (0.1, 0.1) on the line
    setState(st, 5 + along * r - miss * r - 0.1, 5 - along * r - miss * r - 0.1, 0.0);
  };
  ob::State *a = s.si->allocState(), *b = s.si->allocState();
  vertexAt(-14.0, a);
  vertexAt(14.0, b);
  const bool ok = s.si->getMotionValidator()->checkMotion(a, b);
  s.si->freeState(a);
  s.si->freeState(b);
  return ok;
}

TEST(SweptMotion, ALongShortcutGrazingAConvexCornerIsRefused) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  int sampledAccepted = 0;
  for (double cell : {0.05, 0.25, 0.5, 1.0, 2.0, 5.0}) {
    SCOPED_TRACE("cell " + std::to_string(cell));
    EXPECT_FALSE(grazeAccepted(cell, -1e-3, false));
    EXPECT_FALSE(grazeAccepted(cell, -1e-5, false));
    EXPECT_TRUE(grazeAccepted(cell, 1e-3, false));
    sampledAccepted += grazeAccepted(cell, -1e-3, true);
  }
  // What the sampled check did with the same cuts (printed: it depends on where samples fall).
  std::printf(
      "OMPL's sampled check at one cell per step accepted the 1 mm corner cut at %d of 6 cells\n",
      sampledAccepted);
}

// A motion that stays put is valid exactly when its state is: band states included, where the
// certificate needs two positive clearances and no motion at all.
TEST(SweptMotion, AMotionThatStaysPutIsItsState) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const dmg::PolygonSet block = dmg::test::boxSet(4, 4, 6, 6);
  const dmg::PolygonSet robot = dmg::test::boxSet(-0.5, -0.25, 0.5, 0.25);
  const Scene s = makeScene(block, robot, {0, 0, 10, 10}, 0.25, 36, Space::SE2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(2.5, 7.5), ut(-kTestPi, kTestPi);
  ob::State* a = s.si->allocState();
  int band = 0;
  for (int i = 0; i < 2000; ++i) {
    setState(a, u(rng), u(rng), ut(rng));
    const auto* st = a->as<ob::SE2StateSpace::StateType>();
    band +=
        s.checker->grid().classify(st->getX(), st->getY(), st->getYaw()) == dmg::CellClass::Band;
    EXPECT_EQ(s.si->getMotionValidator()->checkMotion(a, a), !collides(s, a));
  }
  EXPECT_GT(band, 100);
  s.si->freeState(a);
}

TEST(SweptMotion, AHugeVolumeStillChecksTheWholeMotion) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const dmg::PolygonSet block = dmg::test::boxSet(-0.5, -0.5, 0.5, 0.5);
  const dmg::PolygonSet robot = dmg::test::boxSet(-0.1, -0.1, 0.1, 0.1);
  const Scene s = makeScene(block, robot, {-1e6, -1e6, 1e6, 1e6}, 2e6 / 64, 16, Space::SE2);
  ob::State *a = s.si->allocState(), *b = s.si->allocState();
  setState(a, -20, 0.1, 0.3);
  setState(b, 20, -0.1, -0.3);
  EXPECT_FALSE(s.si->getMotionValidator()->checkMotion(a, b));
  setState(a, -20, 0.7, 0.0);
  setState(b, 20, 0.7, 0.0);
  EXPECT_TRUE(s.si->getMotionValidator()->checkMotion(a, b));
  s.si->freeState(a);
  s.si->freeState(b);
}

}  // namespace
