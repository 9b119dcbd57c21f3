#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dmg/core/grid.hpp"
#include "support/tent_interpolation.hpp"

using dmg::Field;
using dmg::GridSpec;

GTEST_TEST(GridSpec, CenteredPutsMiddleCellOnOrigin) {
  const GridSpec g = GridSpec::centered(8, 6, 4, 0.5);
  EXPECT_DOUBLE_EQ(g.x(4), 0.0);
  EXPECT_DOUBLE_EQ(g.y(3), 0.0);
  EXPECT_EQ(g.index(1, 2, 3), (3u * 6 + 2) * 8 + 1);
  EXPECT_DOUBLE_EQ(g.cellVolume(), 0.25 * dmg::kTwoPi / 4);
}

GTEST_TEST(GridSpec, ValidateNamesTheField) {
  GridSpec g = GridSpec::centered(8, 6, 0, 0.5);
  EXPECT_THROW(
      {
        try {
          g.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("orientations"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  g.orientations = 3;
  g.cell = -1;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g.cell = 1;
  EXPECT_NO_THROW(g.validate());
}

GTEST_TEST(Field, MassIsTheHaarSum) {
  Field<double> f(GridSpec::centered(4, 4, 8, 0.25), 2.0);
  // 16 cells × 8 slices × value 2 × cell² 1/16 × 2π/8 = 4π.
  EXPECT_NEAR(f.mass(), 4 * M_PI, 1e-12);
}

GTEST_TEST(Field, TrilinearSampleMatchesHandInterpolation) {
  Field<double> f(GridSpec::centered(4, 4, 4, 1.0));
  // f = x + 2y + 10 j on the samples: trilinear interpolation reproduces it inside.
  for (int j = 0; j < 4; ++j)
    for (int iy = 0; iy < 4; ++iy)
      for (int ix = 0; ix < 4; ++ix) f(ix, iy, j) = f.spec().x(ix) + 2 * f.spec().y(iy) + 10 * j;
  const double theta = dmg::kTwoPi / 4 * 1.25;  // a quarter of the way from j=1 to j=2
  EXPECT_NEAR(f.sample(0.3, -0.7, theta), 0.3 - 1.4 + 12.5, 1e-12);
  // θ wraps: between j = 3 and j = 0 (value 30 → 0).
  EXPECT_NEAR(f.sample(0, 0, dmg::kTwoPi * (3.5 / 4)), 15.0, 1e-12);
  EXPECT_NEAR(f.sample(0, 0, -dmg::kTwoPi * (0.5 / 4)), 15.0, 1e-12);
  // Outside the box: zero.
  EXPECT_EQ(f.sample(5.0, 0, 0), 0.0);
  EXPECT_TRUE(f.spec().containsXY(-2.5, 1.5));
  EXPECT_FALSE(f.spec().containsXY(-2.6, 0));
}

// sampleSlice on random (non-linear) values at random points, near and beyond the edges too,
// against the tent-weighted sum written in tests/support (no shared code). 1e-12: both are
// sums of four products of doubles of order 1.
GTEST_TEST(Field, SampleSliceIsTheTentWeightedSumOfTheCentres) {
  const GridSpec g{7, 5, 3, 0.3, -0.4, 1.1};
  Field<double> f(g);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> value(-1, 1);
  for (std::size_t i = 0; i < f.size(); ++i) f.data()[i] = value(rng);
  std::uniform_real_distribution<double> px(g.originX - 2 * g.cell,
                                            g.originX + (g.nx + 1) * g.cell);
  std::uniform_real_distribution<double> py(g.originY - 2 * g.cell,
                                            g.originY + (g.ny + 1) * g.cell);
  int inside = 0;
  for (int k = 0; k < 5000; ++k) {
    const int j = k % g.orientations;
    const double x = px(rng), y = py(rng);
    const double expected = dmg::test::tentInterpolation(f, j, x, y);
    inside += expected != 0.0;
    EXPECT_NEAR(f.sampleSlice(j, x, y), expected, 1e-12)
        << "j " << j << " at (" << x << ", " << y << ")";
  }
  EXPECT_GT(inside, 1500);  // the box is 35 of the 80 sampled cells: ~2190 points inside
  EXPECT_LT(inside, 5000);
}

GTEST_TEST(Field, QuadraticDeviationIsTheRatioOfSquaredNorms) {
  const GridSpec g = GridSpec::centered(2, 1, 1, 1.0);
  Field<double> a(g, std::vector<double>{3, 4});
  Field<double> b(g, std::vector<double>{3, 5});
  EXPECT_NEAR(dmg::quadraticDeviation(a, b), 1.0 / 25.0, 1e-15);
  Field<double> other(GridSpec::centered(1, 2, 1, 1.0));
  EXPECT_THROW(dmg::quadraticDeviation(a, other), std::invalid_argument);
}

// C_N's index arithmetic, against the mathematical j mod n counted out by hand (repeated
// subtraction or addition of n, no %), for signs, multiples and the extremes of long long.
TEST(WrapIndex, IsTheMathematicalRemainder) {
  for (const int n : {1, 2, 7, 36, 4096})
    for (long long j = -3 * n - 2; j <= 3 * n + 2; ++j) {
      long long r = j;
      while (r < 0) r += n;
      while (r >= n) r -= n;
      ASSERT_EQ(dmg::wrapIndex(j, n), r) << j << " mod " << n;
    }
  EXPECT_EQ(dmg::wrapIndex(-9223372036854775807LL - 1, 36),
            28);  // −2^63 = 36·(−256204778801521551) + 28
  EXPECT_EQ(dmg::wrapIndex(9223372036854775807LL, 36), 7);  // 2^63 − 1 = 36·256204778801521550 + 7
  const GridSpec g = GridSpec::centered(2, 2, 8, 1.0);
  EXPECT_EQ(g.wrapOrientation(-1), 7);
  EXPECT_EQ(g.wrapOrientation(8), 0);
  EXPECT_EQ(g.wrapOrientation(17), 1);
}
