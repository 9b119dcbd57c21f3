// The one path from raw shapes and cells to a World or a Robot, shared by the in-memory
// builders (dmg/scene/occupancy_grid.hpp, dmg/scene/shapes.hpp) and the file readers
// (src/io/ros_map.cpp, polygon_world.cpp, robot_file.cpp). Each check throws FieldError with
// the field it blames and what was expected; the builders name the argument
// ("occupancy grid 'data': ..."), the readers turn the field into the file, key and line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/occupancy_grid.hpp"
#include "dmg/scene/world.hpp"

namespace dmg::detail {

struct FieldError : std::invalid_argument {
  FieldError(std::string field_, const std::string& what)
      : std::invalid_argument(what), field(std::move(field_)) {}
  std::string field;  ///< "data", "resolution", "origin", "polygons", "bounds", "points", ...
};

/// "<owner> '<field>': <what>" as std::invalid_argument, for the in-memory builders.
[[noreturn]] void throwNamed(const std::string& owner, const FieldError& e);

/// How messages call the grid: a map file's "pixel image" of "pixels", or a "cell grid".
struct GridWords {
  const char* grid;   ///< "pixel image"
  const char* thing;  ///< "image"
  const char* cell;   ///< "pixel"
  const char* cells;  ///< "pixels"
};
inline constexpr GridWords kImageWords{"pixel image", "image", "pixel", "pixels"};
inline constexpr GridWords kGridWords{"cell grid", "grid", "cell", "cells"};

/// Cell values as bytes: an int8 value v is the byte (uint8_t)v, so -1 is 255 either way.
/// `signedValues` only says how an invalid byte is printed. Blames "width", "height", "data",
/// "resolution", "origin" or "occupiedThreshold". Row 0 at the origin (occupancy_grid.hpp).
World occupancyGridWorld(const std::uint8_t* cells, std::size_t size, const OccupancyGridInfo& info,
                         const OccupancyGridOptions& options, const GridWords& words,
                         bool signedValues);

/// The polygon world: verifiedUnion of `raw` ("polygons": "invalid polygons: ..."), extent
/// from `bounds` ("bounds": min < max) or the obstacles' box ("bounds": missing when there
/// are none). Rings are checked first ("polygons[i].outer", "polygons[i].holes[h]": at least
/// 3 points; finite).
World polygonWorld(const PolygonSet& raw, const std::optional<Box2>& bounds);

/// A ring's points, for the messages a file gives per field: at least 3, every coordinate
/// finite ("<field>[i]").
void checkRingPoints(const Ring& ring, const std::string& field);

/// A robot's shape: verifiedUnion of `raw` ("invalid shape: ..."), positive area, and, when
/// `outline` is given (a polygon robot: raw is that one ring), edges that do not cross.
/// Every failure blames `field`.
PolygonSet robotShape(const PolygonSet& raw, const Ring* outline, const std::string& field);

}  // namespace dmg::detail
