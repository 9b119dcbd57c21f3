#include "transform/detail/fft.hpp"

#include <fftw3.h>

#include "dmg/transform/fourier.hpp"  // allocateLarge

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
  static void exec(Plan p, float* in, Complex* out) { fftwf_execute_dft_r2c(p, in, out); }
  static void exec(Plan p, Complex* in, float* out) { fftwf_execute_dft_c2r(p, in, out); }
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
  static void exec(Plan p, double* in, Complex* out) { fftw_execute_dft_r2c(p, in, out); }
  static void exec(Plan p, Complex* in, double* out) { fftw_execute_dft_c2r(p, in, out); }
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
  if (large) freeLarge(p);
  else Fftw<typename Scalar<V>::type>::free(p);
}

template <class T>
struct RealFft2D<T>::Plans {
  typename Fftw<T>::Plan forward = nullptr;
  typename Fftw<T>::Plan inverse = nullptr;
};

template <class T>
RealFft2D<T>::RealFft2D(int rows, int cols) : rows_(rows), cols_(cols), plans_(new Plans) {
  if (rows < 1 || cols < 1)
    throw std::invalid_argument("fft: expected positive sizes, got " + std::to_string(rows) +
                                "x" + std::to_string(cols));
  FftBuffer<T> real(realSize());
  FftBuffer<std::complex<T>> spectrum(complexSize());
  std::lock_guard<std::mutex> lock(plannerMutex());
  // FFTW_ESTIMATE: planning is instant and leaves the buffers alone; MEASURE gained < 20%
  // on these sizes, not worth seconds of planning per shape.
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

int goodFftSize(int n) {
  if (n < 1) return 1;
  for (int m = n;; ++m) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

template class FftBuffer<float>;
template class FftBuffer<double>;
template class FftBuffer<std::complex<float>>;
template class FftBuffer<std::complex<double>>;
template class RealFft2D<float>;
template class RealFft2D<double>;

}  // namespace dmg::detail
