#include "dmg/io/cspace_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "dmg/core/nearest_orientation.hpp"
#include "dmg/geometry/geometry.hpp"
#include "dmg/io/states_file.hpp"
#include "io/detail/legend.hpp"

namespace dmg {

int nearestSlice(const GridSpec& g, double theta) { return nearestOrientation(g, theta); }

namespace {

// The picture's colours, one place for the map and its legend (so a swatch is exactly the
// colour it explains). Channels stay double until a pixel is written, then are truncated.
using Rgb = std::array<double, 3>;

Rgb greyOf(double c) {  // c = 0 white, c >= 1 the darkest grey (not black: black is the legend's)
  const double grey = 255 * (1 - 0.8 * std::min(1.0, c));
  return {grey, grey, grey};
}
constexpr double kCollisionGrey = 80;  // without stored c
Rgb bandTint(const Rgb& under) {       // amber, half opaque
  return {0.5 * under[0] + 0.5 * 255, 0.5 * under[1] + 0.5 * 190, 0.5 * under[2] + 0.5 * 60};
}
Rgb obstacleCover(const Rgb& under, double coverage) {  // blue, at most 60% opaque
  const double o = 0.6 * coverage;
  return {(1 - o) * under[0] + o * 40, (1 - o) * under[1] + o * 70, (1 - o) * under[2] + o * 200};
}
constexpr Rgb kContour{220, 20, 20};

detail::Colour pixelOf(const Rgb& c) {
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
          static_cast<std::uint8_t>(c[2])};
}

std::string levelText(double epsilon) {
  std::ostringstream out;
  out.precision(3);
  out << epsilon;
  return out.str();
}

}  // namespace

RgbImage cspaceSliceImage(const OverlapGrid& grid, int j, double epsilon, int zoom,
                          const PolygonSet& obstacles) {
  const GridSpec& g = grid.spec();
  std::vector<double> cover;
  if (!obstacles.empty())
    cover = rasterizeCoverage(obstacles, PixelFrame{g.nx, g.ny, g.cell, g.originX, g.originY});
  const float* c = grid.hasOverlap() ? grid.overlapData() + g.sliceSize() * j : nullptr;
  auto value = [&](int ix, int iy) {
    return c ? c[static_cast<std::size_t>(iy) * g.nx + ix] : 0.0f;
  };
  RgbImage image(g.nx * zoom, g.ny * zoom);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const CellClass cls = grid.classAt(ix, iy, j);
      Rgb colour = c ? greyOf(value(ix, iy)) : greyOf(0);
      if (!c && cls == CellClass::Collision)
        colour = {kCollisionGrey, kCollisionGrey, kCollisionGrey};
      if (cls == CellClass::Band) colour = bandTint(colour);
      if (!cover.empty())
        colour = obstacleCover(colour, cover[static_cast<std::size_t>(iy) * g.nx + ix]);
      bool contour = false;
      if (c && value(ix, iy) >= epsilon) {
        const int nx[4] = {ix - 1, ix + 1, ix, ix}, ny[4] = {iy, iy, iy - 1, iy + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && nx[k] < g.nx && ny[k] >= 0 && ny[k] < g.ny &&
              value(nx[k], ny[k]) < epsilon)
            contour = true;
      }
      if (contour) colour = kContour;
      const detail::Colour p = pixelOf(colour);
      for (int dy = 0; dy < zoom; ++dy)
        for (int dx = 0; dx < zoom; ++dx)
          image.set(ix * zoom + dx, (g.ny - 1 - iy) * zoom + dy, p[0], p[1], p[2]);
    }
  // The legend names what this picture can show: c's grey levels and the contour when c is
  // stored, the classes' colours otherwise, the band (over c = 0) and the obstacles if drawn.
  std::vector<detail::LegendEntry> legend;
  if (c) {
    legend.push_back({pixelOf(greyOf(0)), "OVERLAP 0"});
    legend.push_back({pixelOf(greyOf(1)), "OVERLAP 1"});
    legend.push_back({pixelOf(kContour), "OVERLAP = " + levelText(epsilon)});
  } else {
    legend.push_back({pixelOf(greyOf(0)), "FREE"});
    legend.push_back({pixelOf({kCollisionGrey, kCollisionGrey, kCollisionGrey}), "COLLISION"});
  }
  legend.push_back({pixelOf(bandTint(greyOf(0))), "BAND"});
  if (!cover.empty()) legend.push_back({pixelOf(obstacleCover(greyOf(0), 1)), "OBSTACLES"});
  return detail::withLegend(image, legend);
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
