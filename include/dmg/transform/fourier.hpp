// The Fourier transform on the discrete motion group G_N = R² ⋊ C_N (Kyatkin & Chirikjian,
// IJRR 18(6) 1999, §2–3 and §4.2) and convolution as a product of N×N Fourier matrices.
//
// Transform (eq. 11). For each slice i, F_i(p) = ∫ e^{−i p·x} f(x, A_i) d²x: one real 2-D FFT
// of the zero-padded slice, then bilinear interpolation of the half spectrum (Hermitian
// symmetry gives the other half) onto a polar grid of radii ρ_k = k·Δρ, k = 0..N_p−1, and
// N·N_φ angles ψ_t = 2πt/(N·N_φ). In the paper's notation the matrix element is
// f̂_mn(ρ, φ) = F_{n−m}(ρ·u_n^φ), u_n^φ the direction of angle index t = n·N_φ + φ.
//
// Convolution (eq. 13–14). With the measure of docs/conventions.md §2,
//   (f₁ * f₂)(r, A_j) = (2π/N) Σ_i ∫ f₁(a, A_i) f₂(A_i⁻¹(r − a), A_{j−i}) d²a,
// so ∫(f₁*f₂) = ∫f₁·∫f₂. Since a rotation by A_i shifts the polar angle index by i·N_φ,
//   G_j(ρ, t) = (2π/N) Σ_i F₁,ᵢ(ρ, t) · F₂,ⱼ₋ᵢ(ρ, t − i·N_φ),
// which for each (ρ, φ) is the matrix product Ĝ = (2π/N) f̂₂ · f̂₁ (eq. 14, computed with
// Eigen). The paper's eq. (13) writes 1/(2πN) in front instead of 2π/N: its convolution is
// ours divided by (2π)². Its area factor A in eq. (14) is the DFT's continuum scaling, which
// here lives inside F (F = cell² · DFT).
//
// Inverse (eq. 12). Polar → Cartesian by bilinear interpolation in (ρ, ψ) at every frequency
// of the padded FFT frame, then one inverse real FFT per orientation, cropped to the grid.
//
// Accuracy. The two interpolations are where the method loses accuracy; zero padding (the
// frequency grid gets finer) and a denser polar grid reduce it. The result's support must fit
// in the padded frame (it is the sum of the supports): padding 2 is enough for any two
// functions on the same grid. Measured errors: docs/results.md#transform-accuracy (the tests in
// tests/transform/ check them).
//
// Thread safety: construction plans the FFTs (under FFTW's global planner lock); afterwards
// every const member may be called from several threads at once.
#pragma once

#include <complex>
#include <memory>
#include <vector>

#include "dmg/core/grid.hpp"

namespace dmg {

namespace detail {
void* allocateLarge(std::size_t bytes);  ///< throws std::bad_alloc
void freeLarge(void* p) noexcept;

/// Allocator for spectra (hundreds of MB): 2 MiB-aligned and advised for transparent huge
/// pages, because first-touching such a buffer in 4 KiB pages costs seconds on these
/// machines, many times what it costs with huge pages (docs/results.md#transform-speed).
template <class V>
struct LargeBufferAllocator {
  using value_type = V;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}
  V* allocate(std::size_t n) { return static_cast<V*>(allocateLarge(n * sizeof(V))); }
  void deallocate(V* p, std::size_t) noexcept { freeLarge(p); }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const LargeBufferAllocator<U>&) const noexcept { return false; }
};
}  // namespace detail

struct FourierOptions {
  /// Each axis of the FFT frame is at least `padding`·n cells (rounded up to a size of
  /// factors 2, 3, 5, 7). Must be >= 1; 2 keeps any convolution of two fields on the grid
  /// free of wrap-around.
  double padding = 2.0;
  /// N_φ, polar angles per rotation segment. 0 chooses N·N_φ >= 2π·(M/2) (M the larger
  /// padded size): the polar angular step at the Nyquist radius is at most one
  /// frequency step.
  int nphi = 0;
  /// Δρ = (finest frequency step of the frame) / radialOversampling. The radial linear
  /// interpolation of the inverse dominates the error: on smooth fields at padding 2,
  /// oversampling 2 cuts both the round-trip deviation r and the mass lost to the padded
  /// margin several-fold, for twice the matrix products (docs/results.md#transform-accuracy).
  double radialOversampling = 2.0;
  /// N_p, polar radii. 0 chooses radii up to the corner of the frequency square (so the
  /// inverse never extrapolates); fewer cut the spectrum off beyond the last radius.
  int nradii = 0;
  /// Worker threads for one call; 0 uses every hardware thread.
  unsigned threads = 0;
};

/// F_i(ρ_k, ψ_t) of every slice i, stored at [(i·radii + k)·angles + t].
template <class T>
struct PolarSpectrum {
  int slices = 0;
  int radii = 0;
  int angles = 0;
  std::vector<std::complex<T>, detail::LargeBufferAllocator<std::complex<T>>> values;
  std::complex<T>* ring(int slice, int k) {
    return values.data() + (static_cast<std::size_t>(slice) * radii + k) * angles;
  }
  const std::complex<T>* ring(int slice, int k) const {
    return values.data() + (static_cast<std::size_t>(slice) * radii + k) * angles;
  }
};

/// The DMG Fourier transform for functions on one GridSpec. Plans once, reusable, and
/// thread-safe after construction. T is float (default) or double.
template <class T>
class DmgFourier {
 public:
  /// Throws std::invalid_argument for an invalid grid or options.
  explicit DmgFourier(const GridSpec& grid, const FourierOptions& options = {});
  ~DmgFourier();
  DmgFourier(DmgFourier&&) noexcept;
  DmgFourier& operator=(DmgFourier&&) noexcept;

  const GridSpec& grid() const;
  int paddedNx() const;   ///< FFT frame along x
  int paddedNy() const;   ///< FFT frame along y
  int nphi() const;       ///< N_φ
  int radii() const;      ///< N_p
  int angles() const;     ///< N·N_φ
  double radialStep() const;  ///< Δρ in rad/m

  /// Eq. (11): the polar spectra of every slice. f must live on grid().
  PolarSpectrum<T> forward(const Field<T>& f) const;
  /// Eq. (12): back onto grid().
  Field<T> inverse(const PolarSpectrum<T>& spectrum) const;
  /// Eq. (14): the spectrum of f₁ * f₂ from those of f₁ and f₂ (order matters).
  PolarSpectrum<T> multiply(const PolarSpectrum<T>& f1, const PolarSpectrum<T>& f2) const;
  /// f₁ * f₂ = inverse(multiply(forward(f₁), forward(f₂))).
  Field<T> convolve(const Field<T>& f1, const Field<T>& f2) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dmg
