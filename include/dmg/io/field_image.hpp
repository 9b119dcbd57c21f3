// Pictures of a field with the outline of a set drawn over it: the workspace figures of
// Kyatkin & Chirikjian (grey densities, the reachable set's boundary in red).
#pragma once

#include "dmg/core/grid.hpp"
#include "dmg/io/png_image.hpp"

namespace dmg {

/// Every orientation slice of `values` as grey levels (sliceImage, one scale for all slices
/// so that they compare), tiled θ_0 first, 5 per row (10 beyond 10 slices), with the boundary
/// of `set` in red: the samples of the set (> 0) with a 4-neighbour outside it. Cells are 2×2
/// pixels on grids narrower than 200 samples. Throws std::invalid_argument when the two
/// fields do not share a grid.
RgbImage slicesWithContour(const Field<float>& values, const Field<float>& set, GreyScale scale);

}  // namespace dmg
