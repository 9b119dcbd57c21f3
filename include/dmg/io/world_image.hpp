// Pictures of worlds, robots and paths (PNG via png_image.hpp), for people who would rather
// look than read: the planning demo and `dmg plan --png` draw with these.
#pragma once

#include <vector>

#include "dmg/io/png_image.hpp"
#include "dmg/io/world.hpp"

namespace dmg {

/// A canvas over a world box: pixel (0, 0) is the top-left corner, y points up in the world.
class WorldCanvas {
 public:
  /// The box `view` at `maxPixels` pixels along its longer side.
  WorldCanvas(const Box2& view, int maxPixels = 900);

  /// Obstacles in dark blue over white.
  void drawObstacles(const PolygonSet& obstacles);
  /// Polygons filled with `rgb` at `opacity` (area-weighted, so edges are smooth). Costs the
  /// rows of the polygons' box times the columns from the canvas's left side to the box's
  /// right side (both clipped to the canvas), not the whole canvas: a plan's picture fills a
  /// small robot a hundred times. The pixels are those of rasterizing the whole frame and
  /// blending every pixel, byte for byte (tests/io/test_world_image.cpp): rows come from
  /// rasterizeCoverageRows, bit-identical to the full raster's; cutting the frame off right of
  /// the box changes no value left of the cut (a pixel's coverage is a prefix sum of the
  /// differences to its left); and the pixels outside the box get coverage 0 or a rounding
  /// residue (~1e-16) that blends to the same byte. The box does not start the columns at its
  /// left side because moving the frame's origin would round the pixel coordinates anew. A
  /// shape with a non-finite coordinate falls back to the whole frame, as before. Throws
  /// std::invalid_argument for a non-finite opacity.
  void fill(const PolygonSet& shape, const std::array<std::uint8_t, 3>& rgb, double opacity);
  /// The robot at pose g.
  void drawRobot(const PolygonSet& robot, const Pose2& g, const std::array<std::uint8_t, 3>& rgb,
                 double opacity);
  /// A polyline through the points, `width` pixels wide.
  void drawPolyline(const std::vector<Point2>& points, const std::array<std::uint8_t, 3>& rgb,
                    double width = 2);

  const RgbImage& image() const { return image_; }
  double pixelSize() const { return pixel_; }

 private:
  void blend(int px, int py, const std::array<std::uint8_t, 3>& rgb, double alpha);
  Box2 view_;
  double pixel_ = 1;
  PixelFrame frame_;
  RgbImage image_;
};

}  // namespace dmg
