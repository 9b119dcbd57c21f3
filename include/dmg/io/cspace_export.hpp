// An overlap grid for people and for other tools: the paper's Figs. 3–4 as a PNG slice, the
// classes as one array (numpy's (N, ny, nx) layout, GridSpec::index), states looked up as CSV.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dmg/cspace/cspace.hpp"
#include "dmg/io/png_image.hpp"

namespace dmg {

/// The orientation slice nearest to theta (radians, any value: wrapped onto the grid's N): the
/// rule of OverlapGrid::nearestSample, dmg/core/nearest_orientation.hpp.
int nearestSlice(const GridSpec& grid, double theta);

/// Slice `j` as a picture, `zoom` pixels per cell, y up: the C-obstacle's grey levels (c = 0
/// white; without stored overlap, collision samples dark), the band tinted amber, the contour
/// c = epsilon in red, and `obstacles` (may be empty) over it in semi-transparent blue, so the
/// C-obstacle shows inside the obstacles too. Below the map (whose pixels start at (0, 0)) a
/// legend strip: a black line, then a swatch of exactly each colour with its label: with c
/// "OVERLAP 0" (white), "OVERLAP 1" (the darkest grey) and "OVERLAP = ε" (the contour),
/// without c "FREE" and "COLLISION"; then "BAND" (the tint over white) and, with obstacles,
/// "OBSTACLES" (the blue over white). The image is wider than nx·zoom only when a legend
/// entry would not fit.
RgbImage cspaceSliceImage(const OverlapGrid& grid, int j, double epsilon, int zoom,
                          const PolygonSet& obstacles = {});

/// Every sample's CellClass as a number (0 free, 1 band, 2 collision), in grid index order.
std::vector<float> classValues(const OverlapGrid& grid);

/// The states of a states file (dmg/io/states_file.hpp) looked up: the CSV lines
/// `x,y,theta,overlap,class` under that header (overlap empty when the grid holds none; the
/// numbers at 17 significant digits, theta as forEachState wraps it), and
/// how many states fell in each CellClass. Throws as forEachState, before any line is
/// returned, so a malformed file leaves no half-written output.
std::string queryStatesCsv(const OverlapGrid& grid, const std::string& statesPath,
                           std::array<std::size_t, 4>& counts);

}  // namespace dmg
