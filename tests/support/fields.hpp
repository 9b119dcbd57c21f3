// Test inputs shared by the transform tests: smooth random fields and small indicator sets.
#pragma once

#include <cmath>
#include <random>

#include "dmg/core/grid.hpp"

namespace dmg::test {

/// A sum of `bumps` Gaussians per slice with random centres, widths and weights; smooth in
/// space, different in every orientation.
template <class T>
/// Centres lie within reach·(half width) of the origin, widths are minWidth..maxWidth times
/// the half width.
Field<T> randomSmoothField(const GridSpec& g, unsigned seed, int bumps = 3, double reach = 0.4,
                           double minWidth = 0.1, double maxWidth = 0.2) {
  std::mt19937 rng(seed);
  const double half = 0.5 * std::min(g.nx, g.ny) * g.cell;
  std::uniform_real_distribution<double> pos(-reach * half, reach * half);
  std::uniform_real_distribution<double> width(minWidth * half, maxWidth * half);
  std::uniform_real_distribution<double> weight(0.2, 1.0);
  Field<T> f(g);
  for (int j = 0; j < g.orientations; ++j)
    for (int b = 0; b < bumps; ++b) {
      const double cx = pos(rng), cy = pos(rng), s = width(rng), w = weight(rng);
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix) {
          const double dx = g.x(ix) - cx, dy = g.y(iy) - cy;
          f(ix, iy, j) += static_cast<T>(w * std::exp(-(dx * dx + dy * dy) / (2 * s * s)));
        }
    }
  return f;
}

/// 1 on a few random small blobs (discs of 1–3 cells radius) per slice, 0 elsewhere.
template <class T>
Field<T> randomIndicatorField(const GridSpec& g, unsigned seed, int blobs = 2, double reach = 0.2) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> offX(-static_cast<int>(reach * g.nx),
                                          static_cast<int>(reach * g.nx));
  std::uniform_int_distribution<int> offY(-static_cast<int>(reach * g.ny),
                                          static_cast<int>(reach * g.ny));
  std::uniform_real_distribution<double> radius(1.0, 3.0);
  Field<T> f(g);
  for (int j = 0; j < g.orientations; ++j)
    for (int b = 0; b < blobs; ++b) {
      const int cx = g.nx / 2 + offX(rng), cy = g.ny / 2 + offY(rng);
      const double r = radius(rng);
      for (int iy = 0; iy < g.ny; ++iy)
        for (int ix = 0; ix < g.nx; ++ix)
          if (std::hypot(ix - cx, iy - cy) <= r) f(ix, iy, j) = T(1);
    }
  return f;
}

/// The group delta at g = (cell-aligned translation (tx, ty) cells from the origin, A_k).
template <class T>
Field<T> delta(const GridSpec& g, int tx, int ty, int k) {
  Field<T> f(g);
  f(g.nx / 2 + tx, g.ny / 2 + ty, k) = static_cast<T>(1.0 / g.cellVolume());
  return f;
}

}  // namespace dmg::test
