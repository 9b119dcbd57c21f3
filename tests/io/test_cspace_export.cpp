// An overlap grid as pictures, arrays and CSV (include/dmg/io/cspace_export.hpp), against
// the grid's own per-sample answers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dmg/io/cspace_export.hpp"

namespace dmg {
namespace {

OverlapGrid smallGrid() {
  World w;
  w.obstacles = normalize({Polygon{{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}, {}}});
  w.extent = Box2{-2, -2, 2, 2};
  Robot r;
  r.shape = normalize({Polygon{{{-0.3, -0.1}, {0.3, -0.1}, {0.3, 0.1}, {-0.3, 0.1}}, {}}});
  CspaceOptions o;
  o.cell = 0.1;
  o.orientations = 8;
  o.progress = false;
  return buildOverlapGrid(w, r, w.extent, o);
}

TEST(CspaceExport, NearestSliceWrapsTheAngle) {
  GridSpec g;
  g.orientations = 8;
  const double step = kTwoPi / 8;
  for (int k = -16; k <= 16; ++k) {
    EXPECT_EQ(nearestSlice(g, k * step + 0.4 * step), ((k % 8) + 8) % 8) << k;
    EXPECT_EQ(nearestSlice(g, k * step - 0.4 * step), ((k % 8) + 8) % 8) << k;
  }
}

TEST(CspaceExport, ClassValuesAndCsvAreTheGridsAnswers) {
  const OverlapGrid grid = smallGrid();
  const GridSpec& g = grid.spec();
  const std::vector<float> v = classValues(grid);
  ASSERT_EQ(v.size(), g.size());
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix)
        ASSERT_EQ(v[g.index(ix, iy, j)], static_cast<float>(grid.classAt(ix, iy, j)));

  const std::string dir = ::testing::TempDir() + "dmg_cspace_export_";
  std::ofstream(dir + "states.csv") << "x,y,theta\n1,1,0\n# a comment\n-1.5,-1.5,0.3\n9,9,0\n";
  std::array<std::size_t, 4> counts;
  const std::string csv = queryStatesCsv(grid, dir + "states.csv", counts);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x,y,theta,overlap,class");
  for (const auto& [x, y, t] : {std::array<double, 3>{1, 1, 0}, {-1.5, -1.5, 0.3}, {9, 9, 0}}) {
    std::getline(lines, line);
    // At 17 significant digits (the CSV echoes what it read exactly, not at a stream's 6).
    std::ostringstream expected;
    expected.precision(17);
    expected << x << ',' << y << ',' << t << ',' << grid.overlap(x, y, t) << ',' << toString(grid.classify(x, y, t));
    EXPECT_EQ(line, expected.str());
  }
  EXPECT_EQ(counts[0] + counts[1] + counts[2] + counts[3], 3u);
  EXPECT_EQ(counts[3], 1u);  // (9, 9) is outside the grid
  std::ofstream(dir + "bad.csv") << "1,2\n";
  EXPECT_THROW((void)queryStatesCsv(grid, dir + "bad.csv", counts), std::runtime_error);
}

TEST(CspaceExport, SliceImageSizeAndContour) {
  const OverlapGrid grid = smallGrid();
  const GridSpec& g = grid.spec();
  const RgbImage image = cspaceSliceImage(grid, 0, 0.03, 3);
  EXPECT_EQ(image.width, 3 * g.nx);
  EXPECT_EQ(image.height, 3 * g.ny);
  // The contour c = ε is drawn red somewhere around the obstacle, and a far free corner is white.
  bool red = false;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) red = red || (image.rgb[p] == 220 && image.rgb[p + 1] == 20);
  EXPECT_TRUE(red);
  EXPECT_EQ(image.rgb[0], 255);
}

}  // namespace
}  // namespace dmg
