// A world from an occupancy grid held in memory: a ROS node's nav_msgs/OccupancyGrid, a
// costmap, or any array of cell values with the same meaning. The ROS map file reader
// (dmg/io/world.hpp) decodes its image into these cell values and goes through the same code,
// so a file and an array of the same cells give the same World, bit for bit.
//
// Cell values (nav_msgs/OccupancyGrid): -1 unknown (255 when the array is uint8), 0..100 the
// occupancy probability in percent. Any other value is an error naming the cell.
//
// Layout: row-major, `width` cells per row, cell (col, row) at data[row · width + col], and
// ROW 0 AT THE ORIGIN: cell (0, 0) is the one whose corner is `origin`, rows run along the
// grid's +y. This is OccupancyGrid's order, and NOT an image's: a PGM's first row is its top
// row (the map reader flips it). A grid copied from an image without flipping comes out
// mirrored top to bottom.
//
// Geometry: cell (col, row) is the square [col, col + 1] × [row, row + 1] · resolution in the
// grid's frame, placed by the origin pose: rotated by `yaw` about the origin, then moved to
// (x, y), exactly as the map reader places a map with origin [x, y, yaw]. (Nav2's costmap
// ignores the yaw; map_server keeps it; we honour it, as the map reader does.) From a
// geometry_msgs/Pose take yaw = tf2::getYaw(pose.orientation) (a planar map's quaternion).
//
// Obstacles: a cell is an obstacle when its value is >= `occupiedThreshold`, or when it is -1
// and `unknownIsObstacle`; every other cell is free. The default threshold, 100, is the map
// reader's rule (value 100 = OCC_GRID_OCCUPIED, what map_server gives an occupied pixel) and
// Nav2's static layer default (lethal_cost_threshold 100, trinary_costmap): a map gives the
// same obstacles either way. A costmap published as OccupancyGrid holds 0..100 (Nav2 maps
// LETHAL to 100, INSCRIBED to 99, the inflated costs to 1..98), so a lower threshold treats
// high costs as walls; it is an option here, not in the map files, because only an
// in-memory grid is likely to be a costmap.
//
// The obstacle cells become disjoint rectangles (runs of cells per row, a run identical to
// the one below extending its rectangle), counted before any is made: more than
// kMaxMapRectangles is refused (dmg/io/world.hpp says why), so memory stays bounded. The
// extent is the grid's rectangle (its bounding box when rotated), and the same coordinate
// limits as the map files hold: the grid within ±1e9 m of (0, 0) and within 2^40 cells of
// it (where doubles still resolve a cell).
//
// Errors: std::invalid_argument "occupancy grid '<field>': <what was expected>", with the
// map files' wording, for: width or height < 1, width · height overflowing, data.size() !=
// width · height, a resolution that is not finite and > 0, a non-finite origin or yaw, an
// extent beyond the limits above, a cell value outside -1..100, a threshold outside 1..100,
// too many rectangles. Memory: the rectangles made, after all of these checks passed; the
// count before them takes constant memory, so nothing grows with the grid (a 2^24-cell row
// of a checkerboard, 2^23 rectangles, is refused at 26 MB peak, the grid's 16 MB included).
// Time: linear in the cells, 0.13 s for 8000 x 8000 cells (5380 rectangles) on a loaded
// 2-core machine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dmg/scene/world.hpp"

namespace dmg {

/// nav_msgs/MapMetaData's geometry. Sizes are signed so that a negative size (from a cast)
/// is refused by name instead of read as a huge unsigned one; ROS's uint32 fits.
struct OccupancyGridInfo {
  std::int64_t width = 0;   ///< cells per row
  std::int64_t height = 0;  ///< rows
  double resolution = 0;    ///< metres per cell side
  double originX = 0;       ///< world position of cell (0, 0)'s outer corner
  double originY = 0;
  double originYaw = 0;  ///< radians: the grid's +x direction in the world
};

/// Nav2's default lethal threshold, the map files' rule (see the file comment).
inline constexpr int kOccupiedCellValue = 100;

struct OccupancyGridOptions {
  bool unknownIsObstacle = true;
  int occupiedThreshold = kOccupiedCellValue;  ///< 1..100: values >= it are obstacles
  OccupancyGridOptions() = default;
  /// The map files' options: a program that reads maps and grids treats both alike.
  OccupancyGridOptions(const WorldOptions& world)  // NOLINT(google-explicit-constructor)
      : unknownIsObstacle(world.unknownIsObstacle) {}
};

/// `size` cells from `data` (OccupancyGrid::data is std::vector<int8_t>).
World worldFromOccupancyGrid(const std::int8_t* data, std::size_t size,
                             const OccupancyGridInfo& info,
                             const OccupancyGridOptions& options = {});
/// The same for unsigned bytes (numpy, images): 255 is unknown, 101..254 are errors.
World worldFromOccupancyGrid(const std::uint8_t* data, std::size_t size,
                             const OccupancyGridInfo& info,
                             const OccupancyGridOptions& options = {});

inline World worldFromOccupancyGrid(const std::vector<std::int8_t>& data,
                                    const OccupancyGridInfo& info,
                                    const OccupancyGridOptions& options = {}) {
  return worldFromOccupancyGrid(data.data(), data.size(), info, options);
}
inline World worldFromOccupancyGrid(const std::vector<std::uint8_t>& data,
                                    const OccupancyGridInfo& info,
                                    const OccupancyGridOptions& options = {}) {
  return worldFromOccupancyGrid(data.data(), data.size(), info, options);
}

}  // namespace dmg
