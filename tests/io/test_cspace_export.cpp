// An overlap grid as pictures, arrays and CSV (include/dmg/io/cspace_export.hpp), against
// the grid's own per-sample answers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "dmg/io/cspace_export.hpp"

namespace dmg {
namespace {

World smallWorld() {
  World w;
  w.obstacles = normalize({Polygon{{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}, {}}});
  w.extent = Box2{-2, -2, 2, 2};
  return w;
}

// A 0.6 × 2·halfHeight robot; with the square one (halfHeight 0.3) the slices hold all three
// classes (the thin one's band margin leaves no sample provably in collision).
OverlapGrid smallGrid(bool storeOverlap = true, double halfHeight = 0.1) {
  const World w = smallWorld();
  Robot r;
  const double h = halfHeight;
  r.shape = normalize({Polygon{{{-0.3, -h}, {0.3, -h}, {0.3, h}, {-0.3, h}}, {}}});
  CspaceOptions o;
  o.cell = 0.1;
  o.orientations = 8;
  o.progress = false;
  o.storeOverlap = storeOverlap;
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
    expected << x << ',' << y << ',' << t << ',' << grid.overlap(x, y, t) << ','
             << toString(grid.classify(x, y, t));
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
  EXPECT_GT(image.height, 3 * g.ny);  // the legend strip
  // The contour c = ε is drawn red somewhere around the obstacle, and a far free corner is white.
  bool red = false;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3)
    red = red || (image.rgb[p] == 220 && image.rgb[p + 1] == 20);
  EXPECT_TRUE(red);
  EXPECT_EQ(image.rgb[0], 255);
}

using Colour = std::array<int, 3>;

Colour at(const RgbImage& image, int x, int y) {
  const std::uint8_t* p = image.rgb.data() + 3 * (static_cast<std::size_t>(y) * image.width + x);
  return {p[0], p[1], p[2]};
}

// How many pixels of each colour the strip below the map (rows from mapHeight) holds.
std::map<Colour, int> stripColours(const RgbImage& image, int mapHeight) {
  std::map<Colour, int> n;
  for (int y = mapHeight; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) ++n[at(image, x, y)];
  return n;
}

const Colour kWhite{255, 255, 255}, kBlack{0, 0, 0};
// The documented blends worked out by hand: amber (255, 190, 60) at 1/2 over white and blue
// (40, 70, 200) at 0.6 over white, truncated.
const Colour kBand{255, 222, 157}, kObstacles{126, 144, 222};
constexpr int kSwatch = 7 * 7;  // inside the frame, on pictures narrower than 600 pixels

// Without stored c every map pixel is its class's colour, and the strip below the map holds
// exactly those colours: one 7×7 swatch each, on white, with black frames and labels.
TEST(CspaceExport, LegendSwatchesAreTheClassColours) {
  const OverlapGrid grid = smallGrid(false, 0.3);
  const GridSpec& g = grid.spec();
  const int zoom = 2;
  const RgbImage image = cspaceSliceImage(grid, 1, 0.03, zoom);
  ASSERT_EQ(image.width, zoom * g.nx);
  ASSERT_GT(image.height, zoom * g.ny + 1 + 7);
  const std::map<CellClass, Colour> classColour{
      {CellClass::Free, kWhite}, {CellClass::Band, kBand}, {CellClass::Collision, {80, 80, 80}}};
  std::map<CellClass, int> seen;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const CellClass c = grid.classAt(ix, iy, 1);
      ++seen[c];
      for (int d = 0; d < zoom * zoom; ++d)
        ASSERT_EQ(at(image, ix * zoom + d % zoom, (g.ny - 1 - iy) * zoom + d / zoom),
                  classColour.at(c))
            << ix << ' ' << iy;
    }
  ASSERT_EQ(seen.size(), 3u);  // the slice shows all three classes
  for (int x = 0; x < image.width; ++x) ASSERT_EQ(at(image, x, zoom * g.ny), kBlack) << x;
  const std::map<Colour, int> strip = stripColours(image, zoom * g.ny);
  EXPECT_EQ(strip.size(), 4u);
  EXPECT_EQ(strip.at(kBand), kSwatch);
  EXPECT_EQ(strip.at(Colour{80, 80, 80}), kSwatch);
  EXPECT_GT(strip.at(kBlack), 4 * 8);  // frames and text
  EXPECT_GT(strip.at(kWhite), 0);
}

// With c: the white of c = 0, the darkest grey (c >= 1, as the map draws it), the contour's
// red, the band over white and the obstacles over white, each one swatch.
TEST(CspaceExport, LegendSwatchesWithOverlapAndObstacles) {
  const OverlapGrid grid = smallGrid(true, 0.3);
  const GridSpec& g = grid.spec();
  // The robot lies wholly inside the square at its centre (1, 1): c = 1 there.
  const int cx = static_cast<int>(std::lround((1 - g.originX) / g.cell));
  const int cy = static_cast<int>(std::lround((1 - g.originY) / g.cell));
  ASSERT_GE(grid.overlapData()[g.index(cx, cy, 0)], 1.0f);
  ASSERT_EQ(grid.classAt(cx, cy, 0), CellClass::Collision);
  const RgbImage plain = cspaceSliceImage(grid, 0, 0.03, 1);
  const Colour darkest = at(plain, cx, g.ny - 1 - cy);
  EXPECT_LT(darkest[0], 60);  // 255 · (1 − 0.8) at most

  const RgbImage image = cspaceSliceImage(grid, 0, 0.03, 1, smallWorld().obstacles);
  // Wider than the map only for the longest entry: 4 + 9 + 3 + "OVERLAP = 0.03" (14 · 6 − 1)
  // + 4 pixels.
  ASSERT_EQ(image.width, std::max(g.nx, 103));
  const std::map<Colour, int> strip = stripColours(image, g.ny);
  EXPECT_EQ(strip.size(), 6u);
  for (const Colour& c : {darkest, Colour{220, 20, 20}, kBand, kObstacles}) {
    ASSERT_TRUE(strip.count(c)) << c[0] << ' ' << c[1] << ' ' << c[2];
    EXPECT_EQ(strip.at(c), kSwatch) << c[0] << ' ' << c[1] << ' ' << c[2];
  }
}

}  // namespace
}  // namespace dmg
