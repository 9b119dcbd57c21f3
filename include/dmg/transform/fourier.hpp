// The Fourier transform on the discrete motion group G_N = R² ⋊ C_N (Kyatkin & Chirikjian,
// IJRR 18(6) 1999, §2–3 and §4.2) and convolution as a product of N×N Fourier matrices.
//
// Transform (eq. 11). For each slice i, F_i(p) = ∫ e^{−i p·x} f(x, A_i) d²x: one real 2-D FFT
// of the zero-padded slice, then interpolation of the half spectrum (Hermitian symmetry gives
// the other half) onto a polar grid of rings ρ_k = k·Δρ, k = 0..N_p−1, ring k holding
// N·N_φ(k) angles ψ_t = 2πt/(N·N_φ(k)). In the paper's notation the matrix element is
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
// Inverse (eq. 12). Polar → Cartesian by interpolation in (ρ, ψ) at every frequency of the
// padded FFT frame, then one inverse real FFT per orientation, cropped to the grid.
//
// Where the speed comes from (docs/results.md#transform-speed):
//  * Interpolation is the method's only error, and the paper's bilinear kernel needs a dense
//    polar grid to be accurate. Keys' cubic kernel (FourierKernel::Cubic, the default) is
//    exact on quadratics: at one polar sample per frequency step it is 30–100× more accurate
//    than the linear kernel at two (test_fourier, test_fourier_vs_direct).
//  * Each ring has as many angles as its circumference needs (N_φ grows with ρ), not the
//    outer ring's: half the polar points.
//  * Real inputs: F(−p) = conj F(p). With N even the point half a turn away is in the same
//    matrix, so only half of each block is interpolated, and the matrix is [[A, B], [B̄, Ā]],
//    which multiplies as a real N×N matrix: a quarter of the complex product's work.
//  * convolve() fuses the steps: the polar spectra of the inputs are interpolated block by
//    block from their half spectra and multiplied at once; only the product is stored, and
//    for N even only half of each of its blocks (the other half is the conjugate).
//
// Accuracy. Zero padding (the frequency grid gets finer) and a denser polar grid reduce the
// interpolation error. The result's support must fit in the padded frame (it is the sum of
// the supports): padding 2 is enough for any two functions on the same grid. Measured errors:
// docs/results.md#transform-accuracy (the tests in tests/transform/ check them).
//
// Thread safety: construction plans the FFTs (under FFTW's global planner lock); afterwards
// every const member may be called from several threads at once.
#pragma once

#include <complex>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "dmg/core/grid.hpp"

namespace dmg {

namespace detail {
void* allocateLarge(std::size_t bytes);  ///< throws std::bad_alloc
void freeLarge(void* p) noexcept;

/// Allocator for spectra (hundreds of MB): 2 MiB-aligned and advised for transparent huge
/// pages, because first-touching such a buffer in 4 KiB pages costs seconds on these
/// machines, 3–4× what it costs with huge pages (bench/bench_first_touch,
/// docs/results.md#transform-speed).
/// It sits in this public header, not in a private one, because a public type names it:
/// PolarSpectrum::values, the spectrum forward() returns and inverse() reads, is a vector
/// with this allocator, and a public header cannot include the private src/ headers (they
/// are not installed). The private users (the transform's slice buffers, the grid storage in
/// src/cspace/detail/cspace_storage.hpp) reuse it from here rather than keep a second copy.
template <class V>
struct LargeBufferAllocator {
  using value_type = V;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}
  V* allocate(std::size_t n) { return static_cast<V*>(allocateLarge(n * sizeof(V))); }
  void deallocate(V* p, std::size_t) noexcept { freeLarge(p); }
  /// resize() leaves the values unset: every user writes all of them before reading any, and
  /// zeroing hundreds of MB first would cost as much again as the kernel's first touch.
  template <class U>
  void construct(U*) noexcept {
    static_assert(std::is_trivially_copyable_v<U>, "only for plain numbers");
  }
  template <class U, class A, class... Args>
  void construct(U* p, A&& a, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a), std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargeBufferAllocator<U>&) const noexcept {
    return false;
  }
};
}  // namespace detail

/// How the transform interpolates between the FFT's Cartesian frequencies and the polar
/// grid (both directions).
enum class FourierKernel {
  Linear,  ///< the paper's bilinear interpolation: 2 taps per axis
  Cubic,   ///< Keys' cubic convolution (a = −½): 4 taps per axis, exact on quadratics
};

struct FourierOptions {
  /// Each axis of the FFT frame is at least `padding`·n cells (rounded up to a size of
  /// factors 2, 3, 5, 7). Must be >= 1; 2 keeps any convolution of two fields on the grid
  /// free of wrap-around.
  double padding = 2.0;
  /// Interpolation is the transform's only source of error: see FourierKernel.
  FourierKernel kernel = FourierKernel::Cubic;
  // (Dividing the input by the cubic kernel's spatial taper before the FFT, NUFFT-style
  // deapodisation, was tried and left out: the taper's ghost copies come back through the
  // frame's periodicity, so the corrected result over-counts mass and deviates more from the
  // direct sum than the uncorrected one. No bench keeps that variant, hence no figures here.)
  /// N_φ, polar angles per rotation segment. 0 (automatic) gives each ring of radius ρ its
  /// own N_φ(ρ), the smallest whose arc step ρ·2π/(N·N_φ) is at most one frequency step of
  /// the frame divided by `angularOversampling`. > 0: that N_φ on every ring (the paper's grid).
  int nphi = 0;
  double angularOversampling = 1.0;
  /// Δρ = (finest frequency step of the frame) / radialOversampling. With the cubic kernel 1
  /// is enough (r ~1e-5 on smooth fields); 2 halves the deviation for twice the products.
  double radialOversampling = 1.0;
  /// N_p, polar radii. 0 chooses radii up to the corner of the frequency square plus the
  /// kernel's stencil, so the inverse never extrapolates; fewer cut the spectrum off. (Rings
  /// only up to the inscribed disk |p| <= π/h would halve the products, but the sharp circular
  /// cutoff rings on non-smooth inputs: the boundary mode of arm densities marked many more
  /// samples far from the workspace. The products are not where the time goes.)
  int nradii = 0;
  /// Worker threads for one call; 0 uses every hardware thread.
  unsigned threads = 0;
};

/// F_i(ρ_k, ψ_t) of every slice i on the polar grid of one DmgFourier, in its private
/// blocked layout (the N slices of a polar point adjacent): only that transform reads it.
template <class T>
struct PolarSpectrum {
  int slices = 0;
  std::size_t points = 0;  ///< polar points per slice
  std::vector<std::complex<T>, detail::LargeBufferAllocator<std::complex<T>>> values;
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
  int paddedNx() const;          ///< FFT frame along x
  int paddedNy() const;          ///< FFT frame along y
  int nphi() const;              ///< N_φ of the outermost ring (of every ring if given)
  int radii() const;             ///< N_p
  int angles() const;            ///< N·N_φ of the outermost ring
  std::size_t points() const;    ///< polar points per slice, all rings
  std::size_t products() const;  ///< N×N matrix products per multiply (Σ over rings of N_φ)
  double radialStep() const;     ///< Δρ in rad/m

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
