// Workspace densities of discretely actuated arms (Kyatkin & Chirikjian 1999, §1.2, §4.2–4.3;
// docs/conventions.md §2).
//
// The workspace density of a segment with K^m configurations is, per grid sample, the number
// of configurations whose end frame lands in the sample's bin divided by the sample's volume
// cell²·2π/N, so its mass is K^m when the grid covers the reach. A whole arm's density is the
// G_N convolution W₁ * W₂ * … of its segments' densities (base first); that lives elsewhere.
//
// Binning of an end frame (x, y, θ) on a GridSpec (bins centred on the samples):
//   ix = round((x − originX) / cell),  iy = round((y − originY) / cell),
//   j  = round(θ · N / 2π) mod N,
// where round(v) = ⌊v + ½ + kBinTieTolerance⌋ (round half up; the tolerance, in bin units,
// keeps rounding noise in sums of exact values — e.g. revolute stops 2πk/K with K a multiple
// of 2N — from splitting a tie). Frames with ix ∉ [0, nx) or iy ∉ [0, ny) are outside the
// grid: dropped and counted.
#pragma once

#include <cstdint>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/core/grid.hpp"

namespace dmg {

/// Tie tolerance of the binning rule, in units of one bin.
constexpr double kBinTieTolerance = 1e-9;

/// The bin of `g` on `grid` (rule above); false when g lies outside the grid's x–y box.
bool binPose(const GridSpec& grid, const Pose2& g, int& ix, int& iy, int& j);

/// Default number of orientations: the common stop count K when every segment is revolute
/// with the same K (so stops land on samples), else 10 (the paper's VGT grid).
int defaultOrientations(const Arm& arm);

/// A grid centred on the base (cell (nx/2, ny/2) at the origin, nx = ny odd) whose box covers
/// the reach (ArmSegment::reach, a bound on the distance of any end frame) plus a margin of
/// 2 cells. cell <= 0 picks reach/62 (129 cells across); orientations == 0 picks
/// defaultOrientations(). Throws std::invalid_argument for non-finite cell, orientations < 0
/// or a grid of more than 2^31 samples. For a whole arm use the Arm overload: every
/// segment's density must live on the whole arm's grid before they are convolved.
GridSpec reachGrid(const ArmSegment& segment, double cell = 0, int orientations = 0);
GridSpec reachGrid(const Arm& arm, double cell = 0, int orientations = 0);

/// What a density computation saw.
struct BinningStats {
  std::uint64_t configurations = 0;  ///< configurations enumerated or sampled
  std::uint64_t dropped = 0;         ///< of those, end frames outside the grid's x–y box
};

/// Number of configurations per bin (grid layout), by exhaustive enumeration of all K^m
/// configurations on `threads` threads (0: all hardware threads). Throws
/// std::invalid_argument when K^m > kMaxBruteForceConfigurations.
std::vector<std::uint64_t> bruteForceCounts(const ArmSegment& segment, const GridSpec& grid,
                                            unsigned threads = 0, BinningStats* stats = nullptr);

/// The brute-force workspace density: bruteForceCounts / cellVolume.
template <class T>
Field<T> bruteForceDensity(const ArmSegment& segment, const GridSpec& grid, unsigned threads = 0,
                           BinningStats* stats = nullptr);

/// A Monte Carlo estimate of the workspace density from `samples` configurations drawn
/// uniformly (each module's state independent and uniform), binned the same way and scaled
/// by K^m / samples / cellVolume, so its mass estimates K^m times the fraction of end frames
/// landing in the grid. Deterministic for a given seed, and independent of the thread count
/// (the samples are drawn in fixed blocks, each with its own generator seeded from `seed`
/// and the block index). The Arm overload samples the whole arm, so it is a reference for
/// the convolution of segment densities.
template <class T>
Field<T> monteCarloDensity(const ArmSegment& segment, const GridSpec& grid, std::uint64_t samples,
                           std::uint64_t seed, unsigned threads = 0, BinningStats* stats = nullptr);
template <class T>
Field<T> monteCarloDensity(const Arm& arm, const GridSpec& grid, std::uint64_t samples,
                           std::uint64_t seed, unsigned threads = 0, BinningStats* stats = nullptr);

/// The paper's boundary mode (§4.2): `value` where density > 0, else 0.
template <class T>
Field<T> supportIndicator(const Field<T>& density, T value = T(1));

}  // namespace dmg
