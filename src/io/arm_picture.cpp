// The arm motion picture (arm_picture.hpp).
#include "io/detail/arm_picture.hpp"

#include <algorithm>

#include "dmg/io/png_image.hpp"

namespace dmg::detail {
namespace {

Box2 viewOf(const Arm& arm, const Pose2& base, const World& world) {
  const double r = arm.reach() * 1.05;
  Box2 view{base.x - r, base.y - r, base.x + r, base.y + r};
  if (!world.extent.empty()) {
    view.minX = std::min(view.minX, world.extent.minX);
    view.minY = std::min(view.minY, world.extent.minY);
    view.maxX = std::max(view.maxX, world.extent.maxX);
    view.maxY = std::max(view.maxY, world.extent.maxY);
  }
  return view;
}

ArmBodyOptions widened(ArmBodyOptions o, double pixel) {
  o.linkWidth = std::max(o.linkWidth, 2 * pixel);
  return o;
}

}  // namespace

ArmPicture::ArmPicture(const Arm& arm, const ArmBodyOptions& body, const World& world,
                       int maxPixels)
    : canvas(viewOf(arm, body.base, world), maxPixels),
      wideBody(arm, widened(body, canvas.pixelSize())) {
  canvas.drawObstacles(world.obstacles);
}

void ArmPicture::drawArm(const std::vector<ArmLink>& links, const std::array<std::uint8_t, 3>& rgb,
                         double opacity) {
  PolygonSet polygons;
  for (const ArmLink& l : links) polygons.push_back(wideBody.polygon(l));
  canvas.fill(polygons, rgb, opacity);
}

void ArmPicture::drawMotion(const std::vector<ArmLink>& start,
                            const std::vector<std::vector<ArmLink>>& path,
                            const std::vector<Point2>& trace) {
  const std::size_t shown = std::min<std::size_t>(8, path.size());
  for (std::size_t k = 1; k + 1 < shown; ++k)
    drawArm(path[k * (path.size() - 1) / (shown - 1)], {90, 120, 200}, 0.35);
  drawArm(start, {30, 170, 60}, 0.9);
  if (!path.empty()) drawArm(path.back(), {240, 140, 20}, 0.9);
  canvas.drawPolyline(trace, {220, 30, 30}, 2);
}

void ArmPicture::drawGoal(const Pose2& g, double reach) {
  const double a = 0.08 * reach;  // an arrow along the goal frame's x axis
  const auto tip = g.apply(a, 0), left = g.apply(0.7 * a, 0.2 * a),
             right = g.apply(0.7 * a, -0.2 * a);
  canvas.drawPolyline(
      {{g.x, g.y}, {tip[0], tip[1]}, {left[0], left[1]}, {tip[0], tip[1]}, {right[0], right[1]}},
      {200, 0, 0}, 3);
}

void ArmPicture::write(const std::string& pngPath) const { writePng(pngPath, canvas.image()); }

}  // namespace dmg::detail
