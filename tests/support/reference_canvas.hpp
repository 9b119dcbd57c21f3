// The whole-frame fill that WorldCanvas::fill (dmg/io/world_image.hpp) replaced, kept as the
// reference of tests/io/test_world_image.cpp (byte identity) and as the baseline of
// bench/bench_plan_picture.cpp: the area coverage of the WHOLE frame (rasterizeCoverage,
// itself tested against exact polygon clipping in tests/geometry/test_rasterize.cpp) blended
// into EVERY pixel.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dmg/geometry/geometry.hpp"
#include "dmg/io/png_image.hpp"

namespace dmg::test {

/// The former WorldCanvas: its frame (the constructor's arithmetic) and its whole-frame fill.
struct ReferenceCanvas {
  PixelFrame frame;
  RgbImage image;

  ReferenceCanvas(const Box2& view, int maxPixels) {
    const double pixel = std::max(view.maxX - view.minX, view.maxY - view.minY) / maxPixels;
    frame.nx = std::max(1, static_cast<int>(std::ceil((view.maxX - view.minX) / pixel - 1e-9)));
    frame.ny = std::max(1, static_cast<int>(std::ceil((view.maxY - view.minY) / pixel - 1e-9)));
    frame.cell = pixel;
    frame.originX = view.minX + pixel / 2;
    frame.originY = view.minY + pixel / 2;
    image = RgbImage(frame.nx, frame.ny, 255);
  }

  void fill(const PolygonSet& shape, const std::array<std::uint8_t, 3>& rgb, double opacity) {
    const std::vector<double> coverage = rasterizeCoverage(shape, frame);
    for (int y = 0; y < frame.ny; ++y)
      for (int x = 0; x < frame.nx; ++x) {
        double alpha = opacity * coverage[static_cast<std::size_t>(y) * frame.nx + x];
        if (!(alpha > 0)) continue;
        alpha = std::min(alpha, 1.0);
        std::uint8_t* p = image.pixel(x, frame.ny - 1 - y);
        for (int c = 0; c < 3; ++c)
          p[c] = static_cast<std::uint8_t>(std::lround((1 - alpha) * p[c] + alpha * rgb[c]));
      }
  }
};

}  // namespace dmg::test
