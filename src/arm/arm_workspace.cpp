#include "dmg/arm/arm_workspace.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "dmg/arm/arm_split.hpp"
#include "dmg/arm/segment_density.hpp"

namespace dmg {

const char* toString(ReachMode mode) {
  switch (mode) {
    case ReachMode::Support: return "support";
    case ReachMode::Boundary: return "boundary";
    case ReachMode::Threshold: break;
  }
  return "threshold";
}

ArmSegment bruteForceArm(const Arm& arm) {
  ArmSegment joined = joinedSegment(arm);
  if (!joined.bruteForceFeasible())
    throw std::invalid_argument("the whole arm has " + configurationsText(joined) +
                                ", more than the brute-force limit 2^32 = 4294967296");
  return joined;
}

ArmWorkspace armWorkspace(const Arm& arm, const GridSpec& grid, WorkspaceMethod method,
                          bool boundary, const ArmDensityOptions& options) {
  ArmWorkspace w;
  if (method == WorkspaceMethod::Brute) {
    const ArmSegment joined = bruteForceArm(arm);
    BinningStats bs;
    const auto t0 = std::chrono::steady_clock::now();
    w.density = bruteForceDensity<float>(joined, grid, options.threads, &bs);
    w.stats.bruteForceSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    w.stats.configurations = bs.configurations;
    w.stats.dropped = bs.dropped;
    w.stats.bruteForceSegments = 1;
    w.reach = supportIndicator(w.density);
    w.reachMode = ReachMode::Support;
  } else {
    w.density = armDensity<float>(arm, grid, options, &w.stats);
    if (boundary) {
      w.reach = armReachableSet<float>(arm, grid, options, &w.boundary);
      w.reachMode = ReachMode::Boundary;
    } else {  // the density's support above the boundary mode's noise threshold
      float maxValue = 0;
      for (float v : w.density.values()) maxValue = std::max(maxValue, v);
      w.reach = Field<float>(grid);
      for (std::size_t i = 0; i < w.density.size(); ++i)
        w.reach.data()[i] =
            w.density.data()[i] > options.boundaryThreshold * maxValue ? 1.0f : 0.0f;
      w.reachMode = ReachMode::Threshold;
    }
  }
  for (float v : w.reach.values()) w.reachable += v > 0;
  return w;
}

}  // namespace dmg
