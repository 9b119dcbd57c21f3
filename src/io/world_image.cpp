#include "dmg/io/world_image.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dmg {

WorldCanvas::WorldCanvas(const Box2& view, int maxPixels) : view_(view) {
  if (view.empty() || !(view.maxX > view.minX) || !(view.maxY > view.minY) || maxPixels < 2)
    throw std::invalid_argument("WorldCanvas: expected a non-empty view box and maxPixels >= 2");
  pixel_ = std::max(view.maxX - view.minX, view.maxY - view.minY) / maxPixels;
  frame_.nx = std::max(1, static_cast<int>(std::ceil((view.maxX - view.minX) / pixel_ - 1e-9)));
  frame_.ny = std::max(1, static_cast<int>(std::ceil((view.maxY - view.minY) / pixel_ - 1e-9)));
  frame_.cell = pixel_;
  frame_.originX = view.minX + pixel_ / 2;
  frame_.originY = view.minY + pixel_ / 2;
  image_ = RgbImage(frame_.nx, frame_.ny, 255);
}

void WorldCanvas::blend(int px, int py, const std::array<std::uint8_t, 3>& rgb, double alpha) {
  if (px < 0 || py < 0 || px >= frame_.nx || py >= frame_.ny || alpha <= 0) return;
  alpha = std::min(alpha, 1.0);
  std::uint8_t* p = image_.pixel(px, frame_.ny - 1 - py);
  for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::lround((1 - alpha) * p[c] + alpha * rgb[c]));
}

void WorldCanvas::fill(const PolygonSet& shape, const std::array<std::uint8_t, 3>& rgb, double opacity) {
  const std::vector<double> coverage = rasterizeCoverage(shape, frame_);
  for (int y = 0; y < frame_.ny; ++y)
    for (int x = 0; x < frame_.nx; ++x) blend(x, y, rgb, opacity * coverage[static_cast<std::size_t>(y) * frame_.nx + x]);
}

void WorldCanvas::drawObstacles(const PolygonSet& obstacles) { fill(obstacles, {40, 70, 200}, 1.0); }

void WorldCanvas::drawRobot(const PolygonSet& robot, const Pose2& g, const std::array<std::uint8_t, 3>& rgb,
                            double opacity) {
  fill(transformed(robot, g), rgb, opacity);
}

void WorldCanvas::drawPolyline(const std::vector<Point2>& points, const std::array<std::uint8_t, 3>& rgb,
                               double width) {
  const double radius = width / 2;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double ax = (points[i].x - frame_.originX) / pixel_, ay = (points[i].y - frame_.originY) / pixel_;
    const double bx = (points[i + 1].x - frame_.originX) / pixel_, by = (points[i + 1].y - frame_.originY) / pixel_;
    const int steps = static_cast<int>(std::ceil(std::hypot(bx - ax, by - ay) * 2)) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps, cx = ax + t * (bx - ax), cy = ay + t * (by - ay);
      for (int y = static_cast<int>(std::floor(cy - radius)); y <= static_cast<int>(std::ceil(cy + radius)); ++y)
        for (int x = static_cast<int>(std::floor(cx - radius)); x <= static_cast<int>(std::ceil(cx + radius)); ++x)
          if (std::hypot(x - cx, y - cy) <= radius) blend(x, y, rgb, 1.0);
    }
  }
}

}  // namespace dmg
