// What the grid build (cspace_build.cpp) and the grid update (grid_update.cpp) share (private
// header): the plan of a build, the robot's kernel rasters per orientation, the thresholds of
// the class rules (cspace.hpp) and the obstacles' thresholded rasters. The update gives a
// rebuild's classes only because it uses these same functions on the same inputs.
#pragma once

#include <vector>

#include "dmg/cspace/cspace.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/world.hpp"
#include "transform/detail/ring_grid.hpp"

namespace dmg::detail {

/// The three pairs of coverage thresholds whose sum exceeds 1 (cspace.hpp, collision):
/// index 0 = (obstacle, eroded robot) both > ½, 1 = obstacle full and robot touched,
/// 2 = obstacle touched and robot full.
inline constexpr double kHalf = 0.5 + kTouchedCoverage;
struct CoveragePair {
  double obstacle, robot;
};
inline constexpr CoveragePair kCollisionPairs[3] = {
    {kHalf, kHalf}, {kFullCoverage, kTouchedCoverage}, {kTouchedCoverage, kFullCoverage}};

/// Everything about a build that follows from the inputs before anything big is allocated.
struct Plan {
  GridSpec grid;
  CspaceBuildInfo info;
  PolygonSet robot, inner, dilated, eroded;  // body frame
  int pad = 0;                               // kernel half-width in pixels
  PixelFrame frame;        // obstacle raster = FFT frame (grid + pad on each side, good sizes)
  PixelFrame kernel;       // (2·pad + 1)² pixels centred on the reference point
  detail::RingGrid polar;  // Dmg only
  unsigned threads = 1;
};

/// Checks the options and derives the plan (throws std::invalid_argument naming the option).
/// Sample (ix, iy)'s kernel window is frame pixels [ix, ix + 2·pad] × [iy, iy + 2·pad].
Plan makePlan(const World& world, const Robot& robot, const Box2& bounds, const CspaceOptions& o);

/// The robot's rasters at one orientation, on the kernel frame.
struct KernelRasters {
  std::vector<double> weighted;   // rim-weighted coverage (eq. 1's f₂)
  std::vector<double> touched;    // dilated robot: 1 where coverage > kTouchedCoverage
  std::vector<double> eroded[3];  // eroded robot thresholded as kCollisionPairs[i].robot
};

/// The robot's rim-weighted coverage at θ on the kernel frame.
std::vector<double> weightedRaster(const Plan& p, double theta, const CspaceOptions& o);
KernelRasters kernelRasters(const Plan& p, double theta, const CspaceOptions& o);

/// 1 where the coverage is above `above`, else 0.
std::vector<double> thresholded(std::vector<double> coverage, double above);

/// The obstacles' touched raster: coverage above kTouchedCoverage, and every pixel that holds
/// an obstacle vertex (closed pixels: a vertex on a pixel's side marks the pixel its centre is
/// nearest to). The vertices are what make the free test see an obstacle whose whole area is
/// below kTouchedCoverage of a pixel (a 1 m post on a 30 km cell): cspace.hpp, case A.
std::vector<double> touchedObstacles(const std::vector<double>& coverage,
                                     const PolygonSet& obstacles, const PixelFrame& frame);

/// The pixel of `frame` that the vertex rule of touchedObstacles marks for v, if inside: false
/// otherwise. The one definition of that rule (the update marks vertices row by row).
bool vertexPixel(const Point2& v, const PixelFrame& frame, int& ix, int& iy);

}  // namespace dmg::detail
