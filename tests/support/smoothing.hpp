// Gaussian smoothing of each orientation slice, and comparisons of workspace densities that
// tests and benchmarks share.
//
// Why smooth: the density of a finite set of frames is a sum of spikes, and binning alone
// moves a spike to a neighbouring cell, so two correct densities of the same arm (brute
// force vs convolution, or vs Monte Carlo) differ cell by cell by r ≈ 20–50%. Smoothing both
// the same way with σ = 2 cells compares them at the scale the grid can resolve.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "dmg/core/grid.hpp"

namespace dmg::test {

/// Each slice convolved with a normalised 2-D Gaussian of `sigmaCells` cells (separable,
/// truncated at 4σ); values beyond the grid count as 0. Accumulates in double.
template <class T>
Field<T> smoothSlices(const Field<T>& f, double sigmaCells) {
  const GridSpec& g = f.spec();
  const int radius = static_cast<int>(std::ceil(4 * sigmaCells));
  std::vector<double> kernel(2 * radius + 1);
  double sum = 0;
  for (int k = -radius; k <= radius; ++k)
    sum += kernel[k + radius] = std::exp(-0.5 * k * k / (sigmaCells * sigmaCells));
  for (double& k : kernel) k /= sum;
  Field<T> out(g);
  std::vector<double> rows(g.sliceSize());
  for (int j = 0; j < g.orientations; ++j) {
    const T* in = f.slice(j);
    for (int iy = 0; iy < g.ny; ++iy)  // along x
      for (int ix = 0; ix < g.nx; ++ix) {
        double acc = 0;
        for (int k = -radius; k <= radius; ++k) {
          const int x = ix + k;
          if (x >= 0 && x < g.nx)
            acc += kernel[k + radius] * in[static_cast<std::size_t>(iy) * g.nx + x];
        }
        rows[static_cast<std::size_t>(iy) * g.nx + ix] = acc;
      }
    T* o = out.slice(j);
    for (int iy = 0; iy < g.ny; ++iy)  // along y
      for (int ix = 0; ix < g.nx; ++ix) {
        double acc = 0;
        for (int k = -radius; k <= radius; ++k) {
          const int y = iy + k;
          if (y >= 0 && y < g.ny)
            acc += kernel[k + radius] * rows[static_cast<std::size_t>(y) * g.nx + ix];
        }
        o[static_cast<std::size_t>(iy) * g.nx + ix] = static_cast<T>(acc);
      }
  }
  return out;
}

/// How well `approx` covers the samples where `reference` is > 0.
struct Coverage {
  std::size_t occupied = 0;  ///< samples with reference > 0
  std::size_t covered = 0;   ///< of those, samples with approx > 0
  std::size_t extra = 0;     ///< samples with approx > 0 but reference == 0
  double fraction() const { return occupied ? static_cast<double>(covered) / occupied : 1.0; }
};

template <class T, class U>
Coverage coverage(const Field<T>& reference, const Field<U>& approx) {
  Coverage c;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const bool ref = reference.data()[i] > 0, app = approx.data()[i] > 0;
    c.occupied += ref;
    c.covered += ref && app;
    c.extra += app && !ref;
  }
  return c;
}

}  // namespace dmg::test
