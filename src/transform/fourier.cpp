#include "dmg/transform/fourier.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/detail/field_check.hpp"
#include "core/detail/parallel.hpp"
#include "transform/detail/fft.hpp"
#include "transform/detail/ring_grid.hpp"

namespace dmg {
namespace {

using detail::Stencil;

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
  using RealMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using SliceMinor = std::vector<Complex, detail::LargeBufferAllocator<Complex>>;

  GridSpec grid;
  FourierOptions options;
  AxisPlacement ax, ay;
  detail::RingGrid rings;
  int n = 0;  // N
  detail::RealFft2D<T> fft;
  std::vector<Stencil<T>> toPolar;     // per polar point, ring order
  std::vector<Complex> forwardPhase;   // h²·e^{i p·hδ} per polar point
  std::vector<Stencil<T>> toSpectrum;  // per half-spectrum bin
  std::vector<Complex> inversePhase;   // e^{−i p·hδ}/(Mx·My·h²) per bin
  // The (ring, φ) blocks, one N×N matrix product each, in storage order.
  std::vector<std::int32_t> blockRing, blockPhi;
  std::vector<std::int32_t> blockSlot;  // first slot of the block
  std::size_t blockOffset(std::size_t b) const {
    return static_cast<std::size_t>(blockSlot[b]) * n;
  }

  Impl(const GridSpec& g, const FourierOptions& o)
      : grid(g),
        options(o),
        ax(placeAxis(g.nx, g.originX, g.cell, o.padding)),
        ay(placeAxis(g.ny, g.originY, g.cell, o.padding)),
        rings(detail::RingGrid::make(ax.frame, ay.frame, g.cell, g.orientations, o.nphi,
                                     o.radialOversampling, o.angularOversampling, o.nradii,
                                     o.kernel)),
        n(g.orientations),
        fft(ay.frame, ax.frame) {
    if (rings.points() * n > static_cast<std::size_t>(INT32_MAX))
      throw std::invalid_argument("DmgFourier: the polar grid of " + g.describe() +
                                  " is too large to index");
    toPolar = detail::spectrumToPolar<T>(rings, o.kernel);
    toSpectrum = detail::polarToSpectrum<T>(rings, o.kernel);
    for (int k = 0; k < rings.radii; ++k) {
      for (int phi = 0; phi < rings.nphi[k]; ++phi) {
        blockRing.push_back(k);
        blockPhi.push_back(phi);
        blockSlot.push_back(static_cast<std::int32_t>(rings.start[k] + phi * n));
      }
    }
    buildPhases();
  }

  // The world origin's sub-cell offset δ becomes an exact phase factor on each side.
  void buildPhases() {
    const double h = grid.cell;
    forwardPhase.resize(rings.points());
    for (int k = 0; k < rings.radii; ++k)
      for (int t = 0; t < rings.angles(k); ++t) {
        double qx, qy;
        rings.polarPoint(k, t, qx, qy);
        const double phase = qx * h * ax.delta + qy * h * ay.delta;
        forwardPhase[rings.start[k] + t] =
            Complex(T(h * h * std::cos(phase)), T(h * h * std::sin(phase)));
      }
    inversePhase.resize(rings.bins());
    const double scale = 1.0 / (static_cast<double>(ax.frame) * ay.frame * h * h);
    for (int row = 0; row < ay.frame; ++row) {
      const double qy = rings.py(rings.rowFrequency(row));
      for (int col = 0; col < rings.halfX; ++col) {
        const double phase = -(rings.px(col) * h * ax.delta + qy * h * ay.delta);
        inversePhase[static_cast<std::size_t>(row) * rings.halfX + col] =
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
    if (s.slices != n || s.points != rings.points() ||
        s.values.size() != static_cast<std::size_t>(n) * rings.points())
      throw std::invalid_argument(std::string("DmgFourier: ") + what +
                                  " has a polar grid of another shape than this transform's");
  }

  PolarSpectrum<T> emptySpectrum() const {
    PolarSpectrum<T> s;
    s.slices = n;
    s.points = rings.points();
    s.values.resize(static_cast<std::size_t>(n) * rings.points());
    return s;
  }

  // Slices per FFT batch: a batch's half spectra are written slice-minor together, so each
  // bin's write covers adjacent slices.
  int batchSize() const {
    const unsigned threads = options.threads ? options.threads : detail::workerCount();
    return std::clamp((n + static_cast<int>(threads) - 1) / static_cast<int>(threads), 1, 8);
  }

  // acc[0..count) += w·src[0..count): interleaved (re, im) of the N slices of one point.
  static void axpy(T* acc, const T* src, T w, int count) {
    for (int i = 0; i < count; ++i) acc[i] += w * src[i];
  }

  // dst[s] = (acc[s] + conj(accConj[s]))·phase for the N slices (accConj null: none).
  static void rotate(Complex* dst, const T* acc, const T* accConj, Complex phase, int count) {
    const T pr = phase.real(), pi = phase.imag();
    for (int s = 0; s < count; ++s) {
      T re = acc[2 * s], im = acc[2 * s + 1];
      if (accConj) {
        re += accConj[2 * s];
        im -= accConj[2 * s + 1];
      }
      dst[s] = Complex(re * pr - im * pi, re * pi + im * pr);
    }
  }

  // ---- forward: FFTs, then the polar points of each (ring, φ) block ---------------------

  // The half spectra of every slice of f, slice-minor: half[b·N + s]. One r2c FFT per slice.
  SliceMinor halfSpectra(const Field<T>& f) const {
    const std::size_t bins = rings.bins();
    SliceMinor half(bins * n);
    const int batch = batchSize();
    detail::parallelFor(
        (n + batch - 1) / batch,
        [&](long begin, long end) {
          detail::FftBuffer<T> frame(fft.realSize());
          std::vector<detail::FftBuffer<Complex>> spectra;
          for (int c = 0; c < batch; ++c) spectra.emplace_back(fft.complexSize());
          // Zero once: every slice writes the same cells, and r2c out of place keeps its input.
          frame.zero();
          for (long group = begin; group < end; ++group) {
            const int first = static_cast<int>(group) * batch, count = std::min(batch, n - first);
            for (int c = 0; c < count; ++c) {
              const T* s = f.slice(first + c);
              for (int iy = 0; iy < grid.ny; ++iy) {
                T* dst = frame.data() + static_cast<std::size_t>(ay.frameIndex(iy)) * ax.frame;
                const T* src = s + static_cast<std::size_t>(iy) * grid.nx;
                for (int ix = 0; ix < grid.nx; ++ix) dst[ax.frameIndex(ix)] = src[ix];
              }
              fft.forward(frame.data(), spectra[c].data());
            }
            for (std::size_t b = 0; b < bins; ++b)
              for (int c = 0; c < count; ++c) half[b * n + first + c] = spectra[c][b];
          }
        },
        options.threads);
    return half;
  }

  // Block `b` (ring k, offset φ) of the polar spectrum: column c holds the N slices of polar
  // point t = c·N_φ + φ. For real input F(−p) = conj F(p), and with N even the point half a
  // turn away, column c + N/2, is in the same block: only half the columns are interpolated.
  // `acc` holds 4N numbers: the direct and the conjugated taps' sums.
  void polarBlock(const SliceMinor& half, std::size_t b, Complex* block, T* acc) const {
    const int k = blockRing[b], phi = blockPhi[b], nphiK = rings.nphi[k];
    const int computed = n % 2 == 0 ? n / 2 : n;
    const T* values = reinterpret_cast<const T*>(half.data());
    T* accConj = acc + 2 * n;
    for (int c = 0; c < computed; ++c) {
      const std::size_t p = rings.start[k] + static_cast<std::size_t>(c) * nphiK + phi;
      std::fill(acc, acc + 4 * n, T(0));
      const Stencil<T>& st = toPolar[p];
      for (int i = 0; i < st.count; ++i)
        axpy(st.conjugate[i] ? accConj : acc,
             values + 2 * static_cast<std::size_t>(st.index[i]) * n, st.weight[i], 2 * n);
      rotate(block + static_cast<std::size_t>(c) * n, acc, accConj, forwardPhase[p], n);
    }
    for (int c = computed; c < n; ++c) {
      const Complex* mirror = block + static_cast<std::size_t>(c - n / 2) * n;
      Complex* dst = block + static_cast<std::size_t>(c) * n;
      for (int s = 0; s < n; ++s) dst[s] = std::conj(mirror[s]);
    }
  }

  PolarSpectrum<T> forward(const Field<T>& f) const {
    checkGrid(f.spec(), "the input");
    const SliceMinor half = halfSpectra(f);
    PolarSpectrum<T> out = emptySpectrum();
    detail::parallelFor(
        static_cast<long>(blockRing.size()),
        [&](long begin, long end) {
          std::vector<T> acc(4 * n);
          for (long b = begin; b < end; ++b)
            polarBlock(half, b, out.values.data() + blockOffset(b), acc.data());
        },
        options.threads);
    return out;
  }

  // ---- inverse: every half-spectrum bin from its polar taps, then one c2r FFT per slice ---

  // `scratch`, if given, is a buffer of bins·N values to use (a dead half spectrum).
  Field<T> inverse(const PolarSpectrum<T>& s, SliceMinor* scratch = nullptr) const {
    checkSpectrum(s, "the spectrum");
    return inverseFrom(s.values.data(), false, scratch);
  }

  // Where polar slot `slot` (ring_grid.hpp) lives in a spectrum of half blocks (N even: only
  // the columns n < N/2 of each block, since column n + N/2 is the conjugate of column n,
  // the same slices at −p): its slot there, and whether it is read conjugated.
  std::int32_t halfBlockSlot(std::int32_t slot, bool& conj) const {
    const int h = n / 2, col = slot % n;
    conj = col >= h;
    return (slot - col) / 2 + (conj ? col - h : col);
  }

  // `values`: a full spectrum's (PolarSpectrum layout) or, with halfBlocks, the half blocks
  // of convolve's product.
  Field<T> inverseFrom(const Complex* values, bool halfBlocks, SliceMinor* scratch) const {
    const std::size_t bins = rings.bins();
    SliceMinor own;
    if (!scratch) {
      own.resize(bins * n);
      scratch = &own;
    }
    SliceMinor& spectra = *scratch;  // slice-major here: spectra[j·bins + b]
    const T* polar = reinterpret_cast<const T*>(values);
    detail::parallelFor(
        static_cast<long>(bins),
        [&](long begin, long end) {
          // The conjugated taps' sums (accConj) are only read with half blocks.
          const int used = halfBlocks ? 4 * n : 2 * n;
          std::vector<T> acc(4 * n);
          T* accConj = acc.data() + 2 * n;
          std::vector<Complex> row(n);
          for (long b = begin; b < end; ++b) {
            std::fill(acc.begin(), acc.begin() + used, T(0));
            const Stencil<T>& st = toSpectrum[b];
            for (int c = 0; c < st.count; ++c) {
              bool conj = false;
              const std::int32_t slot = halfBlocks ? halfBlockSlot(st.index[c], conj) : st.index[c];
              axpy(conj ? accConj : acc.data(), polar + 2 * static_cast<std::size_t>(slot) * n,
                   st.weight[c], 2 * n);
            }
            rotate(row.data(), acc.data(), halfBlocks ? accConj : nullptr, inversePhase[b], n);
            for (int j = 0; j < n; ++j) spectra[j * bins + b] = row[j];
          }
        },
        options.threads);
    Field<T> out(grid);
    detail::parallelFor(
        n,
        [&](long begin, long end) {
          detail::FftBuffer<T> frame(fft.realSize());
          detail::FftBuffer<Complex> half(fft.complexSize());
          for (long j = begin; j < end; ++j) {
            std::copy_n(spectra.data() + j * bins, bins, half.data());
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

  // ---- multiply: eq. (14), one N×N product per block -------------------------------------
  //
  // Ĝ = (2π/N)·f̂₂·f̂₁ with f̂_mn = F_{n−m}(ρ_k, ψ_{n·N_φ+φ}) = entry n·N + (n − m mod N) of the
  // block. For N even, real inputs make f̂ = [[A, B], [B̄, Ā]] (N/2 blocks: entry (m + N/2,
  // n + N/2) is the conjugate of (m, n), the same slice at −p). Such a matrix acts on vectors
  // [x; x̄] as the real matrix R = [[Ar + Br, Bi − Ai], [Ai + Bi, Ar − Br]] acts on [Re x; Im x],
  // and products correspond: R(f̂₂·f̂₁) = R(f̂₂)·R(f̂₁). One real N×N product costs a quarter of
  // a complex one.

  struct ProductScratch {
    Matrix m1, m2, g;
    RealMatrix r1, r2, rg;
    explicit ProductScratch(int n) : m1(n, n), m2(n, n), g(n, n), r1(n, n), r2(n, n), rg(n, n) {}
  };

  void toReal(const Complex* block, RealMatrix& r) const {
    const int h = n / 2;
    for (int col = 0; col < h; ++col)
      for (int row = 0; row < h; ++row) {
        const Complex a = entry(block, row, col), bb = entry(block, row, col + h);
        r(row, col) = a.real() + bb.real();
        r(row, col + h) = bb.imag() - a.imag();
        r(row + h, col) = a.imag() + bb.imag();
        r(row + h, col + h) = a.real() - bb.real();
      }
  }

  // halfBlock: only the columns < N/2 (their conjugates are the rest, halfBlockSlot).
  void fromReal(const RealMatrix& r, T norm, Complex* block, bool halfBlock) const {
    const int h = n / 2;
    for (int col = 0; col < h; ++col)
      for (int row = 0; row < h; ++row) {
        const T ar = (r(row, col) + r(row + h, col + h)) / 2,
                br = (r(row, col) - r(row + h, col + h)) / 2;
        const T ai = (r(row + h, col) - r(row, col + h)) / 2,
                bi = (r(row + h, col) + r(row, col + h)) / 2;
        const Complex a(norm * ar, norm * ai), bb(norm * br, norm * bi);
        entry(block, row, col) = a;
        entry(block, row + h, col) = std::conj(bb);
        if (halfBlock) continue;
        entry(block, row + h, col + h) = std::conj(a);
        entry(block, row, col + h) = bb;
      }
  }

  // f̂(m, n) inside a block.
  Complex& entry(Complex* block, int m, int col) const {
    const int slice = col >= m ? col - m : col - m + n;
    return block[static_cast<std::size_t>(col) * n + slice];
  }
  const Complex& entry(const Complex* block, int m, int col) const {
    const int slice = col >= m ? col - m : col - m + n;
    return block[static_cast<std::size_t>(col) * n + slice];
  }

  void productBlock(const Complex* b1, const Complex* b2, Complex* out, ProductScratch& w,
                    bool halfBlock = false) const {
    const T norm = T(kTwoPi / n);
    if (n % 2 == 0) {
      toReal(b1, w.r1);
      toReal(b2, w.r2);
      w.rg.noalias() = w.r2 * w.r1;
      fromReal(w.rg, norm, out, halfBlock);
      return;
    }
    for (int col = 0; col < n; ++col)
      for (int row = 0; row < n; ++row) {
        w.m1(row, col) = entry(b1, row, col);
        w.m2(row, col) = entry(b2, row, col);
      }
    w.g.noalias() = w.m2 * w.m1;
    for (int col = 0; col < n; ++col)
      for (int row = 0; row < n; ++row) entry(out, row, col) = norm * w.g(row, col);
  }

  PolarSpectrum<T> multiply(const PolarSpectrum<T>& s1, const PolarSpectrum<T>& s2) const {
    checkSpectrum(s1, "the first spectrum");
    checkSpectrum(s2, "the second spectrum");
    PolarSpectrum<T> out = emptySpectrum();
    detail::parallelFor(
        static_cast<long>(blockRing.size()),
        [&](long begin, long end) {
          ProductScratch w(n);
          for (long b = begin; b < end; ++b)
            productBlock(s1.values.data() + blockOffset(b), s2.values.data() + blockOffset(b),
                         out.values.data() + blockOffset(b), w);
        },
        options.threads);
    return out;
  }

  // ---- convolve: forward, multiply and inverse fused per block -----------------------------
  // The polar spectra of the inputs are never stored: each block of both is interpolated
  // from the half spectra, multiplied, and only the product is kept for the inverse. For N
  // even only half of each product block is kept (halfBlockSlot): half the memory, fresh
  // pages and reads of a full one.
  Field<T> convolve(const Field<T>& f1, const Field<T>& f2) const {
    checkGrid(f1.spec(), "the first input");
    checkGrid(f2.spec(), "the second input");
    const bool halfBlocks = n % 2 == 0;
    SliceMinor product(halfBlocks ? rings.points() * n / 2 : rings.points() * n);  // all written
    SliceMinor half1 = halfSpectra(f1);
    {
      const SliceMinor half2 = halfSpectra(f2);
      detail::parallelFor(
          static_cast<long>(blockRing.size()),
          [&](long begin, long end) {
            std::vector<T> acc(4 * n);
            std::vector<Complex> b1(static_cast<std::size_t>(n) * n), b2(b1.size());
            ProductScratch w(n);
            for (long b = begin; b < end; ++b) {
              polarBlock(half1, b, b1.data(), acc.data());
              polarBlock(half2, b, b2.data(), acc.data());
              productBlock(b1.data(), b2.data(),
                           product.data() + (halfBlocks ? blockOffset(b) / 2 : blockOffset(b)), w,
                           halfBlocks);
            }
          },
          options.threads);
    }
    return inverseFrom(product.data(), halfBlocks, &half1);  // half1 is dead: the inverse's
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
  if (!(options.angularOversampling > 0.0) || !std::isfinite(options.angularOversampling))
    throw std::invalid_argument(
        "DmgFourier: option 'angularOversampling' must be a finite number > 0");
  if (options.kernel != FourierKernel::Linear && options.kernel != FourierKernel::Cubic)
    throw std::invalid_argument("DmgFourier: option 'kernel' must be Linear or Cubic");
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
  return impl_->rings.maxNphi();
}
template <class T>
int DmgFourier<T>::radii() const {
  return impl_->rings.radii;
}
template <class T>
int DmgFourier<T>::angles() const {
  return impl_->n * impl_->rings.maxNphi();
}
template <class T>
std::size_t DmgFourier<T>::points() const {
  return impl_->rings.points();
}
template <class T>
std::size_t DmgFourier<T>::products() const {
  return impl_->rings.products();
}
template <class T>
double DmgFourier<T>::radialStep() const {
  return impl_->rings.dRho;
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
  Field<T> out = impl_->convolve(f1, f2);
  detail::requireFinite(out, "DmgFourier::convolve", detail::kConvolutionRange);
  return out;
}

template class DmgFourier<float>;
template class DmgFourier<double>;

}  // namespace dmg
