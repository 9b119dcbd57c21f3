// Polygon worlds and polygon robots made in memory, normalised and checked by the same code as
// the polygon-world and robot files (dmg/io/world.hpp): what a file accepts, these accept,
// with the same result, and what a file refuses they refuse with the same words, naming the
// argument instead of the file.
//
// Both go through verifiedUnion() (dmg/geometry/geometry.hpp): rings in any orientation, the
// non-zero fill rule, then an independent check that the result is the union. Take these
// rather than filling World::obstacles or Robot::shape yourself: a clockwise ring, an
// overlap or a self-crossing outline put there directly is not normalised, so areas,
// coverages and the C-space grid come out wrong without a word.
//
// Robots differ from worlds in one rule, the robot file's: an outline whose edges cross is
// refused (naming the first two edges that cross), because it is almost always a vertex-order
// mistake and its union would be a shape the user did not mean; an obstacle ring that crosses
// itself is read as the union of its lobes. A clockwise outline, repeated points and
// zero-area spikes are simply normalised away.
//
// Errors: std::invalid_argument "<what> '<field>': <expected>", e.g.
//   robot 'points': expected a simple polygon whose edges do not cross (edges 0 and 2 ...)
//   polygon world 'bounds': expected min_x < max_x and min_y < max_y
#pragma once

#include <optional>
#include <string>

#include "dmg/geometry/geometry.hpp"
#include "dmg/scene/world.hpp"

namespace dmg {

/// Obstacles from polygons (outer ring + holes, as the polygon YAML's `polygons:` list), in
/// world coordinates. extent = `bounds` (min < max on both axes) when given, else the
/// obstacles' bounding box (then at least one obstacle is needed). source = "polygons".
World worldFromPolygons(const PolygonSet& polygons,
                        const std::optional<Box2>& bounds = std::nullopt);

/// A polygon robot from its outline in the body frame (reference point at the origin), as
/// the robot YAML's `type: polygon` `points:`: at least 3 points, finite, any orientation,
/// positive area, edges not crossing. source = "points".
Robot robotFromPoints(const Ring& points, const std::string& name = "");

/// Nav2's `footprint` parameter: "[[x0, y0], [x1, y1], ...]", at least 3 points of 2
/// numbers, commas between numbers and between points, spaces, tabs and line breaks
/// anywhere between tokens, nothing after the closing bracket. Numbers as C++ reads decimal
/// doubles (an optional sign, digits, '.', exponent; no inf or nan). Nav2 keeps them as
/// float (it reads them with parseVVF into std::vector<float>); here they keep the double
/// the text means, a difference below 1e-7 relative. Nav2 also lets commas be left out and
/// lists follow the closing bracket; those are errors here, naming the character offset.
/// Throws std::invalid_argument "footprint: ..." on any malformed text.
Ring parseFootprint(const std::string& text);
/// robotFromPoints(parseFootprint(footprint)); source = "footprint".
Robot robotFromFootprint(const std::string& footprint, const std::string& name = "");

}  // namespace dmg
