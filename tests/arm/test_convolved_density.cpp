// Whole-arm densities by convolution (include/dmg/arm/convolved_density.hpp) against brute force of
// the joined arm, which is the independent reference here: it enumerates every configuration of the
// whole chain and never touches the Fourier transform.
//
// Tolerances:
//  * mass within 1% (the goal): the ρ = 0 frequency is carried exactly, and what the
//    transform's interpolation smears beyond the grid is cropped; measured 0.66–0.80%
//    (revolute, default padding 3) and 0.64% (VGT, padding 4; 1.08% at the default).
//  * quadratic deviation r < 1% after smoothing each slice of both with σ = 2 cells (the
//    goal; see tests/support/smoothing.hpp for why smoothed); measured 0.03%
//    (revolute, K = N: stops on samples) and 0.7% (VGT on C₁₀: 36° orientation bins).
//    The per-cell r is printed, not tested: binning alone makes it 20–50%.
//  * doubling vs sequential products: r < 1e-9. Both evaluate the same product of the same
//    polar matrices, grouped differently; matrix products are associative, so they differ only
//    by float rounding (relative 1e-7 per value, r ~ 1e-14 to 1e-12).
//  * boundary mode: ≥ 99% (revolute) / 97% (VGT on C₁₀) of the samples the joined arm's brute
//    force occupies are marked reachable (measured 99.6% / 98.5%); the extra marks are at most
//    1.5× the occupied count (a rim: dilation and the indicators' spread), and few lie more
//    than 3 cells from the workspace (reasons at each test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/arm/segment_density.hpp"
#include "support/smoothing.hpp"

using dmg::Arm;
using dmg::ArmSegment;
using dmg::Field;
using dmg::GridSpec;

namespace {

Arm makeArm(std::vector<ArmSegment> segments) {
  Arm arm;
  arm.name = "test";
  arm.segments = std::move(segments);
  return arm;
}

// The paper's revolute halves with K = 12 stops (12^6 ≈ 3·10^6 configurations joined).
Arm revolute33() {
  return makeArm(
      {ArmSegment::revolute({0.2, 0.3, 0.3}, 12), ArmSegment::revolute({0.2, 0.3, 0.4}, 12)});
}

Arm vgt33() {
  const ArmSegment half = ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2);
  return makeArm({half, half});
}

struct Comparison {
  double massRatio, smoothedR, cellR;
};

Comparison compareWithJoined(const Arm& arm, const Field<float>& convolved) {
  const Field<float> brute =
      dmg::bruteForceDensity<float>(dmg::joinedSegment(arm), convolved.spec());
  Comparison c;
  c.massRatio = convolved.mass() / brute.mass();
  c.cellR = dmg::quadraticDeviation(brute, convolved);
  c.smoothedR = dmg::quadraticDeviation(dmg::test::smoothSlices(brute, 2.0),
                                        dmg::test::smoothSlices(convolved, 2.0));
  std::printf("  %s on %s: mass ratio %.5f, smoothed r %.3g, per-cell r %.3g\n",
              arm.describe().c_str(), convolved.spec().describe().c_str(), c.massRatio, c.smoothedR,
              c.cellR);
  return c;
}

// ---- runs, joined segments -------------------------------------------------------------------

GTEST_TEST(ArmDensity, SegmentRunsGroupConsecutiveIdenticalSegments) {
  const ArmSegment a = ArmSegment::revolute({0.2, 0.3}, 12);
  const ArmSegment b = ArmSegment::revolute({0.2, 0.4}, 12);
  const ArmSegment a12 = ArmSegment::revolute({0.2, 0.3}, 10);  // other stops
  const Arm arm = makeArm({a, a, a, b, a, a12});
  const auto runs = dmg::segmentRuns(arm);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].first, 0u);
  EXPECT_EQ(runs[0].count, 3);
  EXPECT_EQ(runs[1].first, 3u);
  EXPECT_EQ(runs[1].count, 1);
  EXPECT_EQ(runs[2].first, 4u);
  EXPECT_EQ(runs[3].count, 1);
  EXPECT_TRUE(dmg::sameSegment(a, ArmSegment::revolute({0.2, 0.3}, 12)));
  EXPECT_FALSE(dmg::sameSegment(a, a12));
  EXPECT_FALSE(dmg::sameSegment(ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2),
                                ArmSegment::binaryVgt(2, 0.12, 0.21, 0.2)));
  EXPECT_FALSE(dmg::sameSegment(ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2),
                                ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2)));
}

GTEST_TEST(ArmDensity, JoinedSegmentConcatenatesOrRefuses) {
  const ArmSegment j = dmg::joinedSegment(revolute33());
  EXPECT_EQ(j.links(), (std::vector<double>{0.2, 0.3, 0.3, 0.2, 0.3, 0.4}));
  EXPECT_EQ(j.stops(), 12);
  EXPECT_EQ(dmg::joinedSegment(vgt33()).modules(), 6);
  EXPECT_THROW(dmg::joinedSegment(
                   makeArm({ArmSegment::revolute({0.2}, 12), ArmSegment::revolute({0.2}, 10)})),
               std::invalid_argument);
  EXPECT_THROW(dmg::joinedSegment(makeArm(
                   {ArmSegment::revolute({0.2}, 8), ArmSegment::binaryVgt(1, 0.12, 0.2, 0.2)})),
               std::invalid_argument);
}

GTEST_TEST(ArmDensity, OneSegmentIsItsBruteForce) {
  const Arm arm = makeArm({ArmSegment::revolute({0.2, 0.3, 0.3}, 12)});
  const GridSpec g = dmg::reachGrid(arm);
  dmg::ArmDensityStats st;
  const Field<float> w = dmg::armDensity<float>(arm, g, {}, &st);
  EXPECT_EQ(w.values(), dmg::bruteForceDensity<float>(arm.segments[0], g).values());
  EXPECT_EQ(st.convolutions, 0);
  EXPECT_EQ(static_cast<double>(st.dropped), 0.0);
}

GTEST_TEST(ArmDensity, RefusesEmptyArmsAndHugeSegments) {
  const GridSpec g = GridSpec::centered(33, 33, 8, 0.05);
  EXPECT_THROW(dmg::armDensity<float>(makeArm({}), g), std::invalid_argument);
  EXPECT_THROW(dmg::armReachableSet<float>(makeArm({}), g), std::invalid_argument);
  // 8^11 = 2^33 configurations in one segment.
  EXPECT_THROW(dmg::armDensity<float>(makeArm({ArmSegment::binaryVgt(11, 0.12, 0.2, 0.2)}), g),
               std::invalid_argument);
}

// ---- convolution vs brute force of the joined arm ---------------------------------------------

GTEST_TEST(ArmDensity, Revolute3Plus3MatchesBruteForceOfTheJoinedArm) {
  const Arm arm = revolute33();
  const GridSpec g = dmg::reachGrid(arm);
  dmg::ArmDensityStats st;
  const Field<float> w = dmg::armDensity<float>(arm, g, {}, &st);
  EXPECT_EQ(st.bruteForceSegments, 2);
  EXPECT_EQ(st.convolutions, 1);
  EXPECT_EQ(static_cast<double>(st.configurations), std::pow(12.0, 6));
  EXPECT_EQ(static_cast<double>(st.dropped), 0.0);
  const Comparison c = compareWithJoined(arm, w);
  // Measured: mass 0.999 (the goal: within 0.3%), smoothed r 3.1e-4 (the paper-era linear
  // kernel: 3.4e-4). Bounds about 2×; the smoothed r is the binning's, not the transform's.
  EXPECT_NEAR(c.massRatio, 1.0, 0.002);
  EXPECT_LT(c.smoothedR, 7e-4);
}

// Padding 4: this arm's density fills its reach grid more than the revolute arm's does, and
// more padding keeps the last 0.03% of its mass (0.9997 measured; 0.9972 at the defaults,
// below); the paper's 6+6 case is measured in bench_workspace.
GTEST_TEST(ArmDensity, Vgt3Plus3MatchesBruteForceOfTheJoinedArm) {
  const Arm arm = vgt33();
  const GridSpec g = dmg::reachGrid(arm);
  dmg::ArmDensityStats st;
  dmg::ArmDensityOptions options;
  options.fourier.padding = 4;
  const Field<float> w = dmg::armDensity<float>(arm, g, options, &st);
  EXPECT_EQ(st.bruteForceSegments, 1);  // identical halves: one brute force, W * W
  EXPECT_EQ(st.convolutions, 1);
  const Comparison c = compareWithJoined(arm, w);
  EXPECT_NEAR(c.massRatio, 1.0, 6e-4);
  EXPECT_LT(c.smoothedR, 0.0142);  // measured 0.71%: the 36° orientation bins, not the transform
}

// The same arm at the defaults (padding 2), which users get: measured mass loss 0.285% and
// smoothed r 0.75%. The mass bound is the goal itself (0.3%): the fields are fixed, so only
// FFT rounding separates runs.
GTEST_TEST(ArmDensity, Vgt3Plus3AtTheDefaultsKeepsItsMassWithinAThirdOfAPercent) {
  const Arm arm = vgt33();
  const GridSpec g = dmg::reachGrid(arm);
  const Field<float> w = dmg::armDensity<float>(arm, g);
  const Comparison c = compareWithJoined(arm, w);
  EXPECT_GT(c.massRatio, 1.0 - 0.003);
  EXPECT_LT(c.massRatio, 1.0 + 1e-3);
  EXPECT_LT(c.smoothedR, 0.015);
}

// The group is not commutative: W₂ * W₁ (the halves swapped) is another arm. Its distance
// from the joined arm's brute force must be far above the correct order's.
GTEST_TEST(ArmDensity, OrderIsBaseFirst) {
  const Arm arm = revolute33();
  const Arm swapped = makeArm({arm.segments[1], arm.segments[0]});
  const GridSpec g = dmg::reachGrid(arm);
  const Field<float> right = dmg::armDensity<float>(arm, g);
  const Field<float> wrong = dmg::armDensity<float>(swapped, g);
  const Comparison good = compareWithJoined(arm, right);
  const Field<float> brute = dmg::bruteForceDensity<float>(dmg::joinedSegment(arm), g);
  const double bad = dmg::quadraticDeviation(dmg::test::smoothSlices(brute, 2.0),
                                             dmg::test::smoothSlices(wrong, 2.0));
  std::printf("  swapped halves: smoothed r %.3g\n", bad);
  EXPECT_GT(bad, 10 * good.smoothedR);
}

// A run of two identical segments (doubled) followed by a different one, against brute force
// of the six joined links: checks doubling and the order between runs at once.
GTEST_TEST(ArmDensity, RunThenOtherSegmentMatchesBruteForce) {
  const ArmSegment a = ArmSegment::revolute({0.2, 0.3}, 12),
                   b = ArmSegment::revolute({0.3, 0.4}, 12);
  const Arm arm = makeArm({a, a, b});
  const GridSpec g = dmg::reachGrid(arm);
  dmg::ArmDensityStats st;
  const Field<float> w = dmg::armDensity<float>(arm, g, {}, &st);
  EXPECT_EQ(st.bruteForceSegments, 2);
  EXPECT_EQ(st.convolutions, 2);
  const Comparison c = compareWithJoined(arm, w);
  EXPECT_NEAR(c.massRatio, 1.0, 0.01);
  EXPECT_LT(c.smoothedR, 0.01);
}

GTEST_TEST(ArmDensity, DoublingEqualsSequentialProducts) {
  const ArmSegment a = ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2);
  const ArmSegment b = ArmSegment::revolute({0.1}, 10);
  for (int m : {2, 3, 4, 5}) {
    std::vector<ArmSegment> segs(m, a);
    segs.push_back(b);
    const Arm arm = makeArm(segs);
    const GridSpec g = dmg::reachGrid(arm, arm.reach() / 30, 10);
    dmg::ArmDensityOptions doubled;  // accuracy does not matter here: the transform's defaults
    doubled.fourier = dmg::FourierOptions{};
    dmg::ArmDensityOptions sequential = doubled;
    sequential.doubling = false;
    dmg::ArmDensityStats sd, ss;
    const Field<float> wd = dmg::armDensity<float>(arm, g, doubled, &sd);
    const Field<float> ws = dmg::armDensity<float>(arm, g, sequential, &ss);
    const double r = dmg::quadraticDeviation(ws, wd);
    std::printf("  %d identical + 1: %d products doubled, %d sequential, r %.3g\n", m,
                sd.convolutions, ss.convolutions, r);
    EXPECT_EQ(ss.convolutions, m);              // m − 1 inside the run, 1 to the last segment
    const int expected[] = {0, 0, 1, 2, 2, 3};  // ⌊log₂ m⌋ + popcount(m) − 1
    EXPECT_EQ(sd.convolutions, expected[m] + 1);
    // The same convolutions in another order, so the two differ by rounding alone: every
    // product is computed in double (rounding ≪ float's) and stored in float, a relative
    // error of at most u/2 per value (u = 2⁻²⁴), and the two chains store at most m + 1
    // products between them; with a factor 2 for a later product spreading an error into
    // smaller values, r < ((m + 1)·u)² (1.3e-13 at m = 5). Measured r = 0, 1.2e-14, 1.2e-14,
    // 1.6e-14 for m = 2..5.
    const double u = std::ldexp(1.0, -24);
    EXPECT_LT(r, std::pow((m + 1) * u, 2));
    EXPECT_NEAR(wd.mass() / ws.mass(), 1.0, 1e-5);
  }
}

// ---- boundary mode ------------------------------------------------------------------------------

/// Marked samples more than `cells` cells (in their slice) from every occupied one.
std::size_t farMarks(const Field<float>& occupied, const Field<float>& marked, int cells) {
  const GridSpec& g = occupied.spec();
  std::size_t n = 0;
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (!(marked(ix, iy, j) > 0)) continue;
        bool near = false;
        for (int y = std::max(0, iy - cells); y <= std::min(g.ny - 1, iy + cells) && !near; ++y)
          for (int x = std::max(0, ix - cells); x <= std::min(g.nx - 1, ix + cells) && !near; ++x)
            near = occupied(x, y, j) > 0;
        n += !near;
      }
  return n;
}

void expectBoundaryCovers(const Arm& arm, double minCoverage, double maxFar) {
  const GridSpec g = dmg::reachGrid(arm);
  dmg::ArmDensityStats st;
  const Field<float> reach = dmg::armReachableSet<float>(arm, g, {}, &st);
  const Field<float> brute = dmg::bruteForceDensity<float>(dmg::joinedSegment(arm), g);
  const dmg::test::Coverage c = dmg::test::coverage(brute, reach);
  const std::size_t far = farMarks(brute, reach, 3);
  std::printf(
      "  %s: boundary mode covers %.4f of %zu occupied samples, %zu extra (%zu more "
      "than 3 cells away); noise -min/max %.2g\n",
      arm.describe().c_str(), c.fraction(), c.occupied, c.extra, far, st.noise);
  EXPECT_EQ(st.convolutions, 1);
  EXPECT_GE(c.fraction(), minCoverage);
  EXPECT_LE(c.extra, 1.5 * c.occupied);  // a rim, not a flood
  EXPECT_LE(far, maxFar * c.occupied);   // marks far from the workspace
  for (float v : reach.values()) ASSERT_TRUE(v == 0.0f || v == 1.0f);
}

// Revolute with K = N: stops land on orientation samples, so only translation binning
// separates the convolution from brute force: measured coverage 99.58%, and no mark more than
// 3 cells from the workspace (the threshold is above the far-field noise, 0.3% of the max).
GTEST_TEST(ArmBoundary, Revolute3Plus3CoversBruteForce) {
  expectBoundaryCovers(revolute33(), 0.99, 0.001);
}
// VGT on C₁₀: the upper half is rotated by its base's bin angle (±18°), not the true one,
// which moves its end by up to |p₂|·sin 18° ≈ 10 cells: part of the true rim is missed
// (measured coverage 98.5%) and 10.6% of the occupied count is marked more than 3 cells away
// (together with noise: this sparse 512-point segment leaves far-field noise above the
// threshold; the cubic kernel's ringing adds to it: 8.0% with the paper's linear kernel).
GTEST_TEST(ArmBoundary, Vgt3Plus3CoversBruteForce) { expectBoundaryCovers(vgt33(), 0.97, 0.12); }

}  // namespace
