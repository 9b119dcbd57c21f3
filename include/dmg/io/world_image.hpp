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
  /// Polygons filled with `rgb` at `opacity` (area-weighted, so edges are smooth).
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
