// Pictures of plans (plan_pictures.hpp).
#include "dmg/io/plan_pictures.hpp"

#include <algorithm>
#include <cmath>

#include "dmg/io/world_image.hpp"
#include "io/detail/arm_picture.hpp"

namespace dmg {

RgbImage planPicture(const Problem& p, const std::vector<Pose2>& dense, int maxPixels) {
  WorldCanvas canvas(p.bounds, maxPixels);
  canvas.drawObstacles(p.world.obstacles);
  // Robots spaced about one robot radius apart along the path, so the motion reads clearly.
  const double spacing = std::max(maxRadius(p.robot.shape), canvas.pixelSize());
  double travelled = spacing;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    if (i > 0) travelled += std::hypot(dense[i].x - dense[i - 1].x, dense[i].y - dense[i - 1].y);
    if (travelled >= spacing || i + 1 == dense.size()) {
      canvas.drawRobot(p.robot.shape, dense[i], {250, 160, 30}, 0.45);
      travelled = 0;
    }
  }
  std::vector<Point2> line;
  for (const Pose2& g : dense) line.push_back(Point2{g.x, g.y});
  canvas.drawPolyline(line, {220, 30, 30}, 2);
  canvas.drawRobot(p.robot.shape, p.start, {30, 170, 60}, 0.9);
  canvas.drawRobot(p.robot.shape, p.goal, {220, 30, 30}, 0.9);
  return canvas.image();
}

void drawPlan(const Problem& p, const std::vector<Pose2>& dense, const std::string& pngPath,
              int maxPixels) {
  writePng(pngPath, planPicture(p, dense, maxPixels));
}

void drawArmMotion(const ArmBody& body, const World& world, const std::vector<ArmLink>& start,
                   const std::vector<std::vector<ArmLink>>& path, const std::vector<Point2>& trace,
                   const Pose2& goal, const std::string& pngPath, int maxPixels) {
  detail::ArmPicture picture(body.arm(), body.options(), world, maxPixels);
  picture.drawMotion(start, path, trace);
  picture.drawGoal(goal, body.arm().reach());
  picture.write(pngPath);
}

}  // namespace dmg
