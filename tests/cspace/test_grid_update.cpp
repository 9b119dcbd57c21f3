// GridUpdater (cspace/grid_update.hpp) against the independent reference: a full
// buildOverlapGrid of the new world with the same options. The classes must be equal BYTE FOR
// BYTE (memcmp: they are integer-count decisions, no tolerance), the lookups through the block
// summaries must equal the reference's at every sample, and the update must have recomputed
// far fewer samples than the grid holds (the locality is what the updater is for).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/cspace/cspace.hpp"
#include "dmg/cspace/grid_update.hpp"
#include "support/random_polygons.hpp"

namespace dmg {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

/// A non-convex L, its reference point off its centroid, with bars 0.6 m thick: eroded by the
/// band's margin (0.18–0.24 m at 16 orientations) it keeps an area, so the grids have
/// Collision samples and the collision test is exercised too.
Robot lRobot() {
  Robot r;
  r.shape = normalize(
      {Polygon{{{-0.6, -0.4}, {0.6, -0.4}, {0.6, 0.2}, {0.0, 0.2}, {0.0, 0.6}, {-0.6, 0.6}}, {}}});
  r.name = "L";
  r.source = "test robot";
  return r;
}

CspaceOptions options(OverlapMethod method, double cell, int n) {
  CspaceOptions o;
  o.method = method;
  o.cell = cell;
  o.orientations = n;
  o.storeOverlap = false;
  o.progress = false;
  return o;
}

World world(PolygonSet obstacles, const std::string& name = "test world") {
  World w;
  w.obstacles = std::move(obstacles);
  w.source = name;
  return w;
}

struct Checked {
  GridUpdateStats stats;
  std::shared_ptr<const OverlapGrid> grid;
};

/// Updates to `next` and compares with a rebuild; returns the stats.
Checked updateAndCompare(GridUpdater& u, const World& next, const Robot& robot, const Box2& bounds,
                         const CspaceOptions& o, const std::string& what) {
  Checked c;
  c.grid = u.update(next, &c.stats);
  const OverlapGrid ref = buildOverlapGrid(next, robot, bounds, o);
  EXPECT_EQ(ref.spec(), c.grid->spec()) << what;
  EXPECT_EQ(ref.info().worldDigest, c.grid->info().worldDigest) << what;
  EXPECT_EQ(ref.classBytes(), c.grid->classBytes()) << what;
  EXPECT_EQ(0, std::memcmp(ref.classData(), c.grid->classData(), ref.classBytes()))
      << what << ": classes differ";
  const GridSpec& g = ref.spec();
  std::size_t wrong = 0;
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix)
        wrong += ref.classAt(ix, iy, j) != c.grid->classAt(ix, iy, j);
  EXPECT_EQ(wrong, 0u) << what << ": lookups through the summaries differ";
  EXPECT_EQ(c.grid.get(), u.grid().get());
  return c;
}

/// A random world of star polygons with holes in a 10 m square, not merged (the edits below
/// add and remove polygons as a map server would).
PolygonSet starWorld(std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PolygonSet w;
  for (int k = 0; k < count; ++k) {
    const double cx = 10 * u(rng), cy = 10 * u(rng), r = 0.2 + 0.5 * u(rng);
    Polygon p{test::starRing(rng, cx, cy, 0.6 * r, r, 5 + k % 7), {}};
    if (k % 3 == 0)
      p.holes.push_back(test::reversed(test::starRing(rng, cx, cy, 0.2 * r, 0.4 * r, 6)));
    w.push_back(p);
  }
  return w;
}

class GridUpdateMethods : public ::testing::TestWithParam<OverlapMethod> {};

TEST_P(GridUpdateMethods, RandomEditsGiveTheRebuildsClasses) {
  const OverlapMethod method = GetParam();
  std::mt19937_64 rng(7 + static_cast<int>(method));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Robot robot = lRobot();
  // Direct is the no-FFT reference; kept small (it refuses big grids).
  const double cell = method == OverlapMethod::Direct ? 0.2 : 0.1;
  const Box2 bounds{0, 0, 10, 10};
  const CspaceOptions o = options(method, cell, 16);
  PolygonSet obstacles = starWorld(rng, 25);
  auto grid =
      std::make_shared<const OverlapGrid>(buildOverlapGrid(world(obstacles), robot, bounds, o));
  GridUpdater updater(grid, world(obstacles), robot);
  std::size_t changed = 0;
  for (int edit = 0; edit < 8; ++edit) {
    const int kind = edit % 4;
    if (kind == 0) {  // remove one
      obstacles.erase(obstacles.begin() + static_cast<long>(u(rng) * obstacles.size()));
    } else if (kind == 1) {  // add a star somewhere in the middle of the order
      const double cx = 10 * u(rng), cy = 10 * u(rng);
      obstacles.insert(obstacles.begin() + static_cast<long>(u(rng) * obstacles.size()),
                       Polygon{test::starRing(rng, cx, cy, 0.2, 0.6, 9), {}});
    } else if (kind == 2) {  // move one
      const std::size_t i = static_cast<std::size_t>(u(rng) * obstacles.size());
      const double dx = u(rng) - 0.5, dy = u(rng) - 0.5;
      for (Point2& p : obstacles[i].outer) p = {p.x + dx, p.y + dy};
      for (Ring& h : obstacles[i].holes)
        for (Point2& p : h) p = {p.x + dx, p.y + dy};
    } else {  // remove one, add two boxes
      obstacles.erase(obstacles.begin());
      const double x = 9 * u(rng), y = 9 * u(rng);
      obstacles.push_back(rect(x, y, x + 0.3 + u(rng), y + 0.25));
      obstacles.push_back(rect(y, x, y + 0.2, x + 0.2 + u(rng)));
    }
    const Checked c =
        updateAndCompare(updater, world(obstacles), robot, bounds, o,
                         std::string(toString(method)) + " edit " + std::to_string(edit));
    EXPECT_GT(c.stats.rowsRasterized, 0u);
    EXPECT_LT(c.stats.recomputedSamples, c.grid->spec().size() / 3)
        << "edit " << edit << ": not local";
    changed += c.stats.changedSamples;
  }
  EXPECT_GT(changed, 1000u) << "the edits must change classes for the comparison to mean anything";
  for (double f : updater.grid()->classFractions()) EXPECT_GT(f, 0.01) << "every class must occur";
}

INSTANTIATE_TEST_SUITE_P(Methods, GridUpdateMethods,
                         ::testing::Values(OverlapMethod::Rotate, OverlapMethod::Dmg,
                                           OverlapMethod::Direct),
                         [](const ::testing::TestParamInfo<OverlapMethod>& i) {
                           return std::string(toString(i.param));
                         });

/// A ROS-like raster world: one unit-square polygon per occupied pixel of a 0.1 m map, as a
/// map server's occupancy grid would give before any merging.
struct RasterMap {
  int nx, ny;
  double res;
  std::vector<char> occupied;
  PolygonSet polygons() const {
    PolygonSet out;
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (occupied[static_cast<std::size_t>(y) * nx + x])
          out.push_back(rect(x * res, y * res, (x + 1) * res, (y + 1) * res));
    return out;
  }
  void set(int x0, int y0, int x1, int y1, char v) {
    for (int y = std::max(0, y0); y < std::min(ny, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(nx, x1); ++x)
        occupied[static_cast<std::size_t>(y) * nx + x] = v;
  }
};

TEST(GridUpdate, RasterMapPixelsSetAndClearedBoxMovedAndTheMapsEdge) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RasterMap map{80, 60, 0.1, std::vector<char>(80 * 60, 0)};
  map.set(0, 0, 80, 2, 1);  // walls
  map.set(0, 0, 2, 60, 1);
  map.set(20, 10, 24, 50, 1);  // a rack
  map.set(50, 30, 56, 36, 1);  // a box
  for (int k = 0; k < 60; ++k) {
    const int x = static_cast<int>(80 * u(rng)), y = static_cast<int>(60 * u(rng));
    map.set(x, y, x + 1, y + 1, 1);  // speckle
  }
  const Robot robot = lRobot();
  const Box2 bounds{0, 0, 8, 6};
  // The grid's cell differs from the map's pixel, so the squares' edges fall anywhere in it.
  const CspaceOptions o = options(OverlapMethod::Rotate, 0.07, 16);
  auto grid = std::make_shared<const OverlapGrid>(
      buildOverlapGrid(world(map.polygons()), robot, bounds, o));
  GridUpdater updater(grid, world(map.polygons()), robot);
  const std::size_t samples = grid->spec().size();
  struct Edit {
    const char* what;
    int x0, y0, x1, y1;
    char value;
  };
  const Edit edits[] = {
      {"pixel set", 40, 20, 41, 21, 1},         {"pixel cleared", 40, 20, 41, 21, 0},
      {"box cleared", 50, 30, 56, 36, 0},       {"box set elsewhere", 60, 40, 66, 46, 1},
      {"at the right edge", 76, 50, 80, 60, 1}, {"at the bottom edge", 30, 0, 36, 4, 0},
      {"corner cleared", 0, 0, 3, 3, 0}};
  for (const Edit& e : edits) {
    map.set(e.x0, e.y0, e.x1, e.y1, e.value);
    const Checked c = updateAndCompare(updater, world(map.polygons()), robot, bounds, o, e.what);
    EXPECT_GT(c.stats.changedPixels, 0u) << e.what;
    EXPECT_GT(c.stats.changedSamples, 0u) << e.what;
    EXPECT_LT(c.stats.recomputedSamples, samples / 8) << e.what << ": not local";
  }
  // Several squares at once, in several places.
  map.set(10, 40, 12, 42, 1);
  map.set(70, 5, 71, 6, 1);
  map.set(22, 20, 23, 30, 0);
  updateAndCompare(updater, world(map.polygons()), robot, bounds, o, "three places");
  for (double f : updater.grid()->classFractions()) EXPECT_GT(f, 0.01) << "every class must occur";
}

TEST(GridUpdate, ChangesTouchingNothingAndTheSameWorld) {
  const Robot robot = lRobot();
  const Box2 bounds{0, 0, 6, 6};
  const CspaceOptions o = options(OverlapMethod::Rotate, 0.1, 8);
  const PolygonSet base{rect(1, 1, 3, 2), rect(4, 4, 5, 5.5)};
  auto grid = std::make_shared<const OverlapGrid>(buildOverlapGrid(world(base), robot, bounds, o));
  GridUpdater updater(grid, world(base), robot);

  // The same polygons: the same grid, nothing recomputed.
  GridUpdateStats st;
  EXPECT_EQ(updater.update(world(base, "another file"), &st).get(), grid.get());
  EXPECT_EQ(st.rowsRasterized, 0u);
  EXPECT_EQ(st.recomputedSamples, 0u);

  // A polygon far outside the frame: no row, no pixel, no sample; a new digest.
  PolygonSet far = base;
  far.push_back(rect(100, 100, 101, 101));
  Checked c = updateAndCompare(updater, world(far), robot, bounds, o, "far away");
  EXPECT_EQ(c.stats.rowsRasterized, 0u);
  EXPECT_EQ(c.stats.changedPixels, 0u);
  EXPECT_EQ(c.stats.recomputedSamples, 0u);
  EXPECT_NE(c.grid->info().worldDigest, grid->info().worldDigest);

  // A box inside another whose vertices fall in pixels already full: rows rasterized, no
  // pixel changed (the coverage clamps at 1).
  PolygonSet inside = far;
  inside.push_back(rect(1.5, 1.3, 2.5, 1.7));
  c = updateAndCompare(updater, world(inside), robot, bounds, o, "inside another");
  EXPECT_GT(c.stats.rowsRasterized, 0u);
  EXPECT_EQ(c.stats.changedPixels, 0u);
  EXPECT_EQ(c.stats.recomputedSamples, 0u);

  // Reordered polygons: counted as changed (the coverage sums run in polygon order), and
  // still the rebuild's classes.
  PolygonSet reordered = inside;
  std::reverse(reordered.begin(), reordered.end());
  c = updateAndCompare(updater, world(reordered), robot, bounds, o, "reordered");
  EXPECT_GT(c.stats.polygonsAdded, 0u);

  // The same polygon twice (the multiset), then one of the two removed. Equal copies are
  // matched first to first, so a copy inserted before the old one makes the old one count as
  // moved: one polygon more than needed is re-rasterized, the classes are the rebuild's.
  PolygonSet twice = reordered;
  twice.insert(twice.begin() + 1, base[0]);
  c = updateAndCompare(updater, world(twice), robot, bounds, o, "a polygon twice");
  EXPECT_GE(c.stats.polygonsAdded, 1u);
  EXPECT_LE(c.stats.polygonsAdded + c.stats.polygonsRemoved, 3u);
  twice.erase(twice.begin() + 1);
  c = updateAndCompare(updater, world(twice), robot, bounds, o, "one of the two removed");
  EXPECT_GE(c.stats.polygonsRemoved, 1u);
  EXPECT_LE(c.stats.polygonsAdded + c.stats.polygonsRemoved, 3u);
  twice.push_back(base[0]);  // a copy appended after the other: matched in order, one added
  c = updateAndCompare(updater, world(twice), robot, bounds, o, "a copy appended");
  EXPECT_EQ(c.stats.polygonsAdded, 1u);
  EXPECT_EQ(c.stats.polygonsRemoved, 0u);
}

TEST(GridUpdate, OrientationCounts) {
  std::mt19937_64 rng(5);
  const Robot robot = lRobot();
  const Box2 bounds{0, 0, 10, 10};
  for (int n : {8, 16, 72}) {
    PolygonSet obstacles = starWorld(rng, 20);
    const CspaceOptions o = options(OverlapMethod::Rotate, n == 72 ? 0.125 : 0.1, n);
    auto grid =
        std::make_shared<const OverlapGrid>(buildOverlapGrid(world(obstacles), robot, bounds, o));
    GridUpdater updater(grid, world(obstacles), robot);
    const std::vector<std::uint8_t> before(grid->classData(),
                                           grid->classData() + grid->classBytes());
    obstacles.push_back(rect(4.1, 4.3, 5.1, 5.3));  // a 1 m box
    obstacles.erase(obstacles.begin() + 3);
    const Checked c =
        updateAndCompare(updater, world(obstacles), robot, bounds, o, "N = " + std::to_string(n));
    EXPECT_GT(c.stats.changedSamples, 0u);
    EXPECT_LT(c.stats.recomputedSamples, grid->spec().size() / 4) << "N = " << n;
    // The old grid is untouched: its readers are never disturbed.
    EXPECT_EQ(0, std::memcmp(before.data(), grid->classData(), before.size())) << "N = " << n;
    obstacles.pop_back();  // and removed again: back to a world without the box
    updateAndCompare(updater, world(obstacles), robot, bounds, o,
                     "N = " + std::to_string(n) + ", removed");
  }
}

TEST(GridUpdate, AGridLoadedFromItsFileUpdatesToo) {
  // A memory-mapped grid (cspace_file.cpp): the updater reads it, the result owns a copy.
  const Robot robot = lRobot();
  const Box2 bounds{0, 0, 5, 5};
  const CspaceOptions o = options(OverlapMethod::Rotate, 0.1, 12);
  PolygonSet obstacles{rect(1, 1, 2, 3), rect(3, 0.5, 3.4, 4)};
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dmg-grid-update-" + std::to_string(::getpid()) + ".dmgc"))
                               .string();
  saveOverlapGrid(path, buildOverlapGrid(world(obstacles), robot, bounds, o));
  auto loaded = std::make_shared<const OverlapGrid>(loadOverlapGrid(path));
  std::filesystem::remove(path);
  GridUpdater updater(loaded, world(obstacles), robot);
  obstacles.push_back(rect(0.3, 4.2, 0.7, 4.7));  // in the open: Free samples become Band
  const Checked c = updateAndCompare(updater, world(obstacles), robot, bounds, o, "loaded grid");
  EXPECT_GT(c.stats.changedSamples, 0u);
}

TEST(GridUpdate, RefusesGridsWithOverlapValuesAndOtherInputs) {
  const Robot robot = lRobot();
  const Box2 bounds{0, 0, 4, 4};
  const PolygonSet base{rect(1, 1, 2, 2)};
  CspaceOptions withC = options(OverlapMethod::Rotate, 0.1, 8);
  withC.storeOverlap = true;
  auto c = std::make_shared<const OverlapGrid>(buildOverlapGrid(world(base), robot, bounds, withC));
  try {
    GridUpdater bad(c, world(base), robot);
    ADD_FAILURE() << "a grid with c was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("overlap values"), std::string::npos) << e.what();
  }
  auto grid = std::make_shared<const OverlapGrid>(
      buildOverlapGrid(world(base), robot, bounds, options(OverlapMethod::Rotate, 0.1, 8)));
  try {
    GridUpdater bad(grid, world({rect(1, 1, 2, 2.5)}), robot);
    ADD_FAILURE() << "a grid of another world was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("another world"), std::string::npos) << e.what();
  }
  Robot other = robot;
  other.shape = normalize({rect(-0.2, -0.2, 0.2, 0.2)});
  EXPECT_THROW(GridUpdater(grid, world(base), other), std::invalid_argument);
  EXPECT_THROW(GridUpdater(nullptr, world(base), robot), std::invalid_argument);
  GridUpdater updater(grid, world(base), robot);
  // A new obstacle with a NaN vertex is refused, and the updater keeps its world.
  PolygonSet nan = base;
  nan.push_back(rect(0.5, 0.5, 1.0, std::nan("")));
  EXPECT_THROW(updater.update(world(nan)), std::invalid_argument);
  EXPECT_EQ(updater.grid().get(), grid.get());
  EXPECT_EQ(updater.update(world(base)).get(), grid.get());
}

}  // namespace
}  // namespace dmg
