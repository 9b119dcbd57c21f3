// The orientation slice nearest to an angle: the one rule behind OverlapGrid::nearestSample
// (every grid lookup, the validity checkers' hot path) and nearestSlice (dmg render), so that
// a θ picks the same slice in a picture as in a query.
#pragma once

#include <algorithm>
#include <cmath>

#include "dmg/core/grid.hpp"

namespace dmg {

/// The j in [0, N) whose θ_j = 2πj/N is nearest to `theta` (radians, any finite value: taken
/// mod 2π), ties rounding up (θ = (j + ½)·2π/N gives j + 1 mod N, as far as θ·N/2π rounds to
/// that tie; within an ulp of a tie either neighbour may result). Non-finite θ gives 0
/// (callers that must refuse it test it first).
inline int nearestOrientation(const GridSpec& g, double theta) {
  const double n = g.orientations;
  // θ in orientation steps, + ½ so that truncation rounds to nearest, reduced mod N by floor
  // (cheaper than fmod; this is every grid lookup's path): exact to an ulp while |t| < 2^52,
  // beyond which fmod (exact) is used, θ itself then no longer resolving a slice.
  const double t = theta * (n / kTwoPi) + 0.5;
  double r;
  if (std::abs(t) < 4.5e15)
    r = t - n * std::floor(t / n);  // in [−ulp, N + ulp]
  else if (std::isfinite(t))
    r = std::fmod(std::fmod(t, n) + n, n);  // in [0, N)
  else
    return 0;
  // Truncation is floor but for an r within an ulp below 0, and r may round up to N: both are
  // ties of slices N − 1 and 0 (either is as near), answered 0 and N − 1.
  return std::min(g.orientations - 1, static_cast<int>(r));
}

}  // namespace dmg
