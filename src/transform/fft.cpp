#include "transform/detail/fft.hpp"

#include <fftw3.h>

#include "dmg/transform/fourier.hpp"  // allocateLarge

#include <algorithm>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace dmg::detail {
namespace {

// FFTW's planner is not thread-safe; execution with the new-array functions is.
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}

template <class T>
struct Fftw;

template <>
struct Fftw<float> {
  using Plan = fftwf_plan;
  using Complex = fftwf_complex;
  static void* malloc(std::size_t n) { return fftwf_malloc(n); }
  static void free(void* p) { fftwf_free(p); }
  static Plan r2c(int r, int c, float* in, Complex* out, unsigned f) {
    return fftwf_plan_dft_r2c_2d(r, c, in, out, f);
  }
  static Plan c2r(int r, int c, Complex* in, float* out, unsigned f) {
    return fftwf_plan_dft_c2r_2d(r, c, in, out, f);
  }
  static Plan manyR2c(int n, int howmany, float* in, int idist, Complex* out, int odist,
                      unsigned f) {
    return fftwf_plan_many_dft_r2c(1, &n, howmany, in, nullptr, 1, idist, out, nullptr, 1, odist,
                                   f);
  }
  static Plan manyColumns(int n, int howmany, Complex* in, int istride, Complex* out, int ostride,
                          unsigned f) {
    return fftwf_plan_many_dft(1, &n, howmany, in, nullptr, istride, 1, out, nullptr, ostride, 1,
                               FFTW_FORWARD, f);
  }
  static void exec(Plan p, float* in, Complex* out) { fftwf_execute_dft_r2c(p, in, out); }
  static void exec(Plan p, Complex* in, float* out) { fftwf_execute_dft_c2r(p, in, out); }
  static void exec(Plan p, Complex* in, Complex* out) { fftwf_execute_dft(p, in, out); }
  static int alignment(const void* p) {
    return fftwf_alignment_of(static_cast<float*>(const_cast<void*>(p)));
  }
  static void destroy(Plan p) { fftwf_destroy_plan(p); }
};

template <>
struct Fftw<double> {
  using Plan = fftw_plan;
  using Complex = fftw_complex;
  static void* malloc(std::size_t n) { return fftw_malloc(n); }
  static void free(void* p) { fftw_free(p); }
  static Plan r2c(int r, int c, double* in, Complex* out, unsigned f) {
    return fftw_plan_dft_r2c_2d(r, c, in, out, f);
  }
  static Plan c2r(int r, int c, Complex* in, double* out, unsigned f) {
    return fftw_plan_dft_c2r_2d(r, c, in, out, f);
  }
  static Plan manyR2c(int n, int howmany, double* in, int idist, Complex* out, int odist,
                      unsigned f) {
    return fftw_plan_many_dft_r2c(1, &n, howmany, in, nullptr, 1, idist, out, nullptr, 1, odist, f);
  }
  static Plan manyColumns(int n, int howmany, Complex* in, int istride, Complex* out, int ostride,
                          unsigned f) {
    return fftw_plan_many_dft(1, &n, howmany, in, nullptr, istride, 1, out, nullptr, ostride, 1,
                              FFTW_FORWARD, f);
  }
  static void exec(Plan p, double* in, Complex* out) { fftw_execute_dft_r2c(p, in, out); }
  static void exec(Plan p, Complex* in, double* out) { fftw_execute_dft_c2r(p, in, out); }
  static void exec(Plan p, Complex* in, Complex* out) { fftw_execute_dft(p, in, out); }
  static int alignment(const void* p) {
    return fftw_alignment_of(static_cast<double*>(const_cast<void*>(p)));
  }
  static void destroy(Plan p) { fftw_destroy_plan(p); }
};

template <class V>
struct Scalar {
  using type = V;
};
template <class T>
struct Scalar<std::complex<T>> {
  using type = T;
};

// The one cast point between std::complex<T> and fftw_complex (layout-compatible by the
// standard's array-of-two guarantee).
template <class T>
typename Fftw<T>::Complex* asFftw(std::complex<T>* p) {
  return reinterpret_cast<typename Fftw<T>::Complex*>(p);
}

}  // namespace

// Frames and spectra of the C-space build and the transforms are tens to hundreds of MB:
// those come from allocateLarge (2 MiB-aligned, advised for transparent huge pages), whose
// first touch costs a small fraction of 4 KiB pages' (large_buffer.cpp). 2 MiB alignment is
// more than any FFTW plan asks, so plans made on fftw_malloc'ed arrays execute on them.
constexpr std::size_t kLargeBytes = std::size_t(2) << 20;

template <class V>
FftBuffer<V>::FftBuffer(std::size_t n) : size_(n) {
  using T = typename Scalar<V>::type;
  const std::size_t bytes = sizeof(V) * (n ? n : 1);
  const bool large = bytes >= kLargeBytes;
  void* p = large ? allocateLarge(bytes) : Fftw<T>::malloc(bytes);
  if (!p) throw std::bad_alloc();
  data_ = std::unique_ptr<V[], Free>(static_cast<V*>(p), Free{large});
  zero();
}

template <class V>
void FftBuffer<V>::zero() {
  for (std::size_t i = 0; i < size_; ++i) data_[i] = V(0);
}

template <class V>
void FftBuffer<V>::Free::operator()(V* p) const {
  if (large)
    freeLarge(p);
  else
    Fftw<typename Scalar<V>::type>::free(p);
}

template <class T>
struct RealFft2D<T>::Plans {
  typename Fftw<T>::Plan forward = nullptr;
  typename Fftw<T>::Plan inverse = nullptr;
};

template <class T>
RealFft2D<T>::RealFft2D(int rows, int cols) : rows_(rows), cols_(cols), plans_(new Plans) {
  if (rows < 1 || cols < 1)
    throw std::invalid_argument("fft: expected positive sizes, got " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  FftBuffer<T> real(realSize());
  FftBuffer<std::complex<T>> spectrum(complexSize());
  std::lock_guard<std::mutex> lock(plannerMutex());
  // FFTW_ESTIMATE: planning is instant, leaves the buffers alone and gives the same plan
  // (so the same rounding) every run. MEASURE gained < 20% on most sizes, not worth seconds
  // of planning per shape; where the estimate is far off (2160² inverse: 41 ms against 26 ms
  // measured), goodRealFftSize steers the C-space frames away.
  plans_->forward = Fftw<T>::r2c(rows, cols, real.data(), asFftw(spectrum.data()), FFTW_ESTIMATE);
  plans_->inverse = Fftw<T>::c2r(rows, cols, asFftw(spectrum.data()), real.data(), FFTW_ESTIMATE);
  if (!plans_->forward || !plans_->inverse) throw std::runtime_error("fft: FFTW could not plan");
}

template <class T>
RealFft2D<T>::~RealFft2D() {
  if (!plans_) return;
  std::lock_guard<std::mutex> lock(plannerMutex());
  if (plans_->forward) Fftw<T>::destroy(plans_->forward);
  if (plans_->inverse) Fftw<T>::destroy(plans_->inverse);
}

template <class T>
RealFft2D<T>::RealFft2D(RealFft2D&&) noexcept = default;
template <class T>
RealFft2D<T>& RealFft2D<T>::operator=(RealFft2D&& other) noexcept {
  // Swap, so that our old plans are destroyed (under the lock) by other's destructor.
  std::swap(rows_, other.rows_);
  std::swap(cols_, other.cols_);
  std::swap(plans_, other.plans_);
  return *this;
}

template <class T>
void RealFft2D<T>::forward(T* in, std::complex<T>* out) const {
  Fftw<T>::exec(plans_->forward, in, asFftw(out));
}

template <class T>
void RealFft2D<T>::inverse(std::complex<T>* in, T* out) const {
  Fftw<T>::exec(plans_->inverse, asFftw(in), out);
}

namespace {
/// The columns' FFT length of a band of `band` rows: the smallest divisor of rows >= band.
int columnLength(int rows, int band) {
  for (int q = std::max(band, 1); q < rows; ++q)
    if (rows % q == 0) return q;
  return rows;
}
}  // namespace

template <class T>
struct BandRealFft2D<T>::Plans {
  typename Fftw<T>::Plan rows = nullptr;     // r2c of the band's rows
  typename Fftw<T>::Plan columns = nullptr;  // length-q FFTs of a block's columns, in place
  int bandAlignment = 0, workAlignment = 0;  // of the arrays planned with
};

// work = [the band's row spectra: bandRows() rows | a block: q rows], halfCols() values each.
template <class T>
BandRealFft2D<T>::BandRealFft2D(int rows, int cols, int below, int above)
    : rows_(rows), cols_(cols), below_(below), above_(above), plans_(new Plans) {
  if (rows < 1 || cols < 1 || below < 0 || above < 0 || below + above + 1 > rows)
    throw std::invalid_argument(
        "fft: expected positive sizes and a band of at most the rows, got " + std::to_string(rows) +
        "x" + std::to_string(cols) + " with rows −" + std::to_string(below) + "..+" +
        std::to_string(above));
  const int band = bandRows(), h = halfCols();
  q_ = columnLength(rows, band);
  p_ = rows / q_;
  // w^{n·k₂} with n·k₂ reduced modulo rows in integers, so the angle is exact before cos/sin.
  twiddle_.resize(static_cast<std::size_t>(p_) * band);
  for (int k2 = 0; k2 < p_; ++k2)
    for (int n = -below; n <= above; ++n) {
      long long e = static_cast<long long>(n) * k2 % rows;
      if (e < 0) e += rows;
      const double angle = -2.0 * 3.14159265358979323846 * static_cast<double>(e) / rows;
      twiddle_[static_cast<std::size_t>(k2) * band + n + below] =
          std::complex<T>(std::polar(1.0, angle));
    }

  FftBuffer<T> bandBuffer(bandSize());
  FftBuffer<std::complex<T>> work(workSize());
  std::complex<T>* block = work.data() + static_cast<std::size_t>(band) * h;
  std::lock_guard<std::mutex> lock(plannerMutex());
  plans_->bandAlignment = Fftw<T>::alignment(bandBuffer.data());
  plans_->workAlignment = Fftw<T>::alignment(work.data());
  plans_->rows = Fftw<T>::manyR2c(cols, band, bandBuffer.data(), cols, asFftw(work.data()), h,
                                  FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
  plans_->columns = Fftw<T>::manyColumns(q_, h, asFftw(block), h, asFftw(block), h, FFTW_ESTIMATE);
  if (!plans_->rows || !plans_->columns) throw std::runtime_error("fft: FFTW could not plan");
}

template <class T>
BandRealFft2D<T>::~BandRealFft2D() {
  std::lock_guard<std::mutex> lock(plannerMutex());
  if (plans_->rows) Fftw<T>::destroy(plans_->rows);
  if (plans_->columns) Fftw<T>::destroy(plans_->columns);
}

template <class T>
std::size_t BandRealFft2D<T>::workSize(int rows, int cols, int below, int above) {
  const int band = below + above + 1;
  return static_cast<std::size_t>(band + columnLength(rows, band)) * (cols / 2 + 1);
}

template <class T>
void BandRealFft2D<T>::transformRows(T* band, std::complex<T>* work) const {
  if (Fftw<T>::alignment(band) != plans_->bandAlignment ||
      Fftw<T>::alignment(work) != plans_->workAlignment)
    throw std::invalid_argument("fft: band or work buffer not aligned as planned (use FftBuffer)");
  Fftw<T>::exec(plans_->rows, band, asFftw(work));
}

template <class T>
const std::complex<T>* BandRealFft2D<T>::transformBlock(int k2, std::complex<T>* work) const {
  const int n = bandRows(), h = halfCols();
  const std::complex<T>* spectra = work;  // band row r = frame row r − below
  std::complex<T>* block = work + static_cast<std::size_t>(n) * h;
  // Block row q is the sum over the frame rows ≡ q (mod q): the band's row, twiddled, or 0.
  for (int q = 0; q < q_; ++q) {
    std::complex<T>* dst = block + static_cast<std::size_t>(q) * h;
    const int row = q <= above_ ? q : q - q_;
    if (row < -below_) {
      std::fill(dst, dst + h, std::complex<T>(0));
      continue;
    }
    const std::complex<T> w = twiddle_[static_cast<std::size_t>(k2) * n + row + below_];
    const std::complex<T>* src = spectra + static_cast<std::size_t>(row + below_) * h;
    // The product written out: std::complex's also checks for NaN (Annex G), which keeps
    // this loop from vectorising.
    const T wr = w.real(), wi = w.imag();
    for (int c = 0; c < h; ++c)
      dst[c] = {src[c].real() * wr - src[c].imag() * wi, src[c].real() * wi + src[c].imag() * wr};
  }
  Fftw<T>::exec(plans_->columns, asFftw(block), asFftw(block));
  return block;
}

template <class T>
void BandRealFft2D<T>::forward(T* band, std::complex<T>* out, std::complex<T>* work) const {
  const std::size_t h = halfCols();
  forEachBlock(band, work, [&](int k2, const std::complex<T>* rows) {
    for (int k1 = 0; k1 < q_; ++k1)
      std::copy(rows + k1 * h, rows + (k1 + 1) * h,
                out + (k2 + static_cast<std::size_t>(p_) * k1) * h);
  });
}

int goodFftSize(int n) {
  if (n < 1) return 1;
  for (int m = n;; ++m) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

int goodRealFftSize(int n) {
  for (int m = goodFftSize(n);; m = goodFftSize(m + 1)) {
    int threes = 0;
    for (int r = m; r % 3 == 0; r /= 3) ++threes;
    if (m % 2 == 0 && threes <= 2) return m;
  }
}

template class FftBuffer<float>;
template class FftBuffer<double>;
template class FftBuffer<std::complex<float>>;
template class FftBuffer<std::complex<double>>;
template class RealFft2D<float>;
template class RealFft2D<double>;
template class BandRealFft2D<float>;
template class BandRealFft2D<double>;

}  // namespace dmg::detail
