// The polar sampling of the DMG transform (private header): rings of radius ρ_k = k·Δρ, each
// with its own number of angles N·N_φ(k), and the interpolation stencils between the rings
// and the half spectrum of a real 2-D FFT (fourier.cpp, and the C-space's `dmg` method in
// cspace_build.cpp, which rotates one robot spectrum by shifting it on the rings).
//
// Why rings of their own size: the angular step that interpolation needs is an arc length
// (about one frequency step of the frame), so the number of angles grows with the radius.
// A grid with the outer ring's angle count on every ring (the paper's) does about twice the
// matrix products for nothing.
//
// Layout of a polar spectrum of N slices (what makes each matrix product contiguous): ring
// k's values start at N·start[k]; inside, for each φ < N_φ(k), one N×N block holds
// F_s(ρ_k, ψ_t) at [n·N + s], t = n·N_φ(k) + φ (n the rotation, s the slice). So the N
// slices of one polar point are adjacent, and the matrix of eq. (14) at (k, φ) is one block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dmg/transform/fourier.hpp"

namespace dmg::detail {

using Kernel = FourierKernel;

/// Taps of one target value: `count` (source index, weight, conjugate?) triples.
template <class T>
struct Stencil {
  static constexpr int kMax = 16;
  int count = 0;
  std::int32_t index[kMax];
  T weight[kMax];
  bool conjugate[kMax];
};

struct RingGrid {
  int frameX = 0, frameY = 0, halfX = 0;
  double cell = 1;
  int orientations = 0;  ///< N
  double dRho = 0;       ///< Δρ (rad/m)
  int radii = 0;         ///< rings k = 0..radii−1
  /// Bins of the half spectrum farther than this from the origin (rad/m) are set to zero by
  /// the inverse: the spectrum beyond the last full stencil of rings is not sampled.
  double reach = 0;
  std::vector<int> nphi;           ///< N_φ(k)
  std::vector<std::size_t> start;  ///< first polar point of ring k; start[radii] = points()

  /// nphi > 0: that N_φ on every ring (the paper's grid). nphi == 0: N_φ(k) the smallest with
  /// arc step ρ_k·2π/(N·N_φ) at most (frame frequency step)/angularOversampling, and N·N_φ
  /// even (so −p is a polar point). nradii == 0: rings up to the corner of the frequency
  /// square plus a full stencil, so the inverse never extrapolates.
  static RingGrid make(int frameX, int frameY, double cell, int orientations, int nphi,
                       double radialOversampling, double angularOversampling, int nradii,
                       Kernel kernel);

  int angles(int k) const { return orientations * nphi[k]; }
  std::size_t points() const { return start.back(); }  ///< per slice
  std::size_t bins() const { return static_cast<std::size_t>(frameY) * halfX; }
  std::size_t products() const;  ///< Σ_k N_φ(k): N×N matrix products per multiplication
  int maxNphi() const;
  /// Where slice s of polar point (k, t) sits in the blocked layout (header comment).
  std::size_t offset(int k, int t, int s) const {
    const int n = t / nphi[k], phi = t % nphi[k];
    return (start[k] + static_cast<std::size_t>(phi) * orientations + n) * orientations + s;
  }
  double px(int kx) const;  ///< angular frequency of column kx (rad/m)
  double py(int ky) const;  ///< of signed row frequency ky
  int rowFrequency(int row) const { return row <= frameY / 2 ? row : row - frameY; }
  void polarPoint(int k, int t, double& qx, double& qy) const;
};

/// The taps of polar point (k, t) into the half spectrum (bin indices; beyond Nyquist none;
/// negative x frequencies as conjugates).
template <class T>
void polarPointStencil(const RingGrid& g, Kernel kernel, int k, int t, Stencil<T>& s);

/// The taps of half-spectrum bin (row, col) into the polar points, as slots offset(k, t, 0)/N
/// (the N slices of a slot are adjacent; slot % N is the rotation n of t = n·N_φ(k) + φ, since
/// every ring starts at a multiple of N). None beyond `reach`.
template <class T>
void binStencil(const RingGrid& g, Kernel kernel, int row, int col, Stencil<T>& s);

/// polarPointStencil for every polar point p = start[k] + t (ring order).
template <class T>
std::vector<Stencil<T>> spectrumToPolar(const RingGrid& g, Kernel kernel);

/// binStencil for every half-spectrum bin b = row·halfX + col.
template <class T>
std::vector<Stencil<T>> polarToSpectrum(const RingGrid& g, Kernel kernel);

}  // namespace dmg::detail
