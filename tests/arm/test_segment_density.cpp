// Workspace densities: reach grids, brute force, Monte Carlo, support indicators.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/io/arm_file.hpp"

using dmg::Arm;
using dmg::ArmSegment;
using dmg::BinningStats;
using dmg::Field;
using dmg::GridSpec;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- an independent reference: homogeneous matrices and a naive enumeration ----------------

using M3 = std::array<double, 9>;  // row-major 3×3

M3 matrix(double x, double y, double th) {
  return {std::cos(th), -std::sin(th), x, std::sin(th), std::cos(th), y, 0, 0, 1};
}

M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return r;
}

// One VGT module from the circle equations (see test_arm.cpp for the derivation).
M3 vgtModule(double q1, double q2, double q3, double s) {
  const double yl = (q3 * q3 - q1 * q1) / (2 * s);
  const double xl = std::sqrt(q1 * q1 - (yl - s / 2) * (yl - s / 2));
  const double dx = xl, dy = yl + s / 2;  // T_L − B_R, length q3
  const double along = (q2 * q2 + q3 * q3 - s * s) / (2 * q3);
  const double across = std::sqrt(q2 * q2 - along * along);
  const double ux = dx / q3, uy = dy / q3;
  const double xr = along * ux + across * uy, yr = -s / 2 + along * uy - across * ux;
  return matrix((xl + xr) / 2, (yl + yr) / 2, std::atan2(-(xl - xr), yl - yr));
}

// Per module, per state: the relative transform.
std::vector<std::vector<M3>> vgtTables(int modules, double lMin, double lMax, double s) {
  std::vector<M3> one;
  for (int st = 0; st < 8; ++st)
    one.push_back(
        vgtModule((st & 1) ? lMax : lMin, (st & 2) ? lMax : lMin, (st & 4) ? lMax : lMin, s));
  return std::vector<std::vector<M3>>(modules, one);
}

std::vector<std::vector<M3>> revoluteTables(const std::vector<double>& links, int K) {
  std::vector<std::vector<M3>> t;
  for (double L : links) {
    std::vector<M3> mod;
    for (int k = 0; k < K; ++k) {
      const double phi = 2 * kPi * k / K;
      mod.push_back(matrix(L * std::cos(phi), L * std::sin(phi), phi));
    }
    t.push_back(mod);
  }
  return t;
}

// The documented binning rule, written out: round half up with a 1e-9 tie tolerance.
bool naiveBin(const GridSpec& g, double x, double y, double th, std::size_t& index) {
  const double ix = std::floor((x - g.originX) / g.cell + 0.5 + 1e-9);
  const double iy = std::floor((y - g.originY) / g.cell + 0.5 + 1e-9);
  if (ix < 0 || iy < 0 || ix >= g.nx || iy >= g.ny) return false;
  long j = static_cast<long>(std::floor(th * g.orientations / (2 * kPi) + 0.5 + 1e-9));
  j %= g.orientations;
  if (j < 0) j += g.orientations;
  index = g.index(static_cast<int>(ix), static_cast<int>(iy), static_cast<int>(j));
  return true;
}

std::vector<std::uint64_t> naiveCounts(const std::vector<std::vector<M3>>& tables,
                                       const GridSpec& g, std::uint64_t& dropped) {
  std::vector<std::uint64_t> counts(g.size(), 0);
  dropped = 0;
  const int m = static_cast<int>(tables.size());
  const int K = static_cast<int>(tables[0].size());
  std::uint64_t total = 1;
  for (int i = 0; i < m; ++i) total *= K;
  for (std::uint64_t c = 0; c < total; ++c) {
    std::vector<int> digits(m);
    std::uint64_t r = c;
    for (int d = m - 1; d >= 0; --d) {
      digits[d] = static_cast<int>(r % K);
      r /= K;
    }
    M3 f = matrix(0, 0, 0);
    for (int d = 0; d < m; ++d) f = mul(f, tables[d][digits[d]]);
    std::size_t idx;
    if (naiveBin(g, f[2], f[5], std::atan2(f[3], f[0]), idx))
      ++counts[idx];
    else
      ++dropped;
  }
  return counts;
}

std::vector<double> countsOf(const Field<double>& f) {
  std::vector<double> c(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) c[i] = f.data()[i] * f.spec().cellVolume();
  return c;
}

}  // namespace

// ---- grids ---------------------------------------------------------------------------------

GTEST_TEST(WorkspaceGrid, ReachGridIsCentredAndCoversTheReach) {
  const ArmSegment seg = ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2);
  const double h = 0.013;
  const GridSpec g = dmg::reachGrid(seg, h, 10);
  EXPECT_EQ(g.nx, g.ny);
  EXPECT_EQ(g.nx % 2, 1);
  EXPECT_EQ(g.orientations, 10);
  EXPECT_DOUBLE_EQ(g.cell, h);
  EXPECT_NEAR(g.x(g.nx / 2), 0.0, 1e-12);
  EXPECT_NEAR(g.y(g.ny / 2), 0.0, 1e-12);
  // The outermost centres are at least reach + 2 cells away from the base.
  EXPECT_GE(g.x(g.nx - 1), seg.reach() + 2 * h - 1e-12);
  EXPECT_LE(g.x(g.nx - 1), seg.reach() + 3 * h + 1e-12);
  EXPECT_LE(g.x(0), -(seg.reach() + 2 * h) + 1e-12);
  // The reach bound: six times the longest module translation.
  double longest = 0;
  for (int st = 0; st < 8; ++st) {
    const dmg::Pose2& t = seg.moduleTransform(0, st);
    longest = std::max(longest, std::hypot(t.x, t.y));
  }
  EXPECT_NEAR(seg.reach(), 6 * longest, 1e-12);
}

GTEST_TEST(WorkspaceGrid, Defaults) {
  const Arm rev = dmg::loadArm(std::string(DMG_SOURCE_DIR) + "/maps/arms/revolute6.yaml");
  const GridSpec g = dmg::reachGrid(rev);
  EXPECT_EQ(g.orientations, 60);  // the stops land on samples
  EXPECT_EQ(g.nx, 129);
  EXPECT_NEAR(g.cell, 1.7 / 62, 1e-15);
  const Arm vgt = dmg::loadArm(std::string(DMG_SOURCE_DIR) + "/maps/arms/vgt12.yaml");
  EXPECT_EQ(dmg::reachGrid(vgt).orientations, 10);
  // The whole arm's grid covers both halves: twice one half's reach.
  EXPECT_NEAR(vgt.reach(), 2 * vgt.segments[0].reach(), 1e-12);
  EXPECT_THROW((void)dmg::reachGrid(vgt, 0.1, -1), std::invalid_argument);
  EXPECT_THROW((void)dmg::reachGrid(vgt, 1e-7, 10), std::invalid_argument);
}

GTEST_TEST(WorkspaceGrid, BinPoseRoundsHalfUpAndWraps) {
  const GridSpec g = GridSpec::centered(5, 5, 4, 1.0);  // centres −2..2
  int ix, iy, j;
  ASSERT_TRUE(dmg::binPose(g, {0.49, -0.5, 0.0}, ix, iy, j));
  EXPECT_EQ(ix, 2);
  EXPECT_EQ(iy, 2);  // −0.5 is a tie: rounds up to 0
  EXPECT_EQ(j, 0);
  ASSERT_TRUE(dmg::binPose(g, {2.4, -2.4, -kPi / 4 - 1e-6}, ix, iy, j));
  EXPECT_EQ(ix, 4);
  EXPECT_EQ(iy, 0);
  EXPECT_EQ(j, 3);  // −π/4 − ε is nearest θ_3 = 3π/2 ≡ −π/2
  ASSERT_TRUE(dmg::binPose(g, {0, 0, 2 * kPi * 3 + kPi / 4}, ix, iy, j));
  EXPECT_EQ(j, 1);  // a tie, upward
  EXPECT_FALSE(dmg::binPose(g, {2.5, 0, 0}, ix, iy, j));
  EXPECT_FALSE(dmg::binPose(g, {0, -2.51, 0}, ix, iy, j));
}

// ---- brute force ---------------------------------------------------------------------------

GTEST_TEST(BruteForceDensity, PaperVgtHalfHasMassEightToTheSix) {
  const ArmSegment seg = ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2);
  const GridSpec g = dmg::reachGrid(seg, 0.02, 10);
  BinningStats stats;
  const Field<float> w = dmg::bruteForceDensity<float>(seg, g, 0, &stats);
  EXPECT_EQ(stats.configurations, 262144u);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_NEAR(w.mass(), 262144.0, 262144.0 * 1e-6);
  const Field<double> wd = dmg::bruteForceDensity<double>(seg, g, 2);
  EXPECT_NEAR(wd.mass(), 262144.0, 1e-6);
}

GTEST_TEST(BruteForceDensity, PaperRevoluteHalfHasMassSixtyCubed) {
  const ArmSegment seg = ArmSegment::revolute({0.2, 0.3, 0.3}, 60);
  const GridSpec g = dmg::reachGrid(seg, 0.01, 60);
  BinningStats stats;
  const Field<double> w = dmg::bruteForceDensity<double>(seg, g, 0, &stats);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_NEAR(w.mass(), 216000.0, 1e-6);
  // With N = K every end orientation is a sample: each slice holds 60^2 configurations.
  for (int j = 0; j < 60; ++j) {
    double sum = 0;
    for (std::size_t i = 0; i < g.sliceSize(); ++i) sum += w.slice(j)[i];
    EXPECT_NEAR(sum * g.cellVolume(), 3600.0, 1e-6) << j;
  }
}

GTEST_TEST(BruteForceDensity, VgtCountsEqualNaiveEnumeration) {
  const ArmSegment seg = ArmSegment::binaryVgt(5, 0.12, 0.2, 0.2);
  const GridSpec g = dmg::reachGrid(seg, 0.0137, 7);
  std::uint64_t dropped = 0;
  const auto expected = naiveCounts(vgtTables(5, 0.12, 0.2, 0.2), g, dropped);
  EXPECT_EQ(dropped, 0u);
  for (unsigned threads : {1u, 2u, 3u}) {
    BinningStats stats;
    const auto counts = dmg::bruteForceCounts(seg, g, threads, &stats);
    EXPECT_EQ(stats.dropped, 0u);
    EXPECT_EQ(counts, expected) << threads << " threads";
  }
  const auto density = countsOf(dmg::bruteForceDensity<double>(seg, g, 2));
  for (std::size_t i = 0; i < density.size(); ++i)
    ASSERT_NEAR(density[i], static_cast<double>(expected[i]), 1e-9) << i;
}

GTEST_TEST(BruteForceDensity, RevoluteCountsEqualNaiveEnumerationWithDrops) {
  const std::vector<double> links{0.2, 0.3, 0.25};
  const ArmSegment seg = ArmSegment::revolute(links, 12);
  GridSpec g = dmg::reachGrid(seg, 0.0371, 8);
  g.nx = g.nx * 2 / 3;  // cut off the right third: some end frames fall outside
  g.ny -= 3;
  std::uint64_t dropped = 0;
  const auto expected = naiveCounts(revoluteTables(links, 12), g, dropped);
  EXPECT_GT(dropped, 0u);
  for (unsigned threads : {1u, 2u}) {
    BinningStats stats;
    const auto counts = dmg::bruteForceCounts(seg, g, threads, &stats);
    EXPECT_EQ(stats.configurations, 1728u);
    EXPECT_EQ(stats.dropped, dropped);
    EXPECT_EQ(counts, expected);
  }
  const Field<double> w = dmg::bruteForceDensity<double>(seg, g);
  EXPECT_NEAR(w.mass(), 1728.0 - static_cast<double>(dropped), 1e-9);
}

GTEST_TEST(BruteForceDensity, OrientationTiesRoundUp) {
  // One link, K = 4, N = 2: θ = 0, π/2, π, 3π/2 → u = 0, ½, 1, 3/2 → j = 0, 1, 1, 0.
  const ArmSegment seg = ArmSegment::revolute({1.0}, 4);
  const GridSpec g = dmg::reachGrid(seg, 0.3, 2);
  const auto counts = dmg::bruteForceCounts(seg, g, 1);
  auto at = [&](double x, double y, int j) {
    int ix, iy, jj;
    EXPECT_TRUE(dmg::binPose(g, {x, y, 0}, ix, iy, jj));
    return counts[g.index(ix, iy, j)];
  };
  EXPECT_EQ(at(1, 0, 0), 1u);
  EXPECT_EQ(at(0, 1, 1), 1u);
  EXPECT_EQ(at(-1, 0, 1), 1u);
  EXPECT_EQ(at(0, -1, 0), 1u);
}

GTEST_TEST(BruteForceDensity, RefusesTooManyConfigurations) {
  const ArmSegment seg = ArmSegment::binaryVgt(12, 0.12, 0.2, 0.2);
  const GridSpec g = dmg::reachGrid(seg, 0.1, 4);
  EXPECT_THROW((void)dmg::bruteForceDensity<float>(seg, g), std::invalid_argument);
}

GTEST_TEST(BruteForceDensity, SupportIndicator) {
  const ArmSegment seg = ArmSegment::revolute({0.2, 0.3}, 12);
  const GridSpec g = dmg::reachGrid(seg, 0.05, 12);
  const Field<float> w = dmg::bruteForceDensity<float>(seg, g);
  const Field<float> s = dmg::supportIndicator(w, 2.5f);
  EXPECT_EQ(s.spec(), g);
  std::size_t support = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(s.data()[i], w.data()[i] > 0 ? 2.5f : 0.0f);
    support += w.data()[i] > 0;
  }
  EXPECT_GT(support, 0u);
  EXPECT_LE(support, 144u);
  const Field<float> one = dmg::supportIndicator(w);
  EXPECT_NEAR(one.mass(), support * g.cellVolume(), 1e-5);
}

// ---- Monte Carlo ---------------------------------------------------------------------------

namespace {

// Every cell of a Monte Carlo count within 5 binomial standard deviations (+1) of the
// brute-force expectation; returns the largest deviation in standard deviations.
double maxDeviation(const std::vector<std::uint64_t>& exact, double total, const Field<double>& mc,
                    std::uint64_t samples) {
  double worst = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const double p = static_cast<double>(exact[i]) / total;
    const double expected = samples * p;
    const double got = mc.data()[i] * mc.spec().cellVolume() / total * samples;
    const double sigma = std::sqrt(samples * p * (1 - p));
    EXPECT_LE(std::abs(got - expected), 5 * sigma + 1) << "cell " << i;
    if (sigma > 0) worst = std::max(worst, std::abs(got - expected) / sigma);
  }
  return worst;
}

}  // namespace

GTEST_TEST(MonteCarloDensity, ConvergesToBruteForce) {
  const ArmSegment seg = ArmSegment::binaryVgt(4, 0.12, 0.2, 0.2);
  GridSpec g = dmg::reachGrid(seg, 0.08, 4);  // coarse
  g.nx -= 7;  // part of the workspace only: about 45% of the end frames stay inside
  BinningStats bfStats, mcStats;
  const auto exact = dmg::bruteForceCounts(seg, g, 0, &bfStats);
  const double total = 4096;
  const double p = 1 - static_cast<double>(bfStats.dropped) / total;
  ASSERT_GT(p, 0.2) << "fraction inside";
  ASSERT_LT(p, 0.8) << "fraction inside";
  const std::uint64_t samples = 2000000;
  const Field<double> mc = dmg::monteCarloDensity<double>(seg, g, samples, 42, 0, &mcStats);
  EXPECT_EQ(mcStats.configurations, samples);
  // Mass: K^m times the fraction inside, within 4 standard errors.
  const double se = total * std::sqrt(p * (1 - p) / samples);
  EXPECT_NEAR(mc.mass(), total * p, 4 * se);
  EXPECT_NEAR(static_cast<double>(mcStats.dropped) / samples, 1 - p, 4 * se / total);
  const double worst = maxDeviation(exact, total, mc, samples);
  EXPECT_LT(worst, 5.0);
}

GTEST_TEST(MonteCarloDensity, FullGridMassIsExact) {
  const ArmSegment seg = ArmSegment::revolute({0.2, 0.3, 0.3}, 60);
  const GridSpec g = dmg::reachGrid(seg, 0.05, 10);
  BinningStats stats;
  const Field<double> mc = dmg::monteCarloDensity<double>(seg, g, 100000, 7, 2, &stats);
  EXPECT_EQ(stats.dropped, 0u);
  EXPECT_NEAR(mc.mass(), 216000.0, 1e-6);
}

GTEST_TEST(MonteCarloDensity, DeterministicAndIndependentOfThreads) {
  const ArmSegment seg = ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2);
  const GridSpec g = dmg::reachGrid(seg, 0.05, 6);
  const std::uint64_t n = 300001;  // several blocks, the last one partial
  const auto a = dmg::monteCarloDensity<float>(seg, g, n, 1234, 1);
  const auto b = dmg::monteCarloDensity<float>(seg, g, n, 1234, 2);
  const auto c = dmg::monteCarloDensity<float>(seg, g, n, 1234, 3);
  const auto d = dmg::monteCarloDensity<float>(seg, g, n, 1235, 2);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_EQ(a.values(), c.values());
  EXPECT_NE(a.values(), d.values());
  EXPECT_THROW((void)dmg::monteCarloDensity<float>(seg, g, 0, 1), std::invalid_argument);
}

GTEST_TEST(MonteCarloDensity, WholeArmMatchesBruteForceOfTheWholeChain) {
  // Two 3-module segments sampled as one arm vs the brute force of one 6-module segment.
  Arm arm;
  arm.segments.assign(2, ArmSegment::binaryVgt(3, 0.12, 0.2, 0.2));
  const ArmSegment whole = ArmSegment::binaryVgt(6, 0.12, 0.2, 0.2);
  const GridSpec g = dmg::reachGrid(arm, 0.1, 5);
  EXPECT_EQ(g, dmg::reachGrid(whole, 0.1, 5));
  const auto exact = dmg::bruteForceCounts(whole, g);
  const std::uint64_t samples = 2000000;
  const Field<double> mc = dmg::monteCarloDensity<double>(arm, g, samples, 99);
  EXPECT_NEAR(mc.mass(), 262144.0, 1e-6);
  EXPECT_LT(maxDeviation(exact, 262144.0, mc, samples), 5.0);
}
