// The matrix-product part of a DMG convolution's floor (eq. 14): exactly t.products() N×N
// products of the kind the library runs (src/transform/fourier.cpp, productBlock) — one REAL
// float N×N product when N is even (the Hermitian block [[A, B], [B̄, Ā]] as a real matrix),
// one complex<float> N×N product when N is odd — split over the library's threads as it
// splits its blocks, with nothing else (no gathering, real/complex conversion or scatter).
#pragma once

#include <Eigen/Dense>

#include <atomic>
#include <complex>

#include "bench_support.hpp"
#include "core/detail/parallel.hpp"
#include "dmg/transform/fourier.hpp"

namespace dmg::bench {

/// "real" or "complex": the kind of N×N product the library does for N orientations.
inline const char* productKind(int n) { return n % 2 == 0 ? "real" : "complex"; }

/// Seconds for t.products() products of N×N matrices of type Matrix, over parallelFor.
template <class Matrix>
double timeProductsOf(const DmgFourier<float>& t) {
  const int n = t.grid().orientations;
  const Matrix a = Matrix::Random(n, n), b = Matrix::Random(n, n);
  std::atomic<double> sink{0};  // keeps the products observable
  return seconds([&] {
    detail::parallelFor(static_cast<long>(t.products()), [&](long begin, long end) {
      const Matrix m1 = a, m2 = b;
      Matrix prod(n, n);
      double acc = 0;
      for (long k = begin; k < end; ++k) {
        prod.noalias() = m2 * m1;
        acc += std::abs(prod(0, 0));
      }
      sink = sink + acc;
    });
  });
}

/// Seconds for one set of the products `t` performs per convolution (one multiply).
inline double timeMatrixProducts(const DmgFourier<float>& t) {
  using RealMatrix = Eigen::MatrixXf;
  using ComplexMatrix = Eigen::Matrix<std::complex<float>, Eigen::Dynamic, Eigen::Dynamic>;
  return t.grid().orientations % 2 == 0 ? timeProductsOf<RealMatrix>(t)
                                        : timeProductsOf<ComplexMatrix>(t);
}

}  // namespace dmg::bench
