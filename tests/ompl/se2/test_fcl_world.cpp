// FclCollisionChecker against an independent reference: Boost.Geometry through
// dmg::intersects(transformed(robot, pose), obstacles).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "dmg/geometry/geometry.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "support/random_polygons.hpp"

namespace {

using dmg::FclCollisionChecker;
using dmg::Point2;
using dmg::PolygonSet;
using dmg::Pose2;
using dmg::test::kTestPi;

double segmentPointDistance(Point2 a, Point2 b, Point2 p) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

double orient(Point2 a, Point2 b, Point2 c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double segmentDistance(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 0.0;
  return std::min({segmentPointDistance(a, b, c), segmentPointDistance(a, b, d),
                   segmentPointDistance(c, d, a), segmentPointDistance(c, d, b)});
}

template <class F>
void forEachEdge(const PolygonSet& set, F&& f) {
  for (const auto& polygon : set) {
    auto ring = [&](const dmg::Ring& r) {
      for (std::size_t i = 0; i < r.size(); ++i) f(r[i], r[(i + 1) % r.size()]);
    };
    ring(polygon.outer);
    for (const auto& hole : polygon.holes) ring(hole);
  }
}

/// Brute-force distance between the boundaries (= the distance of disjoint sets; 0 when the
/// boundaries meet).
double boundaryDistance(const PolygonSet& a, const PolygonSet& b) {
  double best = std::numeric_limits<double>::infinity();
  forEachEdge(a, [&](Point2 p, Point2 q) {
    forEachEdge(b, [&](Point2 r, Point2 s) { best = std::min(best, segmentDistance(p, q, r, s)); });
  });
  return best;
}

struct Tally {
  long poses = 0, collisions = 0, touching = 0, disagreements = 0;
  double fclSeconds = 0, boostSeconds = 0;
};

/// Compares n random poses in the box [x0, x1] × [y0, y1] × [−π, π).
Tally compare(const char* name, const PolygonSet& obstacles, const PolygonSet& robot, double x0,
              double y0, double x1, double y1, long n, std::uint64_t seed) {
  const FclCollisionChecker checker(obstacles, robot);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1), ut(-kTestPi, kTestPi);
  Tally t;
  for (long i = 0; i < n; ++i) {
    const Pose2 g{ux(rng), uy(rng), ut(rng)};
    const auto a = std::chrono::steady_clock::now();
    const bool fcl = checker.inCollision(g);
    const auto b = std::chrono::steady_clock::now();
    const PolygonSet placed = dmg::transformed(robot, g);
    const bool boost = dmg::intersects(placed, obstacles);
    const auto c = std::chrono::steady_clock::now();
    t.fclSeconds += std::chrono::duration<double>(b - a).count();
    t.boostSeconds += std::chrono::duration<double>(c - b).count();
    ++t.poses;
    t.collisions += boost;
    if (fcl != boost) {
      const double d = boundaryDistance(placed, obstacles);
      if (d < 1e-9) {
        ++t.touching;
      } else {
        ++t.disagreements;
        ADD_FAILURE() << name << ": pose (" << g.x << ", " << g.y << ", " << g.theta
                      << ") fcl=" << fcl << " boost=" << boost << " boundary distance " << d;
      }
    }
  }
  std::printf(
      "[%s] %ld poses, %ld in collision, %ld touching (<1e-9) disagreements, %ld others; "
      "FCL check %.2f us, Boost.Geometry check %.2f us (%zu world / %zu robot triangles)\n",
      name, t.poses, t.collisions, t.touching, t.disagreements, 1e6 * t.fclSeconds / t.poses,
      1e6 * t.boostSeconds / t.poses, checker.worldTriangles(), checker.robotTriangles());
  return t;
}

TEST(FclWorld, AgreesWithBoostGeometryOnRandomPolygonsWithHoles) {
  std::mt19937_64 rng(11);
  const PolygonSet world = dmg::test::randomWorld(rng, 40, 30.0, 0.5, 3.0);
  ASSERT_GT(world.size(), 10u);
  const Tally t = compare("random+L", world, dmg::test::lRobot(), -2, -2, 32, 32, 30000, 1);
  EXPECT_EQ(t.disagreements, 0);
  // Both outcomes are well represented, or the comparison says little.
  EXPECT_GT(t.collisions, t.poses / 10);
  EXPECT_LT(t.collisions, t.poses * 9 / 10);
}

TEST(FclWorld, AgreesWithBoostGeometryForANonConvexRobot) {
  std::mt19937_64 rng(12);
  const PolygonSet world = dmg::test::randomWorld(rng, 60, 30.0, 0.3, 2.0);
  const Tally t = compare("random+comb", world, dmg::test::combRobot(), -2, -2, 32, 32, 30000, 2);
  EXPECT_EQ(t.disagreements, 0);
  EXPECT_GT(t.collisions, t.poses / 10);
}

TEST(FclWorld, RobotWhollyInsideAnObstacleCollides) {
  // A 10 × 10 block with a 3 × 3 hole, and a small robot: many poses put it wholly inside the
  // block (walls never cross) or wholly inside the hole (free).
  PolygonSet block = dmg::normalize(
      {{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{3.5, 3.5}, {3.5, 6.5}, {6.5, 6.5}, {6.5, 3.5}}}}});
  const PolygonSet robot = dmg::normalize({{dmg::circlePolygon(0, 0, 0.4)}});
  const FclCollisionChecker checker(block, robot);
  EXPECT_TRUE(checker.inCollision(1.5, 1.5, 0.3));    // inside the block's material
  EXPECT_FALSE(checker.inCollision(5.0, 5.0, 0.3));   // inside the hole
  EXPECT_FALSE(checker.inCollision(12.0, 5.0, 0.0));  // outside
  const Tally t = compare("robot-inside", block, robot, -1, -1, 11, 11, 20000, 3);
  EXPECT_EQ(t.disagreements, 0);
  EXPECT_GT(t.collisions, t.poses / 2);
}

TEST(FclWorld, ObstacleWhollyInsideTheRobotCollides) {
  // Small pillars and a big ring-shaped robot (6 × 6 with a 2 × 2 hole): a pillar can lie in
  // the robot's material (collision without crossing walls) or in its hole (free).
  PolygonSet pillars;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      pillars.push_back(dmg::circlePolygon(2.0 + 9.0 * i, 2.0 + 9.0 * j, 0.15));
  pillars = dmg::normalize(pillars);
  const PolygonSet robot = dmg::test::ringRobot();
  const FclCollisionChecker checker(pillars, robot);
  EXPECT_TRUE(checker.inCollision(2.0 + 2.0, 2.0, 0.0));   // pillar in the material
  EXPECT_FALSE(checker.inCollision(2.0, 2.0, 0.7));        // pillar in the hole
  EXPECT_FALSE(checker.inCollision(2.0 + 4.5, 2.0, 0.0));  // between pillars
  const Tally t = compare("pillars-in-ring", pillars, robot, 0, 0, 50, 50, 25000, 4);
  EXPECT_EQ(t.disagreements, 0);
  EXPECT_GT(t.collisions, t.poses / 10);
}

TEST(FclWorld, ClearanceIsTheDistanceBetweenTheSets) {
  std::mt19937_64 rng(13);
  const PolygonSet world = dmg::test::randomWorld(rng, 30, 30.0, 0.5, 3.0);
  const PolygonSet robot = dmg::test::lRobot();
  const FclCollisionChecker checker(world, robot);
  std::uniform_real_distribution<double> u(0.0, 30.0), ut(-kTestPi, kTestPi);
  int free = 0;
  double seconds = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2 g{u(rng), u(rng), ut(rng)};
    const auto a = std::chrono::steady_clock::now();
    const double d = checker.clearance(g.x, g.y, g.theta);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    if (checker.inCollision(g)) {
      EXPECT_EQ(d, 0.0);
      continue;
    }
    ++free;
    EXPECT_NEAR(d, boundaryDistance(dmg::transformed(robot, g), world), 1e-6);
  }
  EXPECT_GT(free, 300);
  std::printf("clearance: %.2f us per call\n", 1e6 * seconds / 3000);
}

TEST(FclWorld, NearTouching) {
  // Unit square obstacle, 1 × 1 robot: at x = 1 + 1 + gap the robot's left edge is `gap` to
  // the right of the obstacle's right edge (collinear walls when gap = 0).
  const FclCollisionChecker checker(dmg::test::boxSet(0, 0, 1, 1),
                                    dmg::test::boxSet(-0.5, -0.5, 0.5, 0.5));
  for (double gap : {1e-6, 1e-9}) {
    EXPECT_FALSE(checker.inCollision(1.5 + gap, 0.5, 0.0)) << gap;
    EXPECT_TRUE(checker.inCollision(1.5 - gap, 0.5, 0.0)) << gap;
  }
  // Corner to corner, rotated 45°: a vertex of the robot approaching the obstacle's edge.
  const double h = std::sqrt(0.5);
  EXPECT_FALSE(checker.inCollision(1.0 + h + 1e-7, 0.5, kTestPi / 4));
  EXPECT_TRUE(checker.inCollision(1.0 + h - 1e-7, 0.5, kTestPi / 4));
  // Exactly touching is not specified (header): report what happens.
  std::printf("touching: edge on edge -> %d, vertex on edge -> %d, corner on corner -> %d\n",
              checker.inCollision(1.5, 0.5, 0.0), checker.inCollision(1.0 + h, 0.5, kTestPi / 4),
              checker.inCollision(1.5, 1.5, 0.0));
}

TEST(FclWorld, EdgeCases) {
  const PolygonSet robot = dmg::test::lRobot();
  const FclCollisionChecker empty({}, robot);
  EXPECT_FALSE(empty.inCollision(0, 0, 0));
  EXPECT_EQ(empty.clearance(0, 0, 0), std::numeric_limits<double>::infinity());
  EXPECT_THROW(FclCollisionChecker(dmg::test::boxSet(0, 0, 1, 1), {}), std::invalid_argument);
  EXPECT_THROW(FclCollisionChecker(dmg::test::boxSet(0, 0, std::nan(""), 1), robot),
               std::invalid_argument);
  EXPECT_NEAR(empty.robotRadius(), std::hypot(1.0, 0.75), 1e-12);
  // A copy shares the geometry and answers alike.
  const FclCollisionChecker box(dmg::test::boxSet(0, 0, 1, 1), robot);
  const FclCollisionChecker copy = box;
  EXPECT_TRUE(copy.inCollision(0.5, 0.5, 0));
  EXPECT_FALSE(copy.inCollision(5, 5, 0));
}

}  // namespace
