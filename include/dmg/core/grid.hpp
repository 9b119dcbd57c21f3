// Functions on the discrete motion group G_N = R² ⋊ C_N sampled on a grid.
//
// Conventions (docs/conventions.md §1–2, fixed for the whole library):
//  * A group element g = (x, y, θ) rotates by θ, then translates by (x, y).
//  * C_N keeps θ_j = 2πj/N, j = 0..N−1; index arithmetic on j is mod N.
//  * A grid is nx × ny square cells of side `cell` metres whose cell (0, 0) centre is the
//    world point (originX, originY), times N orientations. Values are stored slice by slice,
//    index (j·ny + iy)·nx + ix, so each orientation is one contiguous row-major image.
//  * The measure is dx dy dθ with θ ∈ [0, 2π): ∫f = (2π/N) Σ_j Σ_cells f · cell².
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/core/se2.hpp"

namespace dmg {

/// j mod n in [0, n) for any integer j and n > 0: C_N's index arithmetic (j = −1 is n − 1).
/// C++'s % keeps the sign of j, hence the one place that corrects it.
inline int wrapIndex(long long j, int n) {
  const long long r = j % n;
  return static_cast<int>(r < 0 ? r + n : r);
}

/// The sampling of a function on G_N: translations on a regular grid times N rotations.
struct GridSpec {
  int nx = 0;            ///< cells along x
  int ny = 0;            ///< cells along y
  int orientations = 1;  ///< N, the order of the rotation group C_N
  double cell = 1.0;     ///< h, the side of a square cell in metres
  double originX = 0.0;  ///< world x of the centre of cell (0, 0)
  double originY = 0.0;  ///< world y of the centre of cell (0, 0)

  /// A grid whose cell (nx/2, ny/2) (integer division) is centred on the world origin.
  static GridSpec centered(int nx, int ny, int orientations, double cell);

  /// Throws std::invalid_argument naming the field when the spec is unusable
  /// (non-positive sizes or cell, non-finite origin, more than 2^31 samples).
  void validate() const;

  std::size_t sliceSize() const { return static_cast<std::size_t>(nx) * ny; }
  std::size_t size() const { return sliceSize() * orientations; }
  std::size_t index(int ix, int iy, int j) const {
    return (static_cast<std::size_t>(j) * ny + iy) * nx + ix;
  }
  double x(int ix) const { return originX + cell * ix; }
  double y(int iy) const { return originY + cell * iy; }
  double theta(int j) const { return kTwoPi * j / orientations; }
  /// The orientation index j mod N in [0, N) (wrapIndex): j and j + kN are one rotation.
  int wrapOrientation(long long j) const { return wrapIndex(j, orientations); }
  /// The Haar volume of one sample: cell² · 2π/N.
  double cellVolume() const { return cell * cell * kTwoPi / orientations; }
  /// True when (x, y) lies in the box covered by the cells (centres ± cell/2).
  bool containsXY(double x, double y) const;

  bool operator==(const GridSpec& o) const;
  bool operator!=(const GridSpec& o) const { return !(*this == o); }
  std::string describe() const;  ///< "nx×ny×N, cell h, origin (x, y)" for messages
};

/// A real function on G_N sampled on a GridSpec. T is float (the default precision of the
/// library) or double.
template <class T>
class Field {
 public:
  using value_type = T;

  Field() = default;
  explicit Field(const GridSpec& spec, T fill = T(0));
  Field(const GridSpec& spec, std::vector<T> values);  ///< values.size() must equal spec.size()

  const GridSpec& spec() const { return spec_; }
  std::size_t size() const { return values_.size(); }
  T* data() { return values_.data(); }
  const T* data() const { return values_.data(); }
  std::vector<T>& values() { return values_; }
  const std::vector<T>& values() const { return values_; }
  T* slice(int j) { return values_.data() + spec_.sliceSize() * j; }
  const T* slice(int j) const { return values_.data() + spec_.sliceSize() * j; }

  T& operator()(int ix, int iy, int j) { return values_[spec_.index(ix, iy, j)]; }
  T operator()(int ix, int iy, int j) const { return values_[spec_.index(ix, iy, j)]; }

  /// ∫f dμ = (2π/N) Σ f · cell², accumulated in double.
  double mass() const;

  /// Trilinear interpolation between cell centres; θ wraps mod 2π. Inside the grid's box but
  /// beyond the outermost centres the value is held constant; outside the box it is 0 (every
  /// function we sample — densities, overlaps — is taken to vanish off its grid).
  T sample(double x, double y, double theta) const;

  /// Bilinear interpolation of slice j at (x, y), zero outside the box. Used to rotate slices.
  T sampleSlice(int j, double x, double y) const;

  /// Converts precision, keeping the spec.
  template <class U>
  Field<U> cast() const {
    return Field<U>(spec_, std::vector<U>(values_.begin(), values_.end()));
  }

 private:
  GridSpec spec_;
  std::vector<T> values_;
};

using FieldF = Field<float>;
using FieldD = Field<double>;

/// The paper's quadratic deviation (§4.2) of `approx` from `reference`:
/// r = Σ|f − f'|² / Σ|f|² with f the reference, both on the same grid (throws otherwise).
template <class T, class U>
double quadraticDeviation(const Field<T>& reference, const Field<U>& approx);

}  // namespace dmg
