// The reference convolutions on G_N (include/dmg/transform/direct.hpp).
//
// Both methods compute, with the measure of docs/conventions.md §2,
//   (f₁*f₂)(r, A_j) = (2π/N) Σ_i Σ_a h² f₁(a, A_i) f₂(A_i⁻¹(r − a), A_{j−i}),
// r and a cell centres, f₂ looked up between its samples by Field::sampleSlice (bilinear,
// zero outside its box).
//
// Index bookkeeping. With r = o + h·R and a = o + h·A (o the grid's origin, R and A integer
// cell indices) the argument of f₂ is r − a = h·(R − A): the origin cancels, so the offset
// m = R − A is an integer vector with |m_x| < nx, |m_y| < ny, whatever the origin is (centred,
// off-centre, not even cell-aligned). Both methods evaluate f₂ at exactly the same points,
// A_i⁻¹(h·m) computed by the same arithmetic (rotatedInverse below, with exact cos/sin for
// quarter turns), so they differ only by summation order and FFT rounding.
//
// convolveRotate. For each pair (i, k) the slice g_{i,k}[m] = f₂(A_i⁻¹(h·m), A_k) is sampled
// on the integer offsets m of a px × py FFT frame treated circularly: frame index q holds the
// offset m = q for q < ⌈P/2⌉ and m = q − P otherwise (negative offsets wrap to the end of the
// frame). f₁'s slice i sits at frame indices A = 0..n−1 unshifted. The circular convolution
// Σ_A f₁[A]·g[(R − A) mod P] then equals the linear one at every output R = 0..n−1 as soon
// as the frame holds all offsets |m| ≤ n−1, i.e. P ≥ 2n − 1 — true for padding ≥ 2. With a
// smaller frame the offsets beyond the centred window [−⌊P/2⌋, ⌈P/2⌉ − 1] wrap around onto
// small ones: the usual FFT wrap-around error, which is why padding < 2 is an approximation.
#include "dmg/transform/direct.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "core/detail/field_check.hpp"
#include "core/detail/parallel.hpp"
#include "transform/detail/fft.hpp"

namespace dmg {
namespace {

void requireSameGrid(const char* who, const GridSpec& a, const GridSpec& b) {
  if (a != b)
    throw std::invalid_argument(std::string(who) + ": f1 and f2 must share one grid, got f1 on " +
                                a.describe() + " and f2 on " + b.describe());
}

/// cos θ_i and sin θ_i of θ_i = 2πi/N, exact for multiples of a quarter turn so that
/// rotations by 0, π/2, π, 3π/2 map cell offsets onto cell offsets without rounding.
struct Rotation {
  double c = 1, s = 0;
};

Rotation rotationOf(int i, int n) {
  if ((4 * static_cast<long>(i)) % n == 0) {
    switch ((4 * static_cast<long>(i)) / n % 4) {
      case 0: return {1, 0};
      case 1: return {0, 1};
      case 2: return {-1, 0};
      default: return {0, -1};
    }
  }
  const double t = kTwoPi * i / n;
  return {std::cos(t), std::sin(t)};
}

/// f₂ slice k at A_i⁻¹(h·m) = R(−θ_i)·(h·mx, h·my), shared by both methods.
template <class T>
inline double rotatedInverse(const Field<T>& f2, int k, const Rotation& rot, double h, int mx,
                             int my) {
  const double x = h * mx, y = h * my;
  return f2.sampleSlice(k, rot.c * x + rot.s * y, -rot.s * x + rot.c * y);
}

template <class T>
bool sliceIsZero(const Field<T>& f, int j) {
  const T* s = f.slice(j);
  for (std::size_t c = 0; c < f.spec().sliceSize(); ++c)
    if (s[c] != T(0)) return false;
  return true;
}

}  // namespace

template <class T>
Field<T> convolveDirect(const Field<T>& f1, const Field<T>& f2, unsigned threads) {
  requireSameGrid("convolveDirect", f1.spec(), f2.spec());
  const GridSpec& g = f1.spec();
  const int nx = g.nx, ny = g.ny, n = g.orientations;
  const double h = g.cell;

  // The non-zero samples of f₁, slice by slice (sparse inputs are common: deltas, arms).
  struct Sample {
    int ax, ay;
    double v;
  };
  std::vector<std::vector<Sample>> nonzero(n);
  for (int i = 0; i < n; ++i)
    for (int ay = 0; ay < ny; ++ay)
      for (int ax = 0; ax < nx; ++ax)
        if (const T v = f1(ax, ay, i); v != T(0)) nonzero[i].push_back({ax, ay, double(v)});
  std::vector<Rotation> rot(n);
  for (int i = 0; i < n; ++i) rot[i] = rotationOf(i, n);

  Field<T> out(g);
  const double weight = kTwoPi / n * h * h;
  // One task per output row (j, Ry); each row is accumulated in double in its own buffer.
  detail::parallelFor(
      static_cast<long>(n) * ny,
      [&](long begin, long end) {
        std::vector<double> acc(nx);
        for (long row = begin; row < end; ++row) {
          const int j = static_cast<int>(row / ny), ry = static_cast<int>(row % ny);
          std::fill(acc.begin(), acc.end(), 0.0);
          for (int i = 0; i < n; ++i) {
            const int k = wrapIndex(static_cast<long>(j) - i, n);
            for (const Sample& a : nonzero[i])
              for (int rx = 0; rx < nx; ++rx)
                acc[rx] += a.v * rotatedInverse(f2, k, rot[i], h, rx - a.ax, ry - a.ay);
          }
          for (int rx = 0; rx < nx; ++rx) out(rx, ry, j) = static_cast<T>(weight * acc[rx]);
        }
      },
      threads);
  detail::requireFinite(out, "convolveDirect", detail::kConvolutionRange);
  return out;
}

template <class T>
Field<T> convolveRotate(const Field<T>& f1, const Field<T>& f2, double padding, int outputStride,
                        unsigned threads) {
  requireSameGrid("convolveRotate", f1.spec(), f2.spec());
  const GridSpec& g = f1.spec();
  const int nx = g.nx, ny = g.ny, n = g.orientations;
  if (!(padding >= 1) || !std::isfinite(padding))
    throw std::invalid_argument("convolveRotate: padding must be a finite number >= 1, got " +
                                std::to_string(padding));
  if (padding * nx > 1e8 || padding * ny > 1e8)
    throw std::invalid_argument("convolveRotate: padding " + std::to_string(padding) +
                                " makes an FFT frame of more than 1e8 cells per axis");
  if (outputStride < 1 || n % outputStride != 0)
    throw std::invalid_argument("convolveRotate: outputStride must be >= 1 and divide N = " +
                                std::to_string(n) + ", got " + std::to_string(outputStride));

  using C = std::complex<T>;
  const int px = detail::goodFftSize(static_cast<int>(std::ceil(padding * nx)));
  const int py = detail::goodFftSize(static_cast<int>(std::ceil(padding * ny)));
  const detail::RealFft2D<T> fft(py, px);  // rows = y, cols = x, like a slice
  const std::size_t spectrumSize = fft.complexSize();
  const double h = g.cell;

  // The frame index q of offset m stores m = q for q < ⌈P/2⌉, m = q − P otherwise; only
  // |m| ≤ n − 1 can ever be needed (r − a never reaches further), the rest stays zero.
  auto offsetsOf = [](int p, int cells) {
    std::vector<int> m(p);
    for (int q = 0; q < p; ++q) m[q] = q < (p + 1) / 2 ? q : q - p;
    std::vector<int> used;  // frame indices whose offset is reachable
    for (int q = 0; q < p; ++q)
      if (m[q] > -cells && m[q] < cells) used.push_back(q);
    return std::make_pair(m, used);
  };
  // (No structured bindings: C++17 lambdas cannot capture them.)
  const std::pair<std::vector<int>, std::vector<int>> framesX = offsetsOf(px, nx);
  const std::pair<std::vector<int>, std::vector<int>> framesY = offsetsOf(py, ny);
  const std::vector<int>& mx = framesX.first;
  const std::vector<int>& usedX = framesX.second;
  const std::vector<int>& my = framesY.first;
  const std::vector<int>& usedY = framesY.second;

  std::vector<Rotation> rot(n);
  for (int i = 0; i < n; ++i) rot[i] = rotationOf(i, n);
  std::vector<char> f2Zero(n);
  for (int k = 0; k < n; ++k) f2Zero[k] = sliceIsZero(f2, k);

  // Spectra of f₁'s slices (zero slices are skipped and keep an empty buffer).
  std::vector<detail::FftBuffer<C>> spectrum1(n);
  detail::parallelFor(
      n,
      [&](long begin, long end) {
        detail::FftBuffer<T> frame(fft.realSize());
        for (long i = begin; i < end; ++i) {
          if (sliceIsZero(f1, static_cast<int>(i))) continue;
          frame.zero();
          const T* s = f1.slice(static_cast<int>(i));
          for (int ay = 0; ay < ny; ++ay)
            for (int ax = 0; ax < nx; ++ax)
              frame[static_cast<std::size_t>(ay) * px + ax] =
                  s[static_cast<std::size_t>(ay) * nx + ax];
          detail::FftBuffer<C> out(spectrumSize);
          fft.forward(frame.data(), out.data());
          spectrum1[i] = std::move(out);
        }
      },
      threads);

  GridSpec outSpec = g;
  outSpec.orientations = n / outputStride;
  Field<T> result(outSpec);
  // (2π/N)·h² from the measure, 1/(px·py) because FFTW's inverse does not scale.
  const double scale = kTwoPi / n * h * h / (static_cast<double>(px) * py);

  detail::parallelFor(
      outSpec.orientations,
      [&](long begin, long end) {
        detail::FftBuffer<T> frame(fft.realSize());
        detail::FftBuffer<C> spectrum2(spectrumSize);
        std::vector<std::complex<double>> acc(spectrumSize);
        for (long jj = begin; jj < end; ++jj) {
          const int j = static_cast<int>(jj) * outputStride;
          std::fill(acc.begin(), acc.end(), std::complex<double>(0));
          bool any = false;
          for (int i = 0; i < n; ++i) {
            const int k = wrapIndex(static_cast<long>(j) - i, n);
            if (spectrum1[i].size() == 0 || f2Zero[k]) continue;
            // g_{i,k}[m] = f₂(A_i⁻¹(h·m), A_k) on the circular frame.
            frame.zero();
            bool nonzero = false;
            for (int qy : usedY)
              for (int qx : usedX) {
                const double v = rotatedInverse(f2, k, rot[i], h, mx[qx], my[qy]);
                if (v != 0) {
                  frame[static_cast<std::size_t>(qy) * px + qx] = static_cast<T>(v);
                  nonzero = true;
                }
              }
            if (!nonzero) continue;
            fft.forward(frame.data(), spectrum2.data());
            const C* s1 = spectrum1[i].data();
            const C* s2 = spectrum2.data();
            for (std::size_t c = 0; c < spectrumSize; ++c)
              acc[c] += std::complex<double>(s1[c]) * std::complex<double>(s2[c]);
            any = true;
          }
          T* out = result.slice(static_cast<int>(jj));
          if (!any) continue;  // the result slice stays zero
          for (std::size_t c = 0; c < spectrumSize; ++c) spectrum2[c] = C(acc[c]);
          fft.inverse(spectrum2.data(), frame.data());  // destroys spectrum2: refilled next time
          for (int ry = 0; ry < ny; ++ry)
            for (int rx = 0; rx < nx; ++rx)
              out[static_cast<std::size_t>(ry) * nx + rx] =
                  static_cast<T>(scale * frame[static_cast<std::size_t>(ry) * px + rx]);
        }
      },
      threads);
  detail::requireFinite(result, "convolveRotate", detail::kConvolutionRange);
  return result;
}

template Field<float> convolveDirect(const Field<float>&, const Field<float>&, unsigned);
template Field<double> convolveDirect(const Field<double>&, const Field<double>&, unsigned);
template Field<float> convolveRotate(const Field<float>&, const Field<float>&, double, int,
                                     unsigned);
template Field<double> convolveRotate(const Field<double>&, const Field<double>&, double, int,
                                      unsigned);

}  // namespace dmg
