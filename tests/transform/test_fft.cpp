// The FFTW wrappers of src/transform/detail/fft.hpp: the banded forward transform (the C-space
// build's kernel spectra) against the plain full 2-D transform of the same frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <random>

#include "transform/detail/fft.hpp"

namespace {

using dmg::detail::BandRealFft2D;
using dmg::detail::FftBuffer;
using dmg::detail::RealFft2D;

/// max |banded − full| / max |full| over the half spectrum of a random band of rows
/// −below..above (wrapping) in a rows × cols frame.
template <class T>
double bandError(int rows, int cols, int below, int above, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1, 1);
  const BandRealFft2D<T> band(rows, cols, below, above);
  const RealFft2D<T> full(rows, cols);
  FftBuffer<T> frame(full.realSize()), rasterBand(band.bandSize());
  for (int r = 0; r < band.bandRows(); ++r)
    for (int c = 0; c < cols; ++c) {
      // Sparse like a kernel raster: most of the band's pixels outside the shape are 0.
      const T v = value(rng) < 0 ? T(0) : static_cast<T>(value(rng));
      const int y = ((r - below) % rows + rows) % rows;
      frame[static_cast<std::size_t>(y) * cols + c] = v;
      rasterBand[static_cast<std::size_t>(r) * cols + c] = v;
    }
  FftBuffer<std::complex<T>> expected(full.complexSize()), got(band.complexSize()),
      work(band.workSize());
  std::fill(got.data(), got.data() + got.size(),
            std::complex<T>(T(1e30)));  // every value must be written
  full.forward(frame.data(), expected.data());
  band.forward(rasterBand.data(), got.data(), work.data());
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(got[i] - expected[i])));
    scale = std::max(scale, static_cast<double>(std::abs(expected[i])));
  }
  return worst / scale;
}

TEST(BandFft, MatchesTheFullTransformInDouble) {
  // A C-space frame's shape (rows = 18·120 split with q = 120 for a 113-row band), odd and
  // even columns, bands not centred, a band as tall as the frame (q = rows, in place), a band
  // of one row, and rows whose smallest divisor above the band is the frame itself (q = rows).
  struct Case {
    int rows, cols, below, above;
  };
  const Case cases[] = {{2160, 2160, 56, 56}, {240, 243, 20, 20}, {250, 125, 3, 9},
                        {96, 97, 0, 0},       {64, 80, 31, 32},   {49, 50, 24, 24},
                        {98, 66, 0, 40},      {101, 30, 5, 5}};
  unsigned seed = 1;
  for (const Case& c : cases)
    EXPECT_LT(bandError<double>(c.rows, c.cols, c.below, c.above, seed++), 1e-12)
        << c.rows << "x" << c.cols << " band −" << c.below << "..+" << c.above;
}

TEST(BandFft, MatchesTheFullTransformInFloat) {
  EXPECT_LT(bandError<float>(240, 243, 20, 20, 7), 1e-5);
  EXPECT_LT(bandError<float>(64, 80, 31, 32, 8), 1e-5);
}

TEST(BandFft, RefusesABandTallerThanTheFrame) {
  EXPECT_THROW(BandRealFft2D<double>(10, 10, 5, 5), std::invalid_argument);
  EXPECT_THROW(BandRealFft2D<double>(10, 10, -1, 2), std::invalid_argument);
}

}  // namespace
