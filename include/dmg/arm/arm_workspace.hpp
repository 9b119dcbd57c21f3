// An arm's workspace as `dmg workspace` computes it: the density W(g) and the set of frames
// the arm reaches, by convolution of the segments' brute-force densities (convolved_density.hpp)
// or by brute force of the whole arm (segment_density.hpp).
#pragma once

#include <cstddef>

#include "dmg/arm/arm.hpp"
#include "dmg/arm/convolved_density.hpp"
#include "dmg/core/grid.hpp"

namespace dmg {

enum class WorkspaceMethod {
  Convolve,  ///< segments by brute force, the arm by convolution on G_N (armDensity)
  Brute,     ///< the whole arm by brute force (joinedSegment): exact, for small arms
};

/// How the reachable set was found.
enum class ReachMode {
  Support,    ///< Brute: the density's support, exact (brute force has no noise)
  Boundary,   ///< the paper's boundary mode (armReachableSet)
  Threshold,  ///< the density above options.boundaryThreshold times its maximum
};
const char* toString(ReachMode mode);  ///< "support", "boundary", "threshold"

struct ArmWorkspace {
  Field<float> density;
  Field<float> reach;  ///< 1 on the samples the arm reaches, 0 elsewhere
  ReachMode reachMode = ReachMode::Threshold;
  std::size_t reachable = 0;  ///< samples of `reach` set
  ArmDensityStats stats;      ///< the density's (Brute: one brute-force segment)
  ArmDensityStats boundary;   ///< the boundary mode's, when it ran
};

/// The workspace on `grid` (normally reachGrid(arm)). `boundary` asks for the boundary mode's
/// set with the convolution method (Brute always gives the exact support). Throws
/// std::invalid_argument for Brute when the segments are not of one kind or the whole arm
/// has more than kMaxBruteForceConfigurations configurations.
ArmWorkspace armWorkspace(const Arm& arm, const GridSpec& grid, WorkspaceMethod method,
                          bool boundary = false, const ArmDensityOptions& options = {});

/// The whole arm as one brute-force segment (joinedSegment), or std::invalid_argument saying
/// why it cannot be: segments of different kinds, or its size beyond the brute-force limit.
ArmSegment bruteForceArm(const Arm& arm);

}  // namespace dmg
