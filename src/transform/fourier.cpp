#include "dmg/transform/fourier.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "transform/detail/fft.hpp"
#include "core/detail/field_check.hpp"
#include "transform/detail/polar_grid.hpp"
#include "core/detail/parallel.hpp"

namespace dmg {
namespace {

using detail::Tap;

/// Where the world origin sits in the padded FFT frame along one axis. Cell i of the grid
/// goes to frame index (i − shift) mod M, so the world origin lands at frame index δ ∈
/// [−½, ½] and F needs only the small phase e^{i p·hδ} (no fast phase ramp to interpolate).
struct AxisPlacement {
  int frame = 0;     // M
  int shift = 0;     // round(−origin/h)
  double delta = 0;  // −origin/h − shift
  int frameIndex(int cellIndex) const {
    const int n = (cellIndex - shift) % frame;
    return n < 0 ? n + frame : n;
  }
};

AxisPlacement placeAxis(int cells, double origin, double cell, double padding) {
  AxisPlacement a;
  a.frame = detail::goodFftSize(static_cast<int>(std::ceil(padding * cells - 1e-9)));
  const double c = -origin / cell;
  a.shift = static_cast<int>(std::lround(c));
  a.delta = c - a.shift;
  return a;
}

}  // namespace

template <class T>
struct DmgFourier<T>::Impl {
  using Complex = std::complex<T>;
  using Matrix = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic>;

  GridSpec grid;
  FourierOptions options;
  AxisPlacement ax, ay;
  detail::PolarGrid polar;
  int halfX = 0;  // Mx/2 + 1 columns of the half spectrum
  int nphi = 0, radii = 0, angles = 0;
  double dRho = 0;
  detail::RealFft2D<T> fft;
  // forwardTaps[(k·angles + t)·4 + c]: half-spectrum corners of polar point (k, t).
  std::vector<Tap<T>> forwardTaps;
  std::vector<Complex> forwardPhase;  // h²·e^{i p·hδ} per polar point
  // inverseTaps[b·4 + c]: polar corners of half-spectrum bin b = row·halfX + col.
  std::vector<Tap<T>> inverseTaps;
  std::vector<Complex> inversePhase;  // e^{−i p·hδ}/(Mx·My·h²) per half-spectrum bin

  Impl(const GridSpec& g, const FourierOptions& o)
      : grid(g),
        options(o),
        ax(placeAxis(g.nx, g.originX, g.cell, o.padding)),
        ay(placeAxis(g.ny, g.originY, g.cell, o.padding)),
        polar(detail::PolarGrid::make(ax.frame, ay.frame, g.cell, g.orientations, o.nphi,
                                      o.radialOversampling, o.nradii)),
        fft(ay.frame, ax.frame) {
    halfX = polar.halfX;
    nphi = polar.nphi;
    radii = polar.radii;
    angles = polar.angles;
    dRho = polar.dRho;
    forwardTaps = detail::polarFromSpectrumTaps<T>(polar);
    inverseTaps = detail::spectrumFromPolarTaps<T>(polar);
    buildPhases();
  }

  // The world origin's sub-cell offset δ becomes an exact phase factor on each side.
  void buildPhases() {
    const double h = grid.cell;
    forwardPhase.resize(polar.points());
    for (int k = 0; k < radii; ++k)
      for (int t = 0; t < angles; ++t) {
        double qx, qy;
        polar.polarPoint(k, t, qx, qy);
        const double phase = qx * h * ax.delta + qy * h * ay.delta;
        forwardPhase[static_cast<std::size_t>(k) * angles + t] =
            Complex(T(h * h * std::cos(phase)), T(h * h * std::sin(phase)));
      }
    inversePhase.resize(polar.bins());
    const double scale = 1.0 / (static_cast<double>(ax.frame) * ay.frame * h * h);
    for (int row = 0; row < ay.frame; ++row) {
      const double qy = polar.py(polar.rowFrequency(row));
      for (int col = 0; col < halfX; ++col) {
        const double phase = -(polar.px(col) * h * ax.delta + qy * h * ay.delta);
        inversePhase[static_cast<std::size_t>(row) * halfX + col] =
            Complex(T(scale * std::cos(phase)), T(scale * std::sin(phase)));
      }
    }
  }

  void checkGrid(const GridSpec& g, const char* what) const {
    if (g != grid)
      throw std::invalid_argument(std::string("DmgFourier: ") + what + " lives on grid " +
                                  g.describe() + ", the transform was planned for " +
                                  grid.describe());
  }

  void checkSpectrum(const PolarSpectrum<T>& s, const char* what) const {
    if (s.slices != grid.orientations || s.radii != radii || s.angles != angles ||
        s.values.size() != static_cast<std::size_t>(s.slices) * radii * angles)
      throw std::invalid_argument(std::string("DmgFourier: ") + what +
                                  " has a polar grid of another shape than this transform's");
  }

  PolarSpectrum<T> emptySpectrum() const {
    PolarSpectrum<T> s;
    s.slices = grid.orientations;
    s.radii = radii;
    s.angles = angles;
    s.values.assign(static_cast<std::size_t>(s.slices) * radii * angles, Complex(0));
    return s;
  }

  PolarSpectrum<T> forward(const Field<T>& f) const {
    checkGrid(f.spec(), "the input");
    PolarSpectrum<T> out = emptySpectrum();
    const std::size_t points = static_cast<std::size_t>(radii) * angles;
    detail::parallelFor(
        grid.orientations,
        [&](long begin, long end) {
          detail::FftBuffer<T> frame(fft.realSize());
          detail::FftBuffer<Complex> half(fft.complexSize());
          for (long i = begin; i < end; ++i) {
            frame.zero();
            const T* s = f.slice(static_cast<int>(i));
            for (int iy = 0; iy < grid.ny; ++iy) {
              T* dst = frame.data() + static_cast<std::size_t>(ay.frameIndex(iy)) * ax.frame;
              for (int ix = 0; ix < grid.nx; ++ix) dst[ax.frameIndex(ix)] = s[iy * grid.nx + ix];
            }
            fft.forward(frame.data(), half.data());
            Complex* polar = out.ring(static_cast<int>(i), 0);
            for (std::size_t p = 0; p < points; ++p) {
              Complex v(0);
              for (int c = 0; c < 4; ++c) {
                const Tap<T>& tap = forwardTaps[p * 4 + c];
                if (tap.weight == T(0)) continue;
                const Complex value = half[tap.index];
                v += tap.weight * (tap.conjugate ? std::conj(value) : value);
              }
              polar[p] = v * forwardPhase[p];
            }
          }
        },
        options.threads);
    return out;
  }

  Field<T> inverse(const PolarSpectrum<T>& s) const {
    checkSpectrum(s, "the spectrum");
    Field<T> out(grid);
    const std::size_t bins = static_cast<std::size_t>(ay.frame) * halfX;
    detail::parallelFor(
        grid.orientations,
        [&](long begin, long end) {
          detail::FftBuffer<T> frame(fft.realSize());
          detail::FftBuffer<Complex> half(fft.complexSize());
          for (long j = begin; j < end; ++j) {
            const Complex* polar = s.ring(static_cast<int>(j), 0);
            for (std::size_t b = 0; b < bins; ++b) {
              Complex v(0);
              for (int c = 0; c < 4; ++c) {
                const Tap<T>& tap = inverseTaps[b * 4 + c];
                v += tap.weight * polar[tap.index];
              }
              half[b] = v * inversePhase[b];
            }
            fft.inverse(half.data(), frame.data());
            T* dst = out.slice(static_cast<int>(j));
            for (int iy = 0; iy < grid.ny; ++iy) {
              const T* src = frame.data() + static_cast<std::size_t>(ay.frameIndex(iy)) * ax.frame;
              for (int ix = 0; ix < grid.nx; ++ix) dst[iy * grid.nx + ix] = src[ax.frameIndex(ix)];
            }
          }
        },
        options.threads);
    return out;
  }

  // Eq. (14): for each radius k and offset φ, Ĝ = (2π/N)·f̂₂·f̂₁ with f̂_mn = F_{n−m}(k, nN_φ+φ).
  PolarSpectrum<T> multiply(const PolarSpectrum<T>& s1, const PolarSpectrum<T>& s2) const {
    checkSpectrum(s1, "the first spectrum");
    checkSpectrum(s2, "the second spectrum");
    PolarSpectrum<T> out = emptySpectrum();
    const int n = grid.orientations;
    const T norm = T(kTwoPi / n);
    const std::size_t sliceStride = static_cast<std::size_t>(radii) * angles;
    detail::parallelFor(
        radii,
        [&](long begin, long end) {
          Matrix m1(n, n), m2(n, n), g(n, n);
          for (long k = begin; k < end; ++k) {
            const std::size_t ringOffset = static_cast<std::size_t>(k) * angles;
            for (int phi = 0; phi < nphi; ++phi) {
              for (int col = 0; col < n; ++col) {
                const std::size_t at = ringOffset + static_cast<std::size_t>(col) * nphi + phi;
                for (int row = 0; row < n; ++row) {
                  const int slice = ((col - row) % n + n) % n;
                  m1(row, col) = s1.values[slice * sliceStride + at];
                  m2(row, col) = s2.values[slice * sliceStride + at];
                }
              }
              g.noalias() = m2 * m1;
              for (int col = 0; col < n; ++col) {
                const std::size_t at = ringOffset + static_cast<std::size_t>(col) * nphi + phi;
                for (int row = 0; row < n; ++row) {
                  const int slice = ((col - row) % n + n) % n;
                  out.values[slice * sliceStride + at] = norm * g(row, col);
                }
              }
            }
          }
        },
        options.threads);
    return out;
  }
};

template <class T>
DmgFourier<T>::DmgFourier(const GridSpec& grid, const FourierOptions& options) {
  grid.validate();
  if (!(options.padding >= 1.0) || !std::isfinite(options.padding))
    throw std::invalid_argument("DmgFourier: option 'padding' must be a finite number >= 1");
  if (options.nphi < 0)
    throw std::invalid_argument("DmgFourier: option 'nphi' must be >= 1 (or 0 for automatic)");
  if (!(options.radialOversampling >= 1.0) || !std::isfinite(options.radialOversampling))
    throw std::invalid_argument(
        "DmgFourier: option 'radialOversampling' must be a finite number >= 1");
  if (options.nradii < 0 || options.nradii == 1)
    throw std::invalid_argument("DmgFourier: option 'nradii' must be >= 2 (or 0 for automatic)");
  impl_ = std::make_unique<Impl>(grid, options);
}

template <class T>
DmgFourier<T>::~DmgFourier() = default;
template <class T>
DmgFourier<T>::DmgFourier(DmgFourier&&) noexcept = default;
template <class T>
DmgFourier<T>& DmgFourier<T>::operator=(DmgFourier&&) noexcept = default;

template <class T>
const GridSpec& DmgFourier<T>::grid() const {
  return impl_->grid;
}
template <class T>
int DmgFourier<T>::paddedNx() const {
  return impl_->ax.frame;
}
template <class T>
int DmgFourier<T>::paddedNy() const {
  return impl_->ay.frame;
}
template <class T>
int DmgFourier<T>::nphi() const {
  return impl_->nphi;
}
template <class T>
int DmgFourier<T>::radii() const {
  return impl_->radii;
}
template <class T>
int DmgFourier<T>::angles() const {
  return impl_->angles;
}
template <class T>
double DmgFourier<T>::radialStep() const {
  return impl_->dRho;
}

template <class T>
PolarSpectrum<T> DmgFourier<T>::forward(const Field<T>& f) const {
  return impl_->forward(f);
}
template <class T>
Field<T> DmgFourier<T>::inverse(const PolarSpectrum<T>& s) const {
  return impl_->inverse(s);
}
template <class T>
PolarSpectrum<T> DmgFourier<T>::multiply(const PolarSpectrum<T>& f1,
                                         const PolarSpectrum<T>& f2) const {
  return impl_->multiply(f1, f2);
}
template <class T>
Field<T> DmgFourier<T>::convolve(const Field<T>& f1, const Field<T>& f2) const {
  Field<T> out = impl_->inverse(impl_->multiply(impl_->forward(f1), impl_->forward(f2)));
  detail::requireFinite(out, "DmgFourier::convolve", detail::kConvolutionRange);
  return out;
}

template class DmgFourier<float>;
template class DmgFourier<double>;

}  // namespace dmg
