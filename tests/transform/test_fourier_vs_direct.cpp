// The DMG convolution (eq. 14) against the direct sum of eq. (13) — the independent
// reference — on smooth random functions and on indicator functions of small sets.
// Goal: quadratic deviation r at most 1e-4 on smooth fields; the bounds below are tighter,
// from the measured values. The direct sum rotates f₂ by bilinear interpolation in space, the
// DMG transform interpolates in frequency: on indicator functions the reference's own error
// is most of the deviation, so padding no longer lowers it there.
#include <gtest/gtest.h>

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
