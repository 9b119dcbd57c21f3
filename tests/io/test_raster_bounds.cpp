// ROS maps within their bounds: the obstacle rectangles are counted before any is made and a
// map above kMaxMapRectangles is refused (world.hpp), a map at the limit is read whole, and
// unknown YAML keys are errors while every key Nav2's map_io reads is accepted. The images
// are generated here: 1-pixel checkerboards, the worst case of the run merge (one rectangle
// per obstacle pixel), and a random map checked against a brute-force reading of the rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/world.hpp"
#include "support/world_files.hpp"

namespace dmg {
namespace {

using test::expectErrorNaming;
using test::scratchDir;
using test::writeFile;

/// obstacle(x, j): is pixel column x of grid row j (0 = the image's bottom row) an obstacle?
using Cells = std::function<bool(int, int)>;

/// A P5 PGM, 0 (occupied) and 254 (free), top row first as the format stores it.
std::string pgm(int w, int h, const Cells& obstacle) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) s += static_cast<char>(obstacle(x, h - 1 - y) ? 0 : 254);
  return s;
}

constexpr double kResolution = 0.1;

std::string writeMap(const std::string& dir, int w, int h, const Cells& obstacle,
                     const std::string& extraKeys = "") {
  writeFile(dir, "m.pgm", pgm(w, h, obstacle));
  return writeFile(dir, "m.yaml",
                   "image: m.pgm\nresolution: 0.1\norigin: [-3.0, 2.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n" +
                       extraKeys);
}

/// The merge rule read directly: one rectangle per horizontal run of a row, except a run that
/// the row below has too, column for column (that one extends the rectangle below).
std::uint64_t bruteForceCount(int w, int h, const Cells& obstacle) {
  auto runsOf = [&](int j) {
    std::vector<std::pair<int, int>> runs;
    for (int x = 0; x < w; ++x) {
      if (!obstacle(x, j) || (x > 0 && obstacle(x - 1, j))) continue;
      int end = x;
      while (end < w && obstacle(end, j)) ++end;
      runs.emplace_back(x, end);
    }
    return runs;
  };
  std::uint64_t n = 0;
  std::vector<std::pair<int, int>> below;
  for (int j = 0; j < h; ++j) {
    const auto runs = runsOf(j);
    for (const auto& r : runs)
      if (std::find(below.begin(), below.end(), r) == below.end()) ++n;
    below = runs;
  }
  return n;
}

std::uint64_t obstaclePixels(int w, int h, const Cells& obstacle) {
  std::uint64_t n = 0;
  for (int j = 0; j < h; ++j)
    for (int x = 0; x < w; ++x) n += obstacle(x, j) ? 1 : 0;
  return n;
}

const Cells kChecker = [](int x, int j) { return (x + j) % 2 == 0; };

// 500 columns of a 1-pixel checkerboard make 250 rectangles a row, none merged upwards.
constexpr int kWidth = 500;
constexpr int kRowsAtLimit = static_cast<int>(2 * kMaxMapRectangles / kWidth);
static_assert(2 * kMaxMapRectangles % kWidth == 0, "the checkerboard must meet the limit exactly");

TEST(RasterBounds, ACheckerboardAboveTheLimitIsRefusedNamingFileCountAndLimit) {
  const std::string dir = scratchDir();
  // The checkerboard at the limit plus a bottom row holding one pixel, under a free one of the
  // row above (so it cannot merge): one rectangle more than allowed.
  const int h = kRowsAtLimit + 1;
  const Cells oneOver = [](int x, int j) { return j == 0 ? x == 1 : kChecker(x, j - 1); };
  const std::uint64_t count = bruteForceCount(kWidth, h, oneOver);
  ASSERT_EQ(count, kMaxMapRectangles + 1);
  const std::string yaml = writeMap(dir, kWidth, h, oneOver);
  expectErrorNaming(
      [&] { loadWorld(yaml); },
      {yaml, "'image'", std::to_string(count) + " rectangles",
       "limit of " + std::to_string(kMaxMapRectangles), "coarser", "resolution", "crop"});

  // Four times over (a plain checkerboard twice as tall and wide): the full count is named.
  const std::string big = writeMap(dir, 2 * kWidth, 2 * kRowsAtLimit, kChecker);
  expectErrorNaming([&] { loadWorld(big); },
                    {big, std::to_string(4 * kMaxMapRectangles) + " rectangles"});
}

TEST(RasterBounds, ACheckerboardAtTheLimitIsReadWhole) {
  const std::string dir = scratchDir();
  ASSERT_EQ(bruteForceCount(kWidth, kRowsAtLimit, kChecker), kMaxMapRectangles);
  const World w = loadWorld(writeMap(dir, kWidth, kRowsAtLimit, kChecker));
  ASSERT_EQ(w.obstacles.size(), kMaxMapRectangles);
  // Every rectangle is one pixel here; the area is the obstacle pixels' (sums of 0.01 m^2
  // terms: 1e-9 relative covers the rounding of 1e5 additions).
  const double pixelArea = kResolution * kResolution;
  EXPECT_NEAR(area(w.obstacles), obstaclePixels(kWidth, kRowsAtLimit, kChecker) * pixelArea,
              1e-9 * kMaxMapRectangles * pixelArea);
  EXPECT_DOUBLE_EQ(w.extent.minX, -3.0);
  EXPECT_DOUBLE_EQ(w.extent.minY, 2.0);
}

TEST(RasterBounds, ARandomMapMatchesTheRuleAndCoversEachObstaclePixelOnce) {
  const std::string dir = scratchDir();
  const int wd = 97, ht = 61;
  std::mt19937 rng(7);
  std::vector<char> cells(static_cast<std::size_t>(wd) * ht);
  // Noise, plus solid blocks and a diagonal so that runs merge upwards and staircases appear.
  for (int j = 0; j < ht; ++j)
    for (int x = 0; x < wd; ++x) {
      const bool block = (x >= 10 && x < 30 && j >= 5 && j < 25) || (x >= 50 && x < 53);
      const bool diagonal = std::abs(x - j) < 2;
      cells[static_cast<std::size_t>(j) * wd + x] = block || diagonal || rng() % 5 == 0;
    }
  const Cells obstacle = [&](int x, int j) {
    return cells[static_cast<std::size_t>(j) * wd + x] != 0;
  };
  const World w = loadWorld(writeMap(dir, wd, ht, obstacle));
  EXPECT_EQ(w.obstacles.size(), bruteForceCount(wd, ht, obstacle));
  // Each rectangle back to pixel indices (corners are origin + index · 0.1, so rounding is
  // exact): every obstacle pixel covered once, no free pixel covered.
  std::vector<int> cover(cells.size(), 0);
  for (const Polygon& p : w.obstacles) {
    ASSERT_EQ(p.outer.size(), 4u);
    const Box2 b = bounds(PolygonSet{p});
    const int x0 = static_cast<int>(std::lround((b.minX + 3.0) / kResolution));
    const int x1 = static_cast<int>(std::lround((b.maxX + 3.0) / kResolution));
    const int j0 = static_cast<int>(std::lround((b.minY - 2.0) / kResolution));
    const int j1 = static_cast<int>(std::lround((b.maxY - 2.0) / kResolution));
    ASSERT_TRUE(0 <= x0 && x0 < x1 && x1 <= wd && 0 <= j0 && j0 < j1 && j1 <= ht);
    for (int j = j0; j < j1; ++j)
      for (int x = x0; x < x1; ++x) ++cover[static_cast<std::size_t>(j) * wd + x];
  }
  for (std::size_t i = 0; i < cells.size(); ++i)
    ASSERT_EQ(cover[i], cells[i] ? 1 : 0) << "pixel " << i % wd << ", row " << i / wd;
}

TEST(RasterBounds, AnUnknownKeyIsAnErrorNamingFileKeyLineAndTheKeysExpected) {
  const std::string dir = scratchDir();
  const Cells one = [](int x, int j) { return x == 0 && j == 0; };
  writeFile(dir, "m.pgm", pgm(2, 2, one));
  const std::string typo = writeFile(
      dir, "typo.yaml",
      "image: m.pgm\nresolution: 0.1\nnegat: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n");
  expectErrorNaming([&] { loadWorld(typo); },
                    {typo, "'negat'", "line 3", "unknown key", "negate", "image", "resolution",
                     "origin", "occupied_thresh", "free_thresh", "mode"});
  // A polygon world's key in a ROS map is as unknown (it would be silently dropped).
  const std::string mixed =
      writeMap(dir, 2, 2, one, "polygons:\n  - outer: [[0, 0], [1, 0], [1, 1]]\n");
  expectErrorNaming([&] { loadWorld(mixed); }, {mixed, "'polygons'", "line 7", "unknown key"});
}

TEST(RasterBounds, EveryKeyNav2ReadsIsAccepted) {
  const std::string dir = scratchDir();
  // map_saver's output (Nav2 writes these seven keys, ROS 1 the first six).
  const Cells one = [](int x, int j) { return x == 1 && j == 0; };
  const std::string yaml = writeMap(dir, 2, 2, one, "mode: trinary\n");
  const World w = loadWorld(yaml);
  ASSERT_EQ(w.obstacles.size(), 1u);
  EXPECT_NEAR(area(w.obstacles), kResolution * kResolution, 1e-15);
  // negate as Nav2 also reads it (a bool): the free pixels become the obstacles.
  writeFile(dir, "n.yaml",
            "image: m.pgm\nmode: scale\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: true\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(loadWorld(dir + "/n.yaml").obstacles.size(), 2u);  // the top row, and (0, 0)
}

}  // namespace
}  // namespace dmg
