// θ → orientation slice (dmg/core/nearest_orientation.hpp): OverlapGrid::nearestSample (every
// lookup) and nearestSlice (dmg render) give the same slice, and that slice is the nearest one
// by an independent formula: the phase θ·N/2π in long double (x87: 64-bit mantissa, 2π to 20
// digits) rounded half up and reduced by fmodl. Tolerance: where the phase lies within
// 16 double ulps (relative) of a tie, either neighbour is accepted, since the double
// computation may round across it; everywhere else the slice must be the reference's. The
// angles of that test stay below 10^6 rad, where the window is below 10^-7 of a step.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>
#include <vector>

#include "dmg/core/nearest_orientation.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/cspace_export.hpp"

namespace dmg {
namespace {

constexpr long double kTwoPiL = 6.283185307179586476925286766559005768L;

// The reference slice of θ; `tie` set when θ is too close to a tie to decide in double.
int referenceSlice(double theta, int n, bool& tie, int& other) {
  const long double r = static_cast<long double>(theta) * n / kTwoPiL + 0.5L;
  long double m = std::fmod(r, static_cast<long double>(n));
  if (m < 0) m += n;
  const long double frac = m - std::floor(m);
  int j = static_cast<int>(std::floor(m)) % n;
  const long double tol = 16 * DBL_EPSILON * std::max(1.0L, std::fabs(r));
  tie = frac < tol || 1 - frac < tol;
  other = frac < tol ? (j + n - 1) % n : (j + 1) % n;
  return j;
}

OverlapGrid gridWith(int orientations) {
  World w;
  w.obstacles = normalize({Polygon{{{0.5, 0.5}, {0.9, 0.5}, {0.9, 0.9}, {0.5, 0.9}}, {}}});
  w.extent = Box2{-1, -1, 1, 1};
  Robot r;
  r.shape = normalize({Polygon{{{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}, {}}});
  CspaceOptions o;
  o.cell = 0.5;
  o.orientations = orientations;
  o.progress = false;
  return buildOverlapGrid(w, r, w.extent, o);
}

TEST(NearestOrientation, LookupAndRenderAgreeWithAnIndependentFormula) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> anywhere(-100, 100);
  for (int n : {1, 2, 3, 7, 8, 72, 144}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const OverlapGrid grid = gridWith(n);
    const GridSpec& g = grid.spec();
    ASSERT_EQ(g.orientations, n);
    const double belowPi = std::nextafter(kPi, 0.0);
    std::vector<double> thetas = {0.0,    -0.0,    kPi, -kPi, belowPi,   -belowPi,
                                  kTwoPi, -kTwoPi, 1e6, -1e6, 12345.678, -12345.678};
    const double step = kTwoPi / n;
    for (int k = -2 * n; k <= 2 * n; ++k)
      for (double at : {k * step, (k + 0.5) * step})  // on a slice, and exactly half a slice off
        for (double d : {0.0, 1e-9, -1e-9}) {
          thetas.push_back(at + d);
          thetas.push_back(std::nextafter(at + d, HUGE_VAL));
          thetas.push_back(std::nextafter(at + d, -HUGE_VAL));
        }
    for (int i = 0; i < 2000; ++i) thetas.push_back(anywhere(random));
    int ties = 0;
    for (double theta : thetas) {
      int ix = -1, iy = -1, j = -1;
      ASSERT_NE(grid.nearestSample(0, 0, theta, ix, iy, j), CellClass::OutOfBounds);
      ASSERT_EQ(nearestSlice(g, theta), j) << "θ = " << theta;
      bool tie = false;
      int other = -1;
      const int want = referenceSlice(theta, n, tie, other);
      if (tie) {
        ++ties;
        EXPECT_TRUE(j == want || j == other)
            << "θ = " << theta << ": " << j << ", want " << want << " or " << other;
      } else {
        EXPECT_EQ(j, want) << "θ = " << theta;
      }
    }
    EXPECT_GT(ties, 0);  // the half-slice θ were tested as ties
    EXPECT_LT(ties, static_cast<int>(thetas.size()) / 2);
    // ±π is one orientation: for even N it is slice N/2 from either side (not a tie).
    if (n % 2 == 0) {
      int ix, iy, j;
      (void)grid.nearestSample(0, 0, -kPi, ix, iy, j);
      EXPECT_EQ(j, n / 2);
      EXPECT_EQ(nearestSlice(g, kPi), n / 2);
    }
  }
}

TEST(NearestOrientation, HugeAndNonFiniteAngles) {
  const OverlapGrid grid = gridWith(72);
  const GridSpec& g = grid.spec();
  // Where θ·N/2π reaches 10^15 or so, its double has an error of a step or more (θ no longer
  // resolves a slice, let alone a turn): the slice is still in range and both agree.
  for (double theta :
       {1e15, -1e15, 4.5e15, -4.5e15, 1e17, -1e17, 1e300, -1e300, DBL_MAX, -DBL_MAX}) {
    int ix, iy, j = -1;
    ASSERT_NE(grid.nearestSample(0, 0, theta, ix, iy, j), CellClass::OutOfBounds) << theta;
    EXPECT_GE(j, 0);
    EXPECT_LT(j, 72);
    EXPECT_EQ(nearestSlice(g, theta), j) << theta;
  }
  // nearestSample refuses what is not an angle; the shared rule itself answers 0, in range.
  int ix, iy, j;
  EXPECT_EQ(grid.nearestSample(0, 0, NAN, ix, iy, j), CellClass::OutOfBounds);
  EXPECT_EQ(grid.nearestSample(0, 0, HUGE_VAL, ix, iy, j), CellClass::OutOfBounds);
  EXPECT_EQ(nearestOrientation(g, NAN), 0);
  EXPECT_EQ(nearestOrientation(g, -HUGE_VAL), 0);
}

}  // namespace
}  // namespace dmg
