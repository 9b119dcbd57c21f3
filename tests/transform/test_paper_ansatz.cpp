// Reproduces the paper's §4.2 accuracy experiment: the ansatz of eq. (18) convolved with
// itself on C₁₀ by the DMG transform, against the near-continuous result (N = 200, the
// paper's choice), evaluated at the ten orientations of C₁₀. The paper reports a quadratic
// deviation of 3.7%.
//
// The near-continuous reference is convolveRotate (exact up to bilinear resampling) with the
// middle rotation integrated over 200 samples and only the C₁₀ output orientations kept.
//
// Measured here (96×96 cells of 0.06 m, padding 2, float):
//   DMG on C₁₀ vs continuum        r = 1.2e-3  (paper: 3.7e-2)
//   exact C₁₀ sum vs continuum     r = 1.2e-5  (the α integral of this smooth function is
//                                                converged at 10 samples; 3e-8 in double)
//   DMG on C₁₀ vs exact C₁₀ sum    r = 1.3e-3  (so the DMG interpolation is the whole error;
//                                                7e-5 at padding 4)
//   mass of the DMG result          98.2% of mass(f)²: f*f reaches the grid's edge, and the
//                                                interpolation smears 1.8% into the margin
#include <gtest/gtest.h>

#include "dmg/transform/ansatz.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"

using dmg::GridSpec;

GTEST_TEST(PaperAnsatz, SelfConvolutionOnC10MatchesTheContinuum) {
  // The ridge of f reaches r ≈ 1.35 m, that of f*f about 2.7 m: the grid spans ±2.88 m.
  const GridSpec g10 = GridSpec::centered(96, 96, 10, 0.06);
  const GridSpec g200 = GridSpec::centered(96, 96, 200, 0.06);
  const auto f10 = dmg::sampleAnsatz<float>(g10);
  const auto f200 = dmg::sampleAnsatz<float>(g200);
  const auto continuum = dmg::convolveRotate(f200, f200, 2.0, 20);
  const auto exactC10 = dmg::convolveRotate(f10, f10, 2.0);
  const auto viaDmg = dmg::DmgFourier<float>(g10).convolve(f10, f10);

  const double rDmg = dmg::quadraticDeviation(continuum, viaDmg);
  const double rGroup = dmg::quadraticDeviation(continuum, exactC10);
  RecordProperty("r_dmg_vs_continuum", std::to_string(rDmg));
  RecordProperty("r_exactC10_vs_continuum", std::to_string(rGroup));
  RecordProperty("mass_ratio_dmg", std::to_string(viaDmg.mass() / (f10.mass() * f10.mass())));
  // Bound: 2× the measured 1.2e-3, far below the paper's 3.7%: a regression in the
  // interpolation, the polar geometry or the matrix product shows up here.
  EXPECT_LT(rDmg, 2.5e-3);
  EXPECT_LT(rGroup, 1e-4);
  // The continuum's mass is the square of f's (the grid holds f*f): a check on the reference.
  EXPECT_NEAR(continuum.mass() / (f200.mass() * f200.mass()), 1.0, 1e-3);
}
