// rasterizeCoverageRows() against the full raster (the reference): rows [b, e) must be the
// full raster's rows BIT FOR BIT (memcmp, no tolerance) — the C-space grid update
// (cspace/grid_update.hpp) relies on it to give the classes of a rebuild — also when only the
// polygons whose box meets the rows are passed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "support/random_polygons.hpp"

namespace {

using namespace dmg;

/// Polygons of `all` whose vertical extent can reach pixel rows [b, e) of the frame (one row of
/// slack each side; the rasterizer's own row test is the exact one).
PolygonSet reaching(const PolygonSet& all, const PixelFrame& f, int b, int e) {
  PolygonSet out;
  for (const Polygon& p : all) {
    const Box2 box = bounds(PolygonSet{p});
    const double lo = std::floor((box.minY - f.originY) / f.cell + 0.5) - 1;
    const double hi = std::floor((box.maxY - f.originY) / f.cell + 0.5) + 1;
    if (hi >= b && lo < e) out.push_back(p);
  }
  return out;
}

bool sameBits(const std::vector<double>& full, const PixelFrame& f, int b,
              const std::vector<double>& rows) {
  if (rows.size() % static_cast<std::size_t>(std::max(f.nx, 1)) != 0) return false;
  return std::memcmp(full.data() + static_cast<std::size_t>(b) * f.nx, rows.data(),
                     rows.size() * sizeof(double)) == 0;
}

TEST(GeometryRasterizeRows, RowsAreTheFullRastersRowsBitForBit) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0, nonzero = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Random frames: cells and origins that put vertices anywhere relative to the pixels, and
    // shapes that cross the frame's sides (left of it, right of it, above and below).
    PixelFrame f;
    f.nx = 5 + static_cast<int>(120 * u(rng));
    f.ny = 5 + static_cast<int>(120 * u(rng));
    f.cell = 0.01 + 0.2 * u(rng);
    f.originX = -2 + 4 * u(rng);
    f.originY = -2 + 4 * u(rng);
    const double size = std::max(f.nx, f.ny) * f.cell;
    PolygonSet world = test::randomWorld(rng, 3 + trial % 10, size, 0.02 * size, 0.3 * size);
    for (Polygon& p : world)
      for (Point2& q : p.outer) q = {q.x + f.originX - 0.1 * size, q.y + f.originY - 0.1 * size};
    for (Polygon& p : world)
      for (Ring& h : p.holes)
        for (Point2& q : h) q = {q.x + f.originX - 0.1 * size, q.y + f.originY - 0.1 * size};
    // Unnormalized overlapping boxes too: the sums of several polygons per row.
    world.push_back({{{f.originX, f.originY},
                      {f.originX + 0.5 * size, f.originY},
                      {f.originX + 0.5 * size, f.originY + 0.37 * size},
                      {f.originX, f.originY + 0.37 * size}},
                     {}});
    const std::vector<double> full = rasterizeCoverage(world, f);
    for (double v : full) nonzero += v > 0;
    for (int k = 0; k < 6; ++k) {
      int b = static_cast<int>(f.ny * u(rng)), e = static_cast<int>(f.ny * u(rng));
      if (b > e) std::swap(b, e);
      if (k == 0) b = 0, e = f.ny;
      if (k == 1) e = b + 1;  // one row
      const std::vector<double> rows = rasterizeCoverageRows(world, f, b, e);
      ASSERT_EQ(rows.size(), static_cast<std::size_t>(e - b) * f.nx);
      EXPECT_TRUE(sameBits(full, f, b, rows)) << "trial " << trial << " rows " << b << ".." << e;
      const PolygonSet some = reaching(world, f, b, e);
      EXPECT_TRUE(sameBits(full, f, b, rasterizeCoverageRows(some, f, b, e)))
          << "trial " << trial << " rows " << b << ".." << e << " with " << some.size() << " of "
          << world.size() << " polygons";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 240);
  EXPECT_GT(nonzero, 10000) << "the worlds must cover pixels for the check to mean anything";
}

TEST(GeometryRasterizeRows, VerticesOnRowBoundaries) {
  // Edges that start or end exactly on the boundary between two rows, and a polygon that ends
  // exactly where the requested rows begin: it must add nothing there.
  const PixelFrame f{20, 20, 1.0, 0.0, 0.0};
  const PolygonSet world = {{{{2.5, 2.5}, {9.5, 2.5}, {9.5, 7.5}, {2.5, 7.5}}, {}},
                            {{{4.2, 7.5}, {15.0, 7.5}, {11.0, 12.5}}, {}},
                            {{{-3.0, 12.5}, {30.0, 12.5}, {5.0, 25.0}}, {}}};
  const std::vector<double> full = rasterizeCoverage(world, f);
  for (int b = 0; b <= f.ny; ++b)
    for (int e = b; e <= f.ny; ++e) {
      EXPECT_TRUE(sameBits(full, f, b, rasterizeCoverageRows(world, f, b, e))) << b << ".." << e;
      EXPECT_TRUE(sameBits(full, f, b, rasterizeCoverageRows(reaching(world, f, b, e), f, b, e)))
          << b << ".." << e;
    }
}

TEST(GeometryRasterizeRows, BadRowsAreRefused) {
  const PixelFrame f{10, 8, 1.0, 0.0, 0.0};
  const PolygonSet none;
  EXPECT_THROW(rasterizeCoverageRows(none, f, -1, 3), std::invalid_argument);
  EXPECT_THROW(rasterizeCoverageRows(none, f, 4, 3), std::invalid_argument);
  EXPECT_THROW(rasterizeCoverageRows(none, f, 0, 9), std::invalid_argument);
  EXPECT_TRUE(rasterizeCoverageRows(none, f, 3, 3).empty());
  EXPECT_EQ(rasterizeCoverageRows(none, f, 0, 8).size(), 80u);
}

}  // namespace
