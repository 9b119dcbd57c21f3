// Two more ways to compute the convolution of docs/conventions.md §2 on G_N, used as
// references for the DMG transform (include/dmg/transform/fourier.hpp) and offered to users
// who want them:
//
//  * convolveDirect — the direct sum of eq. (13) with our measure:
//      (f₁*f₂)(r, A_j) = (2π/N) Σ_i Σ_a cell² f₁(a, A_i) f₂(A_i⁻¹(r − a), A_{j−i}),
//    f₂ sampled between cell centres by bilinear interpolation (zero off its grid).
//    O(N² · cells²): small grids only.
//  * convolveRotate — "rotate in space" (Kavraki 1995): every slice of f₂ is resampled
//    rotated by every A_i (the same bilinear interpolation), and each pair is convolved with
//    one zero-padded 2-D FFT product: N² forward FFTs. Equal to convolveDirect up to
//    floating-point rounding and FFT wrap-around (none at padding >= 2).
//
// Both are thread-safe and use every hardware thread unless told otherwise.
#pragma once

#include "dmg/core/grid.hpp"

namespace dmg {

template <class T>
Field<T> convolveDirect(const Field<T>& f1, const Field<T>& f2, unsigned threads = 0);

/// `outputStride` s > 1 computes only the orientations j = 0, s, 2s, … (N must be a multiple
/// of s) and returns them as a field on C_{N/s}: the integral over the middle rotation still
/// uses all N samples. This is how a near-continuous reference (N = 200) is evaluated at the
/// orientations of a coarse group (C₁₀) without N² work.
template <class T>
Field<T> convolveRotate(const Field<T>& f1, const Field<T>& f2, double padding = 2.0,
                        int outputStride = 1, unsigned threads = 0);

}  // namespace dmg
