// The orientation slice nearest to an angle: the one rule behind OverlapGrid::nearestSample
// (every grid lookup, the validity checkers' hot path) and nearestSlice (dmg render), so that
// a θ picks the same slice in a picture as in a query.
#pragma once

#include <cmath>

#include "dmg/core/grid.hpp"

namespace dmg {

/// The j in [0, N) whose θ_j = 2πj/N is nearest to `theta` (radians, any finite value: taken
/// mod 2π), ties rounding up (θ = (j + ½)·2π/N gives j + 1 mod N, as far as θ·N/2π rounds to
/// that tie). Non-finite θ gives 0 (callers that must refuse it test it first).
inline int nearestOrientation(const GridSpec& g, double theta) {
  const double n = g.orientations;
  // θ in orientation steps, + ½ so that floor rounds to nearest, reduced mod N by floor
  // (cheaper than fmod): exact to an ulp while |t| < 2^52; beyond, fmod (exact) is used, θ
  // itself then no longer resolving a turn. Within an ulp of a tie either neighbour may result.
  const double t = theta * (n / kTwoPi) + 0.5;
  if (!std::isfinite(t)) return 0;
  const double r = std::abs(t) < 4.5e15 ? t - n * std::floor(t / n) : std::fmod(t, n);
  // r in [−ulp, N + ulp] (floor) or (−N, N) (fmod): one correction brings the slice into [0, N).
  int j = static_cast<int>(std::floor(r));
  if (j < 0) j += g.orientations;
  if (j >= g.orientations) j -= g.orientations;
  return j;
}

}  // namespace dmg
