#include "dmg/io/cspace_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/states_file.hpp"

namespace dmg {

int nearestSlice(const GridSpec& g, double theta) {
  double t = std::fmod(theta / kTwoPi * g.orientations, g.orientations);
  if (t < 0) t += g.orientations;
  return g.wrapOrientation(static_cast<long long>(std::floor(t + 0.5)));  // t just below N is slice 0
}

RgbImage cspaceSliceImage(const OverlapGrid& grid, int j, double epsilon, int zoom,
                          const PolygonSet& obstacles) {
  const GridSpec& g = grid.spec();
  std::vector<double> cover;
  if (!obstacles.empty())
    cover = rasterizeCoverage(obstacles, PixelFrame{g.nx, g.ny, g.cell, g.originX, g.originY});
  const float* c = grid.hasOverlap() ? grid.overlapData() + g.sliceSize() * j : nullptr;
  auto value = [&](int ix, int iy) { return c ? c[static_cast<std::size_t>(iy) * g.nx + ix] : 0.0f; };
  RgbImage image(g.nx * zoom, g.ny * zoom);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const CellClass cls = grid.classAt(ix, iy, j);
      double r, gr, b;
      if (c) {
        const double grey = 255 * (1 - 0.8 * std::min(1.0f, value(ix, iy)));
        r = gr = b = grey;
      } else {
        r = gr = b = cls == CellClass::Collision ? 80 : 255;
      }
      if (cls == CellClass::Band) {  // amber tint
        r = 0.5 * r + 0.5 * 255;
        gr = 0.5 * gr + 0.5 * 190;
        b = 0.5 * b + 0.5 * 60;
      }
      if (!cover.empty()) {
        const double o = 0.6 * cover[static_cast<std::size_t>(iy) * g.nx + ix];
        r = (1 - o) * r + o * 40;
        gr = (1 - o) * gr + o * 70;
        b = (1 - o) * b + o * 200;
      }
      bool contour = false;
      if (c && value(ix, iy) >= epsilon) {
        const int nx[4] = {ix - 1, ix + 1, ix, ix}, ny[4] = {iy, iy, iy - 1, iy + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && nx[k] < g.nx && ny[k] >= 0 && ny[k] < g.ny && value(nx[k], ny[k]) < epsilon)
            contour = true;
      }
      if (contour) r = 220, gr = 20, b = 20;
      for (int dy = 0; dy < zoom; ++dy)
        for (int dx = 0; dx < zoom; ++dx)
          image.set(ix * zoom + dx, (g.ny - 1 - iy) * zoom + dy, static_cast<std::uint8_t>(r),
                    static_cast<std::uint8_t>(gr), static_cast<std::uint8_t>(b));
    }
  return image;
}

std::vector<float> classValues(const OverlapGrid& grid) {
  const GridSpec& g = grid.spec();
  std::vector<float> values(g.size());
  for (int j = 0; j < g.orientations; ++j)
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix)
        values[g.index(ix, iy, j)] = static_cast<float>(grid.classAt(ix, iy, j));
  return values;
}

std::string queryStatesCsv(const OverlapGrid& grid, const std::string& statesPath,
                           std::array<std::size_t, 4>& counts) {
  counts = {0, 0, 0, 0};
  std::ostringstream out;
  out.precision(17);  // %.17g: the echoed state reads back as the double that was read
  out << "x,y,theta,overlap,class\n";
  forEachState(statesPath, [&](double x, double y, double theta) {
    const CellClass c = grid.classify(x, y, theta);
    ++counts[static_cast<int>(c)];
    out << x << ',' << y << ',' << theta << ',';
    if (grid.hasOverlap()) out << grid.overlap(x, y, theta);
    out << ',' << toString(c) << '\n';
  });
  return out.str();
}

}  // namespace dmg
