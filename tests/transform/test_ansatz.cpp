// The ansatz function of the paper's eq. (18) (include/dmg/transform/ansatz.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dmg/core/grid.hpp"
#include "dmg/transform/ansatz.hpp"

using dmg::AnsatzParams;
using dmg::Field;
using dmg::GridSpec;

namespace {

constexpr double kPi = dmg::kTwoPi / 2;

double normal0(double sigma) { return 1 / (sigma * std::sqrt(dmg::kTwoPi)); }

/// The closed-form integral of one slice, ∫∫ f'(r, φ', θ) r dr dφ' over the plane:
///   c5 (1 + c3 cos θ)² · ∫_{−π}^{π} N(u; 0, σ2) du · ∫_0^∞ r N(r; μ, σ1) dr
/// = c5 (1 + c3 cos θ)² · erf(π / (σ2√2)) · [μ Φ(μ/σ1) + σ1 φ(μ/σ1)],
/// μ = x(θ), Φ and φ the standard normal cdf and pdf (the angular factor runs over one full
/// period of the wrapped angle whatever c4θ is).
double sliceMass(double theta, const AnsatzParams& p = {}) {
  const double c = std::cos(theta);
  const double mu = 0.5 * (1 + c) * p.c1 + 0.5 * (1 - c) * p.c2;
  const double z = mu / p.sigma1;
  const double radial = mu * 0.5 * std::erfc(-z / std::sqrt(2.0)) +
                        p.sigma1 * std::exp(-0.5 * z * z) / std::sqrt(dmg::kTwoPi);
  const double angular = std::erf(kPi / (p.sigma2 * std::sqrt(2.0)));
  return p.c5 * (1 + p.c3 * c) * (1 + p.c3 * c) * angular * radial;
}

}  // namespace

// Values at points where every factor is known by hand. Tolerance 1e-12 relative: the only
// error is rounding in cos, atan2, exp.
GTEST_TEST(Ansatz, HandComputedValues) {
  const AnsatzParams p;
  EXPECT_DOUBLE_EQ(p.c1, 0.9);
  EXPECT_DOUBLE_EQ(p.c5, 5.66);
  EXPECT_DOUBLE_EQ(p.sigma2, 0.46);
  const double peak = p.c5 * normal0(p.sigma1) * normal0(p.sigma2);
  // θ = 0: ridge at r = c1 = 0.9 along φ' = 0, weight (1 + c3)² = 1.8².
  EXPECT_NEAR(dmg::ansatz(0.9, 0, 0), peak * 1.8 * 1.8, 1e-12 * peak);
  // θ = π: ridge at r = c2 = 0.6 along φ' = c4π = π/2, weight (1 − c3)² = 0.04.
  EXPECT_NEAR(dmg::ansatz(0, 0.6, kPi), peak * 0.04, 1e-12 * peak);
  // θ = −π/2: ridge at r = 0.75 along −π/4, weight 1; one σ off in each of r and φ'.
  const double phi = -kPi / 4 + p.sigma2, r = 0.75 + p.sigma1;
  EXPECT_NEAR(dmg::ansatz(r * std::cos(phi), r * std::sin(phi), -kPi / 2), peak * std::exp(-1.0),
              1e-12 * peak);
  // The angle difference is wrapped: θ = 0.9π puts the ridge at 0.45π; the point at
  // φ' = −0.9π is 1.35π away one way but 0.65π the other, and the latter counts.
  const double t = 0.9 * kPi, c = std::cos(t);
  const double mu = 0.5 * (1 + c) * p.c1 + 0.5 * (1 - c) * p.c2;
  const double expected = p.c5 * normal0(p.sigma1) * (1 + p.c3 * c) * (1 + p.c3 * c) *
                          normal0(p.sigma2) * std::exp(-0.5 * std::pow(0.65 * kPi / p.sigma2, 2));
  EXPECT_NEAR(dmg::ansatz(mu * std::cos(-0.9 * kPi), mu * std::sin(-0.9 * kPi), t), expected,
              1e-12 * expected);
  // The parameters are used: c5 scales the function.
  AnsatzParams q;
  q.c5 = 2 * p.c5;
  EXPECT_NEAR(dmg::ansatz(0.9, 0, 0, q), 2 * dmg::ansatz(0.9, 0, 0), 1e-12 * peak);
}

// θ is reduced into (−π, π]: 2π-periodic, and −π is the same orientation as π. Tolerance
// 1e-12 relative: θ + 2πk carries the rounding of 2πk (a few ulps of 4π).
GTEST_TEST(Ansatz, PeriodicInTheta) {
  const std::vector<double> thetas = {0.0, 0.3, -1.2, 2.5, -3.0, kPi};
  for (double t : thetas)
    for (double x : {0.7, -0.3, 0.1})
      for (double y : {0.2, -0.8}) {
        const double v = dmg::ansatz(x, y, t);
        for (int k : {-2, -1, 1, 3})
          EXPECT_NEAR(dmg::ansatz(x, y, t + dmg::kTwoPi * k), v,
                      1e-12 * std::max(v, 1e-300) + 1e-300)
              << "theta " << t << " k " << k;
      }
  EXPECT_EQ(dmg::ansatz(0.1, 0.6, -kPi), dmg::ansatz(0.1, 0.6, kPi));
}

// wrap() makes the angular factor a function of the direction only: no jump across the
// negative x axis (where φ' itself jumps from π to −π) even when c4θ ≠ 0.
GTEST_TEST(Ansatz, SmoothAcrossTheNegativeXAxis) {
  for (double t : {kPi / 2, -2.0, 3.0}) {
    const double above = dmg::ansatz(-0.7, 1e-9, t), below = dmg::ansatz(-0.7, -1e-9, t);
    ASSERT_GT(above, 0);
    // 1e-6: the two points are 2e-9 rad apart, the factor's log-slope is at most π/σ2² ≈ 15.
    EXPECT_NEAR(above / below, 1.0, 1e-6) << "theta " << t;
  }
}

// sampleAnsatz: cell centres × θ_j = 2πj/N in (−π, π], with θ_{N/2} = π exactly (the paper's
// interval includes π; eq. (18) jumps there, so the choice matters).
GTEST_TEST(Ansatz, SampleMatchesPointwise) {
  GridSpec g = GridSpec::centered(21, 19, 10, 0.1);
  g.originX += 0.03;
  const Field<double> f = dmg::sampleAnsatz<double>(g);
  const Field<float> ff = dmg::sampleAnsatz<float>(g);
  ASSERT_EQ(f.spec(), g);
  for (int j = 0; j < g.orientations; ++j) {
    const double theta = 2 * j == g.orientations ? kPi : dmg::kTwoPi * j / g.orientations;
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const double v = dmg::ansatz(g.x(ix), g.y(iy), theta);
        // 1e-12 relative: θ_j − 2π vs 2πj/N differ by rounding only. Float: its epsilon.
        EXPECT_NEAR(f(ix, iy, j), v, 1e-12 * v + 1e-300);
        EXPECT_NEAR(ff(ix, iy, j), v, 1.2e-7 * v + 1e-37);
      }
  }
  EXPECT_GT(f.mass(), 0);
}

// The mass of the sampled function on a fine grid against the closed form, slice by slice
// (N = 10, the paper's C₁₀). Grid: 400×400 cells of 0.01 m, i.e. [−2, 2]²: the ridge's radius
// ≤ 0.9 plus 7σ1 stays inside, so truncation costs < e^{−24}. The integrand is smooth and
// decays fast, so the cell-centre sum converges spectrally except near the origin (where φ'
// is undefined and f' is bounded but direction-dependent, with |f'| ≤ 2e−4) and at the kink
// opposite the ridge (height 7e−11 of the peak): both cost O(h²·|f'|) ~ 1e−8 of a slice's
// mass. Tolerance 1e-6 relative per slice (measured 7.6e-9); float samples add ~1e-7.
GTEST_TEST(Ansatz, MassMatchesClosedForm) {
  const GridSpec g = GridSpec::centered(400, 400, 10, 0.01);
  const Field<double> f = dmg::sampleAnsatz<double>(g);
  double total = 0, worst = 0;
  for (int j = 0; j < g.orientations; ++j) {
    const double theta = 2 * j == g.orientations ? kPi : dmg::kTwoPi * j / g.orientations;
    double sum = 0;
    for (std::size_t c = 0; c < g.sliceSize(); ++c) sum += f.slice(j)[c];
    const double numeric = sum * g.cell * g.cell, closed = sliceMass(theta);
    worst = std::max(worst, std::abs(numeric / closed - 1));
    EXPECT_NEAR(numeric / closed, 1.0, 1e-6) << "slice " << j;
    total += closed * dmg::kTwoPi / g.orientations;
  }
  std::printf("[ info ] worst relative slice-mass error %.3g\n", worst);
  EXPECT_NEAR(f.mass() / total, 1.0, 1e-6);
  const Field<float> ff = dmg::sampleAnsatz<float>(g);
  EXPECT_NEAR(ff.mass() / total, 1.0, 1e-6);
}
