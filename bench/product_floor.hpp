// The matrix-product part of a DMG convolution's floor (eq. 14): radii × N_φ products of N×N
// complex matrices, on the library's threads, with nothing else (no gathering or scatter).
#pragma once

#include <Eigen/Dense>

#include <atomic>
#include <complex>

#include "bench_support.hpp"
#include "dmg/transform/fourier.hpp"
#include "core/detail/parallel.hpp"

namespace dmg::bench {

/// Seconds for one set of the products `t` performs per convolution of N-orientation fields.
inline double timeMatrixProducts(const DmgFourier<float>& t, int n) {
  using Matrix = Eigen::Matrix<std::complex<float>, Eigen::Dynamic, Eigen::Dynamic>;
  const Matrix a = Matrix::Random(n, n), b = Matrix::Random(n, n);
  std::atomic<double> sink{0};  // keeps the products observable
  return seconds([&] {
    detail::parallelFor(t.radii(), [&](long begin, long end) {
      const Matrix m1 = a, m2 = b;
      Matrix prod(n, n);
      float acc = 0;
      for (long k = begin; k < end; ++k)
        for (int phi = 0; phi < t.nphi(); ++phi) {
          prod.noalias() = m2 * m1;
          acc += prod(0, 0).real();
        }
      sink = sink + acc;
    });
  });
}

}  // namespace dmg::bench
