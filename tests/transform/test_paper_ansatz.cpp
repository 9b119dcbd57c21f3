// Reproduces the paper's §4.2 accuracy experiment: the ansatz of eq. (18) convolved with
// itself on C₁₀ by the DMG transform, against the near-continuous result, evaluated at the ten
// orientations of C₁₀ on the 96 × 96 grid of 0.06 m cells. The paper reports a quadratic
// deviation of 3.7%.
//
// The near-continuous reference is convolveRotate on a grid 4× finer in space (384 × 384
// cells of 0.015 m, whose centres include every coarse centre) and with N = 200 rotations
// (the paper's choice): the middle rotation is integrated over 200 samples and the output
// is kept at the coarse grid's points and C₁₀'s orientations. Its own error, bilinear
// resampling at 0.015 m, is 16× smaller than at the coarse cell, so the comparison is with
// the continuum and not with the same resampling on the same grid.
//
// The values of each run are printed as test properties (r_dmg_vs_continuum, ...).
#include <gtest/gtest.h>

#include "dmg/transform/ansatz.hpp"
#include "dmg/transform/direct.hpp"
#include "dmg/transform/fourier.hpp"

using dmg::GridSpec;

namespace {

/// The samples of `fine` at the cell centres of `coarse`: both grids are centred on the origin
/// and the coarse cell is `factor` fine cells, so each coarse centre is a fine centre (checked).
dmg::Field<float> atCoarseCentres(const dmg::Field<float>& fine, const GridSpec& coarse,
                                  int factor) {
  const GridSpec& f = fine.spec();
  const int offX = f.nx / 2 - factor * (coarse.nx / 2), offY = f.ny / 2 - factor * (coarse.ny / 2);
  for (int i : {0, coarse.nx - 1}) EXPECT_NEAR(f.x(offX + factor * i), coarse.x(i), 1e-12);
  for (int i : {0, coarse.ny - 1}) EXPECT_NEAR(f.y(offY + factor * i), coarse.y(i), 1e-12);
  dmg::Field<float> out(coarse);
  for (int j = 0; j < coarse.orientations; ++j)
    for (int iy = 0; iy < coarse.ny; ++iy)
      for (int ix = 0; ix < coarse.nx; ++ix)
        out(ix, iy, j) = fine(offX + factor * ix, offY + factor * iy, j);
  return out;
}

}  // namespace

GTEST_TEST(PaperAnsatz, SelfConvolutionOnC10MatchesTheContinuum) {
  // The ridge of f reaches r ≈ 1.35 m, that of f*f about 2.7 m: the grid spans ±2.88 m.
  const GridSpec g10 = GridSpec::centered(96, 96, 10, 0.06);
  const GridSpec g200 = GridSpec::centered(4 * 96, 4 * 96, 200, 0.06 / 4);
  const auto f10 = dmg::sampleAnsatz<float>(g10);
  const auto f200 = dmg::sampleAnsatz<float>(g200);
  const auto fineContinuum = dmg::convolveRotate(f200, f200, 2.0, 20);
  const auto continuum = atCoarseCentres(fineContinuum, g10, 4);
  const auto exactC10 = dmg::convolveRotate(f10, f10, 2.0);
  const auto viaDmg = dmg::DmgFourier<float>(g10).convolve(f10, f10);

  const double rDmg = dmg::quadraticDeviation(continuum, viaDmg);
  const double rGroup = dmg::quadraticDeviation(continuum, exactC10);
  RecordProperty("r_dmg_vs_continuum", std::to_string(rDmg));
  RecordProperty("r_exactC10_vs_continuum", std::to_string(rGroup));
  RecordProperty("mass_ratio_dmg", std::to_string(viaDmg.mass() / (f10.mass() * f10.mass())));
  // Measured against the 4x finer continuum (float, padding 2): DMG r = 6.6e-5 (the paper's
  // linear kernel gave 1.38e-3; the paper reports 3.7%); the exact C10 sum r = 1.6e-5 (the
  // integral over the middle rotation of this smooth function has converged at 10 samples,
  // so the DMG interpolation is most of the error); the DMG result holds 99.66% of mass(f)^2
  // (f*f reaches the grid's edge and the interpolation smears the rest into the margin).
  // Bounds: about 2x each, so a regression in the interpolation, the polar geometry or the
  // matrix product shows up here.
  EXPECT_LT(rDmg, 1.5e-4);
  EXPECT_LT(rGroup, 4e-5);
  const double massRatio = viaDmg.mass() / (f10.mass() * f10.mass());
  EXPECT_GT(massRatio, 1.0 - 2 * 0.0034);
  // The frame's mass is exact (the ρ = 0 value); the grid can only gain where the cubic
  // kernel's negative lobes put negative mass into the margin: not measurably here.
  EXPECT_LT(massRatio, 1.0 + 1e-3);
  // The continuum's mass is the square of f's (the grid holds f*f): a check on the reference.
  EXPECT_NEAR(fineContinuum.mass() / (f200.mass() * f200.mass()), 1.0, 1e-3);
}
