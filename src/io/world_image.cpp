#include "dmg/io/world_image.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
  for (int c = 0; c < 3; ++c)
    p[c] = static_cast<std::uint8_t>(std::lround((1 - alpha) * p[c] + alpha * rgb[c]));
}

namespace {

/// Pixels [x0, x1) × [y0, y1) of a frame: where a shape's coverage can be non-zero.
struct PixelWindow {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

/// The shape's box in the rasterizer's pixel units (the same expressions as rasterize.cpp:
/// pixel ix spans u in [ix, ix + 1]), widened by a pixel each way (a margin: the box's own
/// pixels and the one right of it suffice) and clipped to the frame; the whole frame when a
/// coordinate is not finite.
PixelWindow windowOf(const PolygonSet& shape, const PixelFrame& f) {
  const double inv = 1.0 / f.cell, u0 = f.originX - 0.5 * f.cell, v0 = f.originY - 0.5 * f.cell;
  double uMin = HUGE_VAL, uMax = -HUGE_VAL, vMin = HUGE_VAL, vMax = -HUGE_VAL;
  bool finite = true;
  const auto extend = [&](const Ring& ring) {
    for (const Point2& p : ring) {
      const double u = (p.x - u0) * inv, v = (p.y - v0) * inv;
      finite = finite && std::isfinite(u) && std::isfinite(v);
      uMin = std::min(uMin, u), uMax = std::max(uMax, u);
      vMin = std::min(vMin, v), vMax = std::max(vMax, v);
    }
  };
  for (const Polygon& polygon : shape) {
    extend(polygon.outer);
    for (const Ring& hole : polygon.holes) extend(hole);
  }
  if (!finite) return {0, f.nx, 0, f.ny};
  if (uMin > uMax) return {};  // no vertices: nothing to fill
  // Clamp in double first, so that huge coordinates cannot overflow the int conversion.
  const auto clampTo = [](double x, int n) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(n)));
  };
  return {clampTo(std::floor(uMin) - 1, f.nx), clampTo(std::floor(uMax) + 2, f.nx),
          clampTo(std::floor(vMin) - 1, f.ny), clampTo(std::ceil(vMax) + 1, f.ny)};
}

}  // namespace

void WorldCanvas::fill(const PolygonSet& shape, const std::array<std::uint8_t, 3>& rgb,
                       double opacity) {
  // 0 · NaN is NaN: a non-finite opacity would paint every pixel, not only the shape's.
  if (!std::isfinite(opacity))
    throw std::invalid_argument("WorldCanvas::fill: expected a finite opacity, got " +
                                std::to_string(opacity));
  const PixelWindow w = windowOf(shape, frame_);
  if (w.x0 >= w.x1 || w.y0 >= w.y1) return;
  // Columns [0, x1) of rows [y0, y1): the frame cut off right of the window (see the header).
  PixelFrame cut = frame_;
  cut.nx = w.x1;
  const std::vector<double> coverage = rasterizeCoverageRows(shape, cut, w.y0, w.y1);
  for (int y = w.y0; y < w.y1; ++y) {
    const std::size_t first = static_cast<std::size_t>(y - w.y0) * static_cast<std::size_t>(cut.nx);
    const double* row = &coverage[first];
    for (int x = w.x0; x < w.x1; ++x) blend(x, y, rgb, opacity * row[x]);
  }
}

void WorldCanvas::drawObstacles(const PolygonSet& obstacles) {
  fill(obstacles, {40, 70, 200}, 1.0);
}

void WorldCanvas::drawRobot(const PolygonSet& robot, const Pose2& g,
                            const std::array<std::uint8_t, 3>& rgb, double opacity) {
  fill(transformed(robot, g), rgb, opacity);
}

void WorldCanvas::drawPolyline(const std::vector<Point2>& points,
                               const std::array<std::uint8_t, 3>& rgb, double width) {
  const double radius = width / 2;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double ax = (points[i].x - frame_.originX) / pixel_,
                 ay = (points[i].y - frame_.originY) / pixel_;
    const double bx = (points[i + 1].x - frame_.originX) / pixel_,
                 by = (points[i + 1].y - frame_.originY) / pixel_;
    const int steps = static_cast<int>(std::ceil(std::hypot(bx - ax, by - ay) * 2)) + 1;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps, cx = ax + t * (bx - ax),
                   cy = ay + t * (by - ay);
      for (int y = static_cast<int>(std::floor(cy - radius));
           y <= static_cast<int>(std::ceil(cy + radius)); ++y)
        for (int x = static_cast<int>(std::floor(cx - radius));
             x <= static_cast<int>(std::ceil(cx + radius)); ++x)
          if (std::hypot(x - cx, y - cy) <= radius) blend(x, y, rgb, 1.0);
    }
  }
}

}  // namespace dmg
