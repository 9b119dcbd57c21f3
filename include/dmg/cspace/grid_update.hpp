// Updating an SE(2) class grid where the map changed, with the classes a full rebuild gives.
//
// GridUpdater holds, besides the grid, what the build derived from its inputs: the build's plan
// (cspace_build.cpp, re-derived from the grid's GridSpec and CspaceBuildInfo), per orientation
// the robot's touched kernel and its three eroded kernels as bit rows, the current world's
// binary obstacle rasters over the FFT frame (Touched, Half, Full; cspace.hpp) as bitsets, and
// the current world's polygons with a hash each. update(newWorld) returns a NEW grid (the
// classes are copied: readers of the old grid are never disturbed) whose classes are, byte for
// byte, those of buildOverlapGrid(newWorld, robot, bounds, the same options).
//
// Why the result equals a rebuild:
//  1. A sample's class is a function of two exact integer counts (cspace.hpp, "Classes"):
//     T = Σ Touched(ix + u, iy + v)·touched_j(u, v) and C = Σ_i Σ PairObstacle_i·eroded_i,j
//     over the kernel window u, v ∈ [0, 2·pad] — Free iff T = 0, else Collision iff C >= 1,
//     else Band. The build's FFTs round to exactly these integers (cspace_build.cpp,
//     packingBase), and its Direct method sums them. Here T >= 1 and C >= 1 are decided on
//     the same 0/1 rasters as "some set kernel pixel lies on a set obstacle pixel", which is
//     the same predicate: for 64 consecutive samples at once, each kernel row as runs of set
//     pixels, a run of length L meeting the obstacle row at sample ix0 + t iff bit t of the
//     OR of the row's window shifted by 0 .. L − 1 is set (grid_update.cpp, blockHits).
//     The kernels are the build's own (detail::kernelRasters on the re-derived plan, checked
//     to give the grid's GridSpec, margin and dilation).
//  2. The obstacle rasters are binary functions of the coverage (and of the vertex marks), so
//     a class can change only at a sample whose window meets a pixel where one of them
//     changed; every such sample (window = the bounding box of its orientation's kernels) is
//     recomputed, every other keeps its class.
//  3. The changed pixels are found exactly: the polygons removed and added are the multiset
//     difference of the two worlds (64-bit hash per polygon, confirmed by comparing the
//     coordinates bit for bit). Polygons kept but reordered relative to each other (outside a
//     longest increasing subsequence of their old positions) count as removed and added,
//     since a pixel's coverage is a floating-point sum in polygon order (equal copies of a
//     polygon are matched first to first, so a copy inserted before another can make one more
//     count as moved: more rows re-rasterized, the same result). Only rows that a
//     removed or added polygon's box can reach (± 1 row for the vertex rule, whose rounding
//     differs from the rasterizer's) can change: every other row gets contributions from the
//     same kept polygons in the same order, hence the same bits. Those rows are re-rasterized
//     with rasterizeCoverageRows from the new world's polygons that reach them, in the new
//     world's order, which is bit-identical to the full raster of the new world
//     (geometry.hpp), then thresholded and vertex-marked by the build's rules and diffed
//     against the stored bitsets.
//  4. The block summaries (cspace_storage.hpp) are recomputed for exactly the blocks holding a
//     sample whose class changed (the fine 4³ blocks, then the coarse 16³ blocks above them),
//     by summarize()'s rule: a block's code is its samples' class when they all agree, Band
//     otherwise; every other block's samples are unchanged.
// Tested byte for byte against buildOverlapGrid of the new world
// (tests/cspace/test_grid_update.cpp).
//
// Refused (std::invalid_argument): grids that hold overlap values c — c is a float made by
// FFTs over the whole frame, whose rounding depends on every pixel, so a local update could
// not reproduce a rebuild's values bit for bit (and the planning grids have none); a grid whose
// digests are not those of the given world and robot; a grid whose build the plan does not
// reproduce.
//
// The Direct method's pair "obstacle touched, robot full" uses the coverage threshold without
// the vertex marks (cspace_build.cpp), the FFT methods the touched raster with them; the update
// follows the grid's method, so it reproduces either.
//
// Cost of update(): O(polygons + their vertices) for the diff; O(rows the changed polygons'
// boxes reach × frame width) for rasterizing and diffing those rows; and per orientation
// O((changed box + 2·reach)² / 64 · kernel runs · log2 64) word operations for the samples whose
// window meets a change (the kernels' bounding boxes give the window). Plus a copy of the
// packed classes (2 bits per sample: 23.6 MB for 1024 × 640 × 144) and of the summaries.
// Measured (bench/bench_grid_update: `nice -n 5 build/bench/bench_grid_update`; 2 cores shared
// with other jobs, load average ~10): on the warehouse map's planning grid (1024 × 640 × 144,
// robot car) a rebuild takes 2.9–3.9 s; adding or removing a 0.5 / 1 / 2 m box in an aisle costs
// 7.5–8 / 8.5–9 / 13–15 ms of CPU time (both threads together) and a median wall time of
// 11–20 / 14–26 / 24–31 ms on that loaded machine: 100–230× faster than the rebuild. A 1 m
// square of cells set on a rack row's end through worldFromOccupancyGrid (its rectangles split)
// costs 15–23 ms of CPU, 22–50 ms of wall time at that load (60–125×): near obstacles more
// samples need all three collision pairs. The orientations are shared out one at a time (a
// worker that loses its core holds back one orientation, not half of them).
// Memory: the four bitsets (1 bit per frame pixel each), the kernels' bits, a copy of the
// world's polygons and of the summaries.
//
// Thread safety: a GridUpdater is NOT thread-safe (one caller at a time); the grids it returns
// are immutable and may be read by any number of threads while later updates run.
#pragma once

#include <cstddef>
#include <memory>

#include "dmg/cspace/cspace.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

struct GridUpdateStats {
  std::size_t polygonsRemoved = 0;    ///< including kept polygons whose relative order changed
  std::size_t polygonsAdded = 0;      ///< the same
  std::size_t rowsRasterized = 0;     ///< frame rows re-rasterized
  std::size_t changedPixels = 0;      ///< frame pixels where Touched, Half or Full changed
  std::size_t recomputedSamples = 0;  ///< samples whose window meets a changed pixel
  std::size_t changedSamples = 0;     ///< samples whose class changed
  double seconds = 0;                 ///< wall time of update()
};

class GridUpdater {
 public:
  /// `grid` was built (or loaded) for `world` and `robot` without overlap values. Throws
  /// std::invalid_argument otherwise (see above), naming what differs.
  GridUpdater(std::shared_ptr<const OverlapGrid> grid, const World& world, const Robot& robot);
  ~GridUpdater();
  GridUpdater(GridUpdater&&) noexcept;
  GridUpdater& operator=(GridUpdater&&) noexcept;

  /// The grid of `newWorld`: a new grid (the current one when the worlds' polygons are the
  /// same, in the same order). Its info().worldDigest is newWorld's digest. Afterwards the
  /// updater holds newWorld's state. On an exception the updater is unchanged.
  std::shared_ptr<const OverlapGrid> update(const World& newWorld,
                                            GridUpdateStats* stats = nullptr);

  /// The grid of the current world (the last update's result).
  std::shared_ptr<const OverlapGrid> grid() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace dmg
