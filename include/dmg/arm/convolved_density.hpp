// Whole-arm workspace densities by convolution on G_N, and the paper's boundary mode
// (Kyatkin & Chirikjian 1999, §4.2–4.3; docs/conventions.md §2).
//
// Density. Every segment's brute-force density is computed on the whole arm's grid (the
// segments' densities must share one grid to be convolved), and the arm's density is
//   W = W₁ * W₂ * … * W_s        (base first: the group is not commutative).
// The chain is evaluated in Fourier space with one DmgFourier object: each distinct segment
// is transformed once (eq. 11), the spectra are multiplied as N×N matrices (eq. 14) in
// base-first order, and one inverse (eq. 12) brings the result back. Only the first and last
// interpolation of the method are paid, whatever the number of segments: the intermediate
// products never leave the polar grid. That is exact algebra, not an approximation: the
// padded FFT frame of the transform is periodic, and since the grid covers the whole arm's
// reach every intermediate product's support fits in the grid, so nothing wraps around.
//
// Doubling. A run of m identical consecutive segments (same type and parameters) has density
// W^m, computed by repeated squaring, W₂ₖ = Wₖ * Wₖ: ⌊log₂ m⌋ squarings plus one product per
// further set bit of m, instead of m − 1 products. Powers of one W commute with each other
// (associativity), so inside a run the order of the factors is free; between runs the
// base-first order is kept. In exact arithmetic the result equals the sequential product;
// in floating point the two differ only by the rounding of the matrix products.
//
// Scaling. Each factor enters normalised to unit mass (divided by its configuration count)
// and the result is multiplied by the arm's configuration count at the end, so the spectra
// stay O(1) however many configurations the arm has (8^72 would overflow float).
//
// Boundary mode (paper §4.2, Fig. 6). Each segment's support indicator (1 where its density is
// > 0) is convolved with the next one's and the result is thresholded back to an indicator
// after every convolution ("the density function could be redefined after each convolution
// so as to be constant on the composite segment's workspace", §4.2), identical runs again by
// doubling. The exact convolution of two indicators is, at a sample, the measure of the ways
// to reach it: ≥ 0, and 0 off the reachable set. The DMG output adds interpolation noise of
// either sign (the paper's "oscillations"). Two choices, both measured on the small arms of
// tests/arm/test_convolved_density.cpp and on the paper's arms in bench/bench_workspace.cpp (the
// numbers: docs/results.md#arm-densities):
//  * Threshold: reachable where the convolution exceeds kBoundaryThreshold = 5e-3 of its
//    maximum (the low end of the paper's ε = 0.005–0.035). Far from the reachable set the
//    output's noise is of the order of this threshold, so a lower one marks noise as
//    reachable, while a higher one drops the rim and coverage falls.
//  * Dilation by one cell (3×3, per slice) after each threshold: the convolution is sampled at
//    cell centres, brute force marks any cell whose box a frame lands in. Without it part of
//    the brute-force cells, all on the rim, are missed.
// The result covers nearly all the samples brute force of the joined arm occupies (a little
// less for VGT on C₁₀: its rotation bins are 36° wide, and the convolution rotates the upper
// segment by the bin's angle, not the frame's), and marks a rim of further samples around
// them; on the paper's arms it marks nearly all the Monte Carlo-occupied samples.
#pragma once

#include <cstdint>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/segment_density.hpp"
#include "dmg/core/grid.hpp"
#include "dmg/core/progress.hpp"
#include "dmg/transform/fourier.hpp"

namespace dmg {

/// Reachable when the convolved indicator exceeds this fraction of its maximum (see above).
constexpr double kBoundaryThreshold = 5e-3;

struct ArmDensityOptions {
  /// The transform's defaults (padding 2, cubic interpolation): the density of an arm fills
  /// its reach grid, and at these options the convolution keeps its mass to within 0.1%
  /// (docs/results.md#arm-densities). Any padding >= 2 keeps the chain free of wrap-around.
  FourierOptions fourier;
  bool doubling = true;  ///< false multiplies identical segments one by one
  double boundaryThreshold = kBoundaryThreshold;  ///< boundary mode, fraction of the maximum
  unsigned threads = 0;  ///< brute force and transform; 0: all hardware threads
  bool progress = true;  ///< a progress bar on stderr when it is a terminal
};

/// What a whole-arm computation did.
struct ArmDensityStats {
  long double configurations = 0;  ///< of the whole arm (Π over segments)
  long double dropped = 0;         ///< whole-arm configurations lost because a segment's
                                   ///< end frame fell outside the grid (0 on reachGrid)
  int bruteForceSegments = 0;      ///< distinct segments computed by brute force
  int convolutions = 0;            ///< spectral products (density) or convolutions (boundary)
  double bruteForceSeconds = 0;
  double convolutionSeconds = 0;  ///< transform plan, forward, products and inverse
  double maxValue = 0;            ///< boundary mode: maximum of the last convolution
  double minValue = 0;            ///< boundary mode: its minimum (noise; exact value ≥ 0)
  double noise = 0;               ///< boundary mode: max over convolutions of −min/max
};

/// Consecutive identical segments of an arm: (first segment index, count), base first.
struct SegmentRun {
  std::size_t first = 0;
  int count = 0;
};
std::vector<SegmentRun> segmentRuns(const Arm& arm);

/// Same type and parameters (modules, l_min, l_max, s; or stops and links), so the same
/// density.
bool sameSegment(const ArmSegment& a, const ArmSegment& b);

/// The arm's workspace density W₁ * W₂ * … on `grid` (reachGrid(arm) unless the caller has
/// a reason: a grid smaller than the reach drops configurations, counted in stats.dropped).
/// Mass ≈ the configuration count (less what the transform's interpolation smears beyond
/// the grid). Throws std::invalid_argument for an arm without segments or a segment too
/// large for brute force.
template <class T>
Field<T> armDensity(const Arm& arm, const GridSpec& grid, const ArmDensityOptions& options = {},
                    ArmDensityStats* stats = nullptr);
template <class T>
Field<T> armDensity(const Arm& arm) {
  return armDensity<T>(arm, reachGrid(arm));
}

/// Boundary mode: 1 on the samples the arm reaches (thresholded and dilated convolution of the
/// segments' support indicators, see above), 0 elsewhere. A one-segment arm gives its support.
template <class T>
Field<T> armReachableSet(const Arm& arm, const GridSpec& grid,
                         const ArmDensityOptions& options = {}, ArmDensityStats* stats = nullptr);

/// The spectral chain on its own, for densities computed elsewhere: Π factors[i]^counts[i]
/// (base first) by the method above, each factor multiplied by `scales[i]` on the way in
/// (use it to normalise) — the caller rescales the result. All factors live on
/// transform.grid(). `convolutions` (optional) receives the number of spectral products;
/// `progress` (optional) advances once per forward transform and per product.
template <class T>
Field<T> convolveChain(const DmgFourier<T>& transform, const std::vector<const Field<T>*>& factors,
                       const std::vector<int>& counts, const std::vector<double>& scales,
                       bool doubling = true, int* convolutions = nullptr,
                       Progress* progress = nullptr);

/// The whole arm as one segment when every segment has the same type and state parameters
/// (VGT: l_min, l_max, s; revolute: stops), for brute force of the joined arm. Throws
/// std::invalid_argument otherwise.
ArmSegment joinedSegment(const Arm& arm);

}  // namespace dmg
