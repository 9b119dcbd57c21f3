// The reference convolutions (include/dmg/transform/direct.hpp): they are the ground truth every
// other convolution in the library is checked against, so they are checked here against facts that
// need no other code — deltas, masses, the group law — and against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "dmg/core/grid.hpp"
#include "dmg/transform/direct.hpp"
#include "support/tent_interpolation.hpp"

using dmg::Field;
using dmg::GridSpec;

namespace {

constexpr double kTwoPi = dmg::kTwoPi;

/// A non-centred grid whose world origin is still the centre of cell (ox, oy).
GridSpec alignedOffCentre(int nx, int ny, int n, double h, int ox, int oy) {
  GridSpec g;
  g.nx = nx;
  g.ny = ny;
  g.orientations = n;
  g.cell = h;
  g.originX = -h * ox;
  g.originY = -h * oy;
  return g;
}

/// A grid whose origin is not cell-aligned at all (the world origin falls between centres).
GridSpec unaligned(int nx, int ny, int n, double h) {
  GridSpec g = alignedOffCentre(nx, ny, n, h, 0, 0);
  g.originX = -h * (0.37 * nx);
  g.originY = -h * (0.58 * ny);
  return g;
}

/// Sum of `count` random smooth compact bumps per slice, value a·(1 − d²)⁴ for d < 1 with
/// d² = (dx/ax)² + (dy/ay)² (elliptic, so not rotation invariant), radii ax, ay in
/// [rmin, rmax] cells. Centres lie in [lo, hi] (cell index units, per axis fraction of the
/// grid) so that the bumps stay away from the border. C³, compactly supported: nothing is
/// lost off the grid as long as the bumps and their convolutions fit.
template <class T>
Field<T> bumps(const GridSpec& g, unsigned seed, int count = 3, double rmin = 2.0,
               double rmax = 3.5, double lo = 0.25, double hi = 0.75) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Field<T> f(g);
  for (int j = 0; j < g.orientations; ++j)
    for (int b = 0; b < count; ++b) {
      const double cx = (lo + (hi - lo) * u(rng)) * (g.nx - 1);
      const double cy = (lo + (hi - lo) * u(rng)) * (g.ny - 1);
      const double ax = rmin + (rmax - rmin) * u(rng), ay = rmin + (rmax - rmin) * u(rng);
      const double a = 0.5 + u(rng);
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
          const double dx = (ix - cx) / ax, dy = (iy - cy) / ay, d2 = dx * dx + dy * dy;
          if (d2 < 1) f(ix, iy, j) += static_cast<T>(a * std::pow(1 - d2, 4));
        }
    }
  return f;
}

/// Bumps centred within `spread` cells of the world origin (which must be inside the grid).
template <class T>
Field<T> bumpsNearOrigin(const GridSpec& g, unsigned seed, double spread, double rmin, double rmax,
                         int count = 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), r(0, 1);
  Field<T> f(g);
  const double h = g.cell;
  for (int j = 0; j < g.orientations; ++j)
    for (int b = 0; b < count; ++b) {
      const double cx = spread * u(rng), cy = spread * u(rng);  // in cells, world frame
      const double ax = rmin + (rmax - rmin) * r(rng), ay = rmin + (rmax - rmin) * r(rng);
      const double a = 0.5 + r(rng);
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
          const double dx = (g.x(ix) / h - cx) / ax, dy = (g.y(iy) / h - cy) / ay;
          const double d2 = dx * dx + dy * dy;
          if (d2 < 1) f(ix, iy, j) += static_cast<T>(a * std::pow(1 - d2, 4));
        }
    }
  return f;
}

/// Indicator of a few random cells (and small 2×2 blocks) per slice, away from the border.
template <class T>
Field<T> indicators(const GridSpec& g, unsigned seed, int count = 4) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(2, g.nx - 4), uy(2, g.ny - 4), coin(0, 1);
  Field<T> f(g);
  for (int j = 0; j < g.orientations; ++j)
    for (int b = 0; b < count; ++b) {
      const int ix = ux(rng), iy = uy(rng);
      const int w = 1 + coin(rng);
      for (int dy = 0; dy < w; ++dy)
        for (int dx = 0; dx < w; ++dx) f(ix + dx, iy + dy, j) = T(1);
    }
  return f;
}

/// max |a − b| / max |b|.
template <class T, class U>
double maxRelError(const Field<T>& a, const Field<U>& b) {
  EXPECT_EQ(a.spec(), b.spec());
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    err = std::max(err, std::abs(double(a.data()[i]) - double(b.data()[i])));
    scale = std::max(scale, std::abs(double(b.data()[i])));
  }
  return err / scale;
}

/// A delta at cell (cx, cy), orientation j: mass 1.
template <class T>
Field<T> delta(const GridSpec& g, int cx, int cy, int j) {
  Field<T> d(g);
  d(cx, cy, j) = static_cast<T>(1 / g.cellVolume());
  return d;
}

int originCellX(const GridSpec& g) { return static_cast<int>(std::lround(-g.originX / g.cell)); }
int originCellY(const GridSpec& g) { return static_cast<int>(std::lround(-g.originY / g.cell)); }

template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class E, class F>
void expectThrowMentioning(F&& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos)
          << "'" << e.what() << "' does not mention '" << w << "'";
  }
}

const std::vector<GridSpec>& comparisonGrids() {
  static const std::vector<GridSpec> grids = {
      GridSpec::centered(16, 16, 4, 0.25), GridSpec::centered(20, 24, 6, 0.1),  // non-square
      alignedOffCentre(20, 24, 6, 0.5, 5, 16),  // world origin off centre
      unaligned(17, 13, 5, 1.0),                // odd sizes, odd N, origin between cells
  };
  return grids;
}

}  // namespace

// ---- deltas ---------------------------------------------------------------------------------

// δ_e * f = f. The direct sum computes (2π/N)h² · 1/(h²·2π/N) · f(r) with f looked up exactly
// at its own cell centres: only rounding remains, so 1e-12 (double) / 1e-5 (float, a few ulps
// of 6e-8 in the weights and the interpolation) relative to max|f|.
template <class T>
void checkDeltaAtIdentityDirect(double tol) {
  for (const GridSpec& g :
       {GridSpec::centered(16, 16, 4, 0.25), alignedOffCentre(20, 24, 6, 0.5, 5, 16)}) {
    const Field<T> f = bumps<T>(g, 11);
    const Field<T> d = delta<T>(g, originCellX(g), originCellY(g), 0);
    EXPECT_LT(maxRelError(dmg::convolveDirect(d, f), f), tol) << g.describe();
  }
}
GTEST_TEST(ConvolveDirect, DeltaAtIdentityReturnsF2) {
  checkDeltaAtIdentityDirect<double>(1e-12);
  checkDeltaAtIdentityDirect<float>(1e-5);
}

// The same through FFTs: the rounding of forward/inverse transforms of a 32×32..40×48 frame
// is ~1e-16·log(size) relative to the frame's norm (measured 2e-16), so 1e-12 in double
// leaves a wide margin; in float 1e-5 (measured 2e-7).
template <class T>
void checkDeltaAtIdentityRotate(double tol) {
  for (const GridSpec& g :
       {GridSpec::centered(16, 16, 4, 0.25), alignedOffCentre(20, 24, 6, 0.5, 5, 16)}) {
    const Field<T> f = bumps<T>(g, 12);
    const Field<T> d = delta<T>(g, originCellX(g), originCellY(g), 0);
    EXPECT_LT(maxRelError(dmg::convolveRotate(d, f), f), tol) << g.describe();
  }
}
GTEST_TEST(ConvolveRotate, DeltaAtIdentityReturnsF2) {
  checkDeltaAtIdentityRotate<double>(1e-12);
  checkDeltaAtIdentityRotate<float>(1e-5);
}

// A delta at g = (t, A_1): (δ_g * f)(r, A_j) = f(A_1⁻¹(r − t), A_{j−1}), the left translation
// by g. Expected values come from the tests' own tent-weighted interpolation
// (tests/support/tent_interpolation.hpp), not from Field::sampleSlice, which the reference
// convolutions use; N = 6 makes A_1 a 60° turn, so the points fall between cell centres. Same
// tolerances as the identity (only rounding).
GTEST_TEST(ConvolveDirect, DeltaAtMotionTranslatesAndRotates) {
  for (const GridSpec& g : {GridSpec::centered(20, 24, 6, 0.1), unaligned(17, 13, 5, 1.0)}) {
    const Field<double> f = bumps<double>(g, 13);
    const int tx = 3, ty = 9;  // the cell of t
    const Field<double> d = delta<double>(g, tx, ty, 1);
    const double c = std::cos(kTwoPi / g.orientations), s = std::sin(kTwoPi / g.orientations);
    Field<double> expected(g);
    for (int j = 0; j < g.orientations; ++j)
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
          const double dx = g.cell * (ix - tx), dy = g.cell * (iy - ty);  // r − t
          expected(ix, iy, j) = dmg::test::tentInterpolation(
              f, (j + g.orientations - 1) % g.orientations, c * dx + s * dy, -s * dx + c * dy);
        }
    EXPECT_LT(maxRelError(dmg::convolveDirect(d, f), expected), 1e-12) << g.describe();
    EXPECT_LT(maxRelError(dmg::convolveRotate(d, f), expected), 1e-12) << g.describe();
    // And the result is genuinely moved: it is not f itself.
    EXPECT_GT(dmg::quadraticDeviation(f, expected), 0.1);
  }
}

// The group law on deltas: δ_{g₁} * δ_{g₂} = δ_{g₁g₂} with g₁g₂ = (t₁ + A_{j₁}t₂, A_{j₁+j₂}).
// With N = 4 the product lands on a cell, so the result is a single sample of value
// 1/cellVolume there (exact up to rounding, 1e-12). The other order lands elsewhere.
GTEST_TEST(ConvolveDirect, DeltasComposeByTheGroupLaw) {
  const GridSpec g = GridSpec::centered(16, 16, 4, 0.5);  // world origin at cell (8, 8)
  // g₁ = ((2, 1) cells, A_1 = 90°), g₂ = ((3, −2) cells, A_2 = 180°).
  const Field<double> d1 = delta<double>(g, 8 + 2, 8 + 1, 1),
                      d2 = delta<double>(g, 8 + 3, 8 - 2, 2);
  // g₁g₂: t = (2, 1) + R(90°)(3, −2) = (2 + 2, 1 + 3) = (4, 4), rotation A_3.
  // g₂g₁: t = (3, −2) + R(180°)(2, 1) = (1, −3), rotation A_3.
  const Field<double> e12 = delta<double>(g, 8 + 4, 8 + 4, 3),
                      e21 = delta<double>(g, 8 + 1, 8 - 3, 3);
  EXPECT_LT(maxRelError(dmg::convolveDirect(d1, d2), e12), 1e-12);
  EXPECT_LT(maxRelError(dmg::convolveRotate(d1, d2), e12), 1e-12);
  EXPECT_LT(maxRelError(dmg::convolveDirect(d2, d1), e21), 1e-12);
  EXPECT_LT(maxRelError(dmg::convolveRotate(d2, d1), e21), 1e-12);
}

// ---- integrals ------------------------------------------------------------------------------

// ∫(f₁*f₂) = ∫f₁·∫f₂ when nothing leaves the grid and f₂'s resampling keeps its mass.
// The bumps are compactly supported: f₁ in [−5, 5]² cells, f₂ within 1.5√2 + 3.5 < 5.7 cells
// of the world origin, so the convolution's support (f₁'s plus rotated f₂'s) stays inside
// ±10.7 cells and fits in the 24×24 box.
//
// Exactly, ∫(f₁*f₂) = (2π/N)²h⁴ Σ_i (Σ_A f₁(A, i)) Σ_k L(i, k) with L(i, k) = Σ_m p_k(A_i⁻¹ h m),
// p_k the bilinear interpolant of slice k, m over all of Z² (r − a = h·m covers every offset
// f₂ needs). When A_i maps the lattice onto itself (N = 1, 2, 4) L(i, k) = Σ f₂(·, k) and the
// product law is exact up to rounding: 1e-12. For other rotations the interpolant (kinks
// along every cell line) summed over a rotated lattice differs from Σf₂ by O((h/width)²):
// measured 2e-3 for these 3-cell bumps, 2e-4 for 8-cell ones. So for N = 6, 7, 40 we check
// (a) the exact identity above against an independent O(N²·cells) evaluation of L (1e-11:
// rounding of sums of ~10⁵ positive terms), and (b) the product law to 5e-3, shrinking at
// least 4× when the widths double.
// (The brief asked for 1e-6 on the product law; that only holds for lattice rotations.)
template <class T>
Field<T> massBumps(const GridSpec& g, unsigned seed, double rmax) {
  return bumpsNearOrigin<T>(g, seed, 1.5, 0.7 * rmax, rmax);
}

/// (2π/N)²h⁴ Σ_i Σ_A f₁ Σ_k L(i, k), L evaluated with sampleSlice on every offset of the grid.
double rotatedLatticeMass(const Field<double>& f1, const Field<double>& f2) {
  const GridSpec& g = f1.spec();
  const int n = g.orientations;
  double total = 0;
  for (int i = 0; i < n; ++i) {
    double s1 = 0;
    for (std::size_t c = 0; c < g.sliceSize(); ++c) s1 += f1.slice(i)[c];
    if (s1 == 0) continue;
    const double c = std::cos(kTwoPi * i / n), s = std::sin(kTwoPi * i / n);
    double lattice = 0;
    for (int k = 0; k < n; ++k)
      for (int my = -g.ny; my <= g.ny; ++my)
        for (int mx = -g.nx; mx <= g.nx; ++mx) {
          const double x = g.cell * mx, y = g.cell * my;
          lattice += f2.sampleSlice(k, c * x + s * y, -s * x + c * y);
        }
    total += s1 * lattice;
  }
  const double w = g.cellVolume();
  return w * w * total;
}

template <class Conv>
double massError(const GridSpec& g, Conv conv, double rmax, double identityTol) {
  const Field<double> f1 = massBumps<double>(g, 21, rmax), f2 = massBumps<double>(g, 22, rmax);
  const double m = conv(f1, f2).mass();
  EXPECT_NEAR(m / rotatedLatticeMass(f1, f2), 1.0, identityTol) << g.describe();
  return std::abs(m / (f1.mass() * f2.mass()) - 1);
}

GTEST_TEST(ConvolveDirect, MassMultiplies) {
  auto conv = [](const Field<double>& a, const Field<double>& b) {
    return dmg::convolveDirect(a, b);
  };
  for (int n : {1, 2, 4})
    EXPECT_LT(massError(GridSpec::centered(24, 24, n, 0.5), conv, 3.5, 1e-11), 1e-12) << n;
  EXPECT_LT(massError(GridSpec::centered(24, 24, 6, 0.5), conv, 3.5, 1e-11), 5e-3);
}

GTEST_TEST(ConvolveRotate, MassMultiplies) {
  auto conv = [](const Field<double>& a, const Field<double>& b) {
    return dmg::convolveRotate(a, b);
  };
  EXPECT_LT(massError(GridSpec::centered(24, 24, 4, 0.5), conv, 3.5, 1e-11), 1e-12);
  EXPECT_LT(massError(alignedOffCentre(26, 30, 4, 0.5, 12, 14), conv, 3.5, 1e-11), 1e-12);
  for (const GridSpec& g :
       {GridSpec::centered(24, 24, 6, 0.5), alignedOffCentre(26, 30, 7, 0.5, 12, 14)})
    EXPECT_LT(massError(g, conv, 3.5, 1e-11), 5e-3) << g.describe();
  // Doubling the widths (on a grid twice as large) shrinks the resampling error ≥ 4×.
  const double narrow = massError(GridSpec::centered(24, 24, 6, 0.5), conv, 3.5, 1e-11);
  const double wide = massError(GridSpec::centered(44, 44, 6, 0.5), conv, 7.0, 1e-11);
  EXPECT_LT(wide, narrow / 4) << narrow << " " << wide;
  // A finer group, as used for near-continuous references: 1600 FFT products of 64×64.
  double err = 0;
  const double t =
      seconds([&] { err = massError(GridSpec::centered(32, 32, 40, 0.5), conv, 3.5, 1e-11); });
  EXPECT_LT(err, 5e-3);
  std::printf("[ timing ] convolveRotate 32x32x40 + lattice check: %.3f s (mass error %.2g)\n", t,
              err);
}

// ---- the two methods against each other -----------------------------------------------------

// convolveRotate samples f₂ at exactly the points convolveDirect does (A_i⁻¹(h·(R − A))), so
// they differ by summation order and FFT rounding only: measured ~1e-31 in double; the
// brief's 1e-10 bound leaves room for any FFT size. Float: FFT rounding of ~1e-7 relative per
// value, i.e. a quadratic deviation ~1e-14 (measured 1.5e-14 at most); bound 1e-9.
template <class T>
void checkRotateMatchesDirect(const Field<T>& f1, const Field<T>& f2, double tol,
                              const std::string& what) {
  const Field<T> direct = dmg::convolveDirect(f1, f2);
  const Field<T> rotate = dmg::convolveRotate(f1, f2);
  ASSERT_GT(direct.mass(), 0) << what;
  EXPECT_LT(dmg::quadraticDeviation(direct, rotate), tol) << what;
}

GTEST_TEST(ConvolveRotate, MatchesDirectOnSmoothFields) {
  unsigned seed = 100;
  for (const GridSpec& g : comparisonGrids()) {
    checkRotateMatchesDirect(bumps<double>(g, seed), bumps<double>(g, seed + 1), 1e-10,
                             "double " + g.describe());
    checkRotateMatchesDirect(bumps<float>(g, seed + 2), bumps<float>(g, seed + 3), 1e-9,
                             "float " + g.describe());
    seed += 10;
  }
}

GTEST_TEST(ConvolveRotate, MatchesDirectOnIndicators) {
  unsigned seed = 200;
  for (const GridSpec& g : comparisonGrids()) {
    checkRotateMatchesDirect(indicators<double>(g, seed), indicators<double>(g, seed + 1), 1e-10,
                             "double " + g.describe());
    // A smooth f₂ against a sparse f₁ and vice versa.
    checkRotateMatchesDirect(indicators<double>(g, seed + 2), bumps<double>(g, seed + 3), 1e-10,
                             "indicator*bumps " + g.describe());
    checkRotateMatchesDirect(bumps<double>(g, seed + 4), indicators<double>(g, seed + 5), 1e-10,
                             "bumps*indicator " + g.describe());
    seed += 10;
  }
}

// A larger, denser case on a non-square grid with an unaligned origin; prints the timings.
GTEST_TEST(ConvolveRotate, MatchesDirectOnALargerGrid) {
  GridSpec g = unaligned(40, 48, 12, 0.05);
  const Field<double> f1 = bumps<double>(g, 81, 5, 2.0, 6.0, 0.15, 0.85);
  const Field<double> f2 = bumps<double>(g, 82, 5, 2.0, 6.0, 0.15, 0.85);
  Field<double> direct, rotate;
  const double td = seconds([&] { direct = dmg::convolveDirect(f1, f2); });
  const double tr = seconds([&] { rotate = dmg::convolveRotate(f1, f2); });
  std::printf("[ timing ] %s: convolveDirect %.3f s, convolveRotate %.3f s\n", g.describe().c_str(),
              td, tr);
  EXPECT_LT(dmg::quadraticDeviation(direct, rotate), 1e-10);  // as above
}

// G_N is not commutative: f₁*f₂ ≠ f₂*f₁ in general (here by tens of percent), while each
// order agrees between the two methods.
GTEST_TEST(ConvolveRotate, IsNotCommutative) {
  const GridSpec g = GridSpec::centered(20, 24, 6, 0.1);
  const Field<double> f1 = bumps<double>(g, 31), f2 = bumps<double>(g, 32);
  const Field<double> a = dmg::convolveDirect(f1, f2), b = dmg::convolveDirect(f2, f1);
  EXPECT_GT(std::sqrt(dmg::quadraticDeviation(a, b)), 0.01);
  EXPECT_LT(dmg::quadraticDeviation(a, dmg::convolveRotate(f1, f2)), 1e-10);
  EXPECT_LT(dmg::quadraticDeviation(b, dmg::convolveRotate(f2, f1)), 1e-10);
}

// ---- options ---------------------------------------------------------------------------------

// outputStride s computes slices 0, s, 2s, … with the same arithmetic as the full result.
// Nothing but the choice of output slices differs, so the tolerance is rounding (1e-13).
GTEST_TEST(ConvolveRotate, OutputStrideSelectsSlices) {
  const GridSpec g = GridSpec::centered(20, 24, 6, 0.1);
  const Field<double> f1 = bumps<double>(g, 41), f2 = bumps<double>(g, 42);
  const Field<double> full = dmg::convolveRotate(f1, f2);
  for (int s : {1, 2, 3, 6}) {
    const Field<double> part = dmg::convolveRotate(f1, f2, 2.0, s);
    GridSpec expectedSpec = g;
    expectedSpec.orientations = 6 / s;
    ASSERT_EQ(part.spec(), expectedSpec) << "stride " << s;
    double err = 0, scale = 0;
    for (int jj = 0; jj < 6 / s; ++jj)
      for (std::size_t c = 0; c < g.sliceSize(); ++c) {
        err = std::max(err, std::abs(part.slice(jj)[c] - full.slice(jj * s)[c]));
        scale = std::max(scale, std::abs(full.slice(jj * s)[c]));
      }
    EXPECT_LT(err, 1e-13 * scale) << "stride " << s;
  }
}

// Every padding ≥ 2 gives a frame of at least 2n − 1 cells, so no wrap-around: the results
// agree to rounding. Padding 1 (frame = grid) wraps long offsets onto short ones, so the
// fields differ — proof that the padding is honoured, and that < 2 is an approximation.
GTEST_TEST(ConvolveRotate, PaddingOfTwoOrMoreIsExact) {
  const GridSpec g = GridSpec::centered(20, 24, 6, 0.1);
  const Field<double> f1 = bumps<double>(g, 51, 3, 2.0, 3.5, 0.15, 0.85);
  const Field<double> f2 = bumps<double>(g, 52, 3, 2.0, 3.5, 0.15, 0.85);
  const Field<double> p2 = dmg::convolveRotate(f1, f2, 2.0);
  EXPECT_LT(dmg::quadraticDeviation(p2, dmg::convolveRotate(f1, f2, 3.3)), 1e-20);
  EXPECT_LT(dmg::quadraticDeviation(p2, dmg::convolveRotate(f1, f2, 2.5)), 1e-20);
  EXPECT_GT(dmg::quadraticDeviation(p2, dmg::convolveRotate(f1, f2, 1.0)), 1e-6);
}

// The thread count only changes who computes which slice or row, never the arithmetic.
GTEST_TEST(ConvolveRotate, ThreadCountDoesNotChangeTheResult) {
  const GridSpec g = GridSpec::centered(16, 16, 4, 0.25);
  const Field<double> f1 = bumps<double>(g, 61), f2 = bumps<double>(g, 62);
  EXPECT_EQ(dmg::convolveDirect(f1, f2, 1).values(), dmg::convolveDirect(f1, f2, 2).values());
  EXPECT_EQ(dmg::convolveRotate(f1, f2, 2.0, 1, 1).values(),
            dmg::convolveRotate(f1, f2, 2.0, 1, 2).values());
}

GTEST_TEST(ConvolveRotate, ZeroInputGivesZero) {
  const GridSpec g = GridSpec::centered(16, 16, 4, 0.25);
  const Field<double> zero(g), f = bumps<double>(g, 71);
  // (Named results: a range-for over a temporary's values() would dangle.)
  const Field<double> a = dmg::convolveRotate(zero, f), b = dmg::convolveRotate(f, zero);
  const Field<double> c = dmg::convolveDirect(zero, f);
  for (const Field<double>* r : {&a, &b, &c})
    for (double v : r->values()) ASSERT_EQ(v, 0.0);
}

// ---- errors ----------------------------------------------------------------------------------

GTEST_TEST(ConvolveDirect, RejectsMismatchedGrids) {
  const GridSpec a = GridSpec::centered(16, 16, 4, 0.25);
  GridSpec b = a;
  b.originX += 0.25;
  const Field<double> fa(a), fb(b);
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveDirect(fa, fb); },
                                               {"grid", a.describe(), b.describe()});
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(fa, fb); },
                                               {"grid", a.describe(), b.describe()});
  const Field<double> fc(GridSpec::centered(16, 16, 8, 0.25));
  EXPECT_THROW(dmg::convolveDirect(fa, fc), std::invalid_argument);
  EXPECT_THROW(dmg::convolveRotate(fc, fa), std::invalid_argument);
}

GTEST_TEST(ConvolveRotate, RejectsBadStrideAndPadding) {
  const GridSpec g = GridSpec::centered(8, 8, 6, 0.25);
  const Field<double> f(g);
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(f, f, 2.0, 4); },
                                               {"outputStride", "4"});
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(f, f, 2.0, 0); },
                                               {"outputStride"});
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(f, f, 2.0, -2); },
                                               {"outputStride"});
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(f, f, 0.99); },
                                               {"padding"});
  expectThrowMentioning<std::invalid_argument>([&] { dmg::convolveRotate(f, f, std::nan("")); },
                                               {"padding"});
  EXPECT_NO_THROW(dmg::convolveRotate(f, f, 1.0, 3));
}
