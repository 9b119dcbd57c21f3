// The polar sampling of a padded FFT frame's spectrum, and the bilinear taps between it and
// the half spectrum of a real 2-D FFT (private header). Shared by the DMG Fourier transform
// (fourier.cpp) and the paper's C-space method (cspace_dmg.cpp).
//
// Polar points: radii ρ_k = k·Δρ (k = 0..radii−1) times angles ψ_t = 2πt/angles with
// angles = N·N_φ, stored at k·angles + t. Half-spectrum bins: row·halfX + col of the
// frameY × (frameX/2 + 1) output of an r2c FFT, row frequencies signed (row > frameY/2 is
// negative).
#pragma once

#include <cstdint>
#include <vector>

namespace dmg::detail {

/// One corner of a bilinear interpolation: a value of the source array, its weight, and
/// (for the half spectrum) whether it stands for the conjugate of a mirrored frequency.
template <class T>
struct Tap {
  std::int32_t index;
  T weight;
  bool conjugate;
};

struct PolarGrid {
  int frameX = 0, frameY = 0, halfX = 0;
  double cell = 1;
  int nphi = 0, radii = 0, angles = 0;
  double dRho = 0;

  /// nphi == 0 chooses N·N_φ >= π·max(frame) (the polar angular step at the Nyquist radius
  /// at most one frequency step; N·N_φ even so that −p is a polar point); nradii == 0 reaches
  /// the corner of the frequency square so the inverse never extrapolates.
  static PolarGrid make(int frameX, int frameY, double cell, int orientations, int nphi,
                        double radialOversampling, int nradii);

  double px(int kx) const;                 ///< angular frequency of column kx (rad/m)
  double py(int ky) const;                 ///< of signed row frequency ky
  int rowFrequency(int row) const { return row <= frameY / 2 ? row : row - frameY; }
  std::size_t points() const { return static_cast<std::size_t>(radii) * angles; }
  std::size_t bins() const { return static_cast<std::size_t>(frameY) * halfX; }
  /// The frequency vector of polar point (k, t).
  void polarPoint(int k, int t, double& qx, double& qy) const;
};

/// The 4 taps of polar point (k, t) into the half spectrum; frequencies beyond Nyquist get
/// weight 0 (band-limited functions: no aliased value is ever interpolated).
template <class T>
void polarPointTaps(const PolarGrid& g, int k, int t, Tap<T> taps[4]);

/// polarPointTaps for every polar point, at [(k·angles + t)·4 + c].
template <class T>
std::vector<Tap<T>> polarFromSpectrumTaps(const PolarGrid& g);

/// 4 taps per half-spectrum bin into the polar points (index k·angles + t). Bins beyond the
/// last radius (only with a user-chosen number of radii) get weight 0.
template <class T>
std::vector<Tap<T>> spectrumFromPolarTaps(const PolarGrid& g);

}  // namespace dmg::detail
