// Worlds from occupancy grids in memory (dmg/scene/occupancy_grid.hpp): against hand-counted
// cells, against the ROS map reader on the same cells (bit for bit: one code path), and every
// malformed grid refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "dmg/scene/occupancy_grid.hpp"
#include "support/expect_invalid.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectInvalid;
using test::scratchDir;
using test::writeFile;

OccupancyGridInfo info(std::int64_t w, std::int64_t h, double res = 0.5, double x = 1.0,
                       double y = 2.0, double yaw = 0.0) {
  OccupancyGridInfo g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.originX = x;
  g.originY = y;
  g.originYaw = yaw;
  return g;
}

/// The obstacle rule, written out independently of the library.
bool obstacleValue(int v, bool unknownIsObstacle, int threshold = 100) {
  return v == -1 ? unknownIsObstacle : v >= threshold;
}

/// Every cell centre is covered exactly when its value is an obstacle, and the area is the
/// obstacle cells' count times the cell area: to 1e-12 relative, the rounding of a sum of a
/// few hundred rectangle areas (~1e-16 each) with corners rounded to the resolution.
void expectCellsMatch(const World& w, const std::vector<std::int8_t>& v, const OccupancyGridInfo& g,
                      bool unknownIsObstacle, int threshold = 100) {
  int count = 0;
  for (std::int64_t r = 0; r < g.height; ++r)
    for (std::int64_t c = 0; c < g.width; ++c) {
      const bool obstacle = obstacleValue(v[r * g.width + c], unknownIsObstacle, threshold);
      count += obstacle;
      const Point2 centre{g.originX + (c + 0.5) * g.resolution,
                          g.originY + (r + 0.5) * g.resolution};
      EXPECT_EQ(covers(w.obstacles, centre), obstacle) << "cell " << c << ", " << r;
    }
  const double truth = count * g.resolution * g.resolution;
  EXPECT_NEAR(area(w.obstacles), truth, 1e-12 * std::max(1.0, truth));
}

TEST(SceneOccupancyGrid, RowZeroIsAtTheOriginAndCellsFollowTheRule) {
  // Row 0 first (at the origin, y in [2, 2.5]): unlike an image, the first row is the bottom.
  const std::vector<std::int8_t> v = {100, 100, 0,  -1,    // row 0
                                      100, 0,   99, 100,   // row 1
                                      0,   0,   50, 100};  // row 2 (top, y in [3, 3.5])
  const OccupancyGridInfo g = info(4, 3);
  const World w = worldFromOccupancyGrid(v, g);
  expectCellsMatch(w, v, g, true);
  EXPECT_TRUE(covers(w.obstacles, {1.25, 2.25}));   // cell (0, 0) just above the origin
  EXPECT_FALSE(covers(w.obstacles, {1.25, 3.25}));  // cell (0, 2): the top row
  EXPECT_DOUBLE_EQ(w.extent.minX, 1.0);
  EXPECT_DOUBLE_EQ(w.extent.minY, 2.0);
  EXPECT_DOUBLE_EQ(w.extent.maxX, 3.0);
  EXPECT_DOUBLE_EQ(w.extent.maxY, 3.5);
  EXPECT_EQ(w.source, "occupancy grid");
  // Disjoint rectangles: their areas add up to the area of their union.
  double sum = 0;
  for (const Polygon& p : w.obstacles) sum += area(p);
  EXPECT_DOUBLE_EQ(sum, area(normalize(w.obstacles)));

  OccupancyGridOptions known;
  known.unknownIsObstacle = false;
  expectCellsMatch(worldFromOccupancyGrid(v, g, known), v, g, false);
  WorldOptions fileOptions;  // the map files' options carry over
  fileOptions.unknownIsObstacle = false;
  EXPECT_EQ(geometryDigest(worldFromOccupancyGrid(v, g, fileOptions).obstacles),
            geometryDigest(worldFromOccupancyGrid(v, g, known).obstacles));
}

TEST(SceneOccupancyGrid, Uint8IsTheSameBytesWith255Unknown) {
  std::mt19937 rng(11);
  const int values[] = {-1, 0, 0, 0, 30, 99, 100, 100};
  std::vector<std::int8_t> s(37 * 23);
  for (auto& c : s) c = static_cast<std::int8_t>(values[rng() % 8]);
  std::vector<std::uint8_t> u(s.begin(), s.end());  // -1 becomes 255
  const OccupancyGridInfo g = info(37, 23, 0.25, -3.0, 4.0);
  const World a = worldFromOccupancyGrid(s, g), b = worldFromOccupancyGrid(u, g);
  EXPECT_EQ(geometryDigest(a.obstacles), geometryDigest(b.obstacles));
  expectCellsMatch(a, s, g, true);
}

TEST(SceneOccupancyGrid, ACostmapThresholdMakesHighCostsWalls) {
  // Nav2's costmap as an OccupancyGrid: 100 lethal, 99 inscribed, 1..98 inflated costs.
  const std::vector<std::int8_t> v = {0, 1, 50, 98, 99, 100, -1, 0};
  const OccupancyGridInfo g = info(4, 2, 1.0, 0.0, 0.0);
  for (int threshold : {1, 50, 99, 100}) {
    OccupancyGridOptions o;
    o.occupiedThreshold = threshold;
    expectCellsMatch(worldFromOccupancyGrid(v, g, o), v, g, true, threshold);
  }
}

TEST(SceneOccupancyGrid, YawTurnsTheGridAboutItsOrigin) {
  // One obstacle cell (0, 0) of 1 m at origin (10, 20) turned by 90 degrees: local [0,1]^2
  // goes to x in [9, 10], y in [20, 21]; the 2-cell-wide grid reaches y = 22.
  const std::vector<std::int8_t> v = {100, 0};
  const World w = worldFromOccupancyGrid(v, info(2, 1, 1.0, 10.0, 20.0, M_PI / 2));
  EXPECT_NEAR(area(w.obstacles), 1.0, 1e-12);
  const Box2 b = bounds(w.obstacles);
  EXPECT_NEAR(b.minX, 9.0, 1e-12);
  EXPECT_NEAR(b.maxX, 10.0, 1e-12);
  EXPECT_NEAR(b.minY, 20.0, 1e-12);
  EXPECT_NEAR(b.maxY, 21.0, 1e-12);
  EXPECT_NEAR(w.extent.minX, 9.0, 1e-12);
  EXPECT_NEAR(w.extent.maxY, 22.0, 1e-12);
}

// ---- the same cells from a ROS map file ----------------------------------------------------

/// A raw-mode map: each pixel's grey is its cell value (255 unknown), so the file holds the
/// very cells of `v`; the image's first row is the grid's last.
std::string rawMapFile(const std::string& dir, const std::vector<std::int8_t>& v,
                       const OccupancyGridInfo& g, const std::string& origin) {
  std::string pgm = "P5\n" + std::to_string(g.width) + " " + std::to_string(g.height) + "\n255\n";
  for (std::int64_t r = g.height - 1; r >= 0; --r)
    for (std::int64_t c = 0; c < g.width; ++c)
      pgm += static_cast<char>(static_cast<std::uint8_t>(v[r * g.width + c]));
  writeFile(dir, "grid.pgm", pgm);
  return writeFile(dir, "grid.yaml",
                   "image: grid.pgm\nmode: raw\nresolution: 0.05\norigin: " + origin +
                       "\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

void expectIdentical(const World& a, const World& b) {
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    ASSERT_EQ(a.obstacles[i].outer.size(), b.obstacles[i].outer.size());
    EXPECT_TRUE(a.obstacles[i].holes.empty() && b.obstacles[i].holes.empty());
    for (std::size_t k = 0; k < a.obstacles[i].outer.size(); ++k) {
      // Bit for bit: == on doubles (and the digest below tells -0.0 from 0.0).
      EXPECT_EQ(a.obstacles[i].outer[k].x, b.obstacles[i].outer[k].x) << i << "," << k;
      EXPECT_EQ(a.obstacles[i].outer[k].y, b.obstacles[i].outer[k].y) << i << "," << k;
    }
  }
  EXPECT_EQ(geometryDigest(a.obstacles), geometryDigest(b.obstacles));
  EXPECT_EQ(a.extent.minX, b.extent.minX);
  EXPECT_EQ(a.extent.minY, b.extent.minY);
  EXPECT_EQ(a.extent.maxX, b.extent.maxX);
  EXPECT_EQ(a.extent.maxY, b.extent.maxY);
}

TEST(SceneOccupancyGrid, AFileAndAnArrayOfTheSameCellsGiveTheSameWorldBitForBit) {
  const std::string dir = scratchDir();
  std::mt19937 rng(5);
  const int values[] = {-1, 0, 0, 0, 0, 20, 99, 100, 100, 100};
  // Blobs and speckle, so rectangles merge across rows as well as stay single cells.
  const OccupancyGridInfo g = info(61, 47, 0.05, -1.25, 3.5, 0.3);
  std::vector<std::int8_t> v(static_cast<std::size_t>(g.width * g.height));
  for (std::int64_t r = 0; r < g.height; ++r)
    for (std::int64_t c = 0; c < g.width; ++c)
      v[r * g.width + c] = static_cast<std::int8_t>(
          (rng() % 5 == 0) ? values[rng() % 10] : values[((r / 7) * 13 + (c / 5) * 7) % 10]);
  for (const std::string origin : {"[-1.25, 3.5, 0.3]", "[-1.25, 3.5, 0.0]"}) {
    OccupancyGridInfo gi = g;
    gi.originYaw = origin.find("0.3") != std::string::npos ? 0.3 : 0.0;
    const std::string yaml = rawMapFile(dir, v, gi, origin);
    for (bool unknown : {true, false}) {
      WorldOptions o;
      o.unknownIsObstacle = unknown;
      const World file = loadWorld(yaml, o);
      const World memory = worldFromOccupancyGrid(v, gi, o);
      ASSERT_GT(memory.obstacles.size(), 100u);
      expectIdentical(file, memory);
      if (gi.originYaw == 0) expectCellsMatch(memory, v, gi, unknown);
    }
  }
}

// ---- hostile grids -------------------------------------------------------------------------

TEST(SceneOccupancyGridErrors, SizesThatDoNotMatchTheData) {
  const std::vector<std::int8_t> six(6, 0);
  expectInvalid([&] { worldFromOccupancyGrid(six, info(0, 6)); },
                {"occupancy grid 'width'", "at least 1", "got 0"});
  expectInvalid([&] { worldFromOccupancyGrid(six, info(-2, -3)); },
                {"occupancy grid 'width'", "got -2"});
  expectInvalid([&] { worldFromOccupancyGrid(six, info(6, 0)); },
                {"occupancy grid 'height'", "at least 1 row", "got 0"});
  expectInvalid([&] { worldFromOccupancyGrid(six, info(2, -1)); }, {"'height'", "got -1"});
  expectInvalid([&] { worldFromOccupancyGrid(six, info(4, 2)); },
                {"occupancy grid 'data'", "4 x 2 = 8 cell values", "got 6"});
  expectInvalid([&] { worldFromOccupancyGrid(six, info(5, 1)); }, {"'data'", "got 6"});
  // width · height beyond 64 bits: refused before anything is computed from it.
  const std::int64_t big = std::int64_t{1} << 40;
  expectInvalid([&] { worldFromOccupancyGrid(six, info(big, big)); },
                {"occupancy grid 'data'", "1099511627776 x 1099511627776", "overflows"});
  // A product that fits but claims far more than the array holds: never read past it.
  expectInvalid([&] { worldFromOccupancyGrid(six, info(big, 3)); }, {"'data'", "got 6"});
  expectInvalid(
      [&] { worldFromOccupancyGrid(static_cast<const std::int8_t*>(nullptr), 0, info(1, 1)); },
      {"'data'", "got 0"});
}

TEST(SceneOccupancyGridErrors, NumbersThatAreNotFiniteOrMakeNoMap) {
  const std::vector<std::int8_t> v(12, 100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double r : {nan, inf, -inf, 0.0, -0.5})
    expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, r)); },
                  {"occupancy grid 'resolution'", "finite number > 0"});
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 0.5, nan)); },
                {"occupancy grid 'origin.x'", "finite", "nan"});
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 0.5, 0, inf)); },
                {"occupancy grid 'origin.y'", "finite", "inf"});
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 0.5, 0, 0, nan)); },
                {"occupancy grid 'origin.yaw'", "finite"});
  // The map files' extent limits, in the map files' words (cells instead of pixels).
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 1e300)); },
                {"occupancy grid 'resolution'", "map extent is finite", "got 1e+300 m per cell",
                 "4 x 3 cell grid spans 4e+300 m"});
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 0.5, 1e308)); },
                {"occupancy grid 'origin'", "map extent is finite", "got [1e+308, 2]"});
  expectInvalid([&] { worldFromOccupancyGrid(v, info(4, 3, 1e-5, 1e8)); },
                {"occupancy grid 'origin'", "within 2^40 cells of (0, 0)"});
  // ... and the same numbers where a double still resolves the cells are fine.
  EXPECT_NEAR(worldFromOccupancyGrid(v, info(4, 3, 0.1, 1e8)).extent.minX, 1e8, 1e-6);
}

TEST(SceneOccupancyGridErrors, ValuesOutsideMinusOneTo100NameTheCell) {
  std::vector<std::int8_t> s(12, 0);
  s[7] = 101;  // column 3, row 1 of a 4-wide grid
  expectInvalid([&] { worldFromOccupancyGrid(s, info(4, 3)); },
                {"occupancy grid 'data'", "cell 7 (column 3, row 1) holds 101", "-1", "0..100"});
  s[7] = 0;
  s[11] = -2;
  expectInvalid([&] { worldFromOccupancyGrid(s, info(4, 3)); },
                {"cell 11 (column 3, row 2) holds -2"});
  s[11] = -128;
  expectInvalid([&] { worldFromOccupancyGrid(s, info(4, 3)); }, {"holds -128"});
  std::vector<std::uint8_t> u(12, 255);  // all unknown: fine
  EXPECT_DOUBLE_EQ(area(worldFromOccupancyGrid(u, info(4, 3)).obstacles), 12 * 0.25);
  u[0] = 200;
  expectInvalid([&] { worldFromOccupancyGrid(u, info(4, 3)); },
                {"cell 0 (column 0, row 0) holds 200", "255 as uint8"});
  // An invalid value anywhere is found even where no obstacle run would end.
  std::vector<std::uint8_t> last(12, 100);
  last[11] = 254;
  expectInvalid([&] { worldFromOccupancyGrid(last, info(4, 3)); }, {"cell 11", "holds 254"});
}

TEST(SceneOccupancyGridErrors, ThresholdOutside1To100) {
  const std::vector<std::int8_t> v(4, 0);
  for (int t : {0, -5, 101}) {
    OccupancyGridOptions o;
    o.occupiedThreshold = t;
    expectInvalid([&] { worldFromOccupancyGrid(v, info(2, 2), o); },
                  {"occupancy grid 'occupiedThreshold'", "1..100", "got " + std::to_string(t)});
  }
}

TEST(SceneOccupancyGridErrors, TooManyRectanglesIsRefusedBeforeTheyAreMade) {
  // A 1-cell checkerboard 500 wide: 250 rectangles a row, none merged upwards; 401 rows make
  // 100250, above kMaxMapRectangles.
  const std::int64_t w = 500, h = 401;
  std::vector<std::int8_t> v(static_cast<std::size_t>(w * h));
  for (std::int64_t r = 0; r < h; ++r)
    for (std::int64_t c = 0; c < w; ++c) v[r * w + c] = (r + c) % 2 ? 0 : 100;
  ASSERT_GT(static_cast<std::size_t>(w / 2 * h), kMaxMapRectangles);
  expectInvalid(
      [&] { worldFromOccupancyGrid(v, info(w, h, 0.05)); },
      {"occupancy grid 'data'", "500 x 401 cell grid's obstacle cells make 100250 rectangles",
       "limit of " + std::to_string(kMaxMapRectangles), "resample the grid to fewer cells"});
  // One row of 2^22 cells, a checkerboard: 2^21 rectangles, counted exactly without holding
  // its runs (the count takes constant memory; only a grid within the limit has them made).
  std::vector<std::uint8_t> row(std::size_t{1} << 22);
  for (std::size_t c = 0; c < row.size(); ++c) row[c] = c % 2 ? 0 : 100;
  expectInvalid([&] { worldFromOccupancyGrid(row, info(std::int64_t{1} << 22, 1, 1e-3)); },
                {"4194304 x 1 cell grid's obstacle cells make 2097152 rectangles"});
  // 400 rows make exactly the limit, which is read whole.
  v.resize(static_cast<std::size_t>(w * 400));
  EXPECT_EQ(worldFromOccupancyGrid(v, info(w, 400, 0.05)).obstacles.size(), kMaxMapRectangles);
}

}  // namespace
}  // namespace dmg
