// A small move-only RAII wrapper around FFTW's 2-D real transforms (private header).
//
// FFTW's rule is that only fftw_execute* is thread-safe: plans are made and destroyed under
// one global mutex here, and executed with the new-array functions on buffers that the
// caller allocates with FftBuffer (FFTW's own allocator, so alignment matches the plan's).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

namespace dmg::detail {

/// FFTW-aligned storage (huge-page advised from 2 MiB up). Value-initialised to zero.
template <class V>
class FftBuffer {
 public:
  FftBuffer() = default;
  explicit FftBuffer(std::size_t n);
  V* data() { return data_.get(); }
  const V* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  V& operator[](std::size_t i) { return data_[i]; }
  const V& operator[](std::size_t i) const { return data_[i]; }
  void zero();

 private:
  struct Free {
    bool large = false;  ///< from allocateLarge, else fftw_malloc
    void operator()(V* p) const;
  };
  std::unique_ptr<V[], Free> data_;
  std::size_t size_ = 0;
};

/// Forward (r2c) and inverse (c2r) 2-D transforms of a rows × cols real array, row-major.
/// The half spectrum has rows × (cols/2 + 1) complex values. Neither direction scales:
/// inverse(forward(x)) = rows·cols·x, as in FFTW.
template <class T>
class RealFft2D {
 public:
  RealFft2D(int rows, int cols);
  ~RealFft2D();
  RealFft2D(RealFft2D&&) noexcept;
  RealFft2D& operator=(RealFft2D&&) noexcept;
  RealFft2D(const RealFft2D&) = delete;
  RealFft2D& operator=(const RealFft2D&) = delete;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int halfCols() const { return cols_ / 2 + 1; }
  std::size_t realSize() const { return static_cast<std::size_t>(rows_) * cols_; }
  std::size_t complexSize() const { return static_cast<std::size_t>(rows_) * halfCols(); }

  /// Thread-safe. `in` and `out` are FftBuffers of realSize() and complexSize().
  void forward(T* in, std::complex<T>* out) const;
  /// Thread-safe. Destroys the contents of `in` (FFTW's c2r does).
  void inverse(std::complex<T>* in, T* out) const;

 private:
  struct Plans;
  int rows_ = 0, cols_ = 0;
  std::unique_ptr<Plans> plans_;
};

/// RealFft2D::forward for a rows × cols array that is zero outside a band of rows around row
/// 0: rows −below..above, wrapping (a kernel raster placed with its reference pixel at index
/// 0). Why: a full 2-D FFT transforms every row although only the band's are nonzero, and
/// its column FFTs are as long as the frame although each column has only the band's
/// entries. Here the rows' r2c runs on the band rows only, and the columns use the pruned
/// DFT: with rows = p·q and q >= band rows, output row k = k₂ + p·k₁ is
///     X[k₂ + p·k₁] = Σ_{n=−below}^{above} (x[n]·w^{n·k₂}) · w_q^{(n mod q)·k₁},  w =
///     e^{−2πi/rows},
/// so each k₂ is one twiddle of the band and FFTs of length q instead of rows: rows·log q
/// instead of rows·log(rows), in cache. Measured on a 2160² frame with a 113-row band:
/// about 15 ms instead of 60 for the full transform.
///
/// The spectrum comes in p blocks of q rows (forEachBlock), so that a caller who only
/// multiplies it into something (a correlation) never writes or reads it whole.
template <class T>
class BandRealFft2D {
 public:
  BandRealFft2D(int rows, int cols, int below, int above);
  ~BandRealFft2D();
  BandRealFft2D(const BandRealFft2D&) = delete;
  BandRealFft2D& operator=(const BandRealFft2D&) = delete;

  int bandRows() const { return below_ + above_ + 1; }
  int halfCols() const { return cols_ / 2 + 1; }
  int blocks() const { return p_; }     ///< p
  int blockRows() const { return q_; }  ///< q
  /// Reals of the band: band row r is frame row r − below (mod rows), `cols` values each.
  std::size_t bandSize() const { return static_cast<std::size_t>(bandRows()) * cols_; }
  std::size_t complexSize() const { return static_cast<std::size_t>(rows_) * halfCols(); }
  /// Complex scratch values the transforms need.
  std::size_t workSize() const { return workSize(rows_, cols_, below_, above_); }
  /// The same without planning (memory estimates).
  static std::size_t workSize(int rows, int cols, int below, int above);

  /// Thread-safe. Calls block(k₂, rows) for k₂ = 0..p−1, where `rows` holds q rows of
  /// halfCols() values, its row k₁ being row k₂ + p·k₁ of the half spectrum that
  /// RealFft2D::forward gives for the frame. `band` and `work` are FftBuffers of bandSize()
  /// and workSize(); `band` may be destroyed, `rows` lives until block returns.
  template <class Block>
  void forEachBlock(T* band, std::complex<T>* work, Block&& block) const {
    transformRows(band, work);
    for (int k2 = 0; k2 < p_; ++k2) block(k2, transformBlock(k2, work));
  }
  /// The two steps of forEachBlock, for a caller that runs several transforms in step (one
  /// work buffer each): transformRows once, then transformBlock(k₂) returns block k₂.
  void transformRows(T* band, std::complex<T>* work) const;
  const std::complex<T>* transformBlock(int k2, std::complex<T>* work) const;
  /// Thread-safe. The whole half spectrum into `out` (complexSize()).
  void forward(T* band, std::complex<T>* out, std::complex<T>* work) const;

 private:
  struct Plans;
  int rows_, cols_, below_, above_;
  int q_ = 0, p_ = 0;                     // rows = p·q, q >= bandRows()
  std::vector<std::complex<T>> twiddle_;  // [k₂ · bandRows() + n + below] = w^{n·k₂}
  std::unique_ptr<Plans> plans_;
};

/// The smallest n' >= n whose prime factors are 2, 3, 5 and 7 (sizes FFTW is fast at).
int goodFftSize(int n);

/// The same for a side of 2-D real transforms planned with FFTW_ESTIMATE that run many times
/// (the C-space build's frames): even, and with 3 at most twice. Odd sides get no
/// half-length real transform and run 1.5–2× slower (2187², 2205², 2401² against 2160² here);
/// with 27 | n the estimate planner picks radix-3, 6 and 12 passes: a 2160² inverse took
/// 33–36 ms and 2240²'s 26–27 ms, and the 2048²×72 maze build 15–17 s of CPU instead of
/// 12.4–13.3 s (measured back to back on the 2-core machine; at 1080 against 1120 no
/// difference).
int goodRealFftSize(int n);

}  // namespace dmg::detail
