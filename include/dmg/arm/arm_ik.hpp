// Inverse kinematics of discretely actuated arms with workspace densities (Ebert-Uphoff &
// Chirikjian, ICRA 1996; Kyatkin & Chirikjian 1999 §1.2): to reach a goal frame g*, the
// segments' states are chosen from the base outwards; segment i's configuration c is weighted
// by the density of the rest of the arm (segments i+1..s, the "tail") at the frame still left
// to reach, (g₁⋯gᵢ(c))⁻¹ g*, and the last segment picks its best configuration exactly.
//
// The tail densities W_{i+1..s} (i = 1..s−1) are computed once with the convolution machinery
// (convolved_density.hpp) on a grid covering the tail's reach, and cached on disk beside the arm
// file with the grid file's integrity rules (magic, version, arm digest, checksum; a stale or
// corrupt cache is rebuilt, never trusted). File format: docs/formats.md#dmgt.
//
// Thread safety: a DensityIkSampler is immutable after construction; every const member may be
// called from several threads at once (each call brings its own random generator). sample()
// keeps, per thread, the base segment's weights for the last goal it saw (they depend on the
// goal alone): further samples at that goal skip the base segment's pass of lookups, which
// is most of the cost of a sample (bench/bench_arm_ik.cpp). Results do not depend on it.
//
// Tail grids (measured in bench_arm_ik --explore on the paper's arms; the numbers:
// docs/results.md#ik): blurring the tails never helped; trilinear and nearest lookups are
// within noise of each other at the default cell (reach/62); a finer cell helps, most on the
// revolute arm, for a longer tail build and slower lookups.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dmg/arm/arm.hpp"
#include "dmg/core/grid.hpp"

namespace dmg {

/// How a tail density is read at a remaining frame (measured in bench/bench_arm_ik.cpp).
enum class IkLookup {
  Trilinear,  ///< Field::sample: trilinear between sample centres, θ wraps
  Nearest,    ///< the value of the sample whose bin holds the frame (segment_density.hpp's rule)
};

/// Each segment is enumerated whole, once per sample: more configurations than this (2^24)
/// per segment are refused (split the arm).
constexpr double kMaxIkSegmentConfigurations = 16777216.0;

struct IkOptions {
  double cell = 0;        ///< tail-density grid cell; 0 = reach / 62 (as reachGrid)
  int orientations = 0;   ///< 0 = defaultOrientations(arm)
  std::string cachePath;  ///< "" = no disk cache; see defaultTailCachePath()
  unsigned threads = 0;
  bool progress = true;  ///< progress bar on a TTY while the tails are computed
  IkLookup lookup = IkLookup::Trilinear;
  /// Gaussian σ, in cells, of a blur of each tail slice in x–y before lookups (0: none). Only
  /// the weights see it; reachable() uses the unblurred support.
  double smoothing = 0;
};

/// One configuration of the whole arm and how well it reaches the goal.
struct IkSample {
  std::vector<int> states;      ///< one state per module, base first (Arm::forward's input)
  Pose2 frame;                  ///< Arm::forward(states)
  double positionError = 0;     ///< |frame.xy − goal.xy|
  double orientationError = 0;  ///< |wrapAngle(frame.θ − goal.θ)|
};

class DensityIkSampler {
 public:
  /// Computes (or loads from options.cachePath) the tail densities. The arm must have at least
  /// one segment; each segment is enumerated, so each must be brute-force feasible.
  DensityIkSampler(const Arm& arm, const IkOptions& options = {});
  ~DensityIkSampler();
  DensityIkSampler(DensityIkSampler&&) noexcept;
  DensityIkSampler& operator=(DensityIkSampler&&) noexcept;

  const Arm& arm() const;

  /// A configuration drawn segment by segment in proportion to the tail density at the
  /// remaining frame; the last segment's configuration is the best one exactly (smallest
  /// position error + orientationWeight·orientation error).
  IkSample sample(const Pose2& goal, std::mt19937_64& rng) const;
  /// The k best configurations found: each segment but the last takes its k highest-density
  /// configurations (beam search), the last segment is solved exactly; sorted best first.
  std::vector<IkSample> best(const Pose2& goal, int k) const;
  /// False when no configuration of the first segments leaves a remaining frame with
  /// positive tail density within the tolerances — the goal is unreachable — and, for a
  /// one-segment arm, when the best configuration misses the tolerances.
  bool reachable(const Pose2& goal, double positionTolerance, double orientationTolerance) const;

  /// The weight of orientation error (radians) against position error (metres) in "best":
  /// the arm's reach / π, so a half turn weighs as much as the whole reach.
  double orientationWeight() const;

  /// Whether the tails came from the cache file.
  bool loadedFromCache() const;
  /// "" when there is no cache path or the cache was read or written without trouble; else
  /// why it was not used or not written (the file's own message: corrupt, stale, unwritable).
  const std::string& cacheStatus() const;
  /// Seconds spent computing (or loading) the tail densities in the constructor.
  double tailSeconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `<arm file>.tails-<cell>-<N>.dmgt`; for an arm cut at run time by `split` (the loader's
/// override of the file's split), `<arm file>.split-6-6.tails-<cell>-<N>.dmgt`, since other
/// segments have other tails.
std::string defaultTailCachePath(const std::string& armPath, double cell, int orientations,
                                 const std::vector<int>& split = {});

}  // namespace dmg
