// Bilinear interpolation of one slice written for the tests, as the tent-weighted sum over
// the cell centres, sharing no code with Field::sampleSlice (which it checks, and which the
// reference convolutions use): value(x, y) = Σ_centres f(c)·max(0, 1 − |u − c_x|)·
// max(0, 1 − |v − c_y|), with (u, v) the point in cell units clamped to the outermost
// centres (held constant out to the box edge) and 0 outside the box [−½, n − ½]².
#pragma once

#include <algorithm>
#include <cmath>

#include "dmg/core/grid.hpp"

namespace dmg::test {

template <class T>
double tentInterpolation(const Field<T>& f, int j, double x, double y) {
  const GridSpec& g = f.spec();
  const double u = (x - g.originX) / g.cell, v = (y - g.originY) / g.cell;
  if (u < -0.5 || v < -0.5 || u > g.nx - 0.5 || v > g.ny - 0.5) return 0.0;
  const double uc = std::clamp(u, 0.0, g.nx - 1.0), vc = std::clamp(v, 0.0, g.ny - 1.0);
  double sum = 0;
  for (int iy = 0; iy < g.ny; ++iy) {
    const double wy = 1.0 - std::abs(vc - iy);
    if (wy <= 0) continue;
    for (int ix = 0; ix < g.nx; ++ix) {
      const double wx = 1.0 - std::abs(uc - ix);
      if (wx > 0) sum += wx * wy * static_cast<double>(f(ix, iy, j));
    }
  }
  return sum;
}

}  // namespace dmg::test
