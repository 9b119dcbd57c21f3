// The benchmark's plain raster SAT baseline (bench/raster_sat.hpp) is a correct collision
// check, so that bench_validity times a real alternative:
//  * its convex pieces cover the robot exactly (areas, and points inside / outside agree with
//    dmg::covers) and are convex, for the bundled robots and random simple polygons;
//  * its raster is the map's occupancy: the library's obstacles rasterized at the map's
//    resolution equal a decode of the image here (read by the library's image reader, the
//    trinary rule applied here, unknown as obstacle);
//  * it answers as the library's FclCollisionChecker on 10^5 uniform states and 10^5 states
//    near obstacle boundaries per bundled ROS-map problem, except states within 1e-9 m of
//    touching (|separation()| <= 1e-9: FCL's own resolution, fcl_world.hpp);
//  * touching counts as collision, a gap of 1e-7 m is free.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "bench/raster_sat.hpp"
#include "dmg/io/world.hpp"
#include "dmg/ompl/se2/fcl_world.hpp"
#include "io/detail/world_detail.hpp"
#include "support/bundled_problems.hpp"
#include "support/random_polygons.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTouching = 1e-9;

double pieceArea(const dmg::bench::ConvexPiece& p) {
  return std::abs(dmg::bench::detail::signedArea(p));
}

bool inPiece(const dmg::bench::ConvexPiece& p, dmg::Point2 q) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (dmg::bench::detail::cross(p[i], p[(i + 1) % p.size()], q) < 0) return false;
  return true;
}

/// Pieces convex and counter-clockwise, areas summing to the robot's, and random points in the
/// robot's box inside some piece exactly when the robot covers them (points within 1e-9 of an
/// edge skipped).
void expectExactCover(const dmg::PolygonSet& robot, std::mt19937_64& rng, const std::string& what,
                      int points = 20000) {
  const std::vector<dmg::bench::ConvexPiece> pieces = dmg::bench::convexPieces(robot);
  double sum = 0;
  for (const auto& p : pieces) {
    ASSERT_GE(p.size(), 3u) << what;
    EXPECT_TRUE(dmg::bench::detail::isConvex(p, 0)) << what;
    EXPECT_GT(dmg::bench::detail::signedArea(p), 0) << what;
    sum += pieceArea(p);
  }
  const double a = dmg::area(robot);
  EXPECT_NEAR(sum, a, 1e-12 * a) << what;
  const dmg::Box2 b = dmg::bounds(robot);
  std::uniform_real_distribution<double> ux(b.minX, b.maxX), uy(b.minY, b.maxY);
  int mismatches = 0;
  for (int k = 0; k < points; ++k) {
    const dmg::Point2 q{ux(rng), uy(rng)};
    bool nearEdge = false;
    for (const dmg::Polygon& poly : robot)
      for (std::size_t i = 0; i < poly.outer.size(); ++i) {
        const dmg::Point2 &s = poly.outer[i], &t = poly.outer[(i + 1) % poly.outer.size()];
        const double len = std::hypot(t.x - s.x, t.y - s.y);
        const double u = ((q.x - s.x) * (t.x - s.x) + (q.y - s.y) * (t.y - s.y)) / (len * len);
        const double px = s.x + std::clamp(u, 0.0, 1.0) * (t.x - s.x),
                     py = s.y + std::clamp(u, 0.0, 1.0) * (t.y - s.y);
        nearEdge = nearEdge || std::hypot(q.x - px, q.y - py) < 1e-9;
      }
    if (nearEdge) continue;
    bool in = false;
    for (const auto& p : pieces) in = in || inPiece(p, q);
    mismatches += in != dmg::covers(robot, q);
  }
  EXPECT_EQ(mismatches, 0) << what;
}

TEST(RasterSatPieces, BundledRobots) {
  std::mt19937_64 rng(7);
  const std::string maps = std::string(DMG_SOURCE_DIR) + "/maps/";
  EXPECT_EQ(dmg::bench::convexPieces(dmg::loadRobot(maps + "robots/car.yaml").shape).size(), 1u);
  EXPECT_EQ(dmg::bench::convexPieces(dmg::loadRobot(maps + "robots/lshape.yaml").shape).size(), 2u);
  const dmg::Robot arm = dmg::loadRobot(maps + "warehouse/cart_arm.yaml");
  EXPECT_LE(dmg::bench::convexPieces(arm.shape).size(), 3u);
  for (const char* r : {"robots/car.yaml", "robots/lshape.yaml", "warehouse/cart_arm.yaml"})
    expectExactCover(dmg::loadRobot(maps + r).shape, rng, r);
  expectExactCover(dmg::test::lRobot(), rng, "lRobot");
  expectExactCover(dmg::test::combRobot(), rng, "combRobot");
  expectExactCover(dmg::normalize(dmg::PolygonSet{dmg::ellipsePolygon(0.6, 0.3)}), rng, "ellipse");
}

TEST(RasterSatPieces, RandomSimplePolygons) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const int n = 4 + k % 20;
    const dmg::PolygonSet robot =
        dmg::normalize({{dmg::test::starRing(rng, 0.1, -0.2, 0.2, 1.0, n), {}}});
    ASSERT_EQ(robot.size(), 1u);
    expectExactCover(robot, rng, "star " + std::to_string(k), 2000);
  }
}

TEST(RasterSatPieces, RefusesHoles) {
  dmg::PolygonSet ring = dmg::normalize({{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}},
                                          {{{-0.5, -0.5}, {-0.5, 0.5}, {0.5, 0.5}, {0.5, -0.5}}}}});
  EXPECT_THROW(dmg::bench::convexPieces(ring), std::invalid_argument);
}

/// The bundled problems whose world is a ROS map (a YAML file with `image`), found from the
/// .cfg's `world =` line without loading the problem: every test process lists them (ctest
/// runs each test in a process of its own), and loading every problem would cost more than
/// the short tests themselves.
std::vector<std::string> rasterProblems() {
  std::vector<std::string> out;
  for (const std::string& p : dmg::test::bundledProblems()) {
    std::ifstream in(p);
    for (std::string line; std::getline(in, line);) {
      const auto eq = line.find('=');
      if (eq == std::string::npos || line.compare(line.find_first_not_of(" \t"), 5, "world") != 0)
        continue;
      std::string value = line.substr(eq + 1);
      value = value.substr(0, value.find_first_of(";#"));
      value.erase(0, value.find_first_not_of(" \t"));
      value.erase(value.find_last_not_of(" \t\r") + 1);
      const std::filesystem::path world = std::filesystem::path(p).parent_path() / value;
      const std::string ext = world.extension().string();
      if ((ext == ".yaml" || ext == ".yml") && YAML::LoadFile(world.string())["image"])
        out.push_back(p);
      break;
    }
  }
  return out;
}

TEST(RasterSatProblems, TheBundledRasterProblems) {
  const std::vector<std::string> files = rasterProblems();
  for (const char* p : {"ompl-mazes/normal.cfg", "ompl-mazes/thick.cfg", "warehouse/warehouse.cfg",
                        "thin-maze/thin-maze.cfg"})
    EXPECT_NE(std::find(files.begin(), files.end(), std::string(DMG_SOURCE_DIR) + "/maps/" + p),
              files.end())
        << p;
  // The list is what loadOccupancyRaster accepts: polygon worlds have no raster.
  for (const std::string& p : dmg::test::bundledProblems()) {
    const bool listed = std::find(files.begin(), files.end(), p) != files.end();
    EXPECT_EQ(dmg::bench::loadOccupancyRaster(dmg::loadProblem(p).world).has_value(), listed) << p;
  }
}

class RasterSat : public ::testing::TestWithParam<std::string> {};

TEST_P(RasterSat, RasterIsTheImagesOccupancy) {
  const dmg::Problem problem = dmg::loadProblem(GetParam());
  const dmg::bench::OccupancyRaster r = *dmg::bench::loadOccupancyRaster(problem.world);
  const YAML::Node root = YAML::LoadFile(problem.world.source);
  ASSERT_EQ(root["mode"] ? root["mode"].as<std::string>() : "trinary", "trinary");
  ASSERT_FALSE(root["negate"] && root["negate"].as<int>() != 0);
  const std::string image =
      problem.world.source.substr(0, problem.world.source.find_last_of('/') + 1) +
      root["image"].as<std::string>();
  const dmg::detail::MapImage img = dmg::detail::readMapImage(image);
  ASSERT_EQ(img.channels, 1);
  ASSERT_EQ(img.width, r.width);
  ASSERT_EQ(img.height, r.height);
  const double occThresh = root["occupied_thresh"].as<double>(),
               freeThresh = root["free_thresh"].as<double>();
  std::size_t wrong = 0, obstacles = 0;
  for (int j = 0; j < r.height; ++j)
    for (int i = 0; i < r.width; ++i) {
      const double occ =
          1 - img.data[static_cast<std::size_t>(r.height - 1 - j) * img.width + i] / 255.0;
      const bool obstacle = occ > occThresh || !(occ < freeThresh);  // occupied or unknown
      obstacles += obstacle;
      wrong += obstacle != r.occupied(i, j);
    }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(obstacles, r.occupiedCount());
  EXPECT_GT(obstacles, 0u);
}

/// A point on an obstacle edge (edges weighted by length) offset by up to `reach`, θ uniform.
std::vector<dmg::Pose2> nearObstacles(std::mt19937_64& rng, const dmg::PolygonSet& obstacles,
                                      const dmg::Box2& b, double reach, std::size_t n) {
  std::vector<std::pair<dmg::Point2, dmg::Point2>> edges;
  std::vector<double> lengths;
  for (const dmg::Polygon& p : obstacles)
    for (std::size_t i = 0; i < p.outer.size(); ++i) {
      const dmg::Point2 s = p.outer[i], t = p.outer[(i + 1) % p.outer.size()];
      edges.push_back({s, t});
      lengths.push_back(std::hypot(t.x - s.x, t.y - s.y));
    }
  std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
  std::uniform_real_distribution<double> u(0, 1), ut(-kPi, kPi);
  std::vector<dmg::Pose2> out;
  while (out.size() < n) {
    const auto& [s, t] = edges[pick(rng)];
    const double a = u(rng), r = reach * std::sqrt(u(rng)), phi = 2 * kPi * u(rng);
    const double x = s.x + a * (t.x - s.x) + r * std::cos(phi),
                 y = s.y + a * (t.y - s.y) + r * std::sin(phi);
    if (x >= b.minX && x <= b.maxX && y >= b.minY && y <= b.maxY) out.push_back({x, y, ut(rng)});
  }
  return out;
}

TEST_P(RasterSat, AgreesWithFclButWhereTouching) {
  const dmg::Problem problem = dmg::loadProblem(GetParam());
  const dmg::bench::RasterSatChecker sat(*dmg::bench::loadOccupancyRaster(problem.world),
                                         problem.robot.shape);
  const dmg::FclCollisionChecker fcl(problem.world.obstacles, problem.robot.shape);
  const dmg::Box2& b = problem.bounds;
  std::mt19937_64 rng(0x5a7 +
                      std::hash<std::string>{}(GetParam().substr(GetParam().find_last_of('/'))));
  std::uniform_real_distribution<double> ux(b.minX, b.maxX), uy(b.minY, b.maxY), ut(-kPi, kPi);
  const std::size_t n = 100000;
  std::vector<dmg::Pose2> states(n);
  for (dmg::Pose2& s : states) s = {ux(rng), uy(rng), ut(rng)};
  const std::vector<dmg::Pose2> near =
      nearObstacles(rng, problem.world.obstacles, b, dmg::maxRadius(problem.robot.shape), n);
  // Near contact: bisection (FCL) between a free uniform state and a colliding near-obstacle
  // state, then both sides of the contact at a parameter offset log-uniform in [1e-9, 1e-3]
  // of the segment.
  std::vector<dmg::Pose2> contact;
  {
    std::vector<dmg::Pose2> freeStates, hitStates;
    for (const dmg::Pose2& s : states)
      if (freeStates.size() < n / 50 && !fcl.inCollision(s)) freeStates.push_back(s);
    for (const dmg::Pose2& s : near)
      if (hitStates.size() < n / 50 && fcl.inCollision(s)) hitStates.push_back(s);
    std::uniform_real_distribution<double> le(std::log(1e-9), std::log(1e-3));
    auto at = [](const dmg::Pose2& a, const dmg::Pose2& c, double t) {
      return dmg::Pose2{a.x + t * (c.x - a.x), a.y + t * (c.y - a.y),
                        a.theta + t * std::remainder(c.theta - a.theta, 2 * kPi)};
    };
    for (std::size_t k = 0; k < std::min(freeStates.size(), hitStates.size()); ++k) {
      const dmg::Pose2 &a = freeStates[k], &c = hitStates[k];
      double lo = 0, hi = 1;  // free at lo, colliding at hi
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (fcl.inCollision(at(a, c, mid)) ? hi : lo) = mid;
      }
      const double e = std::exp(le(rng));
      contact.push_back(at(a, c, std::max(0.0, lo - e)));
      contact.push_back(at(a, c, std::min(1.0, hi + e)));
    }
  }
  const char* labels[3] = {"uniform", "near obstacles", "near contact"};
  int set = 0;
  const std::vector<dmg::Pose2>* sets[3] = {&states, &near, &contact};
  for (const std::vector<dmg::Pose2>* v : sets) {
    std::size_t collide = 0, touching = 0, wrong = 0, shown = 0;
    for (const dmg::Pose2& s : *v) {
      const bool a = sat.inCollision(s.x, s.y, s.theta), f = fcl.inCollision(s.x, s.y, s.theta);
      collide += f;
      if (a == f) continue;
      const double sep = sat.separation(s.x, s.y, s.theta);
      // FCL free: its own distance must be tiny too; FCL colliding: SAT's separation decides.
      const double d = f ? sep : fcl.clearance(s.x, s.y, s.theta);
      if (std::abs(sep) <= kTouching && std::abs(d) <= kTouching) {
        ++touching;
        continue;
      }
      ++wrong;
      if (shown++ < 5)
        ADD_FAILURE() << labels[set] << " state (" << s.x << ", " << s.y << ", " << s.theta
                      << "): SAT " << (a ? "collides" : "free") << ", FCL "
                      << (f ? "collides" : "free") << ", separation " << sep;
    }
    std::printf(
        "[%s] %s: %zu states, %.1f%% colliding for FCL, %zu disagreements within %.0e m of "
        "touching, %zu beyond\n",
        dmg::test::problemTestName(GetParam()).c_str(), labels[set], v->size(),
        100.0 * static_cast<double>(collide) / static_cast<double>(v->size()), touching, kTouching,
        wrong);
    EXPECT_EQ(wrong, 0u) << labels[set];
    EXPECT_GT(collide, 0u) << labels[set];
    EXPECT_LT(collide, v->size()) << labels[set];
    ++set;
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, RasterSat, ::testing::ValuesIn(rasterProblems()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return dmg::test::problemTestName(info.param);
                         });

/// A 3 x 3 map with the centre pixel occupied, 1 m pixels, and a 1 x 1 square robot: touching
/// the pixel (edge on edge, corner on corner) collides; 1e-7 m away is free.
TEST(RasterSatTouching, TouchingCollidesAGapIsFree) {
  dmg::bench::OccupancyRaster r;
  r.width = r.height = 3;
  r.resolution = 1;
  r.cells = {0, 0, 0, 0, 1, 0, 0, 0, 0};
  const dmg::PolygonSet square =
      dmg::normalize({{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}, {}}});
  const dmg::bench::RasterSatChecker sat(r, square);
  EXPECT_TRUE(sat.inCollision(1.5, 1.5, 0));
  EXPECT_TRUE(sat.inCollision(0.5 + 1e-7, 1.5, 0));         // overlaps by 1e-7
  EXPECT_FALSE(sat.inCollision(0.5 - 1e-7, 1.5, 0));        // 1e-7 to the left of the pixel
  EXPECT_TRUE(sat.inCollision(2.5 - 1e-7, 2.5 - 1e-7, 0));  // corners overlap
  EXPECT_FALSE(sat.inCollision(2.5 + 1e-7, 2.5, 0));
  // A turned square whose corner reaches into the pixel, and one whose corner stops short.
  const double half = 0.5 * std::sqrt(2.0);
  EXPECT_TRUE(sat.inCollision(1.0 - half + 1e-7, 1.5, kPi / 4));
  EXPECT_FALSE(sat.inCollision(1.0 - half - 1e-7, 1.5, kPi / 4));
  EXPECT_NEAR(sat.separation(1.0 - half - 1e-7, 1.5, kPi / 4), 1e-7, 1e-12);
  EXPECT_NEAR(sat.separation(1.5, 1.5, 0), -1.0, 1e-12);
  EXPECT_NEAR(sat.separation(0.5 - 0.25, 1.5, 0), 0.25, 1e-12);
}

}  // namespace
