// The DMG Fourier transform against exact expectations (deltas, masses, round trips).
// Comparisons with the direct sum of eq. (13) are in test_fourier_vs_direct.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "dmg/transform/fourier.hpp"
#include "support/fields.hpp"

using dmg::DmgFourier;
using dmg::Field;
using dmg::FourierOptions;
using dmg::GridSpec;

namespace {

FourierOptions padded(double padding) {
  FourierOptions o;
  o.padding = padding;
  return o;
}

}  // namespace

// Round trip inverse(forward(f)) ≈ f. Measured r (cubic, the default): 5.5e-6 at padding 2,
// 2.9e-8 at padding 4; the paper's linear kernel 6.1e-4 at padding 2. Bounds: about 2×
// measured; the kernel comparison needs a 10× margin where 100× is measured.
GTEST_TEST(DmgFourier, RoundTripReproducesSmoothFunctions) {
  const GridSpec g = GridSpec::centered(32, 32, 8, 0.1);
  const auto f = dmg::test::randomSmoothField<double>(g, 7);
  const double r2 = dmg::quadraticDeviation(
      f, DmgFourier<double>(g, padded(2)).inverse(DmgFourier<double>(g, padded(2)).forward(f)));
  const DmgFourier<double> t4(g, padded(4));
  const double r4 = dmg::quadraticDeviation(f, t4.inverse(t4.forward(f)));
  RecordProperty("r_pad2", std::to_string(r2));
  RecordProperty("r_pad4", std::to_string(r4));
  EXPECT_LT(r2, 1.2e-5);
  EXPECT_LT(r4, 6e-8);
  EXPECT_LT(r4, r2 / 4);
  FourierOptions linear = padded(2);
  linear.kernel = dmg::FourierKernel::Linear;
  const DmgFourier<double> tl(g, linear);
  const double rLinear = dmg::quadraticDeviation(f, tl.inverse(tl.forward(f)));
  RecordProperty("r_pad2_linear", std::to_string(rLinear));
  EXPECT_GT(rLinear, 10 * r2);  // the cubic kernel is where the accuracy comes from
}

GTEST_TEST(DmgFourier, FloatAgreesWithDouble) {
  const GridSpec g = GridSpec::centered(24, 24, 6, 0.1);
  const auto fd = dmg::test::randomSmoothField<double>(g, 3);
  const auto ff = fd.cast<float>();
  const auto cd = DmgFourier<double>(g).convolve(fd, fd);
  const auto cf = DmgFourier<float>(g).convolve(ff, ff);
  const double r = dmg::quadraticDeviation(cd, cf);
  std::printf("float against double: r = %.3g\n", r);
  // Float rounding only (the two run the same interpolation): the FFT frame is 48² (padding 2),
  // log₂ n ≈ 11 butterfly stages per pass, and a convolution makes k ≈ 4 passes (two forward,
  // the polar product, one inverse). Each stage adds a relative error of RMS at most
  // u = 2⁻²⁴ ≈ 6e-8, independent from stage to stage, so the relative RMS error is about
  // u·√(k·log₂ n) ≈ 4e-7 and r = e² ≈ 1.6e-13; twice that e for the interpolation taps and the
  // casts: r < 4·u²·k·log₂ n ≈ 6.5e-13. Measured r = 3.6e-14 (fixed seed).
  const double u = std::ldexp(1.0, -24), k = 4, log2n = std::log2(48.0 * 48.0);
  EXPECT_LT(r, 4 * u * u * k * log2n);
}

// The convolution of a delta at the identity with f is f, in both orders.
GTEST_TEST(DmgFourier, DeltaAtIdentityIsTheIdentity) {
  const GridSpec g = GridSpec::centered(32, 32, 8, 0.1);
  const auto f = dmg::test::randomSmoothField<double>(g, 11);
  const auto d = dmg::test::delta<double>(g, 0, 0, 0);
  const DmgFourier<double> t(g);
  // The delta's spectrum is flat, so this is a round trip of f plus one more polar product;
  // measured r = 1.6e-5 both ways, bound 2.5×.
  EXPECT_LT(dmg::quadraticDeviation(f, t.convolve(d, f)), 4e-5);
  EXPECT_LT(dmg::quadraticDeviation(f, t.convolve(f, d)), 4e-5);
}

// A delta at g = (t, A_k) on the left shifts by g: (δ_g * f)(r, A_j) = f(A_k⁻¹(r − t), A_{j−k}).
GTEST_TEST(DmgFourier, DeltaAtGShiftsByG) {
  const GridSpec g = GridSpec::centered(32, 32, 8, 0.1);
  const auto f = dmg::test::randomSmoothField<double>(g, 5, 3, 0.3);
  const int tx = 3, ty = -2, k = 1;
  const auto shifted = DmgFourier<double>(g).convolve(dmg::test::delta<double>(g, tx, ty, k), f);
  Field<double> expected(g);
  const double c = std::cos(g.theta(k)), s = std::sin(g.theta(k));
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const double rx = g.x(ix) - tx * g.cell, ry = g.y(iy) - ty * g.cell;
        expected(ix, iy, j) = f.sampleSlice((j - k + g.orientations) % g.orientations,
                                            c * rx + s * ry, -s * rx + c * ry);
      }
  // The expected field itself interpolates f bilinearly in space (error ~4e-4 in r for these
  // widths: it is most of the deviation); the DMG result interpolates in frequency. Measured
  // r = 4.2e-4, bound ~2×.
  const double r = dmg::quadraticDeviation(expected, shifted);
  RecordProperty("r", std::to_string(r));
  EXPECT_LT(r, 1e-3);
}

// ∫ f₁*f₂ = ∫f₁ · ∫f₂: the ρ = 0 value is carried exactly through the transform, so what is
// lost is only what the result puts outside the grid and what interpolation smears into the
// padded margin: measured 0.045% at the defaults (the paper's linear kernel: 1.1%). Bound 2×.
GTEST_TEST(DmgFourier, MassMultiplies) {
  const GridSpec g = GridSpec::centered(48, 48, 10, 0.05);
  const auto f1 = dmg::test::randomSmoothField<double>(g, 21, 2, 0.2, 0.08, 0.12);
  const auto f2 = dmg::test::randomSmoothField<double>(g, 22, 2, 0.2, 0.08, 0.12);
  const auto c = DmgFourier<double>(g).convolve(f1, f2);
  EXPECT_NEAR(c.mass() / (f1.mass() * f2.mass()), 1.0, 1e-3);
}

GTEST_TEST(DmgFourier, NotCommutative) {
  const GridSpec g = GridSpec::centered(32, 32, 6, 0.1);
  const auto f1 = dmg::test::randomSmoothField<double>(g, 1);
  const auto f2 = dmg::test::randomSmoothField<double>(g, 2);
  const DmgFourier<double> t(g);
  EXPECT_GT(dmg::quadraticDeviation(t.convolve(f1, f2), t.convolve(f2, f1)), 1e-2);
}

GTEST_TEST(DmgFourier, FusedConvolveEqualsForwardMultiplyInverse) {
  // convolve keeps, for N even, only half of each product block (the other half is its
  // conjugate) and reads it back conjugated; the split path stores and reads whole blocks.
  // Same arithmetic up to summation order: equal to double rounding (measured r 1.2e-32 for
  // N = 6; N = 7 takes the whole-block path: 0).
  for (int n : {6, 7}) {
    const GridSpec g = GridSpec::centered(24, 20, n, 0.1);
    const DmgFourier<double> t(g);
    const auto f1 = dmg::test::randomSmoothField<double>(g, 3),
               f2 = dmg::test::randomSmoothField<double>(g, 4);
    const auto split = t.inverse(t.multiply(t.forward(f1), t.forward(f2)));
    const double r = dmg::quadraticDeviation(split, t.convolve(f1, f2));
    std::printf("N = %d: r(split, fused) = %.3g\n", n, r);
    EXPECT_LT(r, 1e-24) << "N = " << n;
  }
}

GTEST_TEST(DmgFourier, ConcurrentCallsGiveTheSameAnswer) {
  const GridSpec g = GridSpec::centered(32, 32, 6, 0.1);
  FourierOptions o;
  o.threads = 1;
  const DmgFourier<float> t(g, o);
  const auto f = dmg::test::randomSmoothField<float>(g, 9);
  const auto reference = t.convolve(f, f);
  std::vector<Field<float>> results(8);
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) threads.emplace_back([&, i] { results[i] = t.convolve(f, f); });
  for (auto& th : threads) th.join();
  for (const auto& r : results) EXPECT_EQ(r.values(), reference.values());
}

GTEST_TEST(DmgFourier, RejectsBadOptionsAndMismatchedGrids) {
  const GridSpec g = GridSpec::centered(16, 16, 4, 0.1);
  EXPECT_THROW(DmgFourier<float>(g, padded(0.5)), std::invalid_argument);
  FourierOptions o;
  o.nphi = -1;
  EXPECT_THROW(DmgFourier<float>(g, o), std::invalid_argument);
  GridSpec bad = g;
  bad.orientations = 0;
  EXPECT_THROW(DmgFourier<float>{bad}, std::invalid_argument);
  const DmgFourier<float> t(g);
  const Field<float> other(GridSpec::centered(16, 16, 5, 0.1));
  try {
    t.forward(other);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("16x16x5"), std::string::npos) << e.what();
  }
}

GTEST_TEST(DmgFourier, SingleOrientationIsOrdinaryConvolution) {
  // N = 1: the group is R² and the convolution is the plain 2-D one (times 2π, the measure
  // of the single orientation). Check against a delta shift.
  const GridSpec g = GridSpec::centered(32, 24, 1, 0.1);
  const auto f = dmg::test::randomSmoothField<double>(g, 4, 3, 0.3);
  const auto shifted = DmgFourier<double>(g).convolve(dmg::test::delta<double>(g, 2, 1, 0), f);
  Field<double> expected(g);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      expected(ix, iy, 0) = (ix >= 2 && iy >= 1) ? f(ix - 2, iy - 1, 0) : 0.0;
  EXPECT_LT(dmg::quadraticDeviation(expected, shifted), 5e-6);  // measured 1.9e-6
}
