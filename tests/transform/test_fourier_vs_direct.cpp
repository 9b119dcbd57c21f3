// The DMG convolution (eq. 14) against the direct sum of eq. (13) — the independent
// reference — on smooth random functions and on indicator functions of small sets, and both
// the DMG convolution and rotate-in-space against a closed form (turning Gaussians).
// Goal: quadratic deviation r at most 1e-4 on smooth fields; the bounds below are tighter,
// from the measured values. The direct sum rotates f₂ by bilinear interpolation in space, the
// DMG transform interpolates in frequency: on indicator functions the reference's own error
// is most of the deviation, so padding no longer lowers it there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"
#include "support/fields.hpp"

using dmg::DmgFourier;
using dmg::Field;
using dmg::FourierOptions;
using dmg::GridSpec;

namespace {

double deviationFromDirect(const Field<double>& f1, const Field<double>& f2, double padding,
                           const Field<double>& direct) {
  FourierOptions o;
  o.padding = padding;
  return dmg::quadraticDeviation(direct, DmgFourier<double>(f1.spec(), o).convolve(f1, f2));
}

struct Case {
  const char* name;
  bool indicator;
};

class VsDirect : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(VsDirect, BothOrdersMatchTheDirectSum) {
  const GridSpec g = GridSpec::centered(28, 24, 8, 0.1);
  const bool ind = GetParam().indicator;
  const auto f1 = ind ? dmg::test::randomIndicatorField<double>(g, 31)
                      : dmg::test::randomSmoothField<double>(g, 31);
  const auto f2 = ind ? dmg::test::randomIndicatorField<double>(g, 32)
                      : dmg::test::randomSmoothField<double>(g, 32);
  const auto d12 = dmg::convolveDirect(f1, f2);
  const auto d21 = dmg::convolveDirect(f2, f1);
  const double r12 = deviationFromDirect(f1, f2, 2, d12);
  const double r21 = deviationFromDirect(f2, f1, 2, d21);
  const double r12pad4 = deviationFromDirect(f1, f2, 4, d12);
  RecordProperty("r12_pad2", std::to_string(r12));
  RecordProperty("r21_pad2", std::to_string(r21));
  RecordProperty("r12_pad4", std::to_string(r12pad4));
  // Bounds: the measured deviation with about 2x slack (the fields have fixed seeds, so the
  // slack covers only FFT rounding and plan differences, not luck). Measured at the defaults
  // (double): smooth 3.1e-5 / 3.5e-5 at padding 2 and 9e-6 at padding 4; indicator 3.75e-4 /
  // 2.7e-4 and 3.7e-4. The values of each run are printed as test properties.
  const double boundPad2 = ind ? 8e-4 : 8e-5;
  const double boundPad4 = ind ? 7e-4 : 2e-5;
  EXPECT_LT(r12, boundPad2);
  EXPECT_LT(r21, boundPad2);
  EXPECT_LT(r12pad4, boundPad4);
  if (!ind) {
    EXPECT_LT(r12pad4, r12 / 2);  // on smooth fields padding still buys accuracy
  }
  // The two orders really differ (the group is not commutative), by far more than the error.
  EXPECT_GT(dmg::quadraticDeviation(d12, d21), 10 * std::max(r12, r21));
}

INSTANTIATE_TEST_SUITE_P(Fields, VsDirect,
                         ::testing::Values(Case{"smooth", false}, Case{"indicator", true}),
                         [](const auto& info) { return std::string(info.param.name); });

// Against a closed form that shares nothing with either method. Slice k of f is the Gaussian
// exp(−|x − c_k|²/2σ²), c_k = ρ₀(cos 2πk/N, sin 2πk/N): it turns with the slice. With the
// measure of fourier.hpp, (f * f)(r, A_j) = (2π/N) Σ_i ∫ f(a, A_i) f(A_i⁻¹(r − a), A_{j−i}) d²a,
// and A_i c_{j−i} = c_j, so each term is a convolution of two Gaussians of variance σ²:
//   (f * f)(r, A_j) = (2π/N) · πσ² · Σ_i exp(−|r − c_i − c_j|²/4σ²),
// sampled at the cell centres. σ = 5 cells, ρ₀ = 10 cells on 128² × 12: the result stays inside
// the grid (asserted below: its mass is mass(f)², so nothing is cropped).
TEST(ClosedForm, TurningGaussiansMatchBothMethods) {
  const int n = 12;
  const double h = 0.05, sigma = 5 * h, rho0 = 10 * h;
  const GridSpec g = GridSpec::centered(128, 128, n, h);
  Field<double> f(g), exact(g);
  auto centre = [&](int k, int axis) {
    const double a = 2 * M_PI * k / n;
    return rho0 * (axis == 0 ? std::cos(a) : std::sin(a));
  };
  for (int j = 0; j < n; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        const double x = g.x(ix), y = g.y(iy);
        f(ix, iy, j) = std::exp(-(std::pow(x - centre(j, 0), 2) + std::pow(y - centre(j, 1), 2)) /
                                (2 * sigma * sigma));
        double sum = 0;
        for (int i = 0; i < n; ++i)
          sum += std::exp(-(std::pow(x - centre(i, 0) - centre(j, 0), 2) +
                            std::pow(y - centre(i, 1) - centre(j, 1), 2)) /
                          (4 * sigma * sigma));
        exact(ix, iy, j) = 2 * M_PI / n * M_PI * sigma * sigma * sum;
      }
  EXPECT_NEAR(exact.mass() / (f.mass() * f.mass()), 1.0, 1e-9);  // a check on the reference
  const double rDmg = dmg::quadraticDeviation(exact, DmgFourier<double>(g).convolve(f, f));
  const auto viaRotate = dmg::convolveRotate(f, f);
  const double rRotate = dmg::quadraticDeviation(exact, viaRotate);
  const double massDmg = DmgFourier<double>(g).convolve(f, f).mass() / exact.mass();
  RecordProperty("r_dmg", std::to_string(rDmg));
  RecordProperty("r_rotate", std::to_string(rRotate));
  RecordProperty("mass_dmg", std::to_string(massDmg));
  std::printf("  closed form: r(dmg) %.3g, r(rotate) %.3g, mass(dmg)/exact %.6f\n", rDmg, rRotate,
              massDmg);
  // Measured (double): r(dmg) 2.65e-7, r(rotate) 5.8e-7, mass(dmg) 0.99972. Bounds ~2×. DMG
  // errs by interpolating the spectra (and smears 0.03% of the mass into the margin), rotate
  // by resampling f₂ bilinearly; on this 5-cell-wide Gaussian the transform is the more
  // accurate of the two. (On wider fields rotate's resampling is nearly exact: bench_convolution
  // compares both on the 20-cell Gaussians of the 256²×60 case.)
  EXPECT_LT(rDmg, 6e-7);
  EXPECT_LT(rRotate, 1.2e-6);
  EXPECT_LT(rDmg, rRotate);
  EXPECT_NEAR(massDmg, 1.0, 6e-4);
}
