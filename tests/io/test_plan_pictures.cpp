// planPicture (dmg/io/plan_pictures.hpp): the picture in memory has the problem's bounds at
// maxPixels along the longer side, its pixels show the obstacles, the path, the start and the
// goal where the world puts them, and drawPlan writes exactly that picture.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dmg/io/plan_pictures.hpp"
#include "dmg/io/png_image.hpp"
#include "dmg/scene/shapes.hpp"

namespace {

using dmg::Pose2;
using dmg::RgbImage;

dmg::Problem smallProblem() {
  dmg::Problem p;
  p.world = dmg::worldFromPolygons({dmg::Polygon{{{8, 2}, {12, 2}, {12, 8}, {8, 8}}, {}}},
                                   dmg::Box2{0, 0, 20, 10});
  p.robot = dmg::robotFromPoints({{-0.5, -0.25}, {0.5, -0.25}, {0.5, 0.25}, {-0.5, 0.25}}, "car");
  p.bounds = {0, 0, 20, 10};
  p.start = {3, 5, 0};
  p.goal = {17, 5, 0};
  return p;
}

// The pixel over world point (x, y): 0.1 m pixels, row 0 at the top (y = 10).
std::array<int, 3> at(const RgbImage& im, double x, double y) {
  const int px = static_cast<int>(x / 0.1), py = im.height - 1 - static_cast<int>(y / 0.1);
  const std::uint8_t* p = im.rgb.data() + 3 * (static_cast<std::size_t>(py) * im.width + px);
  return {p[0], p[1], p[2]};
}

}  // namespace

TEST(PlanPictures, PixelsShowTheWorldThePathAndTheEnds) {
  const dmg::Problem p = smallProblem();
  const std::vector<Pose2> dense = {{3, 5, 0}, {3, 9, 0}, {17, 9, 0}, {17, 5, 0}};
  const RgbImage im = dmg::planPicture(p, dense, 200);
  ASSERT_EQ(im.width, 200);
  ASSERT_EQ(im.height, 100);
  ASSERT_EQ(im.rgb.size(), 3u * 200 * 100);
  EXPECT_EQ(at(im, 10.05, 5.05), (std::array<int, 3>{40, 70, 200}));   // inside the obstacle
  EXPECT_EQ(at(im, 0.55, 0.55), (std::array<int, 3>{255, 255, 255}));  // empty space
  const auto start = at(im, 3.05, 4.85), goal = at(im, 17.05, 4.85), path = at(im, 10.05, 9.05);
  EXPECT_GT(start[1], start[0] + 60) << "the start is drawn green";
  EXPECT_GT(goal[0], goal[1] + 100) << "the goal is drawn red";
  EXPECT_GT(path[0], path[1] + 100) << "the path is drawn red";
}

TEST(PlanPictures, DrawPlanWritesThePicture) {
  const dmg::Problem p = smallProblem();
  const std::vector<Pose2> dense = {{3, 5, 0}, {3, 9, 1}, {17, 9, 2}, {17, 5, 0}};
  const std::string path = ::testing::TempDir() + "plan_picture.png";
  dmg::drawPlan(p, dense, path, 300);
  const RgbImage written = dmg::readPng(path), drawn = dmg::planPicture(p, dense, 300);
  EXPECT_EQ(written.width, 300);
  EXPECT_EQ(written.height, 150);
  EXPECT_EQ(written.rgb, drawn.rgb);
  // No path: the world, the start and the goal.
  EXPECT_EQ(dmg::planPicture(p, {}, 300).width, 300);
  EXPECT_THROW(dmg::planPicture(p, dense, 1), std::invalid_argument);
}
