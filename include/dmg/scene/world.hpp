// The scene: a world of planar obstacles and a planar rigid robot, as the C-space grid,
// the checkers and the planners take them. io reads them from files (dmg/io/world.hpp);
// a program may make them in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dmg/geometry/geometry.hpp"

namespace dmg {

struct WorldOptions {
  bool unknownIsObstacle = true;  ///< ROS maps: unknown (between the thresholds) cells
};

/// ROS maps: the most obstacle rectangles a map may make (dmg/io/world.hpp says why).
inline constexpr std::size_t kMaxMapRectangles = 100000;

struct World {
  PolygonSet obstacles;  ///< world coordinates, disjoint interiors (see geometry.hpp)
  Box2 extent;           ///< the map's own extent: image area, `bounds`, or the obstacles' box
  std::string source;    ///< the file it was read from
};

struct Robot {
  PolygonSet shape;  ///< body frame, reference point at the origin, disjoint interiors
  std::string name;
  std::string source;  ///< the file it was read from
};

/// A 64-bit digest of the geometry (vertex coordinates, bit-exact) for grid-file checks.
std::uint64_t geometryDigest(const PolygonSet& polygons);
/// A digest as the error messages show it: 16 lower-case hex digits.
std::string digestText(std::uint64_t digest);

}  // namespace dmg
