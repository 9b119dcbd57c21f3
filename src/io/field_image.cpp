#include "dmg/io/field_image.hpp"

#include <algorithm>
#include <stdexcept>

namespace dmg {

RgbImage slicesWithContour(const Field<float>& values, const Field<float>& set, GreyScale scale) {
  const GridSpec& g = values.spec();
  if (set.spec() != g)
    throw std::invalid_argument("slicesWithContour: the set's grid " + set.spec().describe() +
                                " is not the values' " + g.describe());
  const int zoom = g.nx < 200 ? 2 : 1;  // small grids would make a tiny picture
  float maxValue = 0;
  for (float v : values.values()) maxValue = std::max(maxValue, v);
  std::vector<RgbImage> tiles;
  for (int j = 0; j < g.orientations; ++j) {
    RgbImage im = sliceImage(values, j, scale, maxValue, zoom);
    auto in = [&](int ix, int iy) {
      return ix >= 0 && iy >= 0 && ix < g.nx && iy < g.ny && set(ix, iy, j) > 0;
    };
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        if (!in(ix, iy) || (in(ix - 1, iy) && in(ix + 1, iy) && in(ix, iy - 1) && in(ix, iy + 1)))
          continue;
        const int top = (g.ny - 1 - iy) * zoom;  // as sliceImage: y up
        for (int dy = 0; dy < zoom; ++dy)
          for (int dx = 0; dx < zoom; ++dx) im.set(ix * zoom + dx, top + dy, 220, 0, 0);
      }
    tiles.push_back(std::move(im));
  }
  return tileImages(tiles, g.orientations <= 10 ? 5 : 10);
}

}  // namespace dmg
