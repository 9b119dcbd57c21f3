// The answers `dmg ik` gives: density-guided samples and the beam search of DensityIkSampler
// (arm_ik.hpp) merged into one ranking.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dmg/arm/arm_ik.hpp"

namespace dmg {

struct IkSearch {
  std::vector<IkSample> results;  ///< best first, each configuration once
  double sampleSeconds = 0;       ///< all the samples
  double beamSeconds = 0;

  /// The results as a text table, a header line then one line per result: rank, position
  /// and orientation errors, frame (x, y, theta) and the states, base first.
  std::string table() const;
};

/// `samples` draws of ik.sample (one generator seeded with `seed`) and ik.best(goal, top),
/// ranked by position error + orientationWeight() · orientation error (stable: among equal
/// costs the samples first, in the order drawn), duplicates dropped, the first `top` kept.
IkSearch searchIk(const DensityIkSampler& ik, const Pose2& goal, int samples, int top,
                  std::uint64_t seed);

}  // namespace dmg
