// The overlap grid against exact polygon geometry (Boost.Geometry via geometry.hpp), the
// methods against each other, and the soundness of the classes between samples.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "dmg/cspace/cspace.hpp"

namespace dmg {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

/// A small world: walls, a pillar, a ring with a hole, a thin diagonal wall.
World testWorld() {
  World w;
  PolygonSet obstacles{rect(-4, -4, 4, -3.6), rect(-4, -4, -3.6, 4), rect(1, 1, 2, 2.5),
                       Polygon{{{-2, 1}, {0, 1}, {0, 3}, {-2, 3}},
                               {{{-1.5, 1.5}, {-1.5, 2.5}, {-0.5, 2.5}, {-0.5, 1.5}}}},
                       Polygon{{{0.5, -2}, {3, -0.2}, {2.9, 0}, {0.4, -1.8}}, {}}};
  w.obstacles = normalize(obstacles);
  w.extent = Box2{-4, -4, 4, 4};
  w.source = "test world";
  return w;
}

/// A non-convex L-shaped robot whose reference point is not its centroid.
Robot lRobot() {
  Robot r;
  r.shape = normalize({Polygon{
      {{-0.3, -0.2}, {0.5, -0.2}, {0.5, 0.05}, {0.0, 0.05}, {0.0, 0.4}, {-0.3, 0.4}}, {}}});
  r.name = "L";
  r.source = "test robot";
  return r;
}

CspaceOptions options(OverlapMethod method, double cell, int n) {
  CspaceOptions o;
  o.method = method;
  o.cell = cell;
  o.orientations = n;
  o.progress = false;
  return o;
}

const Box2 kBounds{-3, -3, 3, 3};

double exactOverlap(const World& w, const Robot& r, double x, double y, double theta) {
  return intersectionArea(transformed(r.shape, Pose2{x, y, theta}), w.obstacles) / area(r.shape);
}

/// Pixels of the lattice only partly covered by the robot at a sample: where the raster
/// product may differ from the exact intersection, by at most 1/4 of a pixel each.
int partialPixels(const Robot& r, const GridSpec& g, int ix, int iy, int j) {
  const PixelFrame f{60, 60, g.cell, g.x(ix) - 30 * g.cell, g.y(iy) - 30 * g.cell};
  int n = 0;
  for (double c : rasterizeCoverage(transformed(r.shape, Pose2{g.x(ix), g.y(iy), g.theta(j)}), f))
    n += c > 1e-12 && c < 1 - 1e-12;
  return n;
}

TEST(Cspace, RotateMatchesExactAreasWithinTheRasterBound) {
  const World w = testWorld();
  const Robot r = lRobot();
  const OverlapGrid grid =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Rotate, 0.05, 12));
  const GridSpec& g = grid.spec();
  std::mt19937 rng(3);
  int checked = 0, touching = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int ix = rng() % g.nx, iy = rng() % g.ny, j = rng() % g.orientations;
    const double exact = exactOverlap(w, r, g.x(ix), g.y(iy), g.theta(j));
    const double c = grid.overlapData()[g.index(ix, iy, j)];
    // Per pixel |a·b − area(A∩B∩P)/h²| <= 1/4, and only where both are partial; bound it by
    // the robot's partial pixels. Plus float storage of c (1e-6).
    const double bound =
        0.25 * partialPixels(r, g, ix, iy, j) * g.cell * g.cell / area(r.shape) + 1e-6;
    EXPECT_NEAR(c, exact, bound) << "sample " << ix << "," << iy << "," << j;
    ++checked;
    touching += exact > 0 && exact < 1;
  }
  EXPECT_GT(touching, 20) << "too few samples near obstacle boundaries to mean anything";
  EXPECT_EQ(checked, 400);
}

TEST(Cspace, RotateConvergesToTheExactAreaAsTheCellShrinks) {
  const World w = testWorld();
  const Robot r = lRobot();
  // A state partly over the pillar, on the sample lattice of every cell size below.
  const double x = 1.6, y = 0.8, theta = 0.5 * M_PI;
  const double exact = exactOverlap(w, r, x, y, theta);
  ASSERT_GT(exact, 0.05);
  ASSERT_LT(exact, 0.95);
  const auto errorAt = [&](double cell) {
    const OverlapGrid grid =
        buildOverlapGrid(w, r, Box2{1.6 - cell / 2, 0.8 - cell / 2, 1.6 + cell / 2, 0.8 + cell / 2},
                         options(OverlapMethod::Rotate, cell, 4));
    return std::abs(grid.overlapData()[grid.spec().index(0, 0, 1)] - exact);
  };
  // The coarsest cell only sets the baseline, so that every asserted step has a real previous
  // error to beat.
  double previous = errorAt(0.2);
  for (double cell : {0.1, 0.05, 0.025}) {
    const double error = errorAt(cell);
    EXPECT_LT(error, previous * 0.75 + 1e-6) << "cell " << cell;  // O(h): halves, allow noise
    previous = error;
  }
  EXPECT_LT(previous, 0.01);
}

TEST(Cspace, DirectSumEqualsTheFftCorrelation) {
  const World w = testWorld();
  const Robot r = lRobot();
  const Box2 small{-1, -1, 1.5, 1.5};
  const OverlapGrid direct = buildOverlapGrid(w, r, small, options(OverlapMethod::Direct, 0.1, 8));
  const OverlapGrid rotate = buildOverlapGrid(w, r, small, options(OverlapMethod::Rotate, 0.1, 8));
  ASSERT_EQ(direct.spec(), rotate.spec());
  double worst = 0;
  for (std::size_t i = 0; i < direct.spec().size(); ++i)
    worst = std::max(
        worst, static_cast<double>(std::abs(direct.overlapData()[i] - rotate.overlapData()[i])));
  EXPECT_LT(worst, 1e-6) << "same sum, double FFT rounding, float storage";
  // The classes are integer counts: identical.
  EXPECT_EQ(0, std::memcmp(direct.classData(), rotate.classData(), direct.classBytes()));
}

TEST(Cspace, PackedCountsGiveTheDirectClassesForRobotsOfManyPixels) {
  // The FFT methods round one inverse FFT to two pixel counts packed as T + m·C, m the robot's
  // touched pixels + 1, and fall back to one FFT per count when the rounding bound of
  // cspace_build.cpp (4ε·log2 P·√P·m·(C + 1) < 0.1) fails. The L robot dilated by the margin
  // (0.13 m at 16 orientations) is ~0.7 m²: at cell 2.5 mm it touches ~1.0·10⁵ pixels (bound
  // 0.025: packed), at 1.5 mm ~2.8·10⁵ (bound 0.33: one FFT per count), both measured. Both
  // must give the direct sum's classes, a path of no FFT at all.
  const World w = testWorld();
  const Robot r = lRobot();
  std::array<int, 4> counts{};
  for (double cell : {0.0025, 0.0015}) {
    // Boxes of 4² cells: inside the pillar (collision), near its left edge (band and
    // collision), in the open (free). 16 orientations: a margin of 0.13 m.
    for (const Point2 centre : {Point2{1.5, 1.75}, Point2{0.45, 1.75}, Point2{-1.0, -1.0}}) {
      const Box2 box{centre.x - 2 * cell, centre.y - 2 * cell, centre.x + 2 * cell,
                     centre.y + 2 * cell};
      const OverlapGrid direct =
          buildOverlapGrid(w, r, box, options(OverlapMethod::Direct, cell, 16));
      const OverlapGrid rotate =
          buildOverlapGrid(w, r, box, options(OverlapMethod::Rotate, cell, 16));
      ASSERT_EQ(direct.spec(), rotate.spec());
      const GridSpec& g = direct.spec();
      for (int j = 0; j < g.orientations; ++j)
        for (int iy = 0; iy < g.ny; ++iy)
          for (int ix = 0; ix < g.nx; ++ix) ++counts[static_cast<int>(direct.classAt(ix, iy, j))];
      EXPECT_EQ(0, std::memcmp(direct.classData(), rotate.classData(), direct.classBytes()))
          << "cell " << cell << " at " << centre.x << ", " << centre.y;
    }
  }
  std::printf("free %d, band %d, collision %d\n", counts[static_cast<int>(CellClass::Free)],
              counts[static_cast<int>(CellClass::Band)],
              counts[static_cast<int>(CellClass::Collision)]);
  for (CellClass c : {CellClass::Free, CellClass::Band, CellClass::Collision})
    EXPECT_GT(counts[static_cast<int>(c)], 0)
        << "no " << toString(c) << " sample: the check would be vacuous";
}

TEST(Cspace, DmgMethodAgreesWithRotate) {
  const World w = testWorld();
  const Robot r = lRobot();
  const OverlapGrid dmgGrid =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Dmg, 0.05, 12));
  const OverlapGrid rotate =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Rotate, 0.05, 12));
  double num = 0, den = 0, worst = 0;
  for (std::size_t i = 0; i < rotate.spec().size(); ++i) {
    const double d = dmgGrid.overlapData()[i] - rotate.overlapData()[i];
    num += d * d;
    den += static_cast<double>(rotate.overlapData()[i]) * rotate.overlapData()[i];
    worst = std::max(worst, std::abs(d));
  }
  const double r2 = num / den;
  std::printf("dmg vs rotate: quadratic deviation r = %.3g, max |Δc| = %.3g\n", r2, worst);
  // Measured r = 3.3e-6 and max |Δc| = 0.0078 (cell 0.05, 12 orientations; the bilinear
  // kernel gave 2.1e-5 and 0.0094): bounds with about 2x slack; the inputs are fixed, so only
  // rounding varies between runs.
  EXPECT_LT(r2, 7e-6);
  EXPECT_LT(worst, 0.016);
  EXPECT_EQ(0, std::memcmp(dmgGrid.classData(), rotate.classData(), rotate.classBytes()))
      << "classes come from the same exact counts whatever the overlap method";
}

TEST(Cspace, DmgIsAsCloseToTheExactAreasAsRotate) {
  // The dmg method turns orientation 0's raster in frequency space; rotate rasterises each
  // turned robot. Both differ from the exact overlap by raster error at the robot's boundary;
  // dmg adds its polar interpolation. Held against exact polygon areas at samples where the
  // overlap is partial (elsewhere both are 0 or 1 to rounding).
  const World w = testWorld();
  const Robot r = lRobot();
  const OverlapGrid dmgGrid =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Dmg, 0.05, 12));
  const OverlapGrid rotate =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Rotate, 0.05, 12));
  const GridSpec& g = rotate.spec();
  std::mt19937 rng(11);
  double dmgSq = 0, rotateSq = 0, exactSq = 0;
  int partial = 0;
  while (partial < 300) {
    const int ix = rng() % g.nx, iy = rng() % g.ny, j = rng() % g.orientations;
    const double exact = exactOverlap(w, r, g.x(ix), g.y(iy), g.theta(j));
    if (!(exact > 0.02 && exact < 0.98)) continue;
    const std::size_t i = g.index(ix, iy, j);
    dmgSq += std::pow(dmgGrid.overlapData()[i] - exact, 2);
    rotateSq += std::pow(rotate.overlapData()[i] - exact, 2);
    exactSq += exact * exact;
    ++partial;
  }
  const double rDmg = dmgSq / exactSq, rRotate = rotateSq / exactSq;
  std::printf("against exact areas (%d partial samples): r dmg = %.3g, r rotate = %.3g\n", partial,
              rDmg, rRotate);
  // Measured r dmg 8.4e-6, rotate 4.2e-6. dmg's value is the same at 4x radial and angular
  // oversampling (its interpolation has converged; what is left is that a turned raster is not
  // the raster of the turned robot); the paper's bilinear kernel gave 2.3e-5. Fixed inputs, so
  // only rounding varies: the bounds sit between the cubic and the linear kernel.
  EXPECT_LT(rDmg, 1.4e-5);
  EXPECT_LT(rDmg, 3 * rRotate);
}

TEST(Cspace, ClassesAreSoundBetweenSamples) {
  const World w = testWorld();
  Robot r = lRobot();
  r.shape = scaled(r.shape, 2);  // thick enough to keep a core after erosion by the margin
  const OverlapGrid grid =
      buildOverlapGrid(w, r, kBounds, options(OverlapMethod::Rotate, 0.05, 32));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-3, 3), angle(-M_PI, M_PI);
  int counts[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const double x = pos(rng), y = pos(rng), theta = angle(rng);
    const CellClass c = grid.classify(x, y, theta);
    ++counts[static_cast<int>(c)];
    const PolygonSet placed = transformed(r.shape, Pose2{x, y, theta});
    if (c == CellClass::Free) {
      ASSERT_FALSE(intersects(placed, w.obstacles)) << x << "," << y << "," << theta;
    }
    if (c == CellClass::Collision) {
      ASSERT_GT(intersectionArea(placed, w.obstacles), 0) << x << "," << y << "," << theta;
    }
  }
  EXPECT_EQ(counts[3], 0);
  EXPECT_GT(counts[0], 2000);  // the classes are not vacuous
  EXPECT_GT(counts[2], 1000);
  std::printf("free %d band %d collision %d of 20000\n", counts[0], counts[1], counts[2]);
}

// classAt answers from coarse summaries (blocks of 16³, then 4³ samples) where a block is all
// Free or all Collision (cspace_storage.hpp): it must equal the packed class of every sample,
// including the partial blocks at the edges (no side below a multiple of 4 or 16), on a small
// grid and on one with 16³ blocks wholly free and wholly inside the wide pillar; and on one
// whose rows are whole bytes (nx a multiple of 4: the summary is made from the bytes), with
// partial blocks along y and θ.
TEST(Cspace, LookupsThroughTheBlockSummariesEqualThePackedClasses) {
  World world = testWorld();
  world.obstacles = normalize({rect(1, 1, 2, 2.5), rect(-2.5, -2.5, 0.5, 0.2)});
  Robot square;
  square.shape = normalize({rect(-0.2, -0.2, 0.2, 0.2)});  // wide enough to erode by the margin
  square.source = "square";
  struct Case {
    Box2 box;
    double cell;
    int n;
    std::size_t minFree;
    bool byteRows;
  };
  for (const Case& k : {Case{{-0.05, -0.05, 2.25, 1.65}, 0.1, 7, 64, false},
                        Case{{-2.9, -2.9, 2.95, 2.95}, 0.05, 37, 8 * 4096, false},
                        Case{{-2.9, -2.9, 3.5, 2.95}, 0.05, 37, 8 * 4096, true}}) {
    const OverlapGrid grid =
        buildOverlapGrid(world, square, k.box, options(OverlapMethod::Rotate, k.cell, k.n));
    const GridSpec& g = grid.spec();
    ASSERT_TRUE((k.byteRows ? g.nx % 4 == 0 : g.nx % 4 != 0) && g.ny % 4 && g.orientations % 4)
        << g.describe();
    std::array<std::size_t, 3> seen{};
    for (int j = 0; j < g.orientations; ++j)
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
          const std::size_t i = g.index(ix, iy, j);
          const auto packed =
              static_cast<CellClass>((grid.classData()[i / 4] >> (2 * (i % 4))) & 3u);
          ASSERT_EQ(grid.classAt(ix, iy, j), packed)
              << g.describe() << " at " << ix << "," << iy << "," << j;
          ++seen[static_cast<std::size_t>(packed)];
        }
    // All three classes occur in bulk, so the summaries' shortcuts and fall-through are exercised.
    EXPECT_GT(seen[0], k.minFree) << g.describe();
    EXPECT_GT(seen[1], 0u) << g.describe();
    EXPECT_GT(seen[2], 64u) << g.describe();
  }
}

TEST(Cspace, OutsideTheBoxIsOutOfBounds) {
  const OverlapGrid grid =
      buildOverlapGrid(testWorld(), lRobot(), kBounds, options(OverlapMethod::Rotate, 0.2, 4));
  EXPECT_EQ(grid.classify(3.2, 0, 0), CellClass::OutOfBounds);
  EXPECT_EQ(grid.classify(0, -3.01, 0), CellClass::OutOfBounds);
  EXPECT_EQ(grid.classify(0, 0, std::nan("")), CellClass::OutOfBounds);
  EXPECT_NE(grid.classify(2.99, 2.99, 100.0), CellClass::OutOfBounds);
}

TEST(Cspace, RimWeightReadsAnOverlapInTheRimQTimesLarger) {
  // A robot disc of radius 1 touching a wall so that the overlap lies in the rim.
  World w;
  w.obstacles = normalize({rect(0.95, -3, 3, 3)});
  Robot r;
  r.shape = normalize({circlePolygon(0, 0, 1)});
  CspaceOptions plain = options(OverlapMethod::Rotate, 0.01, 1);
  CspaceOptions rim = plain;
  rim.rimValue = 10;
  rim.rimScale = 1.1;
  const Box2 one{-0.005, -0.005, 0.005, 0.005};
  const double c1 = buildOverlapGrid(w, r, one, plain).overlapData()[0];
  const double c2 = buildOverlapGrid(w, r, one, rim).overlapData()[0];
  const double k = 1.1, v = 10, q = v / (v - (v - 1) / (k * k));
  ASSERT_GT(c1, 1e-4);
  EXPECT_NEAR(c2 / c1, q, 0.02 * q) << "the segment beyond x = 0.95 lies in the rim (r > 1/1.1)";
}

TEST(Cspace, MemoryIsPredictedAndLimited) {
  CspaceOptions o = options(OverlapMethod::Dmg, 0.01, 72);
  const MemoryEstimate m = estimateCspaceMemory(testWorld(), lRobot(), kBounds, o);
  EXPECT_EQ(m.result, (600u * 600u * 72u + 3) / 4 + 600u * 600u * 72u * 4u);
  o.memoryLimit = m.total() - 1;
  try {
    buildOverlapGrid(testWorld(), lRobot(), kBounds, o);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
  }
}

TEST(Cspace, BadOptionsAreRefusedByName) {
  auto refused = [](CspaceOptions o, const char* field) {
    try {
      buildOverlapGrid(testWorld(), lRobot(), kBounds, o);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  CspaceOptions o = options(OverlapMethod::Rotate, 0.1, 8);
  CspaceOptions bad = o;
  bad.cell = -1;
  refused(bad, "cell");
  bad = o;
  bad.orientations = 0;
  refused(bad, "orientations");
  bad = o;
  bad.cell = 0;
  bad.cellsPerSide = 0;
  refused(bad, "cellsPerSide");
  bad = o;
  bad.margin = 0.01;  // below the worst-case displacement
  refused(bad, "margin");
  bad = o;
  bad.rimValue = 0.5;
  refused(bad, "rim");
  bad = o;
  bad.method = OverlapMethod::Direct;
  bad.cell = 0.005;
  refused(bad, "direct");
}

}  // namespace
}  // namespace dmg
